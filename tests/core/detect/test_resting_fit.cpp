// Resting fits, poses from a cluster's shape alone, on a view of the shared generated dataset
// (realistic sensor): an object's own fit lands where it stands; the in-plane ICP brings a
// start centimetres and degrees off back without leaving the plane; a pose in front of the
// object is seen through; the detector uses fits only on clusters the descriptors leave
// undeclared.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>

#include "detect_data.h"
#include "gts/detect/breakdown.h"
#include "gts/detect/detector.h"
#include "gts/detect/resting_fit.h"
#include "gts/detect/run.h"
#include "gts/detect/verify.h"

namespace gts::detect {
namespace {

const ModelSet& models() {
  return test::smallDetectModels();
}

int modelIndex(int objectId) {
  for (std::size_t o = 0; o < models().objects.size(); ++o)
    if (models().objects[o].objectId == objectId) return int(o);
  return -1;
}

// The centre of object o's model cloud's box, model frame.
Eigen::Vector3d modelCentre(int o) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo;
  for (const Eigen::Vector3f& p : models().objects[std::size_t(o)].cloud) {
    lo = lo.cwiseMin(p.cast<double>());
    hi = hi.cwiseMax(p.cast<double>());
  }
  return 0.5 * (lo + hi);
}

std::vector<Eigen::Vector3f> pointsOf(const DetectionView& view, const Cluster& c) {
  std::vector<Eigen::Vector3f> out;
  for (int px : c.pixels) {
    const cv::Vec3f& q = view.cloud.at<cv::Vec3f>(px / view.cloud.cols, px % view.cloud.cols);
    if (std::isfinite(q[2])) out.emplace_back(q[0], q[1], q[2]);
  }
  return out;
}

// An instance standing alone in its cluster, well visible, with that cluster.
struct Alone {
  GtInstance instance;
  int object = -1;  // model index
  const Cluster* cluster = nullptr;
};

struct FitView {
  decltype(openDataset(std::filesystem::path())) dataset = openDataset(test::smallDetectDataset());
  DetectionView in = detectionInput(*dataset, *dataset->view(0, 0));
  Segmentation seg = segmentTabletop(in);
  std::vector<GtInstance> instances = dataset->instances(0, 0);

