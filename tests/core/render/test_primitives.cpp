// The procedural test meshes: counts, closedness, outward orientation and analytic volumes.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <map>
#include <utility>

#include "gts/render/primitives.h"

namespace gts {
namespace {

// Signed volume by the divergence theorem: positive iff the triangles wind outward.
double signedVolume(const Mesh& m) {
  double v = 0;
  for (const auto& t : m.triangles) {
    const Eigen::Vector3d a = m.vertices[t[0]].cast<double>(), b = m.vertices[t[1]].cast<double>(),
                          c = m.vertices[t[2]].cast<double>();
    v += a.dot(b.cross(c)) / 6.0;
  }
  return v;
}

void expectConsistent(const Mesh& m) {
  ASSERT_EQ(m.normals.size(), m.vertices.size());
  ASSERT_EQ(m.uvs.size(), m.vertices.size());
  for (const auto& t : m.triangles)
    for (int k = 0; k < 3; ++k)
      ASSERT_LT(std::size_t(t[k]), m.vertices.size());
  for (const auto& n : m.normals)
    EXPECT_NEAR(n.norm(), 1.0, 1e-5);
  for (const auto& uv : m.uvs) {
    EXPECT_GE(uv.minCoeff(), 0.f);
    EXPECT_LE(uv.maxCoeff(), 1.f);
  }
  // Every face's geometric normal agrees with its vertex normals.
  for (const auto& t : m.triangles) {
    const Eigen::Vector3f g =
        (m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]);
    ASSERT_GT(g.norm(), 0.f);
    EXPECT_GT(g.dot(m.normals[t[0]] + m.normals[t[1]] + m.normals[t[2]]), 0.f);
  }
}

TEST(Primitives, BoxHasExactVolumeAndOutwardFaces) {
  for (int n : {1, 3}) {
    const Mesh box = makeBox(0.1f, 0.2f, 0.3f, n);
    EXPECT_EQ(box.triangles.size(), std::size_t(12 * n * n));
    expectConsistent(box);
    EXPECT_NEAR(signedVolume(box), 0.1 * 0.2 * 0.3, 1e-8);
    EXPECT_TRUE(box.minCorner().isApprox(Eigen::Vector3f(-0.05f, -0.1f, -0.15f)));
    EXPECT_TRUE(box.maxCorner().isApprox(Eigen::Vector3f(0.05f, 0.1f, 0.15f)));
  }
}

TEST(Primitives, PlaneFacesPlusZWithUvAcrossIt) {
  const Mesh plane = makePlane(0.4f, 0.2f, 2);
  EXPECT_EQ(plane.triangles.size(), 8u);
  expectConsistent(plane);
  for (std::size_t i = 0; i < plane.vertices.size(); ++i) {
    EXPECT_EQ(plane.vertices[i].z(), 0.f);
    EXPECT_NEAR(plane.uvs[i].x(), plane.vertices[i].x() / 0.4f + 0.5f, 1e-6);
    EXPECT_NEAR(plane.uvs[i].y(), plane.vertices[i].y() / 0.2f + 0.5f, 1e-6);
  }
}

TEST(Primitives, UvSphereIsClosedAndNearTheAnalyticVolume) {
  const float r = 0.1f;
  const Mesh sphere = makeUvSphere(r, 64, 32);
  EXPECT_EQ(sphere.triangles.size(), std::size_t(2 * 64 * 31));
  expectConsistent(sphere);
  for (const auto& v : sphere.vertices)
    EXPECT_NEAR(v.norm(), r, 1e-6);
  EXPECT_NEAR(signedVolume(sphere) / (4.0 / 3.0 * M_PI * r * r * r), 1.0, 0.01);

  // Closed once coincident seam/pole vertices are merged: every edge is used by two triangles.
  std::map<std::pair<long, long>, int> edges;
  auto key = [&](int i) {
    const Eigen::Vector3f& p = sphere.vertices[std::size_t(i)];
    return std::lround(p.x() * 1e5) * 1000003L * 1000003L + std::lround(p.y() * 1e5) * 1000003L +
           std::lround(p.z() * 1e5);
  };
  for (const auto& t : sphere.triangles) {
    for (int k = 0; k < 3; ++k) {
      long a = key(t[k]), b = key(t[(k + 1) % 3]);
      if (a > b) std::swap(a, b);
      ++edges[{a, b}];
    }
  }
  for (const auto& [edge, count] : edges)
    EXPECT_EQ(count, 2);
}

TEST(Primitives, NonPositiveSizesThrow) {
  EXPECT_ANY_THROW(makeBox(0, 1, 1));
  EXPECT_ANY_THROW(makePlane(1, -1));
  EXPECT_ANY_THROW(makeUvSphere(std::nanf(""), 8, 4));
}

}  // namespace
}  // namespace gts
