#pragma once
// The lazy half of the TUW reader: what openWillowDataset found on disk is handed to this
// backend, which parses clouds, annotations and meshes only when a view or mesh is asked for.
#include <filesystem>
#include <map>
#include <vector>

#include "gts/dataset/dataset.h"
#include "gts/io/label_sidecar.h"

namespace gts::detail {

// The annotation files of one instance in one view.
struct WillowAnnotationFiles {
  int objectId = 0, instanceIndex = 0;
  std::filesystem::path pose;       // cloud_..._object_NN_K.txt
  std::filesystem::path occlusion;  // cloud_..._occlusion_object_NN_K.txt, or empty
};

class WillowBackend : public DatasetBackend {
 public:
  // annotations: per test-view cloud file, its instances sorted by (object, K).
  WillowBackend(std::map<std::filesystem::path, std::vector<WillowAnnotationFiles>> annotations,
                LabelSidecar sidecar)
      : annotations_(std::move(annotations)), sidecar_(std::move(sidecar)) {}

  std::string formatName() const override { return "willow"; }
  View loadView(const SceneInfo& scene, const ViewInfo& view) const override;
  std::vector<GtInstance> loadInstances(const SceneInfo& scene,
                                        const ViewInfo& view) const override;
  Mesh loadMesh(const ObjectModel& model) const override;

 private:
  std::map<std::filesystem::path, std::vector<WillowAnnotationFiles>> annotations_;
  LabelSidecar sidecar_;
};

}  // namespace gts::detail
