#include "gts/detect/pose.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <mutex>
#include <optional>
#include <random>

#include <opencv2/core.hpp>
#include <opencv2/flann.hpp>

namespace gts::detect {

Eigen::Vector3d faceAxis(int k) {
  return (k % 2 ? -1.0 : 1.0) * Eigen::Vector3d::Unit(k / 2);
}

struct SiftIndex::Impl {
  cv::Mat descriptors;           // all objects' SIFT descriptors, stacked
  std::vector<int> object, row;  // per stacked row: object index and its row in that object
  std::unique_ptr<cv::flann::Index> index;
  // Per object and face: how far its model cloud reaches below its origin along the face's
  // axis (found once here, not per cluster).
  std::vector<std::array<double, 6>> faceLows;
  std::vector<std::array<bool, 3>> roundAxes;
};

namespace {

// Whether the model cloud is round about each of its axes (through its box's centre): square
// across the axis within 10 %, and at most 10 % of its points farther from the axis than 1.1
// half-widths (a square's sides are, over half their length). A trained cloud is measured
// through the sensor: its box is taken between the 1st and 99th percentiles, which a few
// stray points do not move.
std::array<bool, 3> roundAxesOf(const std::vector<Eigen::Vector3f>& cloud) {
  std::array<bool, 3> round{};
  if (cloud.size() < 20) return round;
  Eigen::Vector3f lo, hi;
  for (int a = 0; a < 3; ++a) {
    std::vector<float> v;
    v.reserve(cloud.size());
    for (const Eigen::Vector3f& p : cloud)
      v.push_back(p[a]);
    std::sort(v.begin(), v.end());
    lo[a] = v[v.size() / 100];
    hi[a] = v[v.size() - 1 - v.size() / 100];
  }
  const Eigen::Vector3f centre = (lo + hi) / 2, half = (hi - lo) / 2;
  for (int a = 0; a < 3; ++a) {
    const int b = (a + 1) % 3, c = (a + 2) % 3;
    const float r = std::max(half[b], half[c]);
    if (!(r > 0) || std::fabs(half[b] - half[c]) > 0.1f * r) continue;
    std::size_t beyond = 0;
    for (const Eigen::Vector3f& p : cloud)
      beyond += std::hypot(p[b] - centre[b], p[c] - centre[c]) > 1.1f * r;
    round[std::size_t(a)] = double(beyond) <= 0.1 * double(cloud.size());
  }
  return round;
}

}  // namespace

SiftIndex::SiftIndex(const ModelSet& models, const PoseParams& params)
    : models_(models), params_(params), impl_(std::make_unique<Impl>()) {
  for (const TrainedObject& object : models.objects) {
    std::array<double, 6> lows{};
    for (int k = 0; k < 6; ++k) {
      double low = std::numeric_limits<double>::infinity();
      for (const Eigen::Vector3f& p : object.cloud)
        low = std::min(low, faceAxis(k).dot(p.cast<double>()));
      lows[std::size_t(k)] = std::isfinite(low) ? low : 0.0;
    }
    impl_->faceLows.push_back(lows);
    impl_->roundAxes.push_back(roundAxesOf(object.cloud));
  }
  for (std::size_t o = 0; o < models.objects.size(); ++o) {
    const Features& f = models.objects[o].of(Modality::Sift);
    if (f.size() == 0) continue;
    impl_->descriptors.push_back(f.descriptors);
    for (int i = 0; i < f.size(); ++i) {
      impl_->object.push_back(int(o));
      impl_->row.push_back(i);
    }
  }
  if (impl_->descriptors.empty()) return;
  // FLANN's randomised kd-trees draw from this thread's cv::theRNG() and from std::rand(), so
  // the index - and every match found with a bounded number of checks - would depend on what
  // the thread drew before (results changed with the order tests ran in). Both are seeded for
  // the build, which is serialised, and the thread's RNG is given back.
  static std::mutex buildMutex;
  std::lock_guard<std::mutex> lock(buildMutex);
  const cv::RNG before = cv::theRNG();
  cv::theRNG() = cv::RNG(0x5eed + params.seed);
  std::srand(0x5eed + params.seed);
  impl_->index =
      std::make_unique<cv::flann::Index>(impl_->descriptors, cv::flann::KDTreeIndexParams(4));
  cv::theRNG() = before;
}

SiftIndex::~SiftIndex() = default;

const std::array<double, 6>& SiftIndex::faceLows(int object) const {
  return impl_->faceLows.at(std::size_t(object));
}

const std::array<bool, 3>& SiftIndex::roundAxes(int object) const {
  return impl_->roundAxes.at(std::size_t(object));
}

std::vector<std::vector<SiftIndex::Match>> SiftIndex::match(const Features& test,
                                                            const ProgressSink* cancel) const {
  std::vector<std::vector<Match>> out(std::size_t(test.size()));
  if (!impl_->index || test.size() == 0) return out;
  const int k = std::min(params_.neighbours, impl_->descriptors.rows);
  // In blocks of rows with a cancellation check between them: a large cluster's few thousand
  // descriptors take a tenth of a second in one search.
  constexpr int kBlock = 256;
  cv::Mat nn, dist;
  for (int begin = 0; begin < test.size(); begin += kBlock) {
    if (cancel) cancel->throwIfCancelled();
    const int end = std::min(test.size(), begin + kBlock);
    impl_->index->knnSearch(test.descriptors.rowRange(begin, end), nn, dist, k,
                            cv::flann::SearchParams(params_.checks));
    for (int i = begin; i < end; ++i) {
      std::vector<Match>& m = out[std::size_t(i)];
      for (int j = 0; j < k; ++j) {
        const int r = nn.at<int>(i - begin, j);
        if (r < 0 || r >= int(impl_->object.size())) continue;
        const int o = impl_->object[std::size_t(r)];
        if (std::any_of(m.begin(), m.end(), [o](const Match& x) { return x.object == o; }))
          continue;
        m.push_back({o, impl_->row[std::size_t(r)], dist.at<float>(i - begin, j)});
      }
    }
  }
  return out;
}

namespace {

Eigen::Isometry3d rigid(const Eigen::Matrix3Xd& model, const Eigen::Matrix3Xd& test) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.matrix() = Eigen::umeyama(model, test, false);
  return t;
}

}  // namespace

