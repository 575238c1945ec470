#include "gts/visibility/sensitivity.h"

#include <cmath>

#include "gts/common/error.h"

namespace gts {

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

}  // namespace gts
