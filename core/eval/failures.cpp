#include "gts/eval/failures.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "gts/common/error.h"
#include "gts/common/numbers.h"
#include "gts/eval/imposters.h"

namespace gts {

namespace {

Eigen::Vector3d centreOf(const MatchOptions& options, int objectId) {
  const auto c = options.modelCentres.find(objectId);
  return c == options.modelCentres.end() ? Eigen::Vector3d::Zero() : c->second;
}

// Model-frame bounding boxes by object id, read once (an object without a mesh has none).
class Bounds {
 public:
  explicit Bounds(const Dataset& dataset) : dataset_(dataset) {}
  const Eigen::AlignedBox3d* of(int id) {
    auto it = boxes_.find(id);
    if (it == boxes_.end()) {
      Eigen::AlignedBox3d box;  // empty
      try {
        if (const auto mesh = dataset_.mesh(id); mesh && !mesh->vertices.empty())
          box = Eigen::AlignedBox3d(mesh->minCorner().cast<double>(),
                                    mesh->maxCorner().cast<double>());
      } catch (const Error&) {
      }
      it = boxes_.emplace(id, box).first;
    }
    return it->second.isEmpty() ? nullptr : &it->second;
  }

 private:
  const Dataset& dataset_;
  std::map<int, Eigen::AlignedBox3d> boxes_;
};

// The instance (of any object) a hypothesis stands on: the one whose model centre is nearest
// its own, within the match tolerance or inside the instance's posed bounding box (another
// object's centre lies elsewhere in the same place: a can's is lower than a bottle's); -1 when
// none is.
int standingOn(const std::vector<GtInstance>& instances, const Hypothesis& h,
               const MatchOptions& options, Bounds& bounds) {
  const Eigen::Vector3d at = h.pose * centreOf(options, h.objectId);
  int best = -1;
  double bestDistance = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < instances.size(); ++i) {
    const double d = (instances[i].pose * centreOf(options, instances[i].objectId) - at).norm();
    bool there = d <= options.translationTolerance;
    if (!there)
      if (const Eigen::AlignedBox3d* box = bounds.of(instances[i].objectId))
        there =
            box->exteriorDistance(instances[i].pose.inverse() * at) <= options.translationTolerance;
    if (there && d < bestDistance) {
      bestDistance = d;
      best = int(i);
    }
  }
  return best;
}

// The false positives and missed instances of one view, with the view's ground truth read once.
template <typename OnFp, typename OnFn>
void forEachFailure(const Dataset& dataset, const InstancesOf& instancesOf,
                    const HypothesisSet& hypotheses, const Evaluation& evaluation, OnFp onFp,
                    OnFn onFn) {
  Bounds bounds(dataset);
  for (const ViewEvaluation& v : evaluation.views) {
    const std::vector<GtInstance> instances = instancesOf(v.sceneIndex, v.viewIndex);
    const std::vector<Hypothesis>& hyps = hypotheses.forView(v.sceneId, v.viewId);
    const auto& cameraToScene = dataset.scenes()[v.sceneIndex].views[v.viewIndex].cameraToScene;
    for (std::size_t h = 0; h < v.match.hypotheses.size() && h < hyps.size(); ++h)
      if (v.match.hypotheses[h].status == HypothesisStatus::FalsePositive) {
        bool imposter = false;
        if (cameraToScene)
          imposter =
              imposterAt(dataset.imposters, v.sceneId,
                         *cameraToScene * (hyps[h].pose * centreOf(evaluation.options,
                                                                   hyps[h].objectId))) != nullptr;
        onFp(v, int(h), hyps[h], v.match.hypotheses[h], instances,
             standingOn(instances, hyps[h], evaluation.options, bounds), imposter);
      }
    for (std::size_t i = 0; i < v.match.instances.size() && i < instances.size(); ++i)
      if (v.match.instances[i].status == GtStatus::Missed) onFn(v, int(i), instances[i]);
  }
}

// A failure of kind `kind` in view `v`, about `objectId`, item `index`.
Failure failureIn(const ViewEvaluation& v, Failure::Kind kind, int objectId, int index) {
  Failure f;
  f.kind = kind;
  f.sceneIndex = v.sceneIndex;
  f.viewIndex = v.viewIndex;
  f.sceneId = v.sceneId;
  f.viewId = v.viewId;
  f.objectId = objectId;
  f.index = index;
  return f;
}

}  // namespace

