#include "gts/detect/refine.h"

#include <algorithm>
#include <cmath>

#include <pcl/point_types.h>
#include <pcl/registration/icp.h>
#include <pcl/search/kdtree.h>

#include "point_tree.h"

namespace gts::detect {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;
using Tree = pcl::search::KdTree<pcl::PointXYZ>;

// PCL's kd-trees serve its ICP; the single-point queries of nearModel and alignOnPlane go to
// point_tree.h's: a cluster's resting fits make hundreds of thousands of them.
struct RefineIndex::Impl {
  std::vector<Cloud::Ptr> clouds;
  std::vector<Tree::Ptr> trees;
  std::vector<PointTree> pointTrees;
  // The nearest model point to q (model frame) and its squared distance; false when none.
  bool nearest(std::size_t o, const Eigen::Vector3f& q, std::uint32_t& index, float& d2) const {
    return pointTrees[o].nearest(q, index, d2);
  }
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
    impl_->pointTrees.emplace_back(o.cloud);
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

Eigen::Isometry3d RefineIndex::alignOnPlane(int object, const Eigen::Isometry3d& pose,
                                            const std::vector<Eigen::Vector3f>& points,
                                            const Eigen::Vector3d& normal,
                                            const RefineParams& params) const {
  // Written here rather than with PCL's ICP: a fit is a few hundred points aligned a few
  // hundred times per cluster, and PCL's ICP, which enters OpenMP regions on every call, spent
  // most of that time waking its threads; nor has it a motion restricted to a plane.
  const auto o = std::size_t(object);
  if (o >= impl_->trees.size() || !impl_->trees[o] || points.size() < 3) return pose;
  const Eigen::Vector3d n = normal.normalized();
  const Eigen::Vector3d e1 = n.unitOrthogonal(), e2 = n.cross(e1);
  const std::vector<Eigen::Vector3f>& model = impl_->pointTrees[o].points();
  const float r2 = float(params.maxDistance * params.maxDistance);
  Eigen::Isometry3d now = pose;
  for (int it = 0; it < params.iterations; ++it) {
    // Pairs (model point posed, cluster point), in the plane's coordinates.
    const Eigen::Isometry3f toModel = now.inverse().cast<float>();
    Eigen::Vector2d ms = Eigen::Vector2d::Zero(), ss = Eigen::Vector2d::Zero();
    std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> pairs;
    for (const Eigen::Vector3f& s : points) {
      std::uint32_t index = 0;
      float d2 = 0;
      if (!impl_->nearest(o, toModel * s, index, d2) || !(d2 <= r2)) continue;
      const Eigen::Vector3d m = now * model[index].cast<double>();
      const Eigen::Vector3d sd = s.cast<double>();
      pairs.emplace_back(Eigen::Vector2d(e1.dot(m), e2.dot(m)),
                         Eigen::Vector2d(e1.dot(sd), e2.dot(sd)));
      ms += pairs.back().first;
      ss += pairs.back().second;
    }
    if (pairs.size() < 3) break;
    ms /= double(pairs.size());
    ss /= double(pairs.size());
    // The turn that best takes the centred model points onto the centred cluster points.
    double sin = 0, cos = 0;
    for (const auto& [m, s] : pairs) {
      const Eigen::Vector2d a = m - ms, b = s - ss;
      cos += a.dot(b);
      sin += a.x() * b.y() - a.y() * b.x();
    }
    const double turn = std::atan2(sin, cos);
    const Eigen::Rotation2Dd r2d(turn);
    const Eigen::Vector2d shift = ss - r2d * ms;
    Eigen::Isometry3d step = Eigen::Isometry3d::Identity();
    step.linear() = Eigen::AngleAxisd(turn, n).toRotationMatrix();
    step.translation() = shift.x() * e1 + shift.y() * e2;
    now = step * now;
    if (std::fabs(turn) < 1e-4 && shift.norm() < 1e-5) break;
  }
  return now;
}

std::vector<char> RefineIndex::nearModel(int object, const Eigen::Isometry3d& pose,
                                         const std::vector<Eigen::Vector3f>& points,
                                         double radius) const {
  std::vector<char> near(points.size(), 0);
  const auto o = std::size_t(object);
  if (o >= impl_->trees.size() || !impl_->trees[o]) return near;
  const Eigen::Isometry3f toModel = pose.inverse().cast<float>();
  const float r2 = float(radius * radius);
  for (std::size_t i = 0; i < points.size(); ++i) {
    std::uint32_t index = 0;
    float d2 = 0;
    near[i] = impl_->nearest(o, toModel * points[i], index, d2) && d2 <= r2;
  }
  return near;
}

}  // namespace gts::detect
