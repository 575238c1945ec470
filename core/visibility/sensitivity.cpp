#include "gts/visibility/sensitivity.h"

#include <cmath>

#include "gts/common/error.h"

namespace gts {

namespace {

std::string millimetres(double metres) {
  return std::to_string(static_cast<int>(std::lround(metres * 1000))) + " mm";
}

}  // namespace

std::vector<double> defaultSensitivityDeltas() {
  return {0.005, 0.010, 0.015, 0.025};
}

const char* toString(VisibilityRule r) {
  return r == VisibilityRule::Bop ? "bop" : "occluder-aware";
}

VisibilityRule visibilityRuleFromString(const std::string& s) {
  if (s == "bop") return VisibilityRule::Bop;
  if (s == "occluder-aware") return VisibilityRule::OccluderAware;
  throw Error("unknown visibility rule \"" + s + "\" (expected bop or occluder-aware)");
}

double fractionOf(const InstanceVisibility& v, VisibilityRule rule) {
  return rule == VisibilityRule::Bop ? v.bop.visibFract : v.occluderAwareFraction;
}

std::vector<double> fractionsAtDeltas(const InstanceVisibility& v, VisibilityRule rule) {
  std::vector<double> out;
  out.reserve(v.sensitivity.size());
  for (const DeltaCounts& c : v.sensitivity)
    out.push_back(rule == VisibilityRule::Bop ? c.bopFraction : c.occluderAwareFraction);
  return out;
}

ReviewDecision reviewInstance(double fraction, const std::vector<double>& deltas,
                              const std::vector<double>& fractionsAtDeltas,
                              const LabelPolicy& policy) {
  if (deltas.size() != fractionsAtDeltas.size())
    throw Error("reviewInstance: one fraction per delta is needed");
  ReviewDecision r;
  auto add = [&r](const std::string& why) {
    r.reason += (r.needsReview ? "; " : "") + why;
    r.needsReview = true;
  };
  // Compared with the first delta: a change between any two deltas is also a change from it.
  for (std::size_t j = 1; j < deltas.size(); ++j) {
    const VisibilityLabel a = policy.labelFor(fractionsAtDeltas[0]);
    const VisibilityLabel b = policy.labelFor(fractionsAtDeltas[j]);
    if (a != b) {
      add(std::string("label ") + toString(a) + " at " + millimetres(deltas[0]) + " but " +
          toString(b) + " at " + millimetres(deltas[j]));
      break;
    }
  }
  for (std::size_t j = 1; j < deltas.size(); ++j) {
    if (policy.inWillow20(fractionsAtDeltas[0]) != policy.inWillow20(fractionsAtDeltas[j])) {
      add("Willow-20 membership differs between " + millimetres(deltas[0]) + " and " +
          millimetres(deltas[j]));
      break;
    }
  }
  std::string near;
  if (policy.nearThreshold(fraction, &near)) add(near);
  return r;
}

}  // namespace gts
