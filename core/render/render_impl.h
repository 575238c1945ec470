#pragma once
// Private to core/render: the pieces shared by renderer.cpp (meshes, scenes, threads),
// trace.cpp (ray packets per tile) and shading.cpp (normal and colour at a hit).
#include <embree3/rtcore.h>

#include <Eigen/Core>
#include <atomic>
#include <memory>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "gts/render/renderer.h"

namespace gts::render_detail {

// One registered mesh: its own Embree scene holding one triangle geometry, built once and
// instanced by every render() call that places the mesh.
struct MeshEntry {
  std::shared_ptr<const Mesh> mesh;
  RTCScene scene = nullptr;  // null for a mesh without triangles: it is never instanced
  cv::Mat texture;           // continuous BGR8 copy; empty when the mesh has no usable UVs
  bool vertexNormals = false;
  bool vertexColors = false;

  MeshEntry() = default;
  MeshEntry(const MeshEntry&) = delete;
  MeshEntry& operator=(const MeshEntry&) = delete;
  ~MeshEntry() {
    if (scene) rtcReleaseScene(scene);
  }
};

// Builds the entry (validating the mesh) and commits its scene on `device`.
std::unique_ptr<MeshEntry> buildMeshEntry(RTCDevice device, std::shared_ptr<const Mesh> mesh,
                                          int handle);

// One instance of a render() call, as the shading needs it.
struct PlacedInstance {
  const MeshEntry* entry = nullptr;
  Eigen::Matrix3f rotation = Eigen::Matrix3f::Identity();  // model -> camera
};

// Everything the tile workers of one render() call share. Read-only for them except the output
// images, of which each worker writes only the pixels of the tiles it claimed.
struct Frame {
  RTCScene scene = nullptr;  // top-level scene, instance geometry ID = instance index
  int width = 0, height = 0;
  std::vector<float> dirX, dirY;  // camera-frame ray direction per column and per row (z = 1)
  std::vector<PlacedInstance> instances;
  RenderOptions options;
  int packetSize = 8;  // 4, 8 or 16 rays per Embree packet
  RenderOutput* out = nullptr;

  static constexpr int kTile = 16;  // square tiles, a multiple of every packet footprint
  int tilesX() const { return (width + kTile - 1) / kTile; }
  int tileCount() const { return tilesX() * ((height + kTile - 1) / kTile); }
};

// Allocator for the output images that recycles buffers the caller has released, so a
// render's outputs do not page-fault in afresh each frame. Process-wide, thread-safe.
cv::MatAllocator* outputAllocator();

// Claims tiles from `nextTile` until none are left and renders them. Never throws.
void traceTiles(const Frame& frame, std::atomic<int>& nextTile) noexcept;

// Camera-frame unit normal at barycentrics (u, v) of triangle `prim`, facing against `dir`.
Eigen::Vector3f shadeNormal(const PlacedInstance& instance, unsigned prim, float u, float v,
                            const Eigen::Vector3f& dir);
// BGR colour at barycentrics (u, v) of triangle `prim`: texture, else vertex colour, else grey.
cv::Vec3b shadeColor(const MeshEntry& entry, unsigned prim, float u, float v);

}  // namespace gts::render_detail
