// Edit -> Next instance needing review (Ctrl+R): the next flagged or unlabelled instance, in
// this view or the following ones (navigation_controller.h).
#include <QAction>
#include <algorithm>
#include <tuple>

#include "gts/annotate/document.h"
#include "gts/dataset/dataset.h"
#include "gts/ui/job_manager.h"
#include "gts/ui/navigation_controller.h"
#include "gts/ui/view_bundle.h"
#include "gts/ui/window_context.h"
#include "run_in_background.h"

namespace gts::ui {

QAction* NavigationController::nextReviewAction() {
  if (nextReview_) return nextReview_;
  nextReview_ = new QAction("Next instance needing &review", this);
  nextReview_->setObjectName("actionNextReview");
  nextReview_->setShortcut(Qt::CTRL | Qt::Key_R);
  nextReview_->setShortcutContext(Qt::ApplicationShortcut);
  connect(nextReview_, &QAction::triggered, this, &NavigationController::selectNextNeedingReview);
  return nextReview_;
}

void NavigationController::selectNextNeedingReview() {
  const auto bundle = context_.currentBundle();
  if (!bundle || !dataset_) return;
  for (int i = context_.selectedInstance() + 1; i < int(bundle->needsReview.size()); ++i)
    if (bundle->needsReview[std::size_t(i)]) {
      context_.selectInstance(i);
      return;
    }
  // None left here: the following views are measured in the background, without showing each
  // (stepping through them flashed every view on the way), and only the one found is shown. A
  // view load the user starts meanwhile supersedes the search.
  struct Target {
    int scene = -1, view = -1, instance = -1;
  };
  std::vector<std::tuple<int, int, BundleBuilder::HypothesisInput>> order;
  const int total = int(dataset_->viewCount());
  int s = bundle->sceneIndex, v = bundle->viewIndex;
  for (int n = 0; n < total; ++n) {
    if (++v >= int(dataset_->scenes()[std::size_t(s)].views.size())) {
      v = 0;
      s = (s + 1) % int(dataset_->scenes().size());
      if (dataset_->scenes()[std::size_t(s)].views.empty()) continue;
    }
    order.emplace_back(s, v, inputFor(s, v));  // the document is read here, on this thread
  }
  JobManager& jobs = context_.jobManager();
  const JobPtr job =
      jobs.start(JobKind::ViewLoad, "Looking for the next instance needing review", true);
  auto builder = builder_;
  runJob<Target>(
      this, &jobs, job,
      [builder, order](Job& progress) {
        auto found = std::make_shared<Target>();
        for (std::size_t k = 0; k < order.size(); ++k) {
          progress.throwIfCancelled();
          progress.report(double(k) / double(order.size()), "measuring the following views");
          const auto& [scene, view, input] = order[k];
          std::shared_ptr<const ViewBundle> b;
          try {
            b = builder->cached(scene, view, input);
          } catch (const std::exception&) {
            continue;  // a view that cannot be loaded has nothing to review here
          }
          const auto it = std::find(b->needsReview.begin(), b->needsReview.end(), true);
          if (it != b->needsReview.end()) {
            *found = {scene, view, int(it - b->needsReview.begin())};
            break;
          }
        }
        return found;
      },
      [this](const Outcome<Target>& result) {
        if (!result.value || result.value->scene < 0) {
          if (result.value) context_.showStatus("No instance needs review", 5000);
          return;
        }
        const Target t = *result.value;
        const auto shown = context_.currentBundle();
        if (shown && t.scene == shown->sceneIndex && t.view == shown->viewIndex) {
          context_.selectInstance(t.instance);  // round the dataset and back: an earlier one
          return;
        }
        const AnnotationDocument* document = context_.openDocument();
        if (!document) return;
        const auto keys = document->keys(std::size_t(t.scene), std::size_t(t.view));
        if (t.instance < int(keys.size()))
          context_.selectWhenShown(keys[std::size_t(t.instance)], false);
        showView(t.scene, t.view);
      });
}

}  // namespace gts::ui
