// Multi-view scenes: a pose edit in one view moves the same scene instance in every view with a
// camera pose, and undo puts every view back.
#include <gtest/gtest.h>

#include "gts/annotate/history.h"
#include "memory_dataset.h"

namespace gts {
namespace {

using test::cameraToScene;
using test::poseDistance;

// Scene 1: view indices 0, 1, 2 are view ids 10, 11 (both with camera poses) and 12 (none).
const InstanceKey kIn10{1, 10, 2, 0}, kIn11{1, 11, 2, 0}, kIn12{1, 12, 2, 0};

const Eigen::Isometry3d& sceneInstance(int obj, int k) {
  static const auto all = test::sceneOneInstances();
  for (const auto& s : all)
    if (s.objectId == obj && s.k == k) return s.sceneFromModel;
  throw std::logic_error("no such scene instance");
}

TEST(MultiView, APoseEditInOneViewMovesTheInstanceInTheOthers) {
  AnnotationDocument doc(test::makeMemoryDataset());
  History h(doc);
  const Eigen::Isometry3d before11 = doc.instance(kIn11)->pose;
  const Eigen::Isometry3d before12 = doc.instance(kIn12)->pose;
  ASSERT_LE(poseDistance(cameraToScene(11) * before11, sceneInstance(2, 0)), 1e-12);

  // The user moves the object by `delta` in the scene (a small turn and shift), working in view
  // 10: the edited pose is view 10's camera looking at the moved object.
  const Eigen::Isometry3d delta = test::rigid(0.05, -0.02, 0.3, 0.01, -0.03, 0.002);
  const Eigen::Isometry3d moved = delta * sceneInstance(2, 0);
  auto cmd = std::make_unique<SetPoseCommand>(kIn10, cameraToScene(10).inverse() * moved, "fix");
  const SetPoseCommand* raw = cmd.get();
  h.execute(std::move(cmd));

  EXPECT_EQ(raw->affected(), (std::vector<InstanceKey>{kIn10, kIn11}));
  EXPECT_LE(poseDistance(cameraToScene(11) * doc.instance(kIn11)->pose, moved), 1e-12)
      << "view 11 sees the object where it now is in the scene";
  EXPECT_LE(poseDistance(doc.instance(kIn11)->pose, cameraToScene(11).inverse() * moved), 1e-12);
  EXPECT_EQ(doc.instance(kIn12)->pose.matrix(), before12.matrix())
      << "view 12 has no camera pose: it keeps its own";
  EXPECT_FALSE(doc.isEdited(kIn12));
  EXPECT_EQ(doc.instance({1, 11, 1, 0})->pose.matrix(),
            doc.dataset().instances(0, 1)[0].pose.matrix())
      << "other instances of view 11 stay";
  EXPECT_EQ(doc.changeLog().size(), 2u) << "one pose change per view";
  EXPECT_EQ(doc.changeLog().entries()[1].change.viewId, 11);
  EXPECT_EQ(doc.changeLog().actionCount(), 1u) << "one edit of the user's, in two views";

  h.undo();
  EXPECT_FALSE(doc.isEdited(kIn10));
  EXPECT_FALSE(doc.isEdited(kIn11));
  EXPECT_EQ(doc.instance(kIn11)->pose.matrix(), before11.matrix());
  h.redo();
  EXPECT_LE(poseDistance(cameraToScene(11) * doc.instance(kIn11)->pose, moved), 1e-12);
}

TEST(MultiView, EditsInTheOtherDirectionAndWithoutAMatchStayConsistent) {
  AnnotationDocument doc(test::makeMemoryDataset());
  History h(doc);
  // Edited in view 11, applied to view 10.
  const Eigen::Isometry3d moved = test::rigid(0, 0, 0.1, 0.02, 0, 0) * sceneInstance(1, 0);
  h.execute(std::make_unique<SetPoseCommand>(InstanceKey{1, 11, 1, 0},
                                             cameraToScene(11).inverse() * moved));
  EXPECT_LE(poseDistance(cameraToScene(10) * doc.instance({1, 10, 1, 0})->pose, moved), 1e-12);
  EXPECT_FALSE(doc.isEdited({1, 12, 1, 0}));

  // Object 2 #1 is not in view 11: the edit stays in view 10.
  auto noMatch =
      std::make_unique<SetPoseCommand>(InstanceKey{1, 10, 2, 1}, test::rigid(0, 0, 0, 0, 0, 1));
  const SetPoseCommand* raw = noMatch.get();
  h.execute(std::move(noMatch));
  EXPECT_EQ(raw->affected().size(), 1u);

  // A view without camera pose edits only itself.
  auto alone = std::make_unique<SetPoseCommand>(kIn12, test::rigid(0, 0, 0, 0, 0, 1));
  raw = alone.get();
  h.execute(std::move(alone));
  EXPECT_EQ(raw->affected(), std::vector<InstanceKey>{kIn12});

  // PoseScope::View keeps an edit in its view even when the others could follow.
  auto viewOnly =
      std::make_unique<SetPoseCommand>(kIn10, test::rigid(0, 0, 0, 0, 0, 1), "", PoseScope::View);
  raw = viewOnly.get();
  h.execute(std::move(viewOnly));
  EXPECT_EQ(raw->affected(), std::vector<InstanceKey>{kIn10});
  EXPECT_FALSE(doc.isEdited(kIn11));

  // A removed instance is not moved.
  h.execute(std::make_unique<RemoveInstanceCommand>(kIn11));
  auto afterRemoval = std::make_unique<SetPoseCommand>(kIn10, test::rigid(0, 0, 0, 0, 0, 2));
  raw = afterRemoval.get();
  h.execute(std::move(afterRemoval));
  EXPECT_EQ(raw->affected(), std::vector<InstanceKey>{kIn10});

  while (h.canUndo())
    h.undo();
  EXPECT_TRUE(doc.corrections().instances.empty()) << "undoing everything leaves no correction";
}

TEST(MultiView, SameInstanceInOtherViewsNeedsTheViewsCameraPose) {
  AnnotationDocument doc(test::makeMemoryDataset());
  EXPECT_TRUE(doc.cameraToScene(1, 10));
  EXPECT_FALSE(doc.cameraToScene(1, 12));
  EXPECT_FALSE(doc.cameraToScene(3, 0));
  EXPECT_TRUE(doc.sameInstanceInOtherViews(kIn12, Eigen::Isometry3d::Identity()).empty());
  EXPECT_TRUE(doc.sameInstanceInOtherViews({2, 0, 1, 0}, Eigen::Isometry3d::Identity()).empty());
  const auto others = doc.sameInstanceInOtherViews(kIn10, doc.instance(kIn10)->pose);
  ASSERT_EQ(others.size(), 1u);
  EXPECT_EQ(others[0].first, kIn11);
  EXPECT_LE(poseDistance(others[0].second, doc.instance(kIn11)->pose), 1e-12)
      << "the unedited pose maps onto the other view's own annotation";
}

}  // namespace
}  // namespace gts
