#pragma once
// What `score` and `eval` measure against: a dataset's own labels, or a project's corrected ones
// (its dataset with the user's corrections applied to every view).
#include <memory>
#include <string>

#include "gts/annotate/document.h"
#include "gts/dataset/dataset.h"
#include "gts/eval/evaluate.h"

namespace gts::cli {

struct GroundTruthSource {
  std::shared_ptr<const Dataset> dataset;
  std::unique_ptr<AnnotationDocument> document;  // null for a dataset's own labels
  InstancesOf instancesOf() const;
};

// `source`: a dataset folder, or a *.gtsproj project (then a line on stderr says whose labels
// are `verb`ed, e.g. "scoring"). Throws gts::Error naming what cannot be read.
GroundTruthSource openGroundTruth(const std::string& source, const std::string& verb);

}  // namespace gts::cli
