#pragma once
// Which computed instances need a person's look. The point of the flag is that someone who checks
// only the flagged instances ends with correct labels, so it marks what the measurement leaves
// open rather than what merely lies near a threshold:
// - whether the object is fully occluded: counting every silhouette pixel without observed depth
//   as visible, or none of them, puts it on different sides of the fully-occluded threshold;
// - its fraction: the pixels without depth that were inferred leave a range of fractions, from
//   the computed one minus half the pixels counted visible on weaker grounds (in the projector's
//   shadow, or decided by thin evidence) to the computed one plus those judged hidden. A range
//   wider than kMaxDoubt, or one that straddles the Willow-20 threshold, needs a look.
// Measured on generated datasets with exact fractions and the Kinect sensor model (gtstudio-cli
// visibility prints it; README): 94-100 % of the label errors flagged, with 12 % of the
// instances. The fraction's closeness to a threshold caught few errors and flagged many, so it
// only counts when LabelPolicy::reviewMargin is set.
#include <string>

#include "gts/visibility/label_policy.h"
#include "gts/visibility/visibility.h"

namespace gts {

// Of the silhouette: a wider range of possible fractions may be off by more than a label can
// bear (kLabelErrorFraction).
constexpr double kMaxDoubt = 0.06;

// What the measurement of one instance leaves open, as shares of its silhouette (px_count_all).
struct ReviewEvidence {
  double measuredVisible = 0;  // pixels whose observed depth shows the model
  double noDepth = 0;          // pixels without observed depth (resolved either way)
  double uncertain = 0;        // of those, resolved on thin evidence
  double shadow = 0;           // of those, counted visible as the projector's shadow
  double judgedHidden = 0;     // of those, resolved as occluded
};
ReviewEvidence reviewEvidence(const InstanceVisibility& v);

struct ReviewDecision {
  bool needsReview = false;
  std::string reason;  // empty unless needsReview; reasons joined with "; "
};

// `fraction` is the visible fraction the label was derived from.
ReviewDecision reviewInstance(double fraction, const ReviewEvidence& evidence,
                              const LabelPolicy& policy);

// What a label error is, for measuring the flags against exact fractions: the fully-occluded
// decision or the Willow-20 membership differs, or the fraction is off by more than
// kLabelErrorFraction.
constexpr double kLabelErrorFraction = 0.05;
bool isLabelError(double truth, double computed, const LabelPolicy& policy);

}  // namespace gts