  // The cluster that the projection of the instance's model centre falls in, or null.
  const Cluster* clusterOf(const GtInstance& g) const {
    const int o = modelIndex(g.objectId);
    if (o < 0) return nullptr;
    const Eigen::Vector2d uv = in.camera.project(g.pose * modelCentre(o));
    const int u = int(std::lround(uv.x())), v = int(std::lround(uv.y()));
    if (u < 0 || v < 0 || u >= in.cloud.cols || v >= in.cloud.rows) return nullptr;
    for (const Cluster& c : seg.clusters)
      if (c.mask.at<uchar>(v, u)) return &c;
    return nullptr;
  }
  std::vector<Alone> alone() const {
    std::vector<Alone> out;
    for (const GtInstance& g : instances) {
      const Cluster* c = clusterOf(g);
      if (!c || !(g.visibleFraction.value_or(0) >= 0.9)) continue;
      int sharing = 0;
      for (const GtInstance& h : instances)
        sharing += clusterOf(h) == c;
      if (sharing == 1) out.push_back({g, modelIndex(g.objectId), c});
    }
    return out;
  }
};

RestingFitParams on() {
  RestingFitParams p;
  p.enabled = 1;
  return p;
}

TEST(RestingFit, AnObjectsOwnFitLandsWhereItStands) {
  const FitView v;
  ASSERT_TRUE(v.seg.hasPlane);
  const SiftIndex index(models());
  const RefineIndex refine(models());
  const std::vector<Alone> alone = v.alone();
  ASSERT_FALSE(alone.empty()) << "no well visible object stands alone in view 0";
  for (const Alone& a : alone) {
    const auto sample = restingFitSample(pointsOf(v.in, *a.cluster), on().points);
    test::CountingCancel count;
    const std::vector<RestingFit> fits =
        fitResting(v.in, *a.cluster, sample, index, refine, on(), &count);
    EXPECT_GE(count.checks(), int(models().objects.size()));
    const auto own = std::find_if(fits.begin(), fits.end(),
                                  [&](const RestingFit& f) { return f.object == a.object; });
    ASSERT_NE(own, fits.end()) << "object " << a.instance.objectId << " has no fit";
    const Eigen::Vector3d centre = modelCentre(a.object);
    const double off = (own->pose * centre - a.instance.pose * centre).norm();
    std::cout << "object " << a.instance.objectId << ": fit " << off * 1000 << " mm off, explains "
              << own->explained * 100 << " %, seen through " << own->seenThrough * 100 << " %, "
              << fits.size() << " objects fit\n";
    EXPECT_LT(off, 0.015);
    EXPECT_GE(own->explained, on().minExplained);
    EXPECT_LE(own->seenThrough, on().maxSeenThrough);
    for (std::size_t i = 1; i < fits.size(); ++i)
      EXPECT_GE(fits[i - 1].score(), fits[i].score());
  }
  // Switched off, or without a plane, there are none.
  const auto sample = restingFitSample(pointsOf(v.in, *alone[0].cluster), on().points);
  RestingFitParams off;
  off.enabled = 0;
  EXPECT_TRUE(fitResting(v.in, *alone[0].cluster, sample, index, refine, off).empty());
  Cluster floating = *alone[0].cluster;
  floating.plane = Eigen::Vector4d::Zero();
  EXPECT_TRUE(fitResting(v.in, floating, sample, index, refine, on()).empty());
  test::CountingCancel stop(0);
  EXPECT_THROW(fitResting(v.in, *alone[0].cluster, sample, index, refine, on(), &stop), Cancelled);
}

TEST(RestingFit, TheInPlaneIcpBringsAStartOffBackAndStaysOnThePlane) {
  const FitView v;
  const RefineIndex refine(models());
  const std::vector<Alone> alone = v.alone();
  ASSERT_FALSE(alone.empty());
  const Alone& a = alone[0];
  const Eigen::Vector3d n = v.seg.plane.head<3>().normalized();
  const Eigen::Vector3d centre = a.instance.pose * modelCentre(a.object);
  // 2 cm along the plane and 15 degrees about the normal through the object's centre.
  Eigen::Isometry3d off = Eigen::Isometry3d::Identity();
  off.translate(0.02 * n.unitOrthogonal() + centre);
  off.rotate(Eigen::AngleAxisd(15 * M_PI / 180, n));
  off.translate(-centre);
  const Eigen::Isometry3d start = off * a.instance.pose;
  const auto points = restingFitSample(pointsOf(v.in, *a.cluster), 300);
  Eigen::Isometry3d pose = refine.alignOnPlane(a.object, start, points, n, {0.03, 10, 300});
  pose = refine.alignOnPlane(a.object, pose, points, n, {0.01, 10, 300});
  const double before = (start * modelCentre(a.object) - centre).norm();
  const double after = (pose * modelCentre(a.object) - centre).norm();
  std::cout << "centre " << before * 1000 << " mm -> " << after * 1000 << " mm off\n";
  EXPECT_LT(after, 0.01);
  EXPECT_LT(after, 0.5 * before);
  // Moved only along the plane and turned only about its normal.
  EXPECT_NEAR(n.dot(pose.translation() - start.translation()), 0.0, 1e-9);
  EXPECT_NEAR((pose.linear() * start.linear().transpose() * n - n).norm(), 0.0, 1e-9);
}

TEST(RestingFit, APoseInFrontOfTheObjectIsSeenThrough) {
  const FitView v;
  const RefineIndex refine(models());
  const std::vector<Alone> alone = v.alone();
  ASSERT_FALSE(alone.empty());
  const Alone& a = alone[0];
  const auto points = restingFitSample(pointsOf(v.in, *a.cluster), 300);
  const RestingFit truth =
      judgeFit(v.in, models(), refine, a.object, a.instance.pose, points, on());
  // 4 cm nearer the camera: the sensor sees the object's surface behind it.
  Eigen::Isometry3d nearer = a.instance.pose;
  nearer.pretranslate(-0.04 * a.instance.pose.translation().normalized());
  const RestingFit front = judgeFit(v.in, models(), refine, a.object, nearer, points, on());
  std::cout << "at the truth: explains " << truth.explained * 100 << " %, seen through "
            << truth.seenThrough * 100 << " %; 4 cm in front: " << front.explained * 100 << " %, "
            << front.seenThrough * 100 << " %\n";
  EXPECT_GT(truth.explained, 0.8);
  EXPECT_LT(truth.seenThrough, 0.1);
  EXPECT_GT(front.seenThrough, 0.3);
  EXPECT_GT(truth.score(), front.score() + 0.3);
}

// The twins of a box resting on its face keep its corners where they were, each a different
// turn; a box square across the upright axis has the quarter turns too.
TEST(RestingFit, BoxTwinsPutTheBoxWhereItIsEachTurnedOtherwise) {
  const Eigen::Vector3d up = Eigen::Vector3d(0.1, -0.8, 0.6).normalized();
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() =
      Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), up).toRotationMatrix() *
      Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  pose.translation() = Eigen::Vector3d(0.1, 0.05, 0.9);
  // faceLows: -x, +x, -y, +y, -z, +z ends as SiftIndex gives them (the high ends negated).
  auto lows = [](const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
    return std::array<double, 6>{lo.x(), -hi.x(), lo.y(), -hi.y(), lo.z(), -hi.z()};
  };
  for (const bool square : {false, true}) {
    const Eigen::Vector3d lo(-0.03, square ? -0.03 : -0.05, 0.0);
    const Eigen::Vector3d hi(0.03, square ? 0.031 : 0.05, 0.14);
    const std::vector<Eigen::Isometry3d> twins = boxTwins(pose, lows(lo, hi), {}, up);
    ASSERT_EQ(twins.size(), square ? 8u : 4u);
    EXPECT_TRUE(twins[0].isApprox(pose));
    std::vector<Eigen::Vector3d> corners;
    for (int c = 0; c < 8; ++c)
      corners.push_back(pose * Eigen::Vector3d(c & 1 ? hi.x() : lo.x(), c & 2 ? hi.y() : lo.y(),
                                               c & 4 ? hi.z() : lo.z()));
    for (std::size_t i = 0; i < twins.size(); ++i) {
      // A square box's quarter turns put its corners within its 1 mm of unevenness.
      for (int c = 0; c < 8; ++c) {
        const Eigen::Vector3d q =
            twins[i] * Eigen::Vector3d(c & 1 ? hi.x() : lo.x(), c & 2 ? hi.y() : lo.y(),
                                       c & 4 ? hi.z() : lo.z());
        double nearest = 1e9;
        for (const Eigen::Vector3d& p : corners)
          nearest = std::min(nearest, (p - q).norm());
        EXPECT_LT(nearest, 1.1e-3) << "twin " << i << " corner " << c;
      }
      for (std::size_t j = 0; j < i; ++j)
        EXPECT_GT(Eigen::AngleAxisd(twins[i].linear().transpose() * twins[j].linear()).angle(), 1.5)
            << "twins " << i << " and " << j;
    }
  }
}

