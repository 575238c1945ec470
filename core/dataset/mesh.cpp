#include "gts/dataset/mesh.h"

#include <Eigen/Geometry>
#include <algorithm>

namespace gts {

Eigen::Vector3f Mesh::minCorner() const {
  Eigen::Vector3f m = Eigen::Vector3f::Constant(std::numeric_limits<float>::max());
  for (const auto& v : vertices)
    m = m.cwiseMin(v);
  return vertices.empty() ? Eigen::Vector3f::Zero() : m;
}

Eigen::Vector3f Mesh::maxCorner() const {
  Eigen::Vector3f m = Eigen::Vector3f::Constant(std::numeric_limits<float>::lowest());
  for (const auto& v : vertices)
    m = m.cwiseMax(v);
  return vertices.empty() ? Eigen::Vector3f::Zero() : m;
}

double Mesh::diameter() const {
  if (vertices.size() <= 3000) {
    double best = 0;
    for (std::size_t i = 0; i < vertices.size(); ++i)
      for (std::size_t j = i + 1; j < vertices.size(); ++j)
        best = std::max(best, double((vertices[i] - vertices[j]).squaredNorm()));
    return std::sqrt(best);
  }
  // Large meshes: the farthest pair found from the extreme points of a few directions is a lower
  // bound and the box diagonal an upper one; use the exact search over the extreme points only.
  std::vector<Eigen::Vector3f> extremes;
  const Eigen::Vector3f dirs[] = {{1, 0, 0},  {0, 1, 0},  {0, 0, 1}, {1, 1, 0},  {1, -1, 0},
                                  {1, 0, 1},  {1, 0, -1}, {0, 1, 1}, {0, 1, -1}, {1, 1, 1},
                                  {1, 1, -1}, {1, -1, 1}, {-1, 1, 1}};
  for (const auto& d : dirs) {
    auto cmp = [&](const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
      return a.dot(d) < b.dot(d);
    };
    extremes.push_back(*std::min_element(vertices.begin(), vertices.end(), cmp));
    extremes.push_back(*std::max_element(vertices.begin(), vertices.end(), cmp));
  }
  double best = 0;
  for (const auto& a : extremes)
    for (const auto& v : vertices)
      best = std::max(best, double((a - v).squaredNorm()));
  return std::sqrt(best);
}

void Mesh::computeNormals() {
  normals.assign(vertices.size(), Eigen::Vector3f::Zero());
  for (const auto& t : triangles) {
    const Eigen::Vector3f n =
        (vertices[t[1]] - vertices[t[0]]).cross(vertices[t[2]] - vertices[t[0]]);
    for (int k = 0; k < 3; ++k)
      normals[t[k]] += n;
  }
  for (auto& n : normals) {
    const float len = n.norm();
    n = len > 0 ? Eigen::Vector3f(n / len) : Eigen::Vector3f(0, 0, 1);
  }
}

}  // namespace gts
