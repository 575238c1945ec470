#pragma once
// The paper's three methods evaluated from one stored detection run: every cluster's candidates
// keep their scores and metafeatures in the breakdown, so the hand-set rules, blending and
// blending with metafeatures (each with its thresholds) can all decide the same clusters again
// (detect::decideCluster) without detecting again. Each method's thresholds - the colour ratio,
// and with blending the blended-score threshold - are chosen per scene by leave-one-out
// (leave_one_out.h) for each label set.
#include <string>
#include <vector>

#include "gts/common/progress.h"
#include "gts/dataset/dataset.h"
#include "gts/detect/blend.h"
#include "gts/detect/breakdown.h"
#include "gts/detect/global_verify.h"
#include "gts/eval/evaluate.h"
#include "gts/eval/leave_one_out.h"

namespace gts {

struct ThresholdSetting {
  double rColor = 0;
  double blendThreshold = 0;  // only with blending
};

struct SceneChoice {
  int sceneId = 0;
  std::string name;
  ThresholdSetting setting;  // chosen on the other scenes
  Counts counts;             // this scene's, under it
};

// Totals over every scene at one threshold (for a precision-recall curve).
struct CurvePoint {
  double threshold = 0;
  Counts counts;
};

// How a row's detections were decided: the stored scores decided again under thresholds chosen
// by leave-one-out, or a run as it was detected (evaluateAsDetected) - with the global
// verification it was made with, if any.
struct RunVariant {
  bool asDetected = false;
  detect::VerifyMethod verify = detect::VerifyMethod::None;
  bool physics = false;       // with verify: the solutions settled
  bool declaredOnly = false;  // with verify: only the declared clusters decided
};

struct MethodLabelResult {
  detect::BlendMethod method = detect::BlendMethod::None;
  RunVariant variant;
  LabelSet labels = LabelSet::Original;
  std::vector<SceneChoice> scenes;  // scenes the run covers, dataset order
  Counts total;                     // leave-one-out: each scene with its own choice
  ThresholdSetting bestOverall;     // tuned on every scene at once (reference only)
  Counts bestOverallTotal;
  // With blending: the totals at each blended-score threshold, r_color held at bestOverall's;
  // without: at each r_color. Lowest threshold first.
  std::vector<CurvePoint> curve;
  // The detections as scored: every view of a scene decided under that scene's setting (each
  // cluster's best candidate, declared or not), for the failure browser and the pose errors.
  HypothesisSet hypotheses;
};

struct MethodEvaluationOptions {
  MatchOptions match;
  std::vector<LabelSet> labelSets = {LabelSet::Original, LabelSet::Vis, LabelSet::Twenty};
  std::vector<detect::BlendMethod> methods = {detect::BlendMethod::None,
                                              detect::BlendMethod::Scores,
                                              detect::BlendMethod::ScoresAndMetafeatures};
  // The rules the run was made with (r_nn, min_ransac); r_color and blend_threshold are swept.
  // Its r_color (learnt from the training views) is tried besides colorRatios.
  detect::RuleParams rules;
  std::vector<double> colorRatios = {0.0, 0.2, 0.4, 0.5, 0.6, 0.7, 0.75, 0.8, 0.85, 0.9, 0.95};
  int blendThresholds = 24;  // quantiles of the run's best blended scores
};

// The settings tried for a method: every colour ratio, and with blending each combined with
// every blended-score threshold (quantiles of the best candidates' blended scores in `run`,
// lowest first, so ties prefer declaring more).
std::vector<ThresholdSetting> thresholdGrid(const detect::DetectionRun& run,
                                            detect::BlendMethod method,
                                            const detect::Blender* blender,
                                            const MethodEvaluationOptions& options);

// One result per (method, label set) in options' order; a blending method without its blender in
// `blenders` is left out. Only the views the run covers are evaluated. Reports progress per
// setting; cancellable.
std::vector<MethodLabelResult> evaluateMethods(const Dataset& dataset,
                                               const InstancesOf& instancesOf,
                                               const detect::DetectionRun& run,
                                               const detect::BlenderSet* blenders,
                                               const MethodEvaluationOptions& options,
                                               ProgressSink& progress);

// A run evaluated as it was detected, one result per label set: its own decisions under its own
// thresholds (the r_color it learnt from the training views, its blend threshold), nothing tuned
// on the test views. For a run made with the global verification, whose decisions the stored
// scores cannot remake. The result's method and variant are the run's; no curve.
std::vector<MethodLabelResult> evaluateAsDetected(const Dataset& dataset,
                                                  const InstancesOf& instancesOf,
                                                  const detect::DetectionRun& run,
                                                  const MethodEvaluationOptions& options,
                                                  ProgressSink& progress);

}  // namespace gts
