#pragma once
// The label policy: how a visible fraction becomes a visibility label, when an instance belongs
// to Willow-20, and which fractions are too close to a threshold to trust without a look.
//
// The defaults are the synthetic generator's own policy (FullyOccluded below 1 %, Partial below
// 95 %, else Visible), so auto labels on synthetic data are comparable with its exact labels.
#include <optional>
#include <string>

#include "gts/dataset/types.h"

namespace gts {

struct LabelPolicy {
  double fullyOccludedBelow = 0.01;  // Willow-Vis drops these
  double partialBelow = 0.95;        // at or above: Visible
  // Fractions in [from, to) get Ignore (for example "too hidden to judge" between 1 % and 5 %);
  // checked after FullyOccluded, so it never swallows a fully occluded object.
  struct Band {
    double from = 0.0, to = 0.0;
  };
  std::optional<Band> ignore;
  double twentyThreshold = 0.2;  // Willow-20: at least 20 % visible
  // When positive, fractions within this of a threshold need review too (review.h); off by
  // default, since nearness caught few label errors and flagged many correct ones. For a
  // threshold smaller than twice the margin the band is half the threshold instead, so an exact 0
  // is never "near" 1 %.
  double reviewMargin = 0.0;

  VisibilityLabel labelFor(double fraction) const;
  bool inWillow20(double fraction) const { return fraction >= twentyThreshold; }
  // Whether `fraction` lies near one of the thresholds; `which` (when given) receives a short
  // description such as "0.93 is within 0.03 of the partial/visible threshold 0.95".
  bool nearThreshold(double fraction, std::string* which = nullptr) const;

  // Throws gts::Error unless 0 <= fullyOccludedBelow <= partialBelow <= 1, the ignore band is
  // ordered and the margin is not negative.
  void validate() const;
};

// A manual label that the computed visible fraction contradicts: the policy gives another label
// for `computedFraction` (say "fully occluded" by hand, 3.5 % computed visible, which the
// exported occlusion file would then hold). Returns the reason in words, empty when the label is
// not manual, is Ignore or Unknown, or agrees.
std::string manualLabelContradiction(const GtInstance& instance, double computedFraction,
                                     const LabelPolicy& policy);

// Sets `instance`'s label from `fraction` under `policy` with provenance Auto, and its visible
// fraction to `fraction` - unless the instance's provenance is Manual: a user's choice is never
// overwritten by a recompute. Returns whether the instance was changed.
bool applyPolicy(GtInstance& instance, double fraction, const LabelPolicy& policy);

}  // namespace gts
