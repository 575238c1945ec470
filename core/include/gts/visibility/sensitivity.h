#pragma once
// Sensitivity of an instance's fraction to delta. The fractions at the sensitivity deltas come
// from computeVisibility's single pass over the pixels (VisibilityOptions::sensitivityDeltas);
// the Instances dock shows their spread. (Whether an instance needs review: review.h.)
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

}  // namespace gts