namespace {

// Poses of an object resting on the support plane on one of its six faces (a model axis, + or
// -, along the plane's normal): only the turn about the normal and the place on the plane are
// free, so two correspondences fix a pose where the general case needs three. Drawing pairs
// finds a pose among few right correspondences far more often (a share p of right ones gives a
// right pair with p^2, a right triple with p^3): an object with little texture, or mostly
// hidden, has few. Written here because PCL's and OpenCV's estimators have no plane prior.
class RestingPoses {
 public:
  // `bottom`: per face, how far the model reaches below its origin along its axis (the face
  // that lies on the plane).
  RestingPoses(const Eigen::Vector4d& plane, const std::array<double, 6>& bottom,
               const PoseParams& params)
      : n_(plane.head<3>().normalized()),
        d_(plane[3] / plane.head<3>().norm()),
        params_(params),
        bottom_(bottom) {
    for (int k = 0; k < 6; ++k)
      up_[k] = Eigen::Quaterniond::FromTwoVectors(faceAxis(k), n_).toRotationMatrix();
  }

  // Calls `use` with each resting pose that takes model points m1, m2 to test points s1, s2.
  template <class Use>
  void fromPair(const Eigen::Vector3d& m1, const Eigen::Vector3d& m2, const Eigen::Vector3d& s1,
                const Eigen::Vector3d& s2, Use&& use) const {
    const double tol = 2 * params_.eps3d;
    const Eigen::Vector3d ds = s2 - s1;
    const Eigen::Vector3d ps = ds - ds.dot(n_) * n_;
    // Too short a step along the plane tells the turn poorly.
    if (!(ps.norm() >= 3 * params_.eps3d)) return;  // NaN too
    for (int k = 0; k < 6; ++k) {
      const Eigen::Vector3d dm = up_[k] * (m2 - m1);
      if (!(std::fabs(dm.dot(n_) - ds.dot(n_)) <= tol)) continue;
      const Eigen::Vector3d pm = dm - dm.dot(n_) * n_;
      if (!(std::fabs(pm.norm() - ps.norm()) <= tol)) continue;
      const double turn = std::atan2(n_.dot(pm.cross(ps)), pm.dot(ps));
      Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
      t.linear() = Eigen::AngleAxisd(turn, n_).toRotationMatrix() * up_[k];
      t.translation() = 0.5 * (s1 + s2 - t.linear() * (m1 + m2));
      // Resting on the plane: the face the axis points away from lies on it.
      const double gap = bottom_[k] + n_.dot(t.translation()) + d_;
      if (!(std::fabs(gap) <= params_.restingGap)) continue;
      use(t);
    }
  }

 private:
  Eigen::Vector3d n_;
  double d_;
  const PoseParams& params_;
  std::array<Eigen::Matrix3d, 6> up_;
  std::array<double, 6> bottom_;
};

}  // namespace