// A can's twins, standing or lying: its turns about its own axis, every 30 degrees, with it
// upside down too. Each keeps the can's axis and centre where they were and is a turn of its
// own; the round axis found from a model cloud is the can's, and a box has none.
TEST(RestingFit, ACanIsTurnedAboutItsAxisAtEveryStep) {
  const Eigen::Vector3d up = Eigen::Vector3d(0.1, -0.8, 0.6).normalized();
  const Eigen::Vector3d lo(-0.034, -0.034, 0.0), hi(0.034, 0.034, 0.143);
  const std::array<double, 6> lows{lo.x(), -hi.x(), lo.y(), -hi.y(), lo.z(), -hi.z()};
  const Eigen::Vector3d centre = (lo + hi) / 2;
  for (const bool lying : {false, true}) {
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    // Standing: its axis (z) along the normal; lying: the model's x along it, z across.
    const Eigen::Vector3d along = lying ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitZ();
    pose.linear() = Eigen::Quaterniond::FromTwoVectors(along, up).toRotationMatrix() *
                    Eigen::AngleAxisd(0.4, along).toRotationMatrix();
    pose.translation() = Eigen::Vector3d(0.1, 0.05, 0.9);
    const std::vector<Eigen::Isometry3d> twins = boxTwins(pose, lows, {false, false, true}, up, 12);
    ASSERT_EQ(twins.size(), 24u) << (lying ? "lying" : "standing");
    const Eigen::Vector3d axis = pose.linear().col(2);
    for (std::size_t i = 0; i < twins.size(); ++i) {
      EXPECT_LT((twins[i] * centre - pose * centre).norm(), 1e-9) << "twin " << i;
      EXPECT_GT(std::fabs(twins[i].linear().col(2).dot(axis)), 1 - 1e-9) << "twin " << i;
      for (std::size_t j = 0; j < i; ++j)
        EXPECT_GT(Eigen::AngleAxisd(twins[i].linear().transpose() * twins[j].linear()).angle(),
                  29.9 * M_PI / 180)
            << "twins " << i << " and " << j;
    }
    // Without the steps a standing can is a square box: its quarter turns.
    EXPECT_EQ(boxTwins(pose, lows, {false, false, true}, up, 0).size(), lying ? 4u : 8u);
  }
  // The round axes of model clouds: a can's surface, and a box's, each as the sensor measures
  // it (a few millimetres of noise, a few stray points).
  ModelSet set;
  for (const bool can : {true, false}) {
    TrainedObject object;
    for (int k = 0; k < 72; ++k)
      for (int h = 0; h <= 10; ++h) {
        const double a = 2 * M_PI * k / 72, z = 0.143 * h / 10;
        const double noise = 0.003 * std::sin(7.0 * k + 3.0 * h);
        const Eigen::Vector3d p =
            can ? Eigen::Vector3d((0.034 + noise) * std::cos(a), (0.034 + noise) * std::sin(a), z)
                : Eigen::Vector3d(std::clamp(0.05 * std::cos(a), -0.034, 0.034) + noise,
                                  std::clamp(0.05 * std::sin(a), -0.034, 0.034), z);
        object.cloud.push_back(p.cast<float>());
      }
    for (int k = 0; k < 4; ++k)
      object.cloud.emplace_back(0.07f * float(k % 2 ? 1 : -1), 0.0f, 0.05f);
    set.objects.push_back(std::move(object));
  }
  const SiftIndex index(set);
  EXPECT_EQ(index.roundAxes(0), (std::array<bool, 3>{false, false, true}));
  EXPECT_EQ(index.roundAxes(1), (std::array<bool, 3>{false, false, false}));
}

