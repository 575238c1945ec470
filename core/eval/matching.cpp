#include "gts/eval/matching.h"

#include <algorithm>
#include <cmath>

#include "gts/common/error.h"

namespace gts {

const char* toString(LabelSet s) {
  switch (s) {
    case LabelSet::Original:
      return "original";
    case LabelSet::Vis:
      return "vis";
    case LabelSet::Twenty:
      return "twenty";
  }
  return "original";
}

LabelSet labelSetFromString(const std::string& s) {
  for (auto v : {LabelSet::Original, LabelSet::Vis, LabelSet::Twenty})
    if (s == toString(v)) return v;
  throw Error("unknown label set '" + s + "' (expected original, vis or twenty)");
}

const char* toString(GtRole r) {
  switch (r) {
    case GtRole::Counted:
      return "counted";
    case GtRole::DontCare:
      return "dont_care";
    case GtRole::Absent:
      return "absent";
  }
  return "counted";
}

const char* toString(HypothesisStatus s) {
  switch (s) {
    case HypothesisStatus::TruePositive:
      return "true_positive";
    case HypothesisStatus::FalsePositive:
      return "false_positive";
    case HypothesisStatus::Ignored:
      return "ignored";
    case HypothesisStatus::NotDeclared:
      return "not_declared";
  }
  return "not_declared";
}

const char* toString(GtStatus s) {
  switch (s) {
    case GtStatus::Detected:
      return "detected";
    case GtStatus::Missed:
      return "missed";
    case GtStatus::NotCounted:
      return "not_counted";
  }
  return "missed";
}

GtRole gtRole(const GtInstance& instance, LabelSet labels, const MatchOptions& options) {
  if (instance.label == VisibilityLabel::Ignore) return GtRole::DontCare;
  if (labels == LabelSet::Original) return GtRole::Counted;
  const bool fullyOccluded = instance.label == VisibilityLabel::FullyOccluded ||
                             (instance.label == VisibilityLabel::Unknown &&
                              instance.visibleFraction && *instance.visibleFraction <= 0.0);
  if (labels == LabelSet::Vis) return fullyOccluded ? GtRole::Absent : GtRole::Counted;
  // Twenty: below 20 % visible, fully occluded included, is don't-care (Table IX).
  if (fullyOccluded) return GtRole::DontCare;
  if (!instance.visibleFraction) return GtRole::Counted;
  return *instance.visibleFraction >= options.minVisibleFraction ? GtRole::Counted
                                                                 : GtRole::DontCare;
}

double rotationAngle(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  // AngleAxis is accurate near 0 and pi, where acos((trace - 1) / 2) loses digits.
  return Eigen::AngleAxisd(a.transpose() * b).angle();
}

Eigen::Vector3d boundingBoxCentre(const Mesh& mesh) {
  if (mesh.vertices.empty()) return Eigen::Vector3d::Zero();
  return (0.5 * (mesh.minCorner() + mesh.maxCorner())).cast<double>();
}

namespace {

struct PoseError {
  double translation, rotation;
};

PoseError poseError(const Hypothesis& h, const GtInstance& g, const Eigen::Vector3d& centre) {
  return {(h.pose * centre - g.pose * centre).norm(),
          rotationAngle(h.pose.rotation(), g.pose.rotation())};
}

}  // namespace

ViewMatch matchView(const std::vector<GtInstance>& instances,
                    const std::vector<Hypothesis>& hypotheses, const MatchOptions& options,
                    LabelSet labels) {
  ViewMatch out;
  out.hypotheses.resize(hypotheses.size());
  out.instances.resize(instances.size());
  for (std::size_t g = 0; g < instances.size(); ++g)
    out.instances[g].role = gtRole(instances[g], labels, options);

  const auto centreOf = [&](int objectId) {
    const auto it = options.modelCentres.find(objectId);
    return it == options.modelCentres.end() ? Eigen::Vector3d::Zero() : it->second;
  };

  // Errors of every hypothesis to every instance of its object; views hold few of each.
  std::vector<std::vector<PoseError>> errors(hypotheses.size());
  for (std::size_t h = 0; h < hypotheses.size(); ++h) {
    const Eigen::Vector3d centre = centreOf(hypotheses[h].objectId);
    errors[h].resize(instances.size(), {std::numeric_limits<double>::infinity(),
                                        std::numeric_limits<double>::infinity()});
    HypothesisMatch& m = out.hypotheses[h];
    for (std::size_t g = 0; g < instances.size(); ++g) {
      if (instances[g].objectId != hypotheses[h].objectId) continue;
      errors[h][g] = poseError(hypotheses[h], instances[g], centre);
      if (m.nearestGt < 0 || errors[h][g].translation < m.translationError) {
        m.nearestGt = static_cast<int>(g);
        m.translationError = errors[h][g].translation;
        m.rotationError = errors[h][g].rotation;
      }
    }
  }

  std::vector<std::size_t> order;
  for (std::size_t h = 0; h < hypotheses.size(); ++h) {
    if (hypotheses[h].declared && hypotheses[h].score >= options.minScore)
      order.push_back(h);
    else
      ++out.counts.notDeclared;
  }
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return hypotheses[a].score > hypotheses[b].score;
  });

  for (const std::size_t h : order) {
    int best = -1;
    for (std::size_t g = 0; g < instances.size(); ++g) {
      const PoseError& e = errors[h][g];
      if (out.instances[g].role == GtRole::Absent || out.instances[g].hypothesis >= 0) continue;
      if (!(e.translation <= options.translationTolerance) ||
          !(e.rotation <= options.rotationTolerance))
        continue;
      if (best < 0 || e.translation < errors[h][best].translation) best = static_cast<int>(g);
    }
    HypothesisMatch& m = out.hypotheses[h];
    if (best < 0) {
      m.status = HypothesisStatus::FalsePositive;
      ++out.counts.falsePositives;
      continue;
    }
    out.instances[best].hypothesis = static_cast<int>(h);
    m.matchedGt = best;
    m.translationError = errors[h][best].translation;
    m.rotationError = errors[h][best].rotation;
    if (out.instances[best].role == GtRole::Counted) {
      m.status = HypothesisStatus::TruePositive;
      ++out.counts.truePositives;
    } else {
      m.status = HypothesisStatus::Ignored;
      ++out.counts.ignored;
    }
  }

  for (auto& g : out.instances) {
    if (g.role != GtRole::Counted) {
      g.status = GtStatus::NotCounted;
    } else if (g.hypothesis >= 0) {
      g.status = GtStatus::Detected;
    } else {
      g.status = GtStatus::Missed;
      ++out.counts.falseNegatives;
    }
  }
  return out;
}

}  // namespace gts
