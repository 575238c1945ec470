// RANSAC pose from SIFT correspondences: a training view held out of an object's model, moved
// by a known rigid motion, is found as that object at that pose.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "detect_data.h"
#include "gts/detect/pose.h"
#include "gts/detect/training.h"
#include "gts/io/willow_format.h"

namespace gts::detect {
namespace {

ModelSet trainAll(int skipObject = -1, int skipView = -1, TrainingViewData* skipped = nullptr) {
  const auto d = openDataset(test::smallDetectDataset());
  ModelSet models;
  for (const ObjectModel& m : d->models()) {
    ObjectTrainer t(m.id, m.name, {});
    for (std::size_t v = 0; v < m.trainingViews.size(); ++v) {
      TrainingViewData view = readWillowTrainingView(m.trainingViews[v]);
      if (m.id == skipObject && int(v) == skipView)
        *skipped = std::move(view);
      else
        t.add(view);
    }
    models.objects.push_back(t.finish());
  }
  return models;
}

// The scene moves: 12 cm aside, 30 cm further, turned 25 degrees.
Eigen::Isometry3d sceneMotion() {
  Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
  motion.translate(Eigen::Vector3d(0.12, -0.05, 0.3));
  motion.rotate(Eigen::AngleAxisd(25 * M_PI / 180, Eigen::Vector3d(0.2, 1, 0.1).normalized()));
  return motion;
}

TEST(Pose, RansacRecoversAKnownPoseAmongOutliers) {
  const ModelSet models = trainAll();
  const SiftIndex index(models);
  // Half of object 3's model features, posed in the camera frame, and as many features of the
  // other objects thrown in at random places (outliers).
  const TrainedObject& target = models.objects[2];
  const Eigen::Isometry3d truth = sceneMotion();
  Features f;
  const Features& m = target.of(Modality::Sift);
  cv::RNG rng(5);
  for (int i = 0; i < m.size(); i += 2) {
    f.descriptors.push_back(m.descriptors.row(i));
    f.points.push_back((truth * m.points[std::size_t(i)].cast<double>()).cast<float>());
    f.pixels.emplace_back(0, 0);
    const Features& other = models.objects[std::size_t(i / 2) % 2].of(Modality::Sift);
    f.descriptors.push_back(other.descriptors.row(rng.uniform(0, other.size())));
    f.points.emplace_back(float(rng.uniform(-0.2, 0.2)), float(rng.uniform(-0.2, 0.2)),
                          float(rng.uniform(0.6, 1.2)));
    f.pixels.emplace_back(0, 0);
  }
  const std::vector<PoseCandidate> poses = estimatePoses(index, f);
  ASSERT_FALSE(poses.empty());
  const PoseCandidate& best = poses.front();
  EXPECT_EQ(best.object, 2);
  const double dt = (best.pose.translation() - truth.translation()).norm();
  const double dr = Eigen::AngleAxisd(best.pose.linear().transpose() * truth.linear()).angle();
  EXPECT_LT(dt, 0.005) << "translation error " << dt;
  EXPECT_LT(dr * 180 / M_PI, 2.0) << "rotation error (degrees) " << dr * 180 / M_PI;
  EXPECT_EQ(int(best.inliers.size()), best.score);
  EXPECT_GT(best.score, m.size() / 2 * 8 / 10);
}

// Matching a large cluster's descriptors asks for a Cancel between blocks of them (one search
// over all of them took a tenth of a second) and stops when told.
TEST(Pose, MatchingAsksForACancelBetweenBlocksOfFeatures) {
  const ModelSet models = trainAll();
  const SiftIndex index(models);
  Features f;
  for (const TrainedObject& o : models.objects)
    for (int i = 0; i < o.of(Modality::Sift).size() && f.size() < 1000; ++i) {
      f.descriptors.push_back(o.of(Modality::Sift).descriptors.row(i));
      f.points.push_back(o.of(Modality::Sift).points[std::size_t(i)]);
      f.pixels.emplace_back(0, 0);
    }
  ASSERT_EQ(f.size(), 1000);
  test::CountingCancel count;
  const auto all = index.match(f, &count);
  EXPECT_EQ(count.checks(), 4);  // blocks of 256
  EXPECT_EQ(all.size(), 1000u);
  // The matches are those of one search over every feature.
  const auto whole = index.match(f);
  for (std::size_t i = 0; i < all.size(); ++i) {
    ASSERT_EQ(all[i].size(), whole[i].size());
    for (std::size_t j = 0; j < all[i].size(); ++j)
      EXPECT_EQ(all[i][j].feature, whole[i][j].feature);
  }
  for (int after : {0, 2}) {
    test::CountingCancel stop(after);
    EXPECT_THROW(index.match(f, &stop), Cancelled);
    EXPECT_THROW(estimatePoses(index, f, {}, &stop), Cancelled);
  }
}

// The view's object pixels as a mask.
cv::Mat objectMask(const TrainingViewData& view) {
  cv::Mat mask = cv::Mat::zeros(view.cloud.size(), CV_8U);
  for (int i : view.objectIndices)
    mask.data[i] = 255;
  return mask;
}

// ADD-S of `pose` against `truth` over the model cloud: each point to the nearest point at the
// truth (the generator prints a can's design twice around it, a box's front and back alike).
double addS(const std::vector<Eigen::Vector3f>& cloud, const Eigen::Isometry3d& pose,
            const Eigen::Isometry3d& truth) {
  double sum = 0;
  for (const Eigen::Vector3f& p : cloud) {
    const Eigen::Vector3d a = pose * p.cast<double>();
    double nearest = 1e9;
    for (const Eigen::Vector3f& q : cloud)
      nearest = std::min(nearest, (a - truth * q.cast<double>()).squaredNorm());
    sum += std::sqrt(nearest);
  }
  return sum / double(std::max<std::size_t>(1, cloud.size()));
}

// A view not in the model, from between two trained ones: the object is found at a pose that
// puts its model where the truth does, up to the symmetry of its shape and printed design (the
// generator prints a can's design twice around it, a box's front and back alike), so the
// distance is ADD-S: each model point to the nearest model point at the true pose.
TEST(Pose, AHeldOutViewIsFoundWhereItIs) {
  for (int object : {2, 3}) {
    TrainingViewData test;
    const ModelSet models = trainAll(object, 5, &test);
    const cv::Mat mask = objectMask(test);
    FeatureParams fp;
    fp.stride = 4;  // the small preset's training views are 320 x 240
    Features f =
        computeFeatures(Modality::Sift, {test.color, test.cloud, mask, test.intrinsics}, fp);
    ASSERT_GT(f.size(), 50);
    const Eigen::Isometry3d motion = sceneMotion();
    transformPoints(f, motion.cast<float>());
    const Eigen::Isometry3d truth = motion * test.cameraToObject.inverse();
    const SiftIndex index(models);
    const std::vector<PoseCandidate> poses = estimatePoses(index, f);
    ASSERT_FALSE(poses.empty());
    const PoseCandidate& best = poses.front();
    EXPECT_EQ(models.objects[std::size_t(best.object)].objectId, object);
    if (poses.size() > 1) {
      EXPECT_GT(best.score, 2 * poses[1].score) << "a clear winner";
    }
    EXPECT_LT(addS(models.objects[std::size_t(object - 1)].cloud, best.pose, truth), 0.005)
        << "object " << object << " ADD-S";
  }
}

// An object lying on its side shows its print turned in the image, which the upright training
// views never saw: the held-out view with the camera rolled a quarter turn, either way, is found
// by the descriptors turned the same quarter, at its pose, and not by the upright ones alone.
TEST(Pose, AViewTurnedAQuarterInTheImageIsFoundByTheTurnedDescriptors) {
  const int object = 3;
  TrainingViewData view;
  const ModelSet models = trainAll(object, 5, &view);
  const SiftIndex index(models);
  const cv::Mat mask0 = objectMask(view);
  for (const bool clockwise : {true, false}) {
    SCOPED_TRACE(clockwise ? "rolled clockwise" : "rolled anticlockwise");
    // Clockwise: pixel (u, v) goes to (rows - 1 - v, u), point (x, y, z) to (-y, x, z);
    // anticlockwise: (u, v) to (v, cols - 1 - u), (x, y, z) to (y, -x, z).
    const auto code = clockwise ? cv::ROTATE_90_CLOCKWISE : cv::ROTATE_90_COUNTERCLOCKWISE;
    cv::Mat color, cloud, mask;
    cv::rotate(view.color, color, code);
    cv::rotate(view.cloud, cloud, code);
    cv::rotate(mask0, mask, code);
    const float s = clockwise ? 1.f : -1.f;
    for (auto p = cloud.begin<cv::Vec3f>(); p != cloud.end<cv::Vec3f>(); ++p)
      *p = cv::Vec3f(-s * (*p)[1], s * (*p)[0], (*p)[2]);
    CameraIntrinsics k = view.intrinsics;
    const CameraIntrinsics& k0 = view.intrinsics;
    k.cx = clockwise ? view.cloud.rows - 1 - k0.cy : k0.cy;
    k.cy = clockwise ? k0.cx : view.cloud.cols - 1 - k0.cx;
    std::swap(k.width, k.height);
    ASSERT_NEAR(k.fx, k.fy, 1e-6);
    Eigen::Isometry3d roll = Eigen::Isometry3d::Identity();
    roll.linear() = Eigen::AngleAxisd(s * M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const Eigen::Isometry3d truth = roll * view.cameraToObject.inverse();

    std::vector<Features> turned;
    for (int i = 0; i < 8; ++i) {
      FeatureParams fp;
      fp.stride = 4;  // the small preset's training views are 320 x 240
      fp.siftAngle = 45.0 * i;
      turned.push_back(computeFeatures(Modality::Sift, {color, cloud, mask, k}, fp));
    }
    ASSERT_GT(turned[0].size(), 50);
    const std::vector<Features> uprightOnly{turned[0]};
    const std::vector<PoseCandidate> upright = estimatePoses(index, uprightOnly, k);
    const std::vector<PoseCandidate> poses = estimatePoses(index, turned, k);
    ASSERT_FALSE(poses.empty());
    const PoseCandidate& best = poses.front();
    EXPECT_EQ(models.objects[std::size_t(best.object)].objectId, object);
    // OpenCV describes a keypoint at angle a as its patch turned a degrees clockwise on screen.
    EXPECT_EQ(best.orientation, clockwise ? 2 : 6);
    EXPECT_LT(addS(models.objects[std::size_t(object - 1)].cloud, best.pose, truth), 0.005);
    for (const PoseCandidate& p : upright)
      if (models.objects[std::size_t(p.object)].objectId == object) {
        EXPECT_LT(p.score, best.score / 3) << "the upright descriptors matched the turned print";
      }
  }
}

// A set of descriptors turned a quarter that gives a pose showing the object upright agrees on
// nothing but chance: it is dropped. (Here the upright view's own descriptors stand in the
// quarter turn's place, so they give the right pose, at the wrong turn.)
TEST(Pose, APoseThatDoesNotShowTheObjectTurnedAsItsDescriptorsIsDropped) {
  const int object = 2;
  TrainingViewData view;
  const ModelSet models = trainAll(object, 5, &view);
  const cv::Mat mask = objectMask(view);
  FeatureParams fp;
  fp.stride = 4;
  const Features upright =
      computeFeatures(Modality::Sift, {view.color, view.cloud, mask, view.intrinsics}, fp);
  const SiftIndex index(models);
  auto found = [&](const std::vector<Features>& sets) {
    for (const PoseCandidate& p : estimatePoses(index, sets, view.intrinsics))
      if (models.objects[std::size_t(p.object)].objectId == object && p.score >= 15) return true;
    return false;
  };
  EXPECT_TRUE(found({upright, Features{}, Features{}, Features{}}));
  EXPECT_FALSE(found({Features{}, upright, Features{}, Features{}}));
  EXPECT_FALSE(found({Features{}, Features{}, Features{}, upright}));
}

// An object resting on the table, upright or on its side, among so many wrong correspondences
// that triples of right ones are rare: pairs drawn for poses resting on the support plane find
// it, where the same seed's triples alone do not; a plane the object does not rest on gives no
// such pose.
TEST(Pose, PairsForPosesRestingOnTheSupportFindAnObjectAmongFewRightCorrespondences) {
  const ModelSet models = trainAll();
  const SiftIndex index(models);
  const TrainedObject& target = models.objects[2];
  const Features& m = target.of(Modality::Sift);
  const Eigen::Vector3d up = Eigen::Vector3d(0, -0.8, -0.6);  // the table's normal, to the camera
  for (const int axis : {2, 0}) {
    SCOPED_TRACE(axis == 2 ? "upright" : "on its side");
    const Eigen::Vector3d face = Eigen::Vector3d::Unit(axis);
    Eigen::Isometry3d truth = Eigen::Isometry3d::Identity();
    truth.translate(Eigen::Vector3d(0.05, 0.1, 0.9));
    truth.rotate(Eigen::AngleAxisd(40 * M_PI / 180, up));
    truth.rotate(Eigen::Quaterniond::FromTwoVectors(face, up));
    // The plane through the model's lowest point along `face`.
    double low = 1e9;
    for (const Eigen::Vector3f& p : target.cloud)
      low = std::min(low, face.dot(p.cast<double>()));
    const Eigen::Vector4d plane(up.x(), up.y(), up.z(), -(low + up.dot(truth.translation())));
    // One right correspondence in 16: every 8th model feature where the pose puts it, and 15 of
    // its features at random places on and around it beside each (a surface of repeated print
    // or none matches like that).
    Features f;
    cv::RNG rng(11);
    int right = 0;
    for (int i = 0; i < m.size(); i += 8, ++right) {
      f.descriptors.push_back(m.descriptors.row(i));
      f.points.push_back((truth * m.points[std::size_t(i)].cast<double>()).cast<float>());
      f.pixels.emplace_back(0, 0);
      for (int k = 0; k < 15; ++k) {
        f.descriptors.push_back(m.descriptors.row(rng.uniform(0, m.size())));
        f.points.push_back(
            (truth * Eigen::Vector3d(rng.uniform(-0.06, 0.06), rng.uniform(-0.06, 0.06),
                                     rng.uniform(0.0, 0.12)))
                .cast<float>());
        f.pixels.emplace_back(0, 0);
      }
    }
    ASSERT_GT(right, 20);
    auto foundAt = [&](const std::vector<PoseCandidate>& poses) {
      for (const PoseCandidate& p : poses)
        if (p.object == 2 && (p.pose.translation() - truth.translation()).norm() < 0.005 &&
            Eigen::AngleAxisd(p.pose.linear().transpose() * truth.linear()).angle() <
                2 * M_PI / 180)
          return p.score;
      return 0;
    };
    PoseParams params;
    params.iterations = 300;
    params.restingIterations = 0;
    EXPECT_EQ(foundAt(estimatePoses(index, f, params, nullptr, &plane)), 0)
        << "the triples alone found it: the test no longer tells the pairs apart";
    params.restingIterations = 2000;
    EXPECT_GE(foundAt(estimatePoses(index, f, params, nullptr, &plane)), right * 8 / 10);
    EXPECT_EQ(foundAt(estimatePoses(index, f, params)), 0) << "no support plane, no pairs";
    Eigen::Vector4d above = plane;
    above[3] -= 0.05;  // 5 cm above where the object stands
    EXPECT_EQ(foundAt(estimatePoses(index, f, params, nullptr, &above)), 0)
        << "a pose sunk 5 cm into its plane";
  }
}

TEST(Pose, FeaturesOfNoKnownObjectGiveNoConfidentPose) {
  const ModelSet models = trainAll();
  // Random descriptors at random points: correspondences exist but agree on no rigid motion.
  Features f;
  f.descriptors.create(400, 128, CV_32F);
  cv::randu(f.descriptors, 0, 120);
  cv::RNG rng(3);
  for (int i = 0; i < 400; ++i) {
    f.points.emplace_back(float(rng.uniform(-0.1, 0.1)), float(rng.uniform(-0.1, 0.1)),
                          float(rng.uniform(0.8, 1.0)));
    f.pixels.emplace_back(0, 0);
  }
  const SiftIndex index(models);
  for (const PoseCandidate& p : estimatePoses(index, f))
    EXPECT_LT(p.score, 15) << "object " << p.object;
}

}  // namespace
}  // namespace gts::detect
