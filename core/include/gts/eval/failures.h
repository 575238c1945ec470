#pragma once
// What the evaluation dashboard and its failure browser show of one scored set of detections
// (Qt-free, so `eval` and the GUI agree): every false positive and false negative with what is
// known about it, the confusion of declared against true objects, and the visible fractions of
// the instances found and missed.
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "gts/eval/evaluate.h"

namespace gts {

struct Failure {
  enum class Kind { FalsePositive, FalseNegative };
  Kind kind = Kind::FalsePositive;
  std::size_t sceneIndex = 0, viewIndex = 0;
  int sceneId = 0, viewId = 0;
  int objectId = 0;  // declared (FP) or missed (FN)
  // FP: the hypothesis's index in HypothesisSet::forView; FN: the instance's index in the view.
  int index = -1;
  // FN: the missed instance's visible fraction; FP: that of the instance it stands on, if any
  // (NaN when unknown or none).
  double visibleFraction = std::numeric_limits<double>::quiet_NaN();
  double score = std::numeric_limits<double>::quiet_NaN();  // FP: the hypothesis's score
  int trueObjectId = 0;  // FP: the object really at its place (0: none, or an imposter)
  bool onImposter = false;
  std::string why;  // in words
};

// Every declared false positive and every missed instance of `evaluation`, in dataset order.
// A false positive's place is its model centre (MatchOptions::modelCentres); the instance whose
// centre is within the match tolerance of it, of any object, is what stands there.
std::vector<Failure> listFailures(const Dataset& dataset, const InstancesOf& instancesOf,
                                  const HypothesisSet& hypotheses, const Evaluation& evaluation);

// Declared object (rows) against the object really there (columns), over the objects of the
// dataset in id order; the last row counts missed instances ("nothing declared"), the last
// column false positives that are no confusion: where no instance stands (background, an
// imposter) or on an instance of the declared object itself (its pose too far off, a second
// detection).
struct ConfusionMatrix {
  std::vector<int> objects;              // ids, one row and one column each
  std::vector<std::vector<int>> counts;  // (objects + 1) x (objects + 1)
};
ConfusionMatrix confusionMatrix(const Dataset& dataset, const InstancesOf& instancesOf,
                                const HypothesisSet& hypotheses, const Evaluation& evaluation);

// Counted instances found and missed, by visible fraction in `bins` equal bins over [0, 1]
// (instances without a known fraction are left out).
struct VisibilityHistogram {
  std::vector<int> detected, missed;
};
VisibilityHistogram visibilityHistogram(const InstancesOf& instancesOf,
                                        const Evaluation& evaluation, int bins = 10);

}  // namespace gts
