#include "gts/eval/evaluate.h"

#include <set>

#include "gts/common/error.h"
#include "gts/eval/imposters.h"

namespace gts {

std::map<int, Eigen::Vector3d> modelCentresOf(const Dataset& dataset) {
  std::map<int, Eigen::Vector3d> out;
  for (const ObjectModel& m : dataset.models()) {
    try {
      out[m.id] = boundingBoxCentre(*dataset.mesh(m.id));
    } catch (const Error&) {
      // No usable mesh: its origin stands in, as MatchOptions documents.
    }
  }
  return out;
}

Evaluation evaluate(const Dataset& dataset, const HypothesisSet& hypotheses,
                    const MatchOptions& options, LabelSet labels, ProgressSink& progress,
                    ViewScope scope) {
  return evaluate(
      dataset, [&dataset](std::size_t s, std::size_t v) { return dataset.instances(s, v); },
      hypotheses, options, labels, progress, scope);
}

Evaluation evaluate(const Dataset& dataset, const InstancesOf& instancesOf,
                    const HypothesisSet& hypotheses, const MatchOptions& options, LabelSet labels,
                    ProgressSink& progress, ViewScope scope) {
  Evaluation out;
  out.labels = labels;
  out.options = options;
  // Poses are compared at the model centres (as the GUI's per-view overlay does): without them
  // a tall object's origin at its base turned a correct, symmetric flip into a miss.
  for (const auto& [id, centre] : modelCentresOf(dataset))
    out.options.modelCentres.emplace(id, centre);

  const auto& scenes = dataset.scenes();
  std::size_t total = 0;
  for (const auto& s : scenes)
    for (const auto& v : s.views)
      if (scope == ViewScope::AllViews || hypotheses.hasView(s.id, v.id)) ++total;

  std::set<HypothesisSet::ViewKey> known;
  std::size_t done = 0;
  progress.report(0.0, "Matching detections to ground truth");
  for (std::size_t si = 0; si < scenes.size(); ++si) {
    const SceneInfo& scene = scenes[si];
    SceneEvaluation sceneEval;
    sceneEval.sceneIndex = si;
    sceneEval.sceneId = scene.id;
    sceneEval.name = scene.name;
    bool any = false;
    for (std::size_t vi = 0; vi < scene.views.size(); ++vi) {
      const int viewId = scene.views[vi].id;
      known.insert({scene.id, viewId});
      if (scope == ViewScope::ViewsWithHypotheses && !hypotheses.hasView(scene.id, viewId))
        continue;
      progress.throwIfCancelled();
      ViewEvaluation v;
      v.sceneIndex = si;
      v.viewIndex = vi;
      v.sceneId = scene.id;
      v.viewId = viewId;
      const std::vector<Hypothesis>& hyps = hypotheses.forView(scene.id, viewId);
      v.match = matchView(instancesOf(si, vi), hyps, out.options, labels);
      if (const auto& cameraToScene = scene.views[vi].cameraToScene)
        for (std::size_t h = 0; h < hyps.size(); ++h) {
          if (v.match.hypotheses[h].status != HypothesisStatus::FalsePositive) continue;
          const auto c = out.options.modelCentres.find(hyps[h].objectId);
          const Eigen::Vector3d centre =
              c == out.options.modelCentres.end() ? Eigen::Vector3d::Zero() : c->second;
          if (imposterAt(dataset.imposters, scene.id, *cameraToScene * (hyps[h].pose * centre)))
            ++v.match.counts.onImposters;
        }
      sceneEval.counts += v.match.counts;
      out.views.push_back(std::move(v));
      any = true;
      ++done;
      progress.report(static_cast<double>(done) / static_cast<double>(total),
                      "Matching scene " + scene.name);
    }
    if (any) {
      out.total += sceneEval.counts;
      out.scenes.push_back(std::move(sceneEval));
    }
  }
  for (const auto& key : hypotheses.viewKeys())
    if (!known.count(key)) out.unknownViews.push_back(key);
  progress.report(1.0, "Matching done");
  return out;
}

}  // namespace gts