// A fit that put an object upside down, or turned half or a quarter round, or a can turned
// about its axis, is turned back by what the view's SIFT and colour features confirm: the
// object's shape explains the cluster about as well at each of those turns.
TEST(RestingFit, AFitTurnedOverIsTurnedBackByWhatTheObjectLooksLike) {
  const FitView v;
  const SiftIndex index(models());
  const RefineIndex refine(models());
  const VerifyIndex verifier(models());
  const Detector detector(models());
  const FeatureParams fp = sampledAs(models().params.features, detector.params().features);
  const Eigen::Vector3d up = v.seg.plane.head<3>().normalized();
  const std::vector<Alone> alone = v.alone();
  ASSERT_FALSE(alone.empty());
  int turnedBack = 0, sameShape = 0;
  for (const Alone& a : alone) {
    const FeatureInput in{v.in.color, v.in.cloud, a.cluster->mask, v.in.camera};
    const Features sift = computeFeatures(Modality::Sift, in, fp);
    const Features color = computeFeatures(Modality::Color, in, fp);
    const Features shape = computeFeatures(Modality::Shape, in, fp);
    const std::array<const Features*, kModalities> test{&sift, &color, &shape};
    const auto appearance = [&](const Eigen::Isometry3d& pose) {
      const auto c = verifier.verify(a.object, pose, test, detector.params().pose.eps3d,
                                     detector.tolerances());
      return double(c[0] + c[1]);
    };
    const auto points = restingFitSample(pointsOf(v.in, *a.cluster), on().points);
    const RestingFit truth =
        judgeFit(v.in, models(), refine, a.object, a.instance.pose, points, on());
    const std::vector<Eigen::Isometry3d> twins = boxTwins(
        a.instance.pose, index.faceLows(a.object), index.roundAxes(a.object), up, on().roundTurns);
    for (std::size_t i = 1; i < twins.size(); ++i) {
      const RestingFit turned = judgeFit(v.in, models(), refine, a.object, twins[i], points, on());
      if (turned.score() < truth.score() - on().twinMargin) continue;  // the shape tells already
      ++sameShape;
      const RestingFit back =
          turnedByAppearance(turned, v.in, points, index, refine, up, on(), appearance);
      const double angle =
          Eigen::AngleAxisd(back.pose.linear().transpose() * a.instance.pose.linear()).angle();
      std::cout << "object " << a.instance.objectId << ", twin " << i << ": turned back to "
                << angle * 180 / M_PI << " degrees from its pose (appearance "
                << appearance(twins[i]) << " turned, " << appearance(a.instance.pose)
                << " at its pose)\n";
      EXPECT_LT(angle, 10 * M_PI / 180) << "object " << a.instance.objectId << " twin " << i;
      turnedBack += angle < 10 * M_PI / 180;
      // Switched off, the fit keeps its pose.
      RestingFitParams off = on();
      off.twins = 0;
      EXPECT_TRUE(turnedByAppearance(turned, v.in, points, index, refine, up, off, appearance)
                      .pose.isApprox(turned.pose));
      // What no twin can make worth keeping is not looked at: with every score below what
      // the caller asks for, appearance is never asked and the fit comes back as it was.
      int asked = 0;
      const auto counted = [&](const Eigen::Isometry3d& pose) {
        ++asked;
        return appearance(pose);
      };
      EXPECT_TRUE(turnedByAppearance(turned, v.in, points, index, refine, up, on(), counted,
                                     truth.score() + 1.0)
                      .pose.isApprox(turned.pose));
      EXPECT_EQ(asked, 0);
      // Asked for less than the fit scores, it is turned back as without the bound.
      EXPECT_TRUE(turnedByAppearance(turned, v.in, points, index, refine, up, on(), counted,
                                     turned.score() - 1e-6)
                      .pose.isApprox(back.pose));
      EXPECT_GT(asked, 0);
    }
  }
  EXPECT_GT(sameShape, 0) << "no object of view 0 has a twin its shape cannot tell";
  std::cout << turnedBack << " of " << sameShape << " twins turned back\n";
}

