// Renderer: the device and the registered meshes, and per render() call the top-level scene of
// instances and the worker threads over the image tiles.
#include "gts/render/renderer.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <mutex>
#include <string>
#include <thread>

#include "gts/common/error.h"
#include "gts/common/parallel.h"
#include "gts/dataset/plausible.h"
#include "render_impl.h"

namespace gts {

using render_detail::Frame;
using render_detail::MeshEntry;

struct Renderer::Impl {
  RTCDevice device = nullptr;
  int packetSize = 8;
  // Guards the vector only: entries are immutable once built and live as long as the renderer,
  // so render() can use them after copying the pointers out under the lock.
  mutable std::mutex mutex;
  std::vector<std::unique_ptr<MeshEntry>> meshes;

  ~Impl() {
    meshes.clear();  // scenes before the device that made them
    if (device) rtcReleaseDevice(device);
  }
};

namespace {

// Widest packet the Embree build has native kernels for; narrower ones would be emulated.
int nativePacketSize(RTCDevice device) {
  if (rtcGetDeviceProperty(device, RTC_DEVICE_PROPERTY_NATIVE_RAY16_SUPPORTED)) return 16;
  if (rtcGetDeviceProperty(device, RTC_DEVICE_PROPERTY_NATIVE_RAY8_SUPPORTED)) return 8;
  return 4;
}

struct SceneDeleter {
  void operator()(RTCSceneTy* scene) const { rtcReleaseScene(scene); }
};
using ScenePtr = std::unique_ptr<RTCSceneTy, SceneDeleter>;

// Embree aborts the process on a ray it cannot represent; a plausible camera casts none.
void validateCamera(const CameraIntrinsics& c) {
  const std::string problem = problemWithRenderCamera(c);
  if (!problem.empty()) throw Error("render: invalid camera: " + problem);
}

// Uninitialised: the tile workers write every pixel, background included.
void allocateOutput(const RenderOptions& options, int width, int height, RenderOutput& out) {
  auto make = [&](bool wanted, cv::Mat& m, int type) {
    if (!wanted) return;
    m.allocator = render_detail::outputAllocator();
    m.create(height, width, type);
  };
  make(options.depth, out.depth, CV_32F);
  make(options.instanceId, out.instanceId, CV_32S);
  make(options.normals, out.normals, CV_32FC3);
  make(options.color, out.color, CV_8UC3);
}

// The background of every requested image, for when no ray needs casting.
void fillBackground(RenderOutput& out) {
  if (!out.depth.empty()) out.depth.setTo(0);
  if (!out.instanceId.empty()) out.instanceId.setTo(-1);
  if (!out.normals.empty()) out.normals.setTo(cv::Scalar::all(0));
  if (!out.color.empty()) out.color.setTo(cv::Scalar::all(0));
}

}  // namespace

Renderer::Renderer() : impl_(std::make_unique<Impl>()) {
  impl_->device = rtcNewDevice(nullptr);
  if (!impl_->device) {
    throw Error("render: could not create the Embree device (error " +
                std::to_string(int(rtcGetDeviceError(nullptr))) + ")");
  }
  impl_->packetSize = nativePacketSize(impl_->device);
}

Renderer::~Renderer() = default;

int Renderer::addMesh(std::shared_ptr<const Mesh> mesh) {
  // Building the BVH is the slow part; do it outside the lock so renders keep going.
  int handle;
  {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    handle = int(impl_->meshes.size());
  }
  auto entry = render_detail::buildMeshEntry(impl_->device, std::move(mesh), handle);
  std::lock_guard<std::mutex> lock(impl_->mutex);
  // A concurrent addMesh may have taken the handle we named the errors after; the handle
  // returned is the slot actually used.
  handle = int(impl_->meshes.size());
  impl_->meshes.push_back(std::move(entry));
  return handle;
}

std::size_t Renderer::meshCount() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->meshes.size();
}

std::shared_ptr<const Mesh> Renderer::mesh(int handle) const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  if (handle < 0 || std::size_t(handle) >= impl_->meshes.size())
    throw Error("render: unknown mesh handle " + std::to_string(handle));
  return impl_->meshes[handle]->mesh;
}

