#include "gts/detect/rules.h"

#include <algorithm>
#include <limits>

#include "gts/common/numbers.h"
#include "gts/detect/verify.h"

namespace gts::detect {

const char* toString(Rule r) {
  switch (r) {
    case Rule::Declared:
      return "declared";
    case Rule::NoCandidate:
      return "no_candidate";
    case Rule::TooFewInliers:
      return "too_few_inliers";
    case Rule::RatioTest:
      return "ratio_test";
    case Rule::ColorCheck:
      return "color_check";
    case Rule::HalfOfScores:
      return "half_of_scores";
    case Rule::BlendThreshold:
      return "blend_threshold";
    case Rule::VerificationKept:
      return "verification_kept";
    case Rule::VerificationLeftOut:
      return "verification_left_out";
  }
  return "?";
}

namespace {

// Decimals enough (from `decimals`, up to 6) to show `value` and the threshold it missed as
// different numbers: "79.3 % ... not more than 79.3 %" told a user nothing.
int decimalsApart(double value, double threshold, int decimals) {
  while (decimals < 6 && value != threshold &&
         formatFixed(value, decimals) == formatFixed(threshold, decimals))
    ++decimals;
  return decimals;
}

double colorRatioOf(const CandidateScores& c, int colorFeatures) {
  return colorShare(c.verification[1], c.colorOnSurface >= 0 ? c.colorOnSurface : colorFeatures,
                    colorFeatures);
}

// First places of `c` among `candidates` in the four model scores (ties, within `tie` of the
// higher, count for each).
int firstPlaces(const std::vector<CandidateScores>& candidates, const CandidateScores& c,
                double tie) {
  auto first = [&](auto score) {
    return std::none_of(candidates.begin(), candidates.end(), [&](const CandidateScores& o) {
      return double(score(o)) > double(score(c)) * (1 + tie);
    });
  };
  int n = first([](const CandidateScores& o) { return o.ransac; });
  for (int m = 0; m < 3; ++m)
    n += first([m](const CandidateScores& o) { return o.verification[std::size_t(m)]; });
  return n;
}

// When the best (RANSAC score `bestRansac`) fails the ratio test or the half-of-scores rule:
// the plausible candidate leading at least leadOverRatio of the scores, declared (else an
// undeclared decision). Only a candidate RANSAC cannot tell from the best (within r_NN of its
// score) qualifies: a clear RANSAC winner is not overruled.
RuleDecision leaderOverRules(const std::vector<CandidateScores>& candidates, int colorFeatures,
                             const RuleParams& p, const RuleDecision& best, int bestRansac) {
  RuleDecision d;
  if (best.ratio >= p.rNN && best.firstIn >= 2) return d;  // the rules declare it anyway
  for (const CandidateScores& c : candidates) {
    const double ratio = colorRatioOf(c, colorFeatures);
    if (!(ratio > p.rColor) || c.ransac < p.minRansac || c.ransac * p.rNN < bestRansac) continue;
    // Strictly first: two candidates the scores cannot tell apart would both lead within a tie,
    // and a tie is no evidence to overrule the ratio test with.
    const int lead = firstPlaces(candidates, c, 0.0);
    if (lead < p.leadOverRatio || lead <= d.firstIn) continue;
    d.declared = true;
    d.rule = Rule::Declared;
    d.object = c.object;
    d.colorRatio = ratio;
    d.firstIn = lead;
    d.ratio = best.ratio;
  }
  if (d.declared) {
    const int n = decimalsApart(best.ratio, p.rNN, 2);
    d.reason = "first in " + std::to_string(d.firstIn) + " of 4 scores, colour " +
               formatFixed(100 * d.colorRatio, 1) + " %: the verification outweighs " +
               (best.ratio < p.rNN ? "the ratio test (" + formatFixed(best.ratio, n) + " below " +
                                         formatFixed(p.rNN, n) + ")"
                                   : std::string("the half-of-scores rule"));
  }
  return d;
}

}  // namespace

RuleDecision applyRules(const std::vector<CandidateScores>& candidates, int colorFeatures,
                        const RuleParams& p) {
  RuleDecision d;
  if (candidates.empty()) {
    d.reason = "no object has enough correspondences";
    return d;
  }
  auto colorRatio = [&](const CandidateScores& c) { return colorRatioOf(c, colorFeatures); };
  std::vector<const CandidateScores*> byRansac;
  for (const CandidateScores& c : candidates)
    byRansac.push_back(&c);
  // Plausible candidates (colour check passed) first, each group by RANSAC score.
  std::stable_sort(byRansac.begin(), byRansac.end(),
                   [&](const CandidateScores* a, const CandidateScores* b) {
                     const bool pa = colorRatio(*a) > p.rColor, pb = colorRatio(*b) > p.rColor;
                     return pa != pb ? pa : a->ransac > b->ransac;
                   });
  const CandidateScores& best = *byRansac[0];
  d.object = best.object;
  d.colorRatio = colorRatio(best);
  const bool rival = byRansac.size() > 1 && colorRatio(*byRansac[1]) > p.rColor;
  const int second = rival ? byRansac[1]->ransac : 0;
  d.ratio = second > 0 ? double(best.ransac) / second : std::numeric_limits<double>::infinity();
  // First in a score: no other candidate scores more than score_tie higher.
  d.firstIn = firstPlaces(candidates, best, p.scoreTie);

  if (!(d.colorRatio > p.rColor)) {
    d.rule = Rule::ColorCheck;
    const int n = decimalsApart(100 * d.colorRatio, 100 * p.rColor, 1);
    d.reason = "colour confirms " + formatFixed(100 * d.colorRatio, n) + " % of the cluster, " +
               "not more than " + formatFixed(100 * p.rColor, n) + " %";
  } else if (best.ransac < p.minRansac && !best.restingFit) {
    d.rule = Rule::TooFewInliers;
    d.reason =
        "RANSAC score " + std::to_string(best.ransac) + " is below " + std::to_string(p.minRansac);
  } else if (const RuleDecision lead =
                 leaderOverRules(candidates, colorFeatures, p, d, best.ransac);
             lead.declared) {
    d = lead;
    if (lead.object != best.object) d.passedOver = best.object;
  } else if (d.ratio < p.rNN) {
    d.rule = Rule::RatioTest;
    const int n = decimalsApart(d.ratio, p.rNN, 2);
    d.reason = "ratio to the best other plausible candidate " + formatFixed(d.ratio, n) +
               " is below " + formatFixed(p.rNN, n);
  } else if (d.firstIn < 2) {
    d.rule = Rule::HalfOfScores;
    d.reason = "first in " + std::to_string(d.firstIn) + " of the 4 model scores, not half";
  } else {
    d.declared = true;
    d.rule = Rule::Declared;
    d.reason = "ratio " + formatFixed(d.ratio, 2) + ", colour " +
               formatFixed(100 * d.colorRatio, 1) + " %, first in " + std::to_string(d.firstIn) +
               " of 4 scores";
  }
  return d;
}

RuleDecision applyBlendedRules(const std::vector<CandidateScores>& candidates, int colorFeatures,
                               const RuleParams& p) {
  RuleDecision d;
  if (candidates.empty()) {
    d.reason = "no object has enough correspondences";
    return d;
  }
  // Plausible candidates first, each group by blended score (ties: RANSAC score).
  const CandidateScores* best = nullptr;
  const CandidateScores* second = nullptr;
  auto before = [&](const CandidateScores& a, const CandidateScores& b) {
    const bool pa = colorRatioOf(a, colorFeatures) > p.rColor,
               pb = colorRatioOf(b, colorFeatures) > p.rColor;
    if (pa != pb) return pa;
    return a.blended != b.blended ? a.blended > b.blended : a.ransac > b.ransac;
  };
  for (const CandidateScores& c : candidates) {
    if (!best || before(c, *best)) {
      second = best;
      best = &c;
    } else if (!second || before(c, *second)) {
      second = &c;
    }
  }
  d.object = best->object;
  d.blended = best->blended;
  d.colorRatio = colorRatioOf(*best, colorFeatures);
  d.ratio = second && second->ransac > 0 ? double(best->ransac) / second->ransac
                                         : std::numeric_limits<double>::infinity();
  d.firstIn = firstPlaces(candidates, *best, p.scoreTie);
  if (!(d.colorRatio > p.rColor)) {
    d.rule = Rule::ColorCheck;
    const int n = decimalsApart(100 * d.colorRatio, 100 * p.rColor, 1);
    d.reason = "colour confirms " + formatFixed(100 * d.colorRatio, n) + " % of the cluster, " +
               "not more than " + formatFixed(100 * p.rColor, n) + " %";
  } else if (!(d.blended >= p.blendThreshold)) {
    d.rule = Rule::BlendThreshold;
    const int n = decimalsApart(d.blended, p.blendThreshold, 3);
    d.reason = "blended score " + formatFixed(d.blended, n) + " is below " +
               formatFixed(p.blendThreshold, n);
  } else {
    d.declared = true;
    d.rule = Rule::Declared;
    d.reason = "blended score " + formatFixed(d.blended, 3) + " (threshold " +
               formatFixed(p.blendThreshold, 3) + "), colour " +
               formatFixed(100 * d.colorRatio, 1) + " %";
  }
  return d;
}

}  // namespace gts::detect
