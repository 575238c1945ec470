#include "gts/visibility/review.h"

#include <cmath>

#include "gts/common/numbers.h"

namespace gts {
namespace {

std::string percent(double share) {
  return formatFixed(share * 100, 1) + " %";
}

}  // namespace

ReviewEvidence reviewEvidence(const InstanceVisibility& v) {
  ReviewEvidence e;
  const double all = v.bop.pxCountAll;
  if (all <= 0) return e;
  e.measuredVisible = v.pxVisible / all;
  e.noDepth = v.pxNoDepth / all;
  e.uncertain = v.pxNoDepthUncertain / all;
  e.shadow = v.pxNoDepthShadow / all;
  e.judgedHidden = v.pxNoDepthOccluded / all;
  return e;
}

ReviewDecision reviewInstance(double fraction, const ReviewEvidence& e, const LabelPolicy& policy) {
  ReviewDecision r;
  auto add = [&r](const std::string& why) {
    r.reason += (r.needsReview ? "; " : "") + why;
    r.needsReview = true;
  };
  const double t = policy.fullyOccludedBelow;
  const double low = e.measuredVisible, high = e.measuredVisible + e.noDepth;
  if ((low < t) != (high < t))
    add("fully occluded or not depends on the " + percent(e.noDepth) + " of it without depth (" +
        percent(low) + " measured visible)");
  const double lower = fraction - 0.5 * (e.shadow + e.uncertain), upper = fraction + e.judgedHidden;
  const std::string range = "the pixels without depth leave it between " + percent(lower) +
                            " and " + percent(upper) + " visible";
  if (upper - lower > kMaxDoubt)
    add(range);
  else if (policy.inWillow20(lower) != policy.inWillow20(upper))
    add(range + " (Willow-20 or not)");
  std::string near;
  if (policy.reviewMargin > 0 && policy.nearThreshold(fraction, &near)) add(near);
  return r;
}

bool isLabelError(double truth, double computed, const LabelPolicy& policy) {
  const bool fullyOccluded =
      (truth < policy.fullyOccludedBelow) != (computed < policy.fullyOccludedBelow);
  const bool twenty = policy.inWillow20(truth) != policy.inWillow20(computed);
  return fullyOccluded || twenty || std::fabs(truth - computed) > kLabelErrorFraction;
}

}  // namespace gts
