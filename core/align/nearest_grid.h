#pragma once
// Nearest point within a bounded distance, by a uniform grid. ICP and its residual only ever
// ask for the nearest model sample within a correspondence distance of a few millimetres, which
// a grid with cells of that size answers exactly by looking at the 27 cells around the query;
// it is built in well under a millisecond and its queries take a fraction of a microsecond.
// (PCL's FLANN kd-tree enters an OpenMP parallel region for every single-point query, which on
// a busy two-core machine cost several microseconds each and made a snap several times slower.)
// Private to the align module.
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace gts::align {

class NearestGrid {
 public:
  // `cell` > 0 metres; queries are exact for any maxDistance (cost grows past one cell).
  NearestGrid(const std::vector<Eigen::Vector3f>& points, float cell);

  // Index into `points` of the nearest point within maxDistance of q (the lowest index among
  // equally near ones), or -1; its squared distance in *sqrDistance.
  int nearest(const Eigen::Vector3f& q, float maxDistance, float* sqrDistance) const;

  std::size_t size() const { return points_.size(); }

 private:
  struct Cell {
    std::int64_t key;
    int begin, end;  // range in points_ / index_
  };
  std::int64_t keyOf(const Eigen::Vector3i& c) const;
  Eigen::Vector3i cellOf(const Eigen::Vector3f& p) const;

  float cell_;
  std::vector<Eigen::Vector3f> points_;  // sorted by cell
  std::vector<int> index_;               // original index of points_[i]
  std::vector<Cell> cells_;              // sorted by key
};

}  // namespace gts::align
