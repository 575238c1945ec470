#include "surface_samples.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "gts/common/error.h"

namespace gts::align {

namespace {

// std::uniform_real_distribution differs between standard libraries; this does not.
double uniform01(std::mt19937_64& engine) {
  return static_cast<double>(engine() >> 11) * (1.0 / 9007199254740992.0);
}

}  // namespace

SurfaceSamples sampleSurface(const Mesh& mesh, int count, std::uint64_t seed) {
  if (mesh.empty()) throw Error("snap: the mesh is empty (no vertices or no triangles)");
  if (count < 1) throw Error("snap: the number of model samples must be at least 1");
  const int nv = static_cast<int>(mesh.vertices.size());
  const bool vertexNormals = mesh.normals.size() == mesh.vertices.size();

  SurfaceSamples out;
  std::vector<double> cdf;
  cdf.reserve(mesh.triangles.size());
  double area = 0;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Eigen::Vector3i& tri = mesh.triangles[t];
    for (int k = 0; k < 3; ++k) {
      if (tri[k] < 0 || tri[k] >= nv)
        throw Error("snap: mesh triangle " + std::to_string(t) + " refers to vertex " +
                    std::to_string(tri[k]) + " of " + std::to_string(nv));
      const Eigen::Vector3f& v = mesh.vertices[tri[k]];
      if (!v.allFinite())
        throw Error("snap: mesh vertex " + std::to_string(tri[k]) + " is not finite");
      out.bounds.extend(v);
    }
    const Eigen::Vector3d a = mesh.vertices[tri[0]].cast<double>();
    const Eigen::Vector3d b = mesh.vertices[tri[1]].cast<double>();
    const Eigen::Vector3d c = mesh.vertices[tri[2]].cast<double>();
    area += 0.5 * (b - a).cross(c - a).norm();
    cdf.push_back(area);
  }
  if (!(area > 0)) throw Error("snap: the mesh has no surface area (all triangles degenerate)");

  std::mt19937_64 engine(seed);
  out.points.reserve(count);
  out.normals.reserve(count);
  for (int i = 0; i < count; ++i) {
    // Stratified: one sample per 1/count slice of the total area.
    const double target = (i + uniform01(engine)) / count * area;
    const std::size_t t = std::min<std::size_t>(
        std::lower_bound(cdf.begin(), cdf.end(), target) - cdf.begin(), cdf.size() - 1);
    const Eigen::Vector3i& tri = mesh.triangles[t];
    // Uniform over the triangle (square-root trick).
    const double r1 = std::sqrt(uniform01(engine)), r2 = uniform01(engine);
    const float wa = static_cast<float>(1 - r1), wb = static_cast<float>(r1 * (1 - r2)),
                wc = static_cast<float>(r1 * r2);
    const Eigen::Vector3f &a = mesh.vertices[tri[0]], &b = mesh.vertices[tri[1]],
                          &c = mesh.vertices[tri[2]];
    const Eigen::Vector3f face = (b - a).cross(c - a);
    if (face.squaredNorm() == 0) continue;  // a zero-area triangle owns no slice in theory
    Eigen::Vector3f n = face.normalized();
    if (vertexNormals) {
      const Eigen::Vector3f vn =
          wa * mesh.normals[tri[0]] + wb * mesh.normals[tri[1]] + wc * mesh.normals[tri[2]];
      // Vertex normals that are missing, flipped or wild would mislead point-to-plane; the
      // face normal is always right about the side.
      if (vn.allFinite() && vn.squaredNorm() > 1e-12f && vn.normalized().dot(n) > 0.5f)
        n = vn.normalized();
    }
    out.points.push_back(wa * a + wb * b + wc * c);
    out.normals.push_back(n);
  }
  return out;
}

}  // namespace gts::align
