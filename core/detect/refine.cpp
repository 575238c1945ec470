#include "gts/detect/refine.h"

#include <algorithm>

#include <pcl/point_types.h>
#include <pcl/registration/icp.h>
#include <pcl/search/kdtree.h>

namespace gts::detect {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;
using Tree = pcl::search::KdTree<pcl::PointXYZ>;

struct RefineIndex::Impl {
  std::vector<Cloud::Ptr> clouds;
  std::vector<Tree::Ptr> trees;
};

RefineIndex::RefineIndex(const ModelSet& models) : impl_(std::make_unique<Impl>()) {
  for (const TrainedObject& o : models.objects) {
    Cloud::Ptr c(new Cloud);
    for (const Eigen::Vector3f& p : o.cloud)
      c->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
    Tree::Ptr tree;
    if (!c->empty()) {
      tree.reset(new Tree);
      tree->setInputCloud(c);
    }
    impl_->clouds.push_back(c);
    impl_->trees.push_back(tree);
  }
}

RefineIndex::~RefineIndex() = default;

Eigen::Isometry3d RefineIndex::refine(int object, const Eigen::Isometry3d& pose,
                                      const std::vector<Eigen::Vector3f>& points,
                                      const RefineParams& params,
                                      const ProgressSink* cancel) const {
  const auto o = std::size_t(object);
  if (params.iterations <= 0 || o >= impl_->clouds.size() || !impl_->trees[o] || points.size() < 10)
    return pose;
  // The cluster in the model frame (where RANSAC placed it), evenly thinned.
  const Eigen::Isometry3f toModel = pose.inverse().cast<float>();
  const std::size_t step =
      std::max<std::size_t>(1, points.size() / std::size_t(std::max(1, params.maxPoints)));
  Cloud::Ptr source(new Cloud);
  for (std::size_t i = 0; i < points.size(); i += step) {
    const Eigen::Vector3f p = toModel * points[i];
    source->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  }
  pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> icp;
  icp.setInputSource(source);
  icp.setInputTarget(impl_->clouds[o]);
  icp.setSearchMethodTarget(impl_->trees[o], true);  // built once, shared by every call
  icp.setMaxCorrespondenceDistance(params.maxDistance);
  icp.setTransformationEpsilon(1e-8);
  // PCL's align() cannot be interrupted and 20 iterations on 1000+ points take up to 0.12 s
  // (longer under load than a Cancel may wait), so ICP runs in rounds of a few iterations,
  // each starting where the last one stopped, with a cancellation check between them.
  constexpr int kRound = 5;
  Eigen::Matrix4f guess = Eigen::Matrix4f::Identity();
  bool converged = false;
  Cloud aligned;
  for (int done = 0; done < params.iterations; done += kRound) {
    if (cancel) cancel->throwIfCancelled();
    icp.setMaximumIterations(std::min(kRound, params.iterations - done));
    icp.align(aligned, guess);
    if (!icp.hasConverged()) break;
    converged = true;
    guess = icp.getFinalTransformation();
    // Converged on its own (the step fell below epsilon) rather than by running out of
    // iterations: further rounds would not move it.
    if (icp.getConvergeCriteria()->getConvergenceState() !=
        pcl::registration::DefaultConvergenceCriteria<float>::CONVERGENCE_CRITERIA_ITERATIONS)
      break;
  }
  if (!converged) return pose;
  // ICP moved the cluster by `m` in the model frame: the model sits at pose * m^-1.
  Eigen::Isometry3d m = Eigen::Isometry3d::Identity();
  m.matrix() = guess.cast<double>();
  return pose * m.inverse();
}

std::vector<char> RefineIndex::nearModel(int object, const Eigen::Isometry3d& pose,
                                         const std::vector<Eigen::Vector3f>& points,
                                         double radius) const {
  std::vector<char> near(points.size(), 0);
  const auto o = std::size_t(object);
  if (o >= impl_->trees.size() || !impl_->trees[o]) return near;
  const Eigen::Isometry3f toModel = pose.inverse().cast<float>();
  const float r2 = float(radius * radius);
  std::vector<int> index(1);
  std::vector<float> d2(1);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3f p = toModel * points[i];
    near[i] =
        impl_->trees[o]->nearestKSearch(pcl::PointXYZ(p.x(), p.y(), p.z()), 1, index, d2) > 0 &&
        d2[0] <= r2;
  }
  return near;
}

}  // namespace gts::detect
