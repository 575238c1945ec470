#pragma once
// Evaluating a run of hypotheses against a dataset's ground truth: matchView on every view, with
// per-view results (for the GUI's TP/FP/FN overlay), per-scene and whole-dataset counts.
#include <cstddef>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "gts/common/progress.h"
#include "gts/dataset/dataset.h"
#include "gts/dataset/hypothesis.h"
#include "gts/eval/counts.h"
#include "gts/eval/matching.h"

namespace gts {

enum class ViewScope {
  // Every view of the dataset; a view without hypotheses has all its objects missed. Right for
  // imported BOP results, which list only images with estimates.
  AllViews,
  // Only views the hypothesis set has an entry for (even an empty one): the built-in detector
  // run on part of a dataset.
  ViewsWithHypotheses,
};

struct ViewEvaluation {
  std::size_t sceneIndex = 0, viewIndex = 0;  // into Dataset::scenes() / SceneInfo::views
  int sceneId = 0, viewId = 0;
  ViewMatch match;  // indices: Dataset::instances(sceneIndex, viewIndex), HypothesisSet::forView
};

struct SceneEvaluation {
  std::size_t sceneIndex = 0;
  int sceneId = 0;
  std::string name;
  Counts counts;
};

struct Evaluation {
  LabelSet labels = LabelSet::Original;
  MatchOptions options;
  std::vector<ViewEvaluation> views;    // dataset order
  std::vector<SceneEvaluation> scenes;  // dataset order; scenes with no evaluated view omitted
  Counts total;                         // summed over views (micro average, as in the paper)
  // (sceneId, viewId) of hypothesis views the dataset has no view for: a results file for
  // another dataset or split. Not counted anywhere; the caller should warn.
  std::vector<HypothesisSet::ViewKey> unknownViews;
};

// The centre of the bounding box of every model with a usable mesh, by object id.
std::map<int, Eigen::Vector3d> modelCentresOf(const Dataset& dataset);

// Centres missing from options.modelCentres are filled with modelCentresOf(dataset)
// (Evaluation::options shows what was used). Reads each view's ground truth with Dataset::instances
// (no images are loaded). Reports progress per view and throws gts::Cancelled when asked to stop; a
// view whose annotation files are bad throws the dataset's gts::Error.
Evaluation evaluate(const Dataset& dataset, const HypothesisSet& hypotheses,
                    const MatchOptions& options, LabelSet labels, ProgressSink& progress,
                    ViewScope scope = ViewScope::AllViews);

// The ground truth of view (sceneIndex, viewIndex) - the corrected one of a project, say.
using InstancesOf = std::function<std::vector<GtInstance>(std::size_t, std::size_t)>;
// As above, with each view's ground truth from `instancesOf` instead of the dataset's files
// (the scenes and views are still the dataset's). Called from the calling thread only.
Evaluation evaluate(const Dataset& dataset, const InstancesOf& instancesOf,
                    const HypothesisSet& hypotheses, const MatchOptions& options, LabelSet labels,
                    ProgressSink& progress, ViewScope scope = ViewScope::AllViews);

}  // namespace gts
