// Turning a gts::Mesh into a committed Embree scene, once per addMesh().
#include <cmath>
#include <string>

#include <opencv2/imgproc.hpp>

#include "gts/common/error.h"
#include "gts/dataset/plausible.h"
#include "render_impl.h"

namespace gts::render_detail {

namespace {

std::string meshName(int handle) {
  return "render: mesh " + std::to_string(handle);
}

void checkDevice(RTCDevice device, int handle, const char* step) {
  const RTCError error = rtcGetDeviceError(device);
  if (error != RTC_ERROR_NONE)
    throw Error(meshName(handle) + ": Embree error " + std::to_string(int(error)) + " while " +
                step);
}

// The texture as continuous BGR8, whatever channel layout the mesh came with, so sampling is a
// plain pointer walk.
cv::Mat bgr8Texture(const cv::Mat& texture, int handle) {
  cv::Mat t = texture;
  if (t.depth() != CV_8U) {
    throw Error(meshName(handle) + ": texture must have 8-bit channels, got OpenCV depth " +
                std::to_string(t.depth()));
  }
  if (t.channels() == 1) {
    cv::cvtColor(t, t, cv::COLOR_GRAY2BGR);
  } else if (t.channels() == 4) {
    cv::cvtColor(t, t, cv::COLOR_BGRA2BGR);
  } else if (t.channels() != 3) {
    throw Error(meshName(handle) + ": texture has " + std::to_string(t.channels()) +
                " channels; expected 1, 3 or 4");
  }
  return t.isContinuous() ? t : t.clone();
}

}  // namespace

std::unique_ptr<MeshEntry> buildMeshEntry(RTCDevice device, std::shared_ptr<const Mesh> mesh,
                                          int handle) {
  if (!mesh) throw Error(meshName(handle) + ": null mesh");
  auto entry = std::make_unique<MeshEntry>();
  const Mesh& m = *mesh;
  const std::size_t nv = m.vertices.size();
  entry->vertexNormals = !m.normals.empty() && m.normals.size() == nv;
  entry->vertexColors = !m.colors.empty() && m.colors.size() == nv;
  if (m.hasUv()) entry->texture = bgr8Texture(m.texture, handle);

  // Non-finite or absurdly large vertices would make Embree's bounds invalid.
  const std::string problem = problemWithMesh(m);
  if (!problem.empty()) throw Error(meshName(handle) + ": " + problem);

  entry->mesh = std::move(mesh);
  if (m.empty()) return entry;  // nothing to hit; render() skips its instances

  // Embree gets its own copy of the buffers: it needs padding after the last vertex for its
  // 16-byte loads, which a std::vector<Vector3f> does not guarantee.
  RTCGeometry geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(
      geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), nv));
  auto* indices = static_cast<unsigned*>(
      rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                              3 * sizeof(unsigned), m.triangles.size()));
  if (!vertices || !indices) {
    rtcReleaseGeometry(geometry);
    checkDevice(device, handle, "allocating buffers");
    throw Error(meshName(handle) + ": Embree could not allocate the geometry buffers");
  }
  for (std::size_t i = 0; i < nv; ++i)
    for (int k = 0; k < 3; ++k)
      vertices[3 * i + k] = m.vertices[i][k];
  for (std::size_t i = 0; i < m.triangles.size(); ++i)
    for (int k = 0; k < 3; ++k)
      indices[3 * i + k] = unsigned(m.triangles[i][k]);
  rtcSetGeometryBuildQuality(geometry, RTC_BUILD_QUALITY_HIGH);
  rtcCommitGeometry(geometry);

  entry->scene = rtcNewScene(device);
  rtcSetSceneBuildQuality(entry->scene, RTC_BUILD_QUALITY_HIGH);
  rtcAttachGeometryByID(entry->scene, geometry, 0);
  rtcReleaseGeometry(geometry);  // the scene holds the reference now
  rtcCommitScene(entry->scene);
  checkDevice(device, handle, "building its BVH");
  return entry;
}

}  // namespace gts::render_detail
