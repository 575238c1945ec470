#pragma once
// A kd-tree over a fixed set of 3D points (nanoflann), for the detector's single-point queries.
// PCL's trees (FLANN's) enter an OpenMP parallel region and allocate for every query; the
// verification and the resting fits make hundreds of thousands of them per view, and this one
// costs neither.
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include <nanoflann.hpp>

namespace gts::detect {

class PointTree {
 public:
  // The tree keeps its own copy of `points`: its adaptor reads them where they stay put.
  explicit PointTree(std::vector<Eigen::Vector3f> points)
      : points_(std::make_unique<Points>(Points{std::move(points)})) {
    if (!points_->p.empty()) tree_ = std::make_unique<Tree>(3, *points_);
  }

  // Points within a radius, with their squared distances (within's answer and scratch).
  using Neighbours = std::vector<std::pair<std::uint32_t, float>>;

  const std::vector<Eigen::Vector3f>& points() const { return points_->p; }

  // The nearest point to q and its squared distance; false when there is none.
  bool nearest(const Eigen::Vector3f& q, std::uint32_t& index, float& d2) const {
    if (!tree_ || !q.allFinite()) return false;
    return tree_->knnSearch(q.data(), 1, &index, &d2) == 1;
  }

  // The indices of the points within `radius` of q, in no particular order (every use takes
  // any of them, so sorting them would be wasted); `scratch` is reused between calls.
  const Neighbours& within(const Eigen::Vector3f& q, float radius, Neighbours& scratch) const {
    scratch.clear();
    if (tree_ && q.allFinite()) {
      nanoflann::SearchParams params;
      params.sorted = false;
      tree_->radiusSearch(q.data(), radius * radius, scratch, params);
    }
    return scratch;
  }

 private:
  struct Points {
    std::vector<Eigen::Vector3f> p;
    std::size_t kdtree_get_point_count() const { return p.size(); }
    float kdtree_get_pt(std::size_t i, std::size_t d) const { return p[i][Eigen::Index(d)]; }
    template <class Box>
    bool kdtree_get_bbox(Box&) const {
      return false;
    }
  };
  using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, Points>,
                                                   Points, 3, std::uint32_t>;
  std::unique_ptr<Points> points_;
  std::unique_ptr<Tree> tree_;
};

}  // namespace gts::detect
