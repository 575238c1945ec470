#pragma once
// Embree ray caster of posed triangle meshes seen by a pinhole camera. Meshes are added once
// (their BVH is built once); each render() call places instances of them with model -> camera
// poses and casts one ray per pixel centre, tiled over threads. render() is const and may be
// called from several threads at once.
#include <Eigen/Geometry>
#include <memory>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "gts/dataset/camera.h"
#include "gts/dataset/mesh.h"

namespace gts {

struct RenderInstance {
  int mesh = 0;                                            // handle from Renderer::addMesh
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // model -> camera
};

struct RenderOptions {
  bool depth = true;
  bool instanceId = true;
  bool normals = false;  // camera-frame unit normals facing the camera
  bool color = false;    // texture colour at the hit (or vertex colour, or mid grey)
  int threads = 0;       // 0 = all hardware threads
};

struct RenderOutput {
  cv::Mat depth;       // CV_32F z in metres, 0 where nothing is hit
  cv::Mat instanceId;  // CV_32S index into the instances vector, -1 where nothing is hit
  cv::Mat normals;     // CV_32FC3, (0,0,0) where nothing is hit
  cv::Mat color;       // BGR8, black where nothing is hit
};

class Renderer {
 public:
  Renderer();
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Registers a mesh and returns its handle. The mesh is shared, not copied (Embree keeps its own
  // copy of the vertex and index buffers). Throws gts::Error for a null mesh or out-of-range
  // vertex indices. Safe to call while other threads render.
  int addMesh(std::shared_ptr<const Mesh> mesh);
  std::size_t meshCount() const;
  // The mesh behind a handle; throws gts::Error for an unknown handle.
  std::shared_ptr<const Mesh> mesh(int handle) const;

  RenderOutput render(const CameraIntrinsics& camera, const std::vector<RenderInstance>& instances,
                      const RenderOptions& options = {}) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gts
