#include "gts/detect/rendered_views.h"

#include <algorithm>

#include "gts/render/renderer.h"
#include "gts/synth/camera_poses.h"
#include "gts/synth/rng.h"
#include "gts/synth/sensor_model.h"
#include "gts/synth/training_views.h"

namespace gts::detect {

bool hasColour(const Mesh& mesh) {
  return mesh.hasUv() || (!mesh.colors.empty() && mesh.colors.size() == mesh.vertices.size());
}

struct RenderedViews::Impl {
  Renderer renderer;
  int handle = -1;
  std::vector<Eigen::Isometry3d> poses;  // camera -> object
  CameraIntrinsics camera = synth::testIntrinsics(640, 480);
  synth::SensorModel sensor = synth::SensorModel::byName("kinect");
  unsigned seed = 0;
};

RenderedViews::RenderedViews(std::shared_ptr<const Mesh> mesh, int count, unsigned seed)
    : impl_(std::make_unique<Impl>()) {
  impl_->seed = seed;
  const Eigen::Vector3d lo = mesh->minCorner().cast<double>(),
                        hi = mesh->maxCorner().cast<double>();
  const double diameter = mesh->diameter();
  impl_->handle = impl_->renderer.addMesh(std::move(mesh));
  // As the generator frames its objects: the object takes about 60 % of the 0.91 z vertical
  // field of view at 525 px focal, and no nearer than the sensor's good range.
  const double distance = std::max(0.55, diameter / (0.6 * 0.914));
  impl_->poses = synth::trainingViewPoses(std::max(1, count), 0.5 * (lo + hi), distance);
}

RenderedViews::~RenderedViews() = default;

int RenderedViews::count() const {
  return int(impl_->poses.size());
}

TrainingViewData RenderedViews::view(int index) const {
  synth::Rng rng(std::uint64_t(impl_->seed) * 1000003u + std::uint64_t(index));
  return synth::renderTrainingView(impl_->renderer, impl_->handle, impl_->camera,
                                   impl_->poses[std::size_t(index)], impl_->sensor, rng);
}

}  // namespace gts::detect