RenderOutput Renderer::render(const CameraIntrinsics& camera,
                              const std::vector<RenderInstance>& instances,
                              const RenderOptions& options) const {
  validateCamera(camera);
  Frame frame;
  frame.width = camera.width;
  frame.height = camera.height;
  frame.options = options;
  frame.packetSize = impl_->packetSize;
  frame.instances.resize(instances.size());
  {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    for (std::size_t i = 0; i < instances.size(); ++i) {
      const int handle = instances[i].mesh;
      if (handle < 0 || std::size_t(handle) >= impl_->meshes.size()) {
        throw Error("render: instance " + std::to_string(i) + " refers to mesh handle " +
                    std::to_string(handle) + ", but " + std::to_string(impl_->meshes.size()) +
                    " meshes are registered");
      }
      frame.instances[i].entry = impl_->meshes[std::size_t(handle)].get();
    }
  }
  for (std::size_t i = 0; i < instances.size(); ++i) {
    const std::string problem = problemWithPose(instances[i].pose);
    if (!problem.empty()) throw Error("render: instance " + std::to_string(i) + ": " + problem);
  }

  RenderOutput out;
  allocateOutput(options, camera.width, camera.height, out);
  const bool anything = options.depth || options.instanceId || options.normals || options.color;
  if (!anything) return out;
  if (instances.empty()) {
    fillBackground(out);
    return out;
  }
  frame.out = &out;

  // The top-level scene is local to this call, which is what makes render() thread-safe: the
  // shared per-mesh scenes are only read.
  ScenePtr top(rtcNewScene(impl_->device));
  rtcSetSceneBuildQuality(top.get(), RTC_BUILD_QUALITY_LOW);
  for (std::size_t i = 0; i < instances.size(); ++i) {
    const Eigen::Isometry3d& pose = instances[i].pose;
    frame.instances[i].rotation = pose.linear().cast<float>();
    const MeshEntry* entry = frame.instances[i].entry;
    if (!entry->scene) continue;  // no triangles: never hit

    const Eigen::Matrix<float, 3, 4> xfm = pose.matrix().topRows<3>().cast<float>();
    RTCGeometry geometry = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_INSTANCE);
    rtcSetGeometryInstancedScene(geometry, entry->scene);
    rtcSetGeometryTimeStepCount(geometry, 1);
    rtcSetGeometryTransform(geometry, 0, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, xfm.data());
    rtcCommitGeometry(geometry);
    // Attaching by the instance's index makes Embree's instID[0] the index the caller expects.
    rtcAttachGeometryByID(top.get(), geometry, unsigned(i));
    rtcReleaseGeometry(geometry);
  }
  rtcCommitScene(top.get());
  const RTCError error = rtcGetDeviceError(impl_->device);
  if (error != RTC_ERROR_NONE)
    throw Error("render: Embree error " + std::to_string(int(error)) + " building the scene");
  frame.scene = top.get();

  // Directions in double then rounded once, so a padded camera casts bit-identical rays. Padded
  // to whole tiles so packets at the image edge read defined (if unused) values.
  const int tilesY = (camera.height + Frame::kTile - 1) / Frame::kTile;
  frame.dirX.resize(std::size_t(frame.tilesX() * Frame::kTile));
  frame.dirY.resize(std::size_t(tilesY * Frame::kTile));
  for (std::size_t u = 0; u < frame.dirX.size(); ++u)
    frame.dirX[u] = float((double(u) - camera.cx) / camera.fx);
  for (std::size_t v = 0; v < frame.dirY.size(); ++v)
    frame.dirY[v] = float((double(v) - camera.cy) / camera.fy);

  int threads = options.threads > 0 ? options.threads : int(std::thread::hardware_concurrency());
  threads = std::clamp(threads, 1, frame.tileCount());
  // Each of `threads` workers of the core's loop takes tiles from a shared counter until none
  // are left (tiles differ in cost: the background is cheap), so a worker that starts late or
  // not at all only leaves more tiles to the others.
  std::atomic<int> nextTile{0};
  parallelFor(
      0, std::size_t(threads), [&](std::size_t) { render_detail::traceTiles(frame, nextTile); },
      threads);
  return out;
}

}  // namespace gts
