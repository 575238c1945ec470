#include "pending_selection.h"

#include <algorithm>

#include "gts/ui/view_bundle.h"

namespace gts::ui {

std::optional<std::pair<int, bool>> PendingSelection::takeInstance(
    const std::vector<InstanceKey>& keys) {
  if (!instance_) return std::nullopt;
  const auto it = std::find(keys.begin(), keys.end(), instance_->first);
  if (it == keys.end()) return std::nullopt;
  const bool snap = instance_->second;
  instance_.reset();
  return std::make_pair(int(it - keys.begin()), snap);
}

int PendingSelection::takeHypothesis(const ViewBundle& bundle, bool reloading) {
  if (!hypothesis_) return -1;
  if (hypothesis_->sceneId != bundle.view->sceneId || hypothesis_->viewId != bundle.view->viewId) {
    hypothesis_.reset();
    return -1;
  }
  const int wanted = hypothesis_->setIndex;
  if (!reloading) hypothesis_.reset();
  for (std::size_t i = 0; i < bundle.hypotheses.size(); ++i)
    if (bundle.hypotheses[i].setIndex == wanted) return int(i);
  return -1;
}

}  // namespace gts::ui
