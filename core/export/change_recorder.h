#pragma once
// Collects the change summary view by view while an export runs: each exported instance is
// compared with the source dataset's (AnnotationDocument::sourceInstance), and the removed ones
// are found among the document's corrections.
#include <cstddef>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "gts/annotate/document.h"
#include "gts/export/change_summary.h"

namespace gts::detail {

struct ExportedInstance {
  InstanceKey key;
  GtInstance instance;  // as exported to willow/ (relabelled, recomputed fraction)
  bool inVis = false, inTwenty = false;
  std::string contradiction;  // a manual label the recomputed fraction contradicts, or empty
};

class ChangeRecorder {
 public:
  explicit ChangeRecorder(const AnnotationDocument& doc);

  // `exported` are the view's instances in document order.
  void recordView(std::size_t sceneIndex, std::size_t viewIndex,
                  const std::vector<ExportedInstance>& exported);
  const ChangeSummary& summary() const { return summary_; }

 private:
  void addChange(ChangeCounts& counts, InstanceChange change, const char* logField);

  const AnnotationDocument& doc_;
  ChangeSummary summary_;
  // (scene, view, object, index, field) -> the reasons (else the commands) of the edits in
  // force, the one that set the value last at the back.
  std::map<std::tuple<int, int, int, int, std::string>, std::vector<std::string>> notes_;
};

}  // namespace gts::detail
