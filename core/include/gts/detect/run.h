#pragma once
// Detection over many views of a dataset, in parallel (the one parallelFor): each view is read,
// detected and handed to `onView` as soon as it is done, so a caller can show results view by
// view. Used by `gtstudio-cli detect` and by the GUI's detection jobs.
#include <functional>
#include <string>
#include <vector>

#include "gts/common/progress.h"
#include "gts/dataset/dataset.h"
#include "gts/detect/detector.h"

namespace gts::detect {

struct ViewIndex {
  std::size_t scene = 0, view = 0;  // indices into Dataset::scenes() and its views
};

// The detector's input for a loaded view: its colour, cloud, camera and gravity in the camera
// frame (when the dataset knows gravity and the view its pose in the scene).
DetectionView detectionInput(const Dataset& dataset, const View& view);

struct DetectViewsResult {
  int done = 0;                       // views detected
  std::vector<std::string> failures;  // one line per view that failed, naming it
  bool cancelled = false;             // stopped early; `onView` got the views finished before
};

// Detects `views`, calling onView(index, sceneId, viewId, detections) from a worker thread (one
// call at a time) for each one finished, and progress.report per view. A view that cannot be read
// or detected is a failure line, not an exception; cancelling stops soon (the detector checks
// between its stages) and is reported in the result rather than thrown.
DetectViewsResult detectViews(
    const Dataset& dataset, const Detector& detector, const std::vector<ViewIndex>& views,
    ProgressSink& progress,
    const std::function<void(const ViewIndex&, int sceneId, int viewId, ViewDetections&&)>& onView,
    int threads = 0);

}  // namespace gts::detect