std::vector<PoseCandidate> estimatePoses(const SiftIndex& index, const Features& test,
                                         const PoseParams& params, const ProgressSink* cancel,
                                         const Eigen::Vector4d* support) {
  const ModelSet& models = index.models();
  const auto matches = index.match(test, cancel);
  // Correspondences per object: (test feature, model feature).
  std::vector<std::vector<std::pair<int, int>>> corr(models.objects.size());
  for (int i = 0; i < test.size(); ++i)
    for (const SiftIndex::Match& m : matches[std::size_t(i)])
      corr[std::size_t(m.object)].emplace_back(i, m.feature);

  std::vector<PoseCandidate> out;
  const double eps2 = params.eps3d * params.eps3d;
  for (std::size_t o = 0; o < corr.size(); ++o) {
    if (cancel) cancel->throwIfCancelled();
    const auto& c = corr[o];
    if (int(c.size()) < std::max(3, params.minCorrespondences)) continue;
    const std::vector<Eigen::Vector3f>& modelPts = models.objects[o].of(Modality::Sift).points;
    std::mt19937 rng(params.seed + unsigned(o));
    std::uniform_int_distribution<std::size_t> pick(0, c.size() - 1);
    // Both sides of the correspondences side by side, column i for c[i]: every hypothesis is
    // counted over all of them, and 35 objects' 3000 draws each made this loop's scattered
    // look-ups the part of RANSAC that grew with the number of models.
    Eigen::Matrix3Xd modelSide(3, Eigen::Index(c.size())), testSide(3, Eigen::Index(c.size()));
    for (std::size_t i = 0; i < c.size(); ++i) {
      modelSide.col(Eigen::Index(i)) = modelPts[std::size_t(c[i].second)].cast<double>();
      testSide.col(Eigen::Index(i)) = test.points[std::size_t(c[i].first)].cast<double>();
    }
    // The correspondences (indices into c) that pose t brings within eps3d.
    Eigen::Matrix3Xd offset(3, modelSide.cols());  // reused: no allocation per hypothesis
    auto countInliers = [&](const Eigen::Isometry3d& t, std::vector<std::size_t>* inliers) {
      offset.noalias() = t.linear() * modelSide;
      offset.colwise() += t.translation();
      offset -= testSide;
      int n = 0;
      for (Eigen::Index i = 0; i < offset.cols(); ++i)
        if (offset.col(i).squaredNorm() < eps2) {
          ++n;
          if (inliers) inliers->push_back(std::size_t(i));
        }
      return n;
    };
    PoseCandidate best;
    best.object = int(o);
    best.correspondences = int(c.size());
    best.score = -1;
    for (int it = 0; it < params.iterations; ++it) {
      const std::size_t a = pick(rng), b = pick(rng), d = pick(rng);
      if (a == b || b == d || a == d) continue;
      Eigen::Matrix3Xd mp(3, 3), tp(3, 3);
      const std::size_t s[3] = {a, b, d};
      for (int k = 0; k < 3; ++k) {
        mp.col(k) = modelPts[std::size_t(c[s[k]].second)].cast<double>();
        tp.col(k) = test.points[std::size_t(c[s[k]].first)].cast<double>();
      }
      // Degenerate triples (nearly collinear, or test and model sides of different shape)
      // cannot be a rigid motion.
      const double area = (mp.col(1) - mp.col(0)).cross(mp.col(2) - mp.col(0)).norm();
      if (area < 1e-5) continue;
      bool consistent = true;
      for (int k = 0; k < 3 && consistent; ++k) {
        const int l = (k + 1) % 3;
        consistent = std::fabs((mp.col(k) - mp.col(l)).norm() - (tp.col(k) - tp.col(l)).norm()) <
                     2 * params.eps3d;
      }
      if (!consistent) continue;
      const Eigen::Isometry3d t = rigid(mp, tp);
      const int n = countInliers(t, nullptr);
      if (n > best.score) best.score = n, best.pose = t;
    }
    if (support && params.restingIterations > 0 && support->allFinite() &&
        support->head<3>().norm() > 0) {
      const RestingPoses resting(*support, index.faceLows(int(o)), params);
      for (int it = 0; it < params.restingIterations; ++it) {
        const std::size_t a = pick(rng), b = pick(rng);
        if (a == b) continue;
        resting.fromPair(modelPts[std::size_t(c[a].second)].cast<double>(),
                         modelPts[std::size_t(c[b].second)].cast<double>(),
                         test.points[std::size_t(c[a].first)].cast<double>(),
                         test.points[std::size_t(c[b].first)].cast<double>(),
                         [&](const Eigen::Isometry3d& t) {
                           const int n = countInliers(t, nullptr);
                           if (n > best.score) best.score = n, best.pose = t;
                         });
      }
    }
    if (best.score < 3) continue;
    // Refit on the inliers, then count them again with the refined pose.
    std::vector<std::size_t> inl;
    countInliers(best.pose, &inl);
    if (inl.size() >= 3) {
      Eigen::Matrix3Xd mp(3, Eigen::Index(inl.size())), tp(3, Eigen::Index(inl.size()));
      for (std::size_t k = 0; k < inl.size(); ++k) {
        mp.col(Eigen::Index(k)) = modelPts[std::size_t(c[inl[k]].second)].cast<double>();
        tp.col(Eigen::Index(k)) = test.points[std::size_t(c[inl[k]].first)].cast<double>();
      }
      const Eigen::Isometry3d refined = rigid(mp, tp);
      std::vector<std::size_t> refinedInliers;
      const int n = countInliers(refined, &refinedInliers);
      if (n >= best.score) best.pose = refined, best.score = n, inl = std::move(refinedInliers);
    }
    for (std::size_t i : inl) {
      best.inliers.push_back(c[i].first);
      best.modelInliers.push_back(c[i].second);
    }
    out.push_back(std::move(best));
  }
  std::sort(out.begin(), out.end(),
            [](const PoseCandidate& a, const PoseCandidate& b) { return a.score > b.score; });
  return out;
}

