// Adding, removing and promoting in a multi-view scene: one undo step that covers every view with
// a camera pose, one instance index in all of them, the views without camera poses untouched.
#include <gtest/gtest.h>

#include <set>

#include "gts/annotate/history.h"
#include "gts/annotate/scene_edits.h"
#include "gts/common/error.h"
#include "memory_dataset.h"

namespace gts {
namespace {

using test::cameraToScene;
using test::poseDistance;

// Scene 1: view ids 10, 11 (with camera poses) and 12 (none); see memory_dataset.h.
int countOf(const AnnotationDocument& doc, std::size_t view, int objectId) {
  int n = 0;
  for (const GtInstance& g : doc.instances(0, view))
    n += g.objectId == objectId;
  return n;
}

TEST(SceneEdits, AnAddedInstanceIsOneObjectOfTheSceneInEveryPosedView) {
  AnnotationDocument doc(test::makeMemoryDataset());
  History h(doc);
  const int object = 3;
  const int before10 = countOf(doc, 0, object), before11 = countOf(doc, 1, object),
            before12 = countOf(doc, 2, object);
  GtInstance g;
  g.objectId = object;
  g.label = VisibilityLabel::Visible;
  const Eigen::Isometry3d sceneFromModel = test::rigid(0.1, 0.05, 0.2, 0.1, 0.2, 0.0);
  g.pose = cameraToScene(10).inverse() * sceneFromModel;
  h.execute(makeAddToSceneCommand(doc, 1, 10, g, "missing"));
  EXPECT_EQ(countOf(doc, 0, object), before10 + 1);
  EXPECT_EQ(countOf(doc, 1, object), before11 + 1);
  EXPECT_EQ(countOf(doc, 2, object), before12) << "view 12 has no camera pose";
  // The same index in both views, the pose where view 11 sees the same scene point.
  int index10 = -1, index11 = -1;
  for (const GtInstance& x : doc.instances(0, 0))
    if (x.objectId == object && x.provenance == Provenance::Manual) index10 = x.instanceIndex;
  for (const GtInstance& x : doc.instances(0, 1))
    if (x.objectId == object && x.provenance == Provenance::Auto) {
      index11 = x.instanceIndex;
      EXPECT_LE(poseDistance(cameraToScene(11) * x.pose, sceneFromModel), 1e-12);
      EXPECT_EQ(x.label, VisibilityLabel::Unknown) << "not looked at there yet";
    }
  EXPECT_GE(index10, 0);
  EXPECT_EQ(index10, index11);
  EXPECT_EQ(doc.changeLog().size(), 2u) << "one change per view";
  h.undo();
  EXPECT_EQ(countOf(doc, 0, object), before10);
  EXPECT_EQ(countOf(doc, 1, object), before11);
  h.redo();
  EXPECT_EQ(countOf(doc, 1, object), before11 + 1);

  // Removing it from view 11 removes it from view 10 too, in one step.
  const InstanceKey key{1, 11, object, index11};
  h.execute(makeRemoveFromSceneCommand(doc, key, "wrong"));
  EXPECT_EQ(countOf(doc, 0, object), before10);
  EXPECT_EQ(countOf(doc, 1, object), before11);
  h.undo();
  EXPECT_EQ(countOf(doc, 0, object), before10 + 1);
  EXPECT_THROW(makeRemoveFromSceneCommand(doc, {1, 11, object, 99}), Error);
}

TEST(SceneEdits, AnObjectAlreadyThereInAnotherViewIsNotAddedTwice) {
  AnnotationDocument doc(test::makeMemoryDataset());
  History h(doc);
  // Object 2 #0 is in views 10 and 11: removed from view 10 and added back at the same place,
  // view 11 keeps its own.
  const InstanceKey in10{1, 10, 2, 0};
  const GtInstance original = *doc.instance(in10);
  const int before10 = countOf(doc, 0, 2);
  h.execute(std::make_unique<RemoveInstanceCommand>(in10));
  const int before11 = countOf(doc, 1, 2);
  h.execute(makeAddToSceneCommand(doc, 1, 10, original));
  EXPECT_EQ(countOf(doc, 1, 2), before11);
  EXPECT_EQ(countOf(doc, 0, 2), before10);
}

TEST(SceneEdits, PromotingAViewsDetectionsIsOneStepAndSkipsThoseAlreadyPromoted) {
  AnnotationDocument doc(test::makeMemoryDataset());
  History h(doc);
  Hypothesis a, b;
  a.sceneId = b.sceneId = 1;
  a.viewId = b.viewId = 10;
  a.objectId = b.objectId = 4;  // two instances of one object: two indices
  a.pose = cameraToScene(10).inverse() * test::rigid(0, 0, 0.1, 0.1, 0, 0);
  b.pose = cameraToScene(10).inverse() * test::rigid(0, 0, 0.2, -0.1, 0, 0);
  const int before10 = countOf(doc, 0, 4), before11 = countOf(doc, 1, 4);
  h.execute(makePromoteToSceneCommand(doc, {{a, 0}, {b, 1}}, "detected"));
  EXPECT_EQ(countOf(doc, 0, 4), before10 + 2);
  EXPECT_EQ(countOf(doc, 1, 4), before11 + 2);
  EXPECT_TRUE(doc.isPromoted(hypothesisKey(a, 0)));
  EXPECT_TRUE(doc.isPromoted(hypothesisKey(b, 1)));
  std::set<int> indices;
  for (const GtInstance& x : doc.instances(0, 0))
    if (x.objectId == 4 && x.provenance == Provenance::Manual) {
      indices.insert(x.instanceIndex);
      EXPECT_EQ(x.label, VisibilityLabel::Visible);
    }
  EXPECT_EQ(indices.size(), 2u);
  // Again: both are ground truth already, nothing to do.
  EXPECT_TRUE(makePromoteToSceneCommand(doc, {{a, 0}, {b, 1}})->empty());
  h.undo();
  EXPECT_EQ(countOf(doc, 0, 4), before10);
  EXPECT_FALSE(doc.isPromoted(hypothesisKey(a, 0)));
}

}  // namespace
}  // namespace gts
