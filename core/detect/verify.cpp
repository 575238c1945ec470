#include "gts/detect/verify.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "point_tree.h"

namespace gts::detect {

namespace {

using Near = PointTree::Neighbours;

std::unique_ptr<PointTree> treeOf(const Features& f) {
  if (f.size() == 0) return nullptr;
  return std::make_unique<PointTree>(f.points);
}

// Row i of a against row j of b (both CV_32F, as wide). On raw rows rather than cv::norm of
// two row headers: this runs for every test feature near a model feature of every candidate, and
// making the headers cost more than the few dozen multiplications.
float descriptorDistance(const cv::Mat& a, int i, const cv::Mat& b, int j) {
  const Eigen::Map<const Eigen::VectorXf> x(a.ptr<float>(i), a.cols);
  const Eigen::Map<const Eigen::VectorXf> y(b.ptr<float>(j), b.cols);
  return (x - y).norm();
}

}  // namespace

double colorShare(int confirmed, int onSurface, int features) {
  const double of = std::max(double(onSurface), 0.5 * double(features));
  return of > 0 ? double(confirmed) / of : 0.0;
}

struct VerifyIndex::Impl {
  const ModelSet& models;
  std::vector<std::array<std::unique_ptr<PointTree>, kModalities>> trees;
};

VerifyIndex::VerifyIndex(const ModelSet& models) : impl_(new Impl{models, {}}) {
  impl_->trees.resize(models.objects.size());
  for (std::size_t o = 0; o < models.objects.size(); ++o)
    for (int m = 0; m < kModalities; ++m)
      impl_->trees[o][std::size_t(m)] = treeOf(models.objects[o].features[std::size_t(m)]);
}

VerifyIndex::~VerifyIndex() = default;

Tolerances VerifyIndex::learnTolerances(double radius) const {
  const ModelSet& models = impl_->models;
  Tolerances t{};
  for (int m = 0; m < kModalities; ++m) {
    std::vector<float> same, apart;
    // With a single training view no point is seen twice, and nothing lies within `radius` of
    // a feature but itself: its nearest neighbours on the voxel grid (a leaf or two away, what
    // a small pose error pairs it with) stand in for a second look.
    for (double r = radius; same.empty() && r <= 4 * radius; r += radius) {
      apart.clear();
      for (std::size_t oi = 0; oi < models.objects.size(); ++oi) {
        const Features& f = models.objects[oi].features[std::size_t(m)];
        const PointTree* tree = impl_->trees[oi][std::size_t(m)].get();
        if (!tree) continue;
        // A sample of each object's features is plenty.
        const int step = std::max(1, f.size() / 2000);
        Near near;
        for (int i = 0; i < f.size(); i += step) {
          const Eigen::Vector3f& p = f.points[std::size_t(i)];
          if (tree->within(p, float(r), near).size() > 1) {
            float best = 1e30f;
            for (const auto& [j, d2] : near)
              if (int(j) != i)
                best = std::min(best, descriptorDistance(f.descriptors, i, f.descriptors, int(j)));
            same.push_back(best);
          }
          // A deterministic partner far away: the first one at least 5 cm off, from a stride.
          for (int k = 1; k < 64; ++k) {
            const int j =
                int((std::size_t(i) * 7919u + std::size_t(k) * 104729u) % std::size_t(f.size()));
            if ((f.points[std::size_t(j)] - p).norm() >= 0.05f) {
              apart.push_back(descriptorDistance(f.descriptors, i, f.descriptors, j));
              break;
            }
          }
        }
      }
    }
    if (same.empty() || apart.empty()) continue;
    std::sort(same.begin(), same.end());
    std::sort(apart.begin(), apart.end());
    double bestGap = -1;
    for (std::size_t i = 0; i < same.size(); ++i) {
      const double below = double(i + 1) / double(same.size());
      const double wrong =
          double(std::upper_bound(apart.begin(), apart.end(), same[i]) - apart.begin()) /
          double(apart.size());
      if (below - wrong > bestGap) bestGap = below - wrong, t[std::size_t(m)] = same[i];
    }
  }
  return t;
}

std::array<int, kModalities> VerifyIndex::verify(
    int object, const Eigen::Isometry3d& pose, const std::array<const Features*, kModalities>& test,
    double eps3d, const Tolerances& tolerances, std::array<int, kModalities>* onSurface) const {
  std::array<int, kModalities> scores{};
  if (onSurface) onSurface->fill(0);
  const Eigen::Isometry3f toModel = pose.inverse().cast<float>();
  const TrainedObject& o = impl_->models.objects.at(std::size_t(object));
  Near near;
  for (int m = 0; m < kModalities; ++m) {
    const PointTree* tree = impl_->trees[std::size_t(object)][std::size_t(m)].get();
    const Features* f = test[std::size_t(m)];
    if (!tree || !f) continue;
    const Features& model = o.features[std::size_t(m)];
    for (int j = 0; j < f->size(); ++j) {
      if (tree->within(toModel * f->points[std::size_t(j)], float(eps3d), near).empty()) continue;
      if (onSurface) ++(*onSurface)[std::size_t(m)];
      for (const auto& [k, d2] : near)
        if (descriptorDistance(f->descriptors, j, model.descriptors, int(k)) <
            tolerances[std::size_t(m)]) {
          ++scores[std::size_t(m)];
          break;
        }
    }
  }
  return scores;
}

double VerifyIndex::learnColorRatio(double eps3d, float colorTolerance, double fallback) const {
  const ModelSet& models = impl_->models;
  const int color = int(Modality::Color);
  // The share of `view`'s features confirmed by object `o`'s colour model, leaving out its rows
  // [skipBegin, skipEnd).
  auto share = [&](const Features& view, std::size_t o, int skipBegin, int skipEnd) {
    const PointTree* tree = impl_->trees[o][std::size_t(color)].get();
    if (!tree) return 0.0;
    const Features& model = models.objects[o].features[std::size_t(color)];
    Near within;
    int confirmed = 0, near = 0;
    for (int j = 0; j < view.size(); ++j) {
      tree->within(view.points[std::size_t(j)], float(eps3d), within);
      bool anyNear = false;
      confirmed += std::any_of(within.begin(), within.end(), [&](const auto& kd) {
        const int k = int(kd.first);
        if (k >= skipBegin && k < skipEnd) return false;
        anyNear = true;
        return descriptorDistance(view.descriptors, j, model.descriptors, k) < colorTolerance;
      });
      near += anyNear;
    }
    return colorShare(confirmed, near, view.size());
  };
  std::vector<double> right, wrong;
  int n = 0;
  for (std::size_t a = 0; a < models.objects.size(); ++a)
    for (const TrainedObject::HeldOutView& h : models.objects[a].heldOut) {
      if (h.color.size() < 20) continue;  // a glimpse of the object says little
      // At test time the pose is RANSAC's, not the truth: off by up to about 5 mm and 2 degrees
      // (what test_pose asks of it). Each view is checked at such an error, in turn about
      // each axis.
      const Eigen::Vector3f axis = Eigen::Vector3f::Unit(n++ % 3);
      const Eigen::Isometry3f off = Eigen::Translation3f(0.005f * axis.unitOrthogonal()) *
                                    Eigen::AngleAxisf(float(2.0 * M_PI / 180.0), axis);
      Features moved = h.color;
      transformPoints(moved, off);
      right.push_back(share(moved, a, h.begin, h.end));
      for (std::size_t b = 0; b < models.objects.size(); ++b)
        if (b != a) wrong.push_back(share(moved, b, 0, 0));
    }
  if (right.empty() || wrong.empty()) return fallback;
  // Halfway between the 1 % tails: nearly every correct view confirms more, nearly every wrong
  // object less, with a margin on each side for what a test view adds (RANSAC's pose error,
  // mixed pixels at the outline, a neighbour merged into the cluster). The very extremes are
  // single views and would set the threshold by chance.
  std::sort(right.begin(), right.end());
  std::sort(wrong.begin(), wrong.end());
  const double lowRight = right[std::size_t(0.01 * double(right.size()))];
  const double highWrong =
      wrong[std::min(wrong.size() - 1, std::size_t(0.99 * double(wrong.size())))];
  return std::clamp((lowRight + highWrong) / 2, 0.0, 1.0);
}

}  // namespace gts::detect
