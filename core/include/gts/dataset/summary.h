#pragma once
// Counts over a whole dataset: what `gtstudio-cli info` prints and the GUI's browser shows.
#include <map>
#include <string>
#include <vector>

#include "gts/common/progress.h"
#include "gts/dataset/dataset.h"

namespace gts {

struct ViewSummary {
  int sceneId = 0, viewId = 0;
  int instances = 0;
  std::map<VisibilityLabel, int> labels;
  int withFraction = 0;  // instances whose visible fraction is known
};

struct DatasetSummary {
  std::string format;
  int models = 0, modelsWithMesh = 0, trainingViews = 0;
  int scenes = 0, views = 0, instances = 0;
  std::map<VisibilityLabel, int> labels;
  int withFraction = 0;
  int viewsWithCameraPose = 0;
  std::vector<ViewSummary> perView;
};

// Reads every view's ground truth (not its images). Throws gts::Error on a bad annotation file.
DatasetSummary summarizeDataset(const Dataset& dataset, ProgressSink& progress);

}  // namespace gts
