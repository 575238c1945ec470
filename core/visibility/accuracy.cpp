#include "gts/visibility/accuracy.h"

#include <algorithm>
#include <cmath>

namespace gts {

void BinaryCounts::add(bool truth, bool predicted) {
  if (truth)
    ++(predicted ? truePositive : falseNegative);
  else
    ++(predicted ? falsePositive : trueNegative);
}

AccuracyReport scoreAccuracy(const DatasetVisibility& result, const AccuracyTargets& targets) {
  AccuracyReport report;
  report.rule = result.options.rule;
  report.targets = targets;
  const LabelPolicy& policy = result.options.policy;
  double sumBop = 0, sumAware = 0;
  auto score = [&policy](RuleAccuracy& a, double truth, double computed) {
    const double err = std::fabs(computed - truth);
    a.maxAbsError = std::max(a.maxAbsError, err);
    a.fullyOccluded.add(truth < policy.fullyOccludedBelow, computed < policy.fullyOccludedBelow);
    a.willow20.add(policy.inWillow20(truth), policy.inWillow20(computed));
    ++a.labelConfusion[{policy.labelFor(truth), policy.labelFor(computed)}];
    return err;
  };
  for (const ViewResult& v : result.views) {
    for (const InstanceResult& i : v.instances) {
      if (!i.computed || !i.sourceFraction) continue;
      ++report.instances;
      sumBop += score(report.bop, *i.sourceFraction, i.bop.visibFract);
      sumAware += score(report.occluderAware, *i.sourceFraction, i.occluderAwareFraction);
      ReviewAccuracy& r = report.review;
      ++r.instances;
      r.flagged += i.needsReview;
      if (isLabelError(*i.sourceFraction, i.fraction, policy)) {
        ++r.labelErrors;
        r.flaggedErrors += i.needsReview;
      }
    }
  }
  if (report.instances > 0) {
    report.bop.meanAbsError = sumBop / report.instances;
    report.occluderAware.meanAbsError = sumAware / report.instances;
  }
  return report;
}

}  // namespace gts
