#pragma once
// Deterministic generator of Willow-like datasets with exact ground-truth visibility.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "gts/common/progress.h"
#include "gts/dataset/shard.h"
#include "gts/io/dataset_writer.h"

namespace gts {

struct SynthOptions {
  std::uint64_t seed = 1;
  int objects = 35;   // training objects
  int imposters = 5;  // objects that appear in scenes but are not training objects
  int scenes = 24;
  int viewsPerScene = 20;  // upper bound; with 8 or more, scenes draw 60-100 % of it
  int minObjectsPerScene = 3, maxObjectsPerScene = 10;
  int trainingViews = 37;
  int trainWidth = 640, trainHeight = 480;
  int testWidth = 640, testHeight = 480;
  std::filesystem::path texturesDir;  // optional photos for extra textures
  // The depth sensor: "kinect" (calibrated to a real Kinect: noise, quantization, clustered
  // holes, projector shadows) or "clean" (exact geometry, for tests that need it).
  std::string sensor = "kinect";
  DatasetFormat format = DatasetFormat::Willow;
  bool force = false;
  // Generate only this shard's part: every N-th scene and every N-th object from the K-th, each
  // exactly as the whole run generates it (every scene and object has its own random stream),
  // with a manifest (gts/io/shard_folder.h); `merge synth` joins the shards.
  Shard shard;

  // The "small" preset for tests: 6 objects, 3 scenes x 4 views, 320x240 training views.
  static SynthOptions small();
  // A preset by name ("default", "small", "demo"); throws gts::Error on an unknown name.
  static SynthOptions preset(const std::string& name);
};

struct SynthSummary {
  int objects = 0, scenes = 0, views = 0, instances = 0;
  int fullyOccluded = 0;           // instance-views with visible fraction < 1 %
  std::vector<std::string> notes;  // e.g. working folders of killed runs that were cleaned up
};

SynthSummary synthesizeDataset(const SynthOptions& options, const std::filesystem::path& out,
                               ProgressSink& progress);

}  // namespace gts
