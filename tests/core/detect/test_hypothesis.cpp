// The hypothesis set: grouping per view, lookup, replacing a view's hypotheses, thresholds.
#include <gtest/gtest.h>

#include "gts/common/error.h"
#include "gts/dataset/hypothesis.h"

namespace gts {
namespace {

Hypothesis hyp(int scene, int view, int object, double score) {
  Hypothesis h;
  h.sceneId = scene;
  h.viewId = view;
  h.objectId = object;
  h.score = score;
  return h;
}

TEST(HypothesisSet, GroupsPerViewInInsertionOrder) {
  HypothesisSet set;
  set.add(hyp(2, 5, 1, 0.5));
  set.add(hyp(1, 7, 3, 0.9));
  set.add(hyp(2, 5, 4, 0.7));
  EXPECT_EQ(set.size(), 3u);
  EXPECT_EQ(set.viewCount(), 2u);
  ASSERT_EQ(set.forView(2, 5).size(), 2u);
  EXPECT_EQ(set.forView(2, 5)[0].objectId, 1);
  EXPECT_EQ(set.forView(2, 5)[1].objectId, 4);
  EXPECT_TRUE(set.forView(5, 2).empty()) << "scene and view must not be confused";
  EXPECT_FALSE(set.hasView(5, 2));
  const auto keys = set.viewKeys();
  ASSERT_EQ(keys.size(), 2u);
  EXPECT_EQ(keys[0], (HypothesisSet::ViewKey{1, 7}));
  EXPECT_EQ(keys[1], (HypothesisSet::ViewKey{2, 5}));
}

TEST(HypothesisSet, SetViewReplacesAndKeepsEmptyViews) {
  HypothesisSet set;
  set.add(hyp(1, 1, 1, 0.5));
  set.add(hyp(1, 1, 2, 0.5));
  set.add(hyp(1, 2, 2, 0.5));
  set.setView(1, 1, {hyp(9, 9, 3, 0.1)});
  EXPECT_EQ(set.size(), 2u);
  ASSERT_EQ(set.forView(1, 1).size(), 1u);
  EXPECT_EQ(set.forView(1, 1)[0].sceneId, 1) << "ids follow the view they are stored under";
  EXPECT_EQ(set.forView(1, 1)[0].viewId, 1);
  EXPECT_FALSE(set.hasView(9, 9));

  set.setView(1, 3, {});
  EXPECT_TRUE(set.hasView(1, 3)) << "a view the detector ran on with no result is recorded";
  EXPECT_EQ(set.size(), 2u);
  EXPECT_FALSE(set.empty());

  set.eraseView(1, 1);
  EXPECT_EQ(set.size(), 1u);
  EXPECT_FALSE(set.hasView(1, 1));
  set.clear();
  EXPECT_TRUE(set.empty());
  EXPECT_EQ(set.viewCount(), 0u);
}

TEST(HypothesisSet, DeclareByThresholdIncludesTheThreshold) {
  HypothesisSet set;
  set.add(hyp(1, 1, 1, 0.2));
  set.add(hyp(1, 1, 2, 0.5));
  set.add(hyp(1, 2, 3, 0.8));
  set.declareByThreshold(0.5);
  EXPECT_FALSE(set.forView(1, 1)[0].declared);
  EXPECT_TRUE(set.forView(1, 1)[1].declared);
  EXPECT_TRUE(set.forView(1, 2)[0].declared);
}

TEST(HypothesisSource, NamesRoundTrip) {
  for (auto s : {HypothesisSource::Imported, HypothesisSource::BuiltIn})
    EXPECT_EQ(hypothesisSourceFromString(toString(s)), s);
  EXPECT_THROW(hypothesisSourceFromString("magic"), Error);
}

}  // namespace
}  // namespace gts
