#include "gts/eval/method_evaluation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "gts/detect/params.h"

namespace gts {

namespace {

using detect::BlendMethod;

// One stored cluster, ready to be decided again: its candidates' scores (blended for the method
// at hand) and what a hypothesis needs of each.
struct StoredCluster {
  std::vector<detect::CandidateScores> scores;
  int colorFeatures = 0;
  const detect::ClusterResult* result = nullptr;
};

struct StoredView {
  int sceneId = 0, viewId = 0;
  std::vector<StoredCluster> clusters;
};

std::vector<StoredView> storedViews(const detect::DetectionRun& run,
                                    const detect::Blender* blender) {
  std::vector<StoredView> views;
  for (const auto& [key, d] : run.views) {
    StoredView v{key.first, key.second, {}};
    for (const detect::ClusterResult& r : d->clusters) {
      StoredCluster c;
      c.colorFeatures = r.features[1];
      c.result = &r;
      for (std::size_t i = 0; i < r.candidates.size(); ++i) {
        const detect::CandidateResult& k = r.candidates[i];
        c.scores.push_back(detect::candidateScores(
            k, int(i),
            blender ? blender->score(detect::blendFeatures(blender->method, k, r.features))
                    : std::numeric_limits<double>::quiet_NaN()));
      }
      v.clusters.push_back(std::move(c));
    }
    views.push_back(std::move(v));
  }
  return views;
}

HypothesisSet decideAll(const std::vector<StoredView>& views, const detect::RuleParams& rules,
                        bool blended) {
  HypothesisSet set;
  for (const StoredView& v : views) {
    std::vector<Hypothesis> hyps;
    for (const StoredCluster& c : v.clusters) {
      const detect::RuleDecision d =
          blended ? detect::applyBlendedRules(c.scores, c.colorFeatures, rules)
                  : detect::applyRules(c.scores, c.colorFeatures, rules);
      if (d.object < 0) continue;
      const detect::CandidateResult& k = c.result->candidates[std::size_t(d.object)];
      Hypothesis h;
      h.sceneId = v.sceneId;
      h.viewId = v.viewId;
      h.objectId = k.objectId;
      h.pose = k.pose;
      h.declared = d.declared;
      h.score = blended ? c.scores[std::size_t(d.object)].blended : double(k.ransac);
      hyps.push_back(std::move(h));
    }
    set.setView(v.sceneId, v.viewId, std::move(hyps));
  }
  return set;
}

}  // namespace

std::vector<ThresholdSetting> thresholdGrid(const detect::DetectionRun& run, BlendMethod method,
                                            const detect::Blender* blender,
                                            const MethodEvaluationOptions& options) {
  std::vector<double> blendThresholds = {0.0};
  if (method != BlendMethod::None && blender) {
    std::vector<double> best;
    for (const StoredView& v : storedViews(run, blender))
      for (const StoredCluster& c : v.clusters) {
        double top = -std::numeric_limits<double>::infinity();
        for (const detect::CandidateScores& s : c.scores)
          top = std::max(top, s.blended);
        if (std::isfinite(top)) best.push_back(top);
      }
    std::sort(best.begin(), best.end());
    blendThresholds.clear();
    const int n = std::max(1, options.blendThresholds);
    for (int i = 0; i < n && !best.empty(); ++i) {
      const double t = best[std::size_t(double(i) / n * double(best.size()))];
      if (blendThresholds.empty() || t > blendThresholds.back()) blendThresholds.push_back(t);
    }
    if (blendThresholds.empty()) blendThresholds.push_back(0.0);
  }
  std::vector<double> colorRatios = options.colorRatios;
  if (std::isfinite(options.rules.rColor)) colorRatios.push_back(options.rules.rColor);
  std::sort(colorRatios.begin(), colorRatios.end());
  colorRatios.erase(std::unique(colorRatios.begin(), colorRatios.end()), colorRatios.end());
  std::vector<ThresholdSetting> grid;
  for (double c : colorRatios)
    for (double b : blendThresholds)
      grid.push_back({c, b});
  return grid;
}

std::vector<MethodLabelResult> evaluateMethods(const Dataset& dataset,
                                               const InstancesOf& instancesOf,
                                               const detect::DetectionRun& run,
                                               const detect::BlenderSet* blenders,
                                               const MethodEvaluationOptions& options,
                                               ProgressSink& progress) {
  // Every setting reads the same ground truth: read each view once.
  std::map<std::pair<std::size_t, std::size_t>, std::vector<GtInstance>> cache;
  const InstancesOf cached = [&](std::size_t s, std::size_t v) {
    auto it = cache.find({s, v});
    if (it == cache.end()) it = cache.emplace(std::make_pair(s, v), instancesOf(s, v)).first;
    return it->second;
  };
  struct Plan {
    BlendMethod method;
    const detect::Blender* blender;
    std::vector<ThresholdSetting> grid;
  };
  std::vector<Plan> plans;
  std::size_t steps = 0;
  for (BlendMethod m : options.methods) {
    const detect::Blender* b = blenders ? blenders->of(m) : nullptr;
    if (m != BlendMethod::None && !b) continue;
    plans.push_back({m, b, thresholdGrid(run, m, b, options)});
    steps += plans.back().grid.size();
  }

  std::vector<MethodLabelResult> results;
  std::size_t done = 0;
  NullProgress quiet;
  for (const Plan& plan : plans) {
    const std::vector<StoredView> views = storedViews(run, plan.blender);
    // perSetting[label][setting][scene column]
    std::vector<std::vector<std::vector<Counts>>> counts(options.labelSets.size());
    std::vector<std::size_t> sceneIndices;  // the columns, in dataset order
    std::map<std::size_t, std::string> names;
    for (const ThresholdSetting& setting : plan.grid) {
      progress.throwIfCancelled();
      progress.report(double(done++) / double(std::max<std::size_t>(1, steps)),
                      std::string("evaluating ") + detect::toString(plan.method));
      detect::RuleParams rules = options.rules;
      rules.rColor = setting.rColor;
      rules.blendThreshold = setting.blendThreshold;
      const HypothesisSet hyps = decideAll(views, rules, plan.method != BlendMethod::None);
      for (std::size_t l = 0; l < options.labelSets.size(); ++l) {
        const Evaluation e = evaluate(dataset, cached, hyps, options.match, options.labelSets[l],
                                      quiet, ViewScope::ViewsWithHypotheses);
        if (sceneIndices.empty())
          for (const SceneEvaluation& s : e.scenes) {
            sceneIndices.push_back(s.sceneIndex);
            names[s.sceneIndex] = s.name;
          }
        std::vector<Counts> row(sceneIndices.size());
        for (const SceneEvaluation& s : e.scenes) {
          const auto col = std::find(sceneIndices.begin(), sceneIndices.end(), s.sceneIndex);
          if (col != sceneIndices.end()) row[std::size_t(col - sceneIndices.begin())] = s.counts;
        }
        counts[l].push_back(std::move(row));
      }
    }
    for (std::size_t l = 0; l < options.labelSets.size(); ++l) {
      const LeaveOneOut loo = leaveOneOut(counts[l]);
      MethodLabelResult r;
      r.method = plan.method;
      r.labels = options.labelSets[l];
      r.total = loo.total;
      if (loo.bestOverall >= 0) {
        r.bestOverall = plan.grid[std::size_t(loo.bestOverall)];
        r.bestOverallTotal = loo.bestOverallTotal;
      }
      for (std::size_t k = 0; k < plan.grid.size(); ++k) {
        const ThresholdSetting& g = plan.grid[k];
        const bool blended = plan.method != BlendMethod::None;
        if (blended && g.rColor != r.bestOverall.rColor) continue;
        CurvePoint point{blended ? g.blendThreshold : g.rColor, {}};
        for (const Counts& c : counts[l][k])
          point.counts += c;
        r.curve.push_back(point);
      }
      // Decide each scene's views under its own setting (one pass per distinct setting).
      std::map<int, HypothesisSet> bySetting;
      for (int k : loo.chosen)
        if (!bySetting.count(k)) {
          detect::RuleParams rules = options.rules;
          rules.rColor = plan.grid[std::size_t(k)].rColor;
          rules.blendThreshold = plan.grid[std::size_t(k)].blendThreshold;
          bySetting[k] = decideAll(views, rules, plan.method != BlendMethod::None);
        }
      std::map<int, int> settingOfScene;  // scene id -> setting
      for (std::size_t s = 0; s < sceneIndices.size(); ++s)
        settingOfScene[dataset.scenes()[sceneIndices[s]].id] = loo.chosen[s];
      for (const StoredView& v : views) {
        const auto it = settingOfScene.find(v.sceneId);
        const int k = it != settingOfScene.end() ? it->second : 0;
        if (bySetting.count(k))
          r.hypotheses.setView(v.sceneId, v.viewId, bySetting[k].forView(v.sceneId, v.viewId));
      }
      for (std::size_t s = 0; s < sceneIndices.size(); ++s) {
        SceneChoice c;
        c.sceneId = dataset.scenes()[sceneIndices[s]].id;
        c.name = names[sceneIndices[s]];
        c.setting = plan.grid[std::size_t(loo.chosen[s])];
        c.counts = loo.perScene[s];
        r.scenes.push_back(std::move(c));
      }
      results.push_back(std::move(r));
    }
  }
  progress.report(1.0, "evaluated");
  return results;
}

std::vector<MethodLabelResult> evaluateAsDetected(const Dataset& dataset,
                                                  const InstancesOf& instancesOf,
                                                  const detect::DetectionRun& run,
                                                  const MethodEvaluationOptions& options,
                                                  ProgressSink& progress) {
  const detect::DetectorParams params = run.paramsJson.empty()
                                            ? detect::DetectorParams{}
                                            : detect::storedRunParams(run.paramsJson, "run");
  ThresholdSetting setting{params.rules.rColor, params.rules.blendThreshold};
  const HypothesisSet hyps = run.hypotheses();
  std::vector<MethodLabelResult> results;
  NullProgress quiet;
  for (std::size_t l = 0; l < options.labelSets.size(); ++l) {
    progress.throwIfCancelled();
    progress.report(double(l) / double(options.labelSets.size()), "evaluating the run as detected");
    const Evaluation e = evaluate(dataset, instancesOf, hyps, options.match, options.labelSets[l],
                                  quiet, ViewScope::ViewsWithHypotheses);
    MethodLabelResult r;
    r.method = params.blending;
    const bool verified = params.verify.method != detect::VerifyMethod::None;
    r.variant = {true, params.verify.method, verified && params.verify.physics,
                 verified && params.verify.declaredOnly};
    r.labels = options.labelSets[l];
    r.total = e.total;
    r.bestOverall = setting;
    r.bestOverallTotal = e.total;
    for (const SceneEvaluation& s : e.scenes)
      r.scenes.push_back({s.sceneId, s.name, setting, s.counts});
    r.hypotheses = hyps;
    results.push_back(std::move(r));
  }
  progress.report(1.0, "evaluated");
  return results;
}

}  // namespace gts
