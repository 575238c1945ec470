#pragma once
// Private to the DetectionController's files: the detector kept between runs, and the inbox a
// running detection's workers put finished views into for the GUI thread to collect.
#include <QString>
#include <memory>
#include <mutex>
#include <vector>

#include "gts/detect/breakdown.h"
#include "gts/detect/detector.h"

namespace gts::ui {

struct LoadedDetector {
  QString folder;
  detect::BlendMethod method = detect::BlendMethod::None;
  detect::VerifyMethod verify = detect::VerifyMethod::None;
  bool physics = false;
  std::unique_ptr<detect::ModelSet> models;  // before the detector, which refers to it
  std::unique_ptr<detect::Detector> detector;
  std::shared_ptr<const detect::DetectionRun> info;  // models folder, parameters, tolerances
};

struct DetectionInbox {
  struct Landed {
    int sceneId, viewId;
    std::shared_ptr<const detect::ViewDetections> detections;
  };
  std::mutex mutex;  // guards everything below
  std::vector<Landed> views;
  std::shared_ptr<const detect::DetectionRun> info;  // set once the detector is ready
  std::shared_ptr<LoadedDetector> detector;          // likewise, to keep for the next run
  // GUI thread only:
  bool replaceAll = false;  // the loaded results were imported: the run's first views replace them
  int requested = 0;        // views the run was asked for
  int landed = 0;           // views landed so far
};

}  // namespace gts::ui
