#include "gts/render/primitives.h"

#include <algorithm>
#include <cmath>

#include "gts/common/error.h"

namespace gts {

namespace {

constexpr float kPi = 3.14159265358979323846f;

// Appends an (n+1) x (n+1) vertex grid spanning centre +- a/2 +- b/2 with normal `normal`, and
// its 2 n^2 triangles. a x b must point along `normal` so the triangles come out
// counter-clockwise seen from the side the normal points to.
void appendGrid(Mesh& mesh, const Eigen::Vector3f& centre, const Eigen::Vector3f& a,
                const Eigen::Vector3f& b, const Eigen::Vector3f& normal, int n) {
  const int base = static_cast<int>(mesh.vertices.size());
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) {
      const float s = float(i) / float(n), t = float(j) / float(n);
      mesh.vertices.push_back(centre + (s - 0.5f) * a + (t - 0.5f) * b);
      mesh.normals.push_back(normal);
      mesh.uvs.emplace_back(s, t);
    }
  }
  auto id = [&](int i, int j) { return base + j * (n + 1) + i; };
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      mesh.triangles.emplace_back(id(i, j), id(i + 1, j), id(i + 1, j + 1));
      mesh.triangles.emplace_back(id(i, j), id(i + 1, j + 1), id(i, j + 1));
    }
  }
}

void requirePositive(float value, const char* what) {
  if (!(value > 0) || !std::isfinite(value))
    throw Error(std::string("primitive mesh: ") + what + " must be positive and finite");
}

}  // namespace

Mesh makeBox(float sx, float sy, float sz, int subdivisions) {
  requirePositive(sx, "box size x");
  requirePositive(sy, "box size y");
  requirePositive(sz, "box size z");
  const int n = std::max(1, subdivisions);
  const Eigen::Vector3f x(sx, 0, 0), y(0, sy, 0), z(0, 0, sz);
  const Eigen::Vector3f ex = Eigen::Vector3f::UnitX(), ey = Eigen::Vector3f::UnitY(),
                        ez = Eigen::Vector3f::UnitZ();
  Mesh mesh;
  // Each face's two spanning edges are ordered so their cross product is the outward normal.
  appendGrid(mesh, x / 2, y, z, ex, n);
  appendGrid(mesh, -x / 2, z, y, -ex, n);
  appendGrid(mesh, y / 2, z, x, ey, n);
  appendGrid(mesh, -y / 2, x, z, -ey, n);
  appendGrid(mesh, z / 2, x, y, ez, n);
  appendGrid(mesh, -z / 2, y, x, -ez, n);
  return mesh;
}

Mesh makePlane(float sx, float sy, int subdivisions) {
  requirePositive(sx, "plane size x");
  requirePositive(sy, "plane size y");
  Mesh mesh;
  appendGrid(mesh, Eigen::Vector3f::Zero(), Eigen::Vector3f(sx, 0, 0), Eigen::Vector3f(0, sy, 0),
             Eigen::Vector3f::UnitZ(), std::max(1, subdivisions));
  return mesh;
}

Mesh makeUvSphere(float radius, int segments, int rings) {
  requirePositive(radius, "sphere radius");
  segments = std::max(3, segments);
  rings = std::max(2, rings);
  Mesh mesh;
  for (int j = 0; j <= rings; ++j) {
    const float theta = kPi * float(j) / float(rings);  // 0 at the -z pole
    for (int i = 0; i <= segments; ++i) {
      const float phi = 2 * kPi * float(i) / float(segments);
      const Eigen::Vector3f n(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                              -std::cos(theta));
      mesh.vertices.push_back(radius * n);
      mesh.normals.push_back(n);
      mesh.uvs.emplace_back(float(i) / float(segments), float(j) / float(rings));
    }
  }
  auto id = [&](int i, int j) { return j * (segments + 1) + i; };
  for (int j = 0; j < rings; ++j) {
    for (int i = 0; i < segments; ++i) {
      // Increasing longitude then latitude is counter-clockwise seen from outside. The polar
      // bands drop the triangle whose two corners coincide at the pole.
      if (j != 0) mesh.triangles.emplace_back(id(i, j), id(i + 1, j), id(i + 1, j + 1));
      if (j != rings - 1) mesh.triangles.emplace_back(id(i, j), id(i + 1, j + 1), id(i, j + 1));
    }
  }
  return mesh;
}

}  // namespace gts