namespace {

// How far (degrees, clockwise) the pose turns the image up of the object's training views
// (`viewUp`, object frame) from the image's up; nothing when that cannot be told (no common up,
// or it points nearly at the camera); NaN, which no turn matches, for a pose that puts the
// object behind the camera or is not finite.
std::optional<double> imageTurn(const Eigen::Isometry3d& pose, const Eigen::Vector3f& viewUp,
                                const CameraIntrinsics& camera) {
  if (viewUp.isZero()) return std::nullopt;
  const Eigen::Vector3d origin = pose.translation();
  const Eigen::Vector3d up = origin + 0.05 * (pose.linear() * viewUp.cast<double>());
  if (!(origin.z() > 0 && up.z() > 0)) return std::numeric_limits<double>::quiet_NaN();
  const Eigen::Vector2d d = camera.project(up) - camera.project(origin);
  // Shorter than a third of 5 cm seen square on: mostly along the line of sight.
  if (d.norm() < 0.05 * camera.fx / origin.z() / 3) return std::nullopt;
  return std::atan2(d.x(), -d.y()) * 180.0 / 3.14159265358979323846;
}

}  // namespace

std::vector<PoseCandidate> estimatePoses(const SiftIndex& index,
                                         const std::vector<Features>& orientations,
                                         const CameraIntrinsics& camera, const PoseParams& params,
                                         const ProgressSink* cancel) {
  std::vector<std::vector<PoseCandidate>> perSet;
  for (const Features& set : orientations)
    perSet.push_back(estimatePoses(index, set, params, cancel));
  return bestOverOrientations(index, perSet, camera, params);
}

std::vector<PoseCandidate> bestOverOrientations(
    const SiftIndex& index, const std::vector<std::vector<PoseCandidate>>& perSet,
    const CameraIntrinsics& camera, const PoseParams& params) {
  const int n = int(perSet.size());
  std::vector<PoseCandidate> best;  // per object, at most one
  for (int k = 0; k < n; ++k)
    for (PoseCandidate c : perSet[std::size_t(k)]) {
      c.orientation = k;
      if (n > 1) {
        const std::optional<double> turn =
            imageTurn(c.pose, index.models().objects[std::size_t(c.object)].viewUp, camera);
        if (turn) {
          const double off = std::remainder(*turn - 360.0 * k / n, 360.0);
          if (!(std::fabs(off) <= 180.0 / n + params.orientationSlackDeg)) continue;
        }
      }
      const auto same = std::find_if(best.begin(), best.end(),
                                     [&](const PoseCandidate& b) { return b.object == c.object; });
      if (same == best.end())
        best.push_back(std::move(c));
      else if (c.score > same->score)
        *same = std::move(c);
    }
  // Equal scores in object order, as one set gives them whatever order the sets came in.
  std::stable_sort(best.begin(), best.end(), [](const PoseCandidate& a, const PoseCandidate& b) {
    return a.score > b.score || (a.score == b.score && a.object < b.object);
  });
  return best;
}

}  // namespace gts::detect
