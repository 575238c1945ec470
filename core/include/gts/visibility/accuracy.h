#pragma once
// Accuracy of computed visibility against a dataset's own fractions (the synthetic generator
// writes exact ones): mean absolute error of the visible fraction, fully-occluded classification
// and Willow-20 membership, for both rules, with confusion counts of the labels.
#include <map>
#include <utility>

#include "gts/visibility/dataset_visibility.h"

namespace gts {

struct AccuracyTargets {
  double maxMeanAbsError = 0.02;
  double minFullyOccludedAccuracy = 0.99;
  double minWillow20Accuracy = 0.98;
  // The review flags: of the label errors (isLabelError), this many flagged, while at most this
  // share of all instances is.
  double minReviewRecall = 0.95;
  double maxReviewShare = 0.05;
};

// How predictive the "needs review" flags are: would checking only the flagged instances fix
// every label error?
struct ReviewAccuracy {
  int instances = 0, flagged = 0;
  int labelErrors = 0, flaggedErrors = 0;
  double recall() const { return labelErrors > 0 ? double(flaggedErrors) / labelErrors : 1.0; }
  double share() const { return instances > 0 ? double(flagged) / instances : 0.0; }
};

// A yes/no classification against the truth: "positive" is fully occluded, or in Willow-20.
struct BinaryCounts {
  int truePositive = 0, falsePositive = 0, falseNegative = 0, trueNegative = 0;
  int total() const { return truePositive + falsePositive + falseNegative + trueNegative; }
  double accuracy() const {
    return total() > 0 ? double(truePositive + trueNegative) / total() : 1.0;
  }
  void add(bool truth, bool predicted);
};

struct RuleAccuracy {
  double meanAbsError = 0, maxAbsError = 0;
  BinaryCounts fullyOccluded;  // fraction < policy.fullyOccludedBelow, on both sides
  BinaryCounts willow20;       // fraction >= policy.twentyThreshold, on both sides
  // (label of the source fraction, label of the computed fraction) under the policy -> count
  std::map<std::pair<VisibilityLabel, VisibilityLabel>, int> labelConfusion;
};

struct AccuracyReport {
  int instances = 0;  // computed instances that have a source fraction
  RuleAccuracy bop, occluderAware;
  ReviewAccuracy review;                                // of the run's rule and flags
  VisibilityRule rule = VisibilityRule::OccluderAware;  // the one that drove the labels
  AccuracyTargets targets;

  const RuleAccuracy& ofRule() const { return rule == VisibilityRule::Bop ? bop : occluderAware; }
  bool maeMet() const { return ofRule().meanAbsError <= targets.maxMeanAbsError; }
  bool fullyOccludedMet() const {
    return ofRule().fullyOccluded.accuracy() >= targets.minFullyOccludedAccuracy;
  }
  bool willow20Met() const { return ofRule().willow20.accuracy() >= targets.minWillow20Accuracy; }
  bool reviewRecallMet() const { return review.recall() >= targets.minReviewRecall; }
  bool reviewShareMet() const { return review.share() <= targets.maxReviewShare; }
  bool allMet() const {
    return maeMet() && fullyOccludedMet() && willow20Met() && reviewRecallMet() && reviewShareMet();
  }
};

// Scores every computed instance that has a source fraction; `instances` = 0 when none has
// (then the dataset carries nothing to score against). Uses the run's own policy.
AccuracyReport scoreAccuracy(const DatasetVisibility& result, const AccuracyTargets& targets = {});

}  // namespace gts
