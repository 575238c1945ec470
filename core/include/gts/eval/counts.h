#pragma once
// True/false positive and false negative counts and the precision, recall and F-score derived
// from them, as reported in the paper's tables (micro-averaged: counts are summed over views
// before dividing).
namespace gts {

struct Counts {
  int truePositives = 0;
  int falsePositives = 0;
  int falseNegatives = 0;
  int ignored = 0;      // declared hypotheses matched to a don't-care instance: neither TP nor FP
  int notDeclared = 0;  // hypotheses below the threshold: not evaluated
  // Of falsePositives: detections standing on an imposter the dataset records (an object that
  // is none of the dataset's, which the paper's detector should reject).
  int onImposters = 0;

  // The 0/0 cases are defined so that doing nothing wrong scores 1: precision is 1 when nothing
  // was declared (no false claims), recall is 1 when there was nothing to find. F is
  // 2TP / (2TP + FP + FN), the harmonic mean of the two wherever that is defined, and 1 for a
  // view with neither labels nor detections.
  double precision() const;
  double recall() const;
  double f1() const;

  Counts& operator+=(const Counts& o);
};

inline Counts operator+(Counts a, const Counts& b) {
  return a += b;
}
bool operator==(const Counts& a, const Counts& b);

}  // namespace gts
