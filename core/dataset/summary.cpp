#include "gts/dataset/summary.h"

namespace gts {

DatasetSummary summarizeDataset(const Dataset& dataset, ProgressSink& progress) {
  DatasetSummary s;
  s.format = dataset.format();
  s.models = static_cast<int>(dataset.models().size());
  for (const auto& m : dataset.models()) {
    if (!m.meshFile.empty()) ++s.modelsWithMesh;
    s.trainingViews += static_cast<int>(m.trainingViews.size());
  }
  s.scenes = static_cast<int>(dataset.scenes().size());
  const double total = std::max<std::size_t>(1, dataset.viewCount());
  int done = 0;
  for (std::size_t si = 0; si < dataset.scenes().size(); ++si) {
    const SceneInfo& scene = dataset.scenes()[si];
    for (std::size_t vi = 0; vi < scene.views.size(); ++vi) {
      progress.throwIfCancelled();
      ViewSummary v;
      v.sceneId = scene.id;
      v.viewId = scene.views[vi].id;
      for (const GtInstance& inst : dataset.instances(si, vi)) {
        ++v.instances;
        ++v.labels[inst.label];
        if (inst.visibleFraction) ++v.withFraction;
      }
      s.instances += v.instances;
      s.withFraction += v.withFraction;
      for (const auto& [label, n] : v.labels)
        s.labels[label] += n;
      if (scene.views[vi].cameraToScene) ++s.viewsWithCameraPose;
      s.perView.push_back(std::move(v));
      progress.report(++done / total, "reading annotations of " + scene.name);
    }
  }
  s.views = done;
  return s;
}

}  // namespace gts
