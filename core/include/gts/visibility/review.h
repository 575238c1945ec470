#pragma once
// Which computed instances need a person's look. The point of the flag is that someone who checks
// only the flagged instances ends with correct labels, so it marks what the measurement leaves
// open rather than what merely lies near a threshold:
// - whether the object is fully occluded: counting every silhouette pixel without observed depth
//   as visible, or none of them, puts it on different sides of the fully-occluded threshold;
// - its fraction: more than kMaxUncertainShare of its silhouette are pixels without depth whose
//   neighbours decided on thin evidence (InstanceVisibility::pxNoDepthUncertain).
// Measured on generated datasets with exact fractions (gtstudio-cli visibility prints it): the
// flags catch every label error there while flagging under 5 % of the instances; the
// fraction's closeness to a threshold caught few errors and flagged many, so it only counts when
// LabelPolicy::reviewMargin is set.
#include <string>

#include "gts/visibility/label_policy.h"
#include "gts/visibility/visibility.h"

namespace gts {

// Of the silhouette; above it, the fraction may be off by more than a label can bear.
constexpr double kMaxUncertainShare = 0.02;

// What the measurement of one instance leaves open, as shares of its silhouette (px_count_all).
struct ReviewEvidence {
  double measuredVisible = 0;  // pixels whose observed depth shows the model
  double noDepth = 0;          // pixels without observed depth (resolved either way)
  double uncertain = 0;        // of those, resolved on thin evidence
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
