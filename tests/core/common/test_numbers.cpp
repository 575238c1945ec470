// Locale-independent number text (gts/common/numbers.h). This binary also runs under
// de_DE.UTF-8 (tests/CMakeLists.txt), where printf and strtod use a decimal comma.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>

#include "gts/common/numbers.h"
#include "test_support.h"

namespace gts {
namespace {

TEST(Numbers, ParsesDecimalPointNumbersOnly) {
  EXPECT_EQ(parseDouble("0.93831766755701262"), 0.93831766755701262);
  EXPECT_EQ(parseDouble("-1e-3"), -1e-3);
  EXPECT_EQ(parseDouble("+2.5"), 2.5);
  EXPECT_EQ(parseDouble("7"), 7.0);
  EXPECT_TRUE(std::isnan(*parseDouble("nan")));
  EXPECT_TRUE(std::isinf(*parseDouble("inf")));
  for (const char* bad : {"", "0,5", "1.5x", " 1", "1 ", "+", "++1", "+-1", "abc", "1e400", "0x10"})
    EXPECT_FALSE(parseDouble(bad).has_value()) << "'" << bad << "'";
}

TEST(Numbers, ParsesIntegersWithinRange) {
  EXPECT_EQ(parseInteger("-42"), -42);
  EXPECT_EQ(parseInteger("+42"), 42);
  EXPECT_EQ(parseInt("2147483647"), 2147483647);
  EXPECT_FALSE(parseInt("2147483648").has_value());
  EXPECT_FALSE(parseInt("12345678901234").has_value());  // a 14-digit instance number
  EXPECT_FALSE(parseInteger("99999999999999999999").has_value());
  for (const char* bad : {"", "1.0", "1,000", "1e3", "12a", " 3"})
    EXPECT_FALSE(parseInteger(bad).has_value()) << "'" << bad << "'";
}

TEST(Numbers, FormatsWithAPointAndReadsBackExactly) {
  for (double v : {0.1, 1.0 / 3.0, -2.5e-7, 1e300, 123456789.125, 0.0,
                   std::numeric_limits<double>::denorm_min()}) {
    const std::string text = formatNumber(v);
    EXPECT_EQ(text.find(','), std::string::npos) << text;
    EXPECT_EQ(parseDouble(text), v) << text;
  }
  EXPECT_EQ(formatNumber(0.5), "0.5");
  EXPECT_EQ(formatGeneral(0.958333333, 3), "0.958");
  EXPECT_EQ(formatGeneral(15.0, 6), "15");
  EXPECT_EQ(formatGeneral(1.5e-5, 3), "1.5e-05");
  EXPECT_EQ(formatFixed(0.965, 6), "0.965000");
  EXPECT_EQ(formatFixed(-3.14159, 1), "-3.1");
  EXPECT_EQ(formatFixed(2.0, 0), "2");
}

// What the binary's second run relies on: the locale really is a comma one, so the tests above
// would fail if the functions followed it (and printf here shows what the old code wrote).
TEST(Numbers, TheLocaleRunIsReallyUnderACommaLocale) {
  const char* name = std::getenv("GTS_TEST_LOCALE");
  if (!name) GTEST_SKIP() << "runs in the de_DE. copy of this binary";
  EXPECT_TRUE(test::commaDecimalLocaleActive());
  EXPECT_EQ(std::strtod("0.5", nullptr), 0.0);  // strtod stops at the point
  EXPECT_EQ(formatNumber(0.5), "0.5");
  EXPECT_EQ(parseDouble("0.5"), 0.5);
}

}  // namespace
}  // namespace gts