std::vector<Failure> listFailures(const Dataset& dataset, const InstancesOf& instancesOf,
                                  const HypothesisSet& hypotheses, const Evaluation& evaluation) {
  std::vector<Failure> out;
  forEachFailure(
      dataset, instancesOf, hypotheses, evaluation,
      [&](const ViewEvaluation& v, int h, const Hypothesis& hyp, const HypothesisMatch& m,
          const std::vector<GtInstance>& instances, int under, bool imposter) {
        Failure f = failureIn(v, Failure::Kind::FalsePositive, hyp.objectId, h);
        f.score = hyp.score;
        f.onImposter = imposter;
        if (under >= 0) {
          const GtInstance& g = instances[std::size_t(under)];
          f.trueObjectId = g.objectId;
          if (g.visibleFraction) f.visibleFraction = *g.visibleFraction;
        }
        const double tolerance = evaluation.options.translationTolerance;
        if (imposter)
          f.why = "stands on an imposter";
        else if (under >= 0 && f.trueObjectId != hyp.objectId)
          f.why = "object " + std::to_string(f.trueObjectId) + " is there";
        else if (m.nearestGt >= 0 && m.translationError > tolerance)
          f.why = "object " + std::to_string(hyp.objectId) + " is " +
                  formatFixed(100 * m.translationError, 1) + " cm away";
        else if (m.nearestGt >= 0 && m.rotationError > evaluation.options.rotationTolerance)
          f.why = "its rotation is " + formatFixed(m.rotationError * 180 / 3.14159265358979, 0) +
                  " degrees off";
        else if (m.nearestGt >= 0)
          f.why = "a second detection of the same instance, or one the labels do not count";
        else
          f.why = "no object " + std::to_string(hyp.objectId) + " in the view";
        out.push_back(std::move(f));
      },
      [&](const ViewEvaluation& v, int i, const GtInstance& g) {
        Failure f = failureIn(v, Failure::Kind::FalseNegative, g.objectId, i);
        f.trueObjectId = g.objectId;
        if (g.visibleFraction) f.visibleFraction = *g.visibleFraction;
        f.why = g.visibleFraction
                    ? "missed, " + formatFixed(100 * *g.visibleFraction, 0) + " % visible"
                    : "missed";
        out.push_back(std::move(f));
      });
  return out;
}

ConfusionMatrix confusionMatrix(const Dataset& dataset, const InstancesOf& instancesOf,
                                const HypothesisSet& hypotheses, const Evaluation& evaluation) {
  ConfusionMatrix c;
  for (const ObjectModel& m : dataset.models())
    c.objects.push_back(m.id);
  std::sort(c.objects.begin(), c.objects.end());
  const std::size_t n = c.objects.size();
  c.counts.assign(n + 1, std::vector<int>(n + 1, 0));
  Bounds bounds(dataset);
  auto indexOf = [&](int id) {
    const auto it = std::lower_bound(c.objects.begin(), c.objects.end(), id);
    return it != c.objects.end() && *it == id ? std::size_t(it - c.objects.begin()) : n;
  };
  for (const ViewEvaluation& v : evaluation.views) {
    const std::vector<GtInstance> instances = instancesOf(v.sceneIndex, v.viewIndex);
    const std::vector<Hypothesis>& hyps = hypotheses.forView(v.sceneId, v.viewId);
    for (std::size_t h = 0; h < v.match.hypotheses.size() && h < hyps.size(); ++h) {
      const HypothesisMatch& m = v.match.hypotheses[h];
      if (m.status == HypothesisStatus::TruePositive) {
        const std::size_t k = indexOf(hyps[h].objectId);
        ++c.counts[k][k];
      } else if (m.status == HypothesisStatus::FalsePositive) {
        // On an instance of another object: a confusion. On its own object (a pose too far off,
        // a second detection) or on nothing: the last column.
        const int under = standingOn(instances, hyps[h], evaluation.options, bounds);
        const int there = under >= 0 ? instances[std::size_t(under)].objectId : 0;
        ++c.counts[indexOf(hyps[h].objectId)]
                  [there != 0 && there != hyps[h].objectId ? indexOf(there) : n];
      }
    }
    for (std::size_t i = 0; i < v.match.instances.size() && i < instances.size(); ++i)
      if (v.match.instances[i].status == GtStatus::Missed)
        ++c.counts[n][indexOf(instances[i].objectId)];
  }
  return c;
}

VisibilityHistogram visibilityHistogram(const InstancesOf& instancesOf,
                                        const Evaluation& evaluation, int bins) {
  VisibilityHistogram hist;
  bins = std::max(1, bins);
  hist.detected.assign(std::size_t(bins), 0);
  hist.missed.assign(std::size_t(bins), 0);
  for (const ViewEvaluation& v : evaluation.views) {
    const std::vector<GtInstance> instances = instancesOf(v.sceneIndex, v.viewIndex);
    for (std::size_t i = 0; i < v.match.instances.size() && i < instances.size(); ++i) {
      const GtMatch& m = v.match.instances[i];
      if (m.role != GtRole::Counted || !instances[i].visibleFraction) continue;
      const double f = std::clamp(*instances[i].visibleFraction, 0.0, 1.0);
      const std::size_t bin = std::min(std::size_t(bins - 1), std::size_t(f * bins));
      ++(m.status == GtStatus::Detected ? hist.detected : hist.missed)[bin];
    }
  }
  return hist;
}

}  // namespace gts
