#pragma once
// The generator's working parts, exposed for tests and benchmarks: the catalogue and its meshes
// in one renderer, and the rendering of single test and training views. synthesizeDataset()
// drives these over a whole dataset.
#include <functional>
#include <memory>
#include <vector>

#include "gts/render/renderer.h"
#include "gts/synth/objects.h"
#include "gts/synth/scene_layout.h"
#include "gts/synth/scene_render.h"
#include "gts/synth/sensor_model.h"
#include "gts/synth/synthesize.h"
#include "gts/synth/training_views.h"

namespace gts::synth {

class SynthContext {
 public:
  // Builds the catalogue (meshes and textures) and registers every mesh with the renderer.
  explicit SynthContext(const SynthOptions& options);

  const SynthOptions& options() const { return options_; }
  const std::vector<ObjectSpec>& catalogue() const { return catalogue_; }
  const Renderer& renderer() const { return renderer_; }
  const SensorModel& sensor() const { return sensor_; }
  int meshOf(int catalogueIndex) const { return meshes_[catalogueIndex]; }

  CameraIntrinsics testCamera() const;
  CameraIntrinsics trainingCamera() const;

  // The scene's render items: its table (added to the renderer on the first call for that
  // layout) followed by its placements. Not thread-safe (it may add a mesh).
  std::vector<RenderItem> sceneItems(const SceneLayout& layout);

  // Test view `viewIndex` of a scene with its ground truth. Thread-safe.
  View testView(const SceneLayout& layout, const std::vector<RenderItem>& items,
                int viewIndex) const;
  // Training view `viewIndex` of catalogue object `object` from camera pose `cameraToObject`.
  // Thread-safe.
  TrainingViewData trainingView(int object, int viewIndex,
                                const Eigen::Isometry3d& cameraToObject) const;

 private:
  SynthOptions options_;
  std::vector<ObjectSpec> catalogue_;
  Renderer renderer_;
  std::vector<int> meshes_;
  SensorModel sensor_;
  std::vector<std::pair<int, int>> tables_;  // scene id -> table mesh handle
};

// Called with every test view just before it is written (tests compare what was computed with
// what a reader gets back).
using ViewObserver = std::function<void(const SceneInfo&, const View&)>;

SynthSummary synthesizeDataset(const SynthOptions& options, const std::filesystem::path& out,
                               ProgressSink& progress, const ViewObserver& observer);

}  // namespace gts::synth
