// Surface attributes at a ray hit: camera-frame normal and colour, from the hit triangle's
// barycentric coordinates (Embree's u, v weight vertices 1 and 2; vertex 0 gets 1 - u - v).
#include <algorithm>
#include <cmath>

#include <opencv2/core.hpp>

#include "render_impl.h"

namespace gts::render_detail {

namespace {

template <typename T>
T interpolate(const std::vector<T>& values, const Eigen::Vector3i& t, float u, float v) {
  return (1.f - u - v) * values[std::size_t(t[0])] + u * values[std::size_t(t[1])] +
         v * values[std::size_t(t[2])];
}

// Bilinear lookup in a continuous BGR8 image at OBJ-convention UV: v = 0 is the bottom row.
// UVs outside [0, 1] are clamped to the border, as texture atlases expect.
cv::Vec3b sampleBilinear(const cv::Mat& texture, Eigen::Vector2f uv) {
  if (!uv.allFinite()) uv.setZero();  // a broken UV must not index outside the image
  const float x = std::clamp(uv.x(), 0.f, 1.f) * float(texture.cols - 1);
  const float y = (1.f - std::clamp(uv.y(), 0.f, 1.f)) * float(texture.rows - 1);
  const int x0 = std::min(int(x), texture.cols - 1), y0 = std::min(int(y), texture.rows - 1);
  const int x1 = std::min(x0 + 1, texture.cols - 1), y1 = std::min(y0 + 1, texture.rows - 1);
  const float ax = x - float(x0), ay = y - float(y0);
  const cv::Vec3b* row0 = texture.ptr<cv::Vec3b>(y0);
  const cv::Vec3b* row1 = texture.ptr<cv::Vec3b>(y1);
  cv::Vec3b out;
  for (int c = 0; c < 3; ++c) {
    const float top = (1.f - ax) * float(row0[x0][c]) + ax * float(row0[x1][c]);
    const float bottom = (1.f - ax) * float(row1[x0][c]) + ax * float(row1[x1][c]);
    out[c] = cv::saturate_cast<uchar>((1.f - ay) * top + ay * bottom);
  }
  return out;
}

}  // namespace

Eigen::Vector3f shadeNormal(const PlacedInstance& instance, unsigned prim, float u, float v,
                            const Eigen::Vector3f& dir) {
  const Mesh& mesh = *instance.entry->mesh;
  const Eigen::Vector3i& t = mesh.triangles[prim];
  Eigen::Vector3f n = Eigen::Vector3f::Zero();
  if (instance.entry->vertexNormals) n = interpolate(mesh.normals, t, u, v);
  // Opposite vertex normals can cancel; the face normal is the honest answer then.
  if (!(n.squaredNorm() > 1e-12f)) {
    const Eigen::Vector3f& p0 = mesh.vertices[std::size_t(t[0])];
    n = (mesh.vertices[std::size_t(t[1])] - p0).cross(mesh.vertices[std::size_t(t[2])] - p0);
  }
  n = instance.rotation * n;
  const float length = n.norm();
  if (!(length > 0.f) || !std::isfinite(length)) return -dir.normalized();
  n /= length;
  return n.dot(dir) > 0.f ? Eigen::Vector3f(-n) : n;
}

cv::Vec3b shadeColor(const MeshEntry& entry, unsigned prim, float u, float v) {
  const Mesh& mesh = *entry.mesh;
  const Eigen::Vector3i& t = mesh.triangles[prim];
  if (!entry.texture.empty()) return sampleBilinear(entry.texture, interpolate(mesh.uvs, t, u, v));
  if (entry.vertexColors) {
    const Eigen::Vector3f rgb = 255.f * interpolate(mesh.colors, t, u, v);
    return cv::Vec3b(cv::saturate_cast<uchar>(rgb.z()), cv::saturate_cast<uchar>(rgb.y()),
                     cv::saturate_cast<uchar>(rgb.x()));
  }
  return cv::Vec3b(128, 128, 128);
}

}  // namespace gts::render_detail
