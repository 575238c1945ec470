#pragma once
// How accurate the poses of the true positives are, where the ground truth has poses: per true
// positive the translation and rotation errors, ADD, ADD-S and the BOP challenge's MSSD, MSPD and
// VSD (symmetries from models_info where the dataset has them), and over all of them the recall
// at each of BOP 2019's thresholds and the average recalls AR_MSSD, AR_MSPD, AR_VSD and AR, as
// the BOP toolkit defines them:
//   MSSD  thresholds 0.05, 0.10, ..., 0.50 of the object's diameter;
//   MSPD  thresholds 5, 10, ..., 50 px, scaled by image width / 640;
//   VSD   delta 15 mm, tau 0.05, ..., 0.50 of the diameter, thresholds 0.05, ..., 0.50;
//   AR    the mean of the three.
// One difference from the toolkit: an estimate is first matched to an instance by the project's
// own rule (model centres within the match tolerance, matching.h), and the recall counts the
// matched instances whose error is below a threshold among all the instances the label set
// counts; the toolkit matches an estimate anew at every threshold.
#include <string>
#include <vector>

#include "gts/common/progress.h"
#include "gts/eval/evaluate.h"

namespace gts {

struct PoseErrors {
  double translation = 0;  // metres
  double rotationDeg = 0;
  double add = 0, adds = 0, mssd = 0;  // metres
  double mspd = 0;                     // pixels
  double vsd20 = 0;                    // VSD at tau = 20 mm (BOP 2018's single tau)
  std::vector<double> vsd;             // at each of BOP 2019's taus (PoseAccuracy::vsdTaus)
  double diameter = 0;                 // metres
};

struct TruePositivePose {
  int sceneId = 0, viewId = 0, objectId = 0;
  int instance = -1, hypothesis = -1;  // indices into the view's instances and hypotheses
  PoseErrors errors;
};

struct PoseAccuracy {
  std::vector<TruePositivePose> truePositives;  // dataset order
  int targets = 0;                              // instances the label set counts (TP + FN)
  std::vector<double> mssdThresholds, mspdThresholds, vsdTaus, vsdThresholds;
  std::vector<double> mssdRecall, mspdRecall;  // per threshold
  std::vector<std::vector<double>> vsdRecall;  // [tau][threshold]
  double arMssd = 0, arMspd = 0, arVsd = 0, ar = 0;
  // The LINEMOD convention: ADD (ADD-S) below a tenth of the object's diameter, of the counted.
  double addRecall = 0, addsRecall = 0;
  std::vector<std::string> notes;  // objects whose true positives had no usable mesh
};

// The poses of evaluation's true positives against the ground truth of `instancesOf`. Reads each
// view with a true positive (its depth, for VSD) and renders the model at both poses. Reports
// progress per view; cancellable.
PoseAccuracy poseAccuracy(const Dataset& dataset, const InstancesOf& instancesOf,
                          const HypothesisSet& hypotheses, const Evaluation& evaluation,
                          ProgressSink& progress);

// Median of a list of values (0 when empty), for summaries.
double median(std::vector<double> values);

// Two lines for a terminal: the medians of each error over the true positives, and the recalls.
std::string poseAccuracyText(const PoseAccuracy& accuracy);

}  // namespace gts
