#include "nearest_grid.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "gts/common/error.h"

namespace gts::align {

namespace {

// Cell coordinates are packed into 21 bits each; 2^20 cells of a few millimetres reach
// kilometres, and anything farther is clamped (it then finds no point within reach anyway).
constexpr int kHalfRange = 1 << 20;

int clampCoord(double c) {
  return static_cast<int>(std::clamp(c, double(-kHalfRange + 1), double(kHalfRange - 2)));
}

}  // namespace

std::int64_t NearestGrid::keyOf(const Eigen::Vector3i& c) const {
  return (std::int64_t(c.x() + kHalfRange) << 42) | (std::int64_t(c.y() + kHalfRange) << 21) |
         std::int64_t(c.z() + kHalfRange);
}

Eigen::Vector3i NearestGrid::cellOf(const Eigen::Vector3f& p) const {
  return {clampCoord(std::floor(double(p.x()) / cell_)),
          clampCoord(std::floor(double(p.y()) / cell_)),
          clampCoord(std::floor(double(p.z()) / cell_))};
}

NearestGrid::NearestGrid(const std::vector<Eigen::Vector3f>& points, float cell) : cell_(cell) {
  if (!(cell > 0) || !std::isfinite(cell)) throw Error("nearest grid: cell size must be > 0");
  std::vector<std::pair<std::int64_t, int>> keyed;
  keyed.reserve(points.size());
  for (int i = 0; i < static_cast<int>(points.size()); ++i)
    if (points[i].allFinite()) keyed.emplace_back(keyOf(cellOf(points[i])), i);
  std::sort(keyed.begin(), keyed.end());
  points_.reserve(keyed.size());
  index_.reserve(keyed.size());
  for (std::size_t i = 0; i < keyed.size(); ++i) {
    if (i == 0 || keyed[i].first != keyed[i - 1].first)
      cells_.push_back({keyed[i].first, static_cast<int>(i), static_cast<int>(i)});
    ++cells_.back().end;
    points_.push_back(points[keyed[i].second]);
    index_.push_back(keyed[i].second);
  }
}

int NearestGrid::nearest(const Eigen::Vector3f& q, float maxDistance, float* sqrDistance) const {
  if (cells_.empty() || !q.allFinite() || !(maxDistance >= 0)) return -1;
  const int reach = std::max(1, static_cast<int>(std::ceil(maxDistance / cell_)));
  const Eigen::Vector3i c = cellOf(q);
  float best = maxDistance * maxDistance;
  int found = -1;
  for (int dx = -reach; dx <= reach; ++dx)
    for (int dy = -reach; dy <= reach; ++dy)
      for (int dz = -reach; dz <= reach; ++dz) {
        const std::int64_t key = keyOf(c + Eigen::Vector3i(dx, dy, dz));
        const auto it = std::lower_bound(cells_.begin(), cells_.end(), key,
                                         [](const Cell& a, std::int64_t k) { return a.key < k; });
        if (it == cells_.end() || it->key != key) continue;
        for (int i = it->begin; i < it->end; ++i) {
          const float d = (points_[i] - q).squaredNorm();
          if (d < best || (d == best && found >= 0 && index_[i] < found)) {
            best = d;
            found = index_[i];
          }
        }
      }
  if (found >= 0 && sqrDistance) *sqrDistance = best;
  return found;
}

}  // namespace gts::align
