#pragma once
// What the window is asked to select in a view it is not showing yet (or is about to show
// again): an instance just added, promoted or found for review, and a hypothesis the failure
// browser chose. Each request waits for a bundle of its view and is spent there.
#include <optional>
#include <utility>
#include <vector>

#include "gts/annotate/keys.h"

namespace gts::ui {

struct ViewBundle;

class PendingSelection {
 public:
  // Selected (and snapped, with `snap`) once a bundle holding the instance is shown.
  void instanceWhenShown(const InstanceKey& key, bool snap) {
    instance_ = std::make_pair(key, snap);
  }
  void hypothesisWhenShown(int sceneId, int viewId, int setIndex) {
    hypothesis_ = Hypothesis{sceneId, viewId, setIndex};
  }
  void clear() {  // a dataset was opened
    instance_.reset();
    hypothesis_.reset();
  }
  void dropHypothesis() { hypothesis_.reset(); }  // the user picked one

  // The index among `keys` (the instances of the view `bundle` shows) of the instance asked for,
  // and whether to snap it; the request is spent. Nothing when the view does not hold it.
  std::optional<std::pair<int, bool>> takeInstance(const std::vector<InstanceKey>& keys);

  // The index in bundle.hypotheses of the hypothesis asked for, or -1. A request for another
  // view is dropped (the user moved on). While a newer bundle of this view is being built
  // (`reloading`: new results or labels), the one shown may lack the hypothesis and showing the
  // new one drops the selection made now, so the request stays for the new bundle.
  int takeHypothesis(const ViewBundle& bundle, bool reloading);

 private:
  struct Hypothesis {
    int sceneId, viewId, setIndex;
  };
  std::optional<std::pair<InstanceKey, bool>> instance_;
  std::optional<Hypothesis> hypothesis_;
};

}  // namespace gts::ui
