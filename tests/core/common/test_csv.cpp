// CSV text fields: plain text as it is, a comma, quote or line break quoted (RFC 4180).
#include <gtest/gtest.h>

#include "gts/common/csv.h"

namespace gts {
namespace {

TEST(Csv, FieldsAreQuotedOnlyWhenTheyMustBe) {
  EXPECT_EQ(csvField("stands on an imposter"), "stands on an imposter");
  EXPECT_EQ(csvField(""), "");
  EXPECT_EQ(csvField("missed, 45 % visible"), "\"missed, 45 % visible\"");
  EXPECT_EQ(csvField("a \"note\""), "\"a \"\"note\"\"\"");
  EXPECT_EQ(csvField("two\nlines"), "\"two\nlines\"");
  EXPECT_EQ(csvField("cr\r"), "\"cr\r\"");
}

}  // namespace
}  // namespace gts
