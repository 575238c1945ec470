#include "gts/visibility/label_policy.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "gts/common/error.h"
#include "gts/common/numbers.h"

namespace gts {

namespace {

std::string number(double v) {
  return formatGeneral(v, 3);
}

}  // namespace

VisibilityLabel LabelPolicy::labelFor(double fraction) const {
  if (fraction < fullyOccludedBelow) return VisibilityLabel::FullyOccluded;
  if (ignore && fraction >= ignore->from && fraction < ignore->to) return VisibilityLabel::Ignore;
  if (fraction < partialBelow) return VisibilityLabel::Partial;
  return VisibilityLabel::Visible;
}

bool LabelPolicy::nearThreshold(double fraction, std::string* which) const {
  struct Threshold {
    double value;
    const char* name;
  };
  std::vector<Threshold> thresholds = {{fullyOccludedBelow, "fully-occluded/partial"},
                                       {twentyThreshold, "Willow-20"},
                                       {partialBelow, "partial/visible"}};
  if (ignore) {
    thresholds.push_back({ignore->from, "ignore band start"});
    thresholds.push_back({ignore->to, "ignore band end"});
  }
  for (const Threshold& t : thresholds) {
    const double margin = std::min(reviewMargin, t.value / 2);
    // A threshold of 1 (or more) can only be reached from below: "near" it is not ambiguous
    // when the fraction is exactly 1.
    if (std::fabs(fraction - t.value) < margin && !(t.value >= 1.0 && fraction >= 1.0)) {
      if (which)
        *which = number(fraction) + " is within " + number(margin) + " of the " + t.name +
                 " threshold " + number(t.value);
      return true;
    }
  }
  return false;
}

void LabelPolicy::validate() const {
  if (!(fullyOccludedBelow >= 0 && fullyOccludedBelow <= partialBelow && partialBelow <= 1))
    throw Error("label policy: need 0 <= fully-occluded threshold (" + number(fullyOccludedBelow) +
                ") <= partial threshold (" + number(partialBelow) + ") <= 1");
  if (ignore && !(ignore->from <= ignore->to))
    throw Error("label policy: the ignore band starts (" + number(ignore->from) +
                ") after it ends (" + number(ignore->to) + ")");
  if (!(twentyThreshold >= 0 && twentyThreshold <= 1))
    throw Error("label policy: the Willow-20 threshold must be in [0, 1]");
  if (!(reviewMargin >= 0)) throw Error("label policy: the review margin must not be negative");
}

std::string manualLabelContradiction(const GtInstance& instance, double computedFraction,
                                     const LabelPolicy& policy) {
  if (instance.provenance != Provenance::Manual) return {};
  if (instance.label == VisibilityLabel::Ignore || instance.label == VisibilityLabel::Unknown)
    return {};
  const VisibilityLabel computed = policy.labelFor(computedFraction);
  if (computed == instance.label) return {};
  return std::string("manual label ") + toString(instance.label) + " but " +
         formatFixed(computedFraction * 100, 1) + " % is computed visible (" + toString(computed) +
         ")";
}

bool applyPolicy(GtInstance& instance, double fraction, const LabelPolicy& policy) {
  if (instance.provenance == Provenance::Manual) return false;
  instance.label = policy.labelFor(fraction);
  instance.provenance = Provenance::Auto;
  instance.visibleFraction = fraction;
  return true;
}

}  // namespace gts