TEST(RestingFit, TheDetectorFitsOnlyWhatTheDescriptorsLeaveUndeclared) {
  const FitView v;
  DetectorParams without, with;
  without.restingFit.enabled = 0;
  EXPECT_EQ(with.restingFit.enabled, 1) << "on by default";
  const ViewDetections a = Detector(models(), without).detect(v.in);
  const ViewDetections b = Detector(models(), with).detect(v.in);
  // The segmentation's clusters come first in both; the rests of clusters split after a
  // declaration follow, and more declarations make more of them.
  const auto segmented = [](const ViewDetections& d) {
    return std::count_if(d.clusters.begin(), d.clusters.end(),
                         [](const ClusterResult& r) { return r.splitFrom < 0; });
  };
  ASSERT_EQ(segmented(a), segmented(b));
  int fitted = 0;
  for (std::size_t i = 0; i < std::size_t(segmented(a)); ++i) {
    const ClusterResult& x = a.clusters[i];
    const ClusterResult& y = b.clusters[i];
    for (const CandidateResult& c : x.candidates)
      EXPECT_FALSE(std::isfinite(c.fitExplained));
    if (x.decision.declared) {
      // Decided by the descriptors: the same decision, and no fit was made.
      EXPECT_EQ(y.decision.object, x.decision.object);
      EXPECT_TRUE(y.decision.declared);
      for (const CandidateResult& c : y.candidates)
        EXPECT_FALSE(std::isfinite(c.fitExplained));
      continue;
    }
    for (const CandidateResult& c : y.candidates) {
      if (!std::isfinite(c.fitExplained)) continue;
      ++fitted;
      EXPECT_GE(c.fitExplained, with.restingFit.minExplained);
      EXPECT_LE(c.fitSeenThrough, with.restingFit.maxSeenThrough);
      EXPECT_TRUE(c.inliers.empty()) << "RANSAC's inliers are not the fit's";
    }
  }
  std::cout << fitted << " candidates posed by their fit\n";
  EXPECT_GT(fitted, 0) << "view 0 has a cluster the descriptors leave undeclared and a fit for it";
  // The breakdown keeps a fit's shares.
  DetectionRun run;
  run.views[{1, 0}] = std::make_shared<const ViewDetections>(b);
  const auto dir = test::freshDir("resting_fit_breakdown");
  writeDetectionRun(dir / "run.csv", run);
  const DetectionRun back = readDetectionBreakdown(dir / "run.json");
  const ViewDetections& r = *back.views.at({1, 0});
  ASSERT_EQ(r.clusters.size(), b.clusters.size());
  for (std::size_t i = 0; i < b.clusters.size(); ++i)
    for (std::size_t k = 0; k < b.clusters[i].candidates.size(); ++k) {
      const CandidateResult& c = b.clusters[i].candidates[k];
      const CandidateResult& g = r.clusters[i].candidates[k];
      EXPECT_EQ(std::isfinite(c.fitExplained), std::isfinite(g.fitExplained));
      if (std::isfinite(c.fitExplained)) {
        EXPECT_NEAR(g.fitExplained, c.fitExplained, 1e-9);
        EXPECT_NEAR(g.fitSeenThrough, c.fitSeenThrough, 1e-9);
      }
    }
}

}  // namespace
}  // namespace gts::detect
