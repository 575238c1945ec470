#pragma once
// Sensitivity of an instance's label to delta, and the "needs review" decision. The fractions at
// the sensitivity deltas come from computeVisibility's single pass over the pixels
// (VisibilityOptions::sensitivityDeltas); this decides what they mean for the label.
#include <string>
#include <vector>

#include "gts/visibility/label_policy.h"
#include "gts/visibility/visibility.h"

namespace gts {

// The deltas the issue asks for: 5, 10, 15 and 25 mm (in metres).
std::vector<double> defaultSensitivityDeltas();

// Which of the two rules gives the fraction that drives the auto label.
enum class VisibilityRule { Bop, OccluderAware };
const char* toString(VisibilityRule r);                         // "bop", "occluder-aware"
VisibilityRule visibilityRuleFromString(const std::string& s);  // throws gts::Error

// The rule's fraction at the main delta, and at each sensitivity delta (in their order).
double fractionOf(const InstanceVisibility& v, VisibilityRule rule);
std::vector<double> fractionsAtDeltas(const InstanceVisibility& v, VisibilityRule rule);

struct ReviewDecision {
  bool needsReview = false;
  std::string reason;  // empty unless needsReview; reasons joined with "; "
};

// An instance needs review when its label or its Willow-20 membership differs between any two
// of the sensitivity deltas, or when `fraction` (at the main delta) lies near a policy
// threshold. `deltas` (metres) and `fractionsAtDeltas` are parallel.
ReviewDecision reviewInstance(double fraction, const std::vector<double>& deltas,
                              const std::vector<double>& fractionsAtDeltas,
                              const LabelPolicy& policy);

}  // namespace gts
