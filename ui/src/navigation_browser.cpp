// The Dataset dock: scenes and views, their instances and the count that needs review
// (navigation_controller.h).
#include <QSignalBlocker>
#include <QTreeWidget>

#include "gts/dataset/dataset.h"
#include "gts/dataset/summary.h"
#include "gts/ui/navigation_controller.h"
#include "gts/ui/view_bundle.h"
#include "gts/ui/window_context.h"

namespace gts::ui {

void NavigationController::populateBrowser(const DatasetSummary& summary) {
  const QSignalBlocker block(browser_);
  browser_->clear();
  std::size_t flat = 0;  // index into summary.perView, which is in scene/view order
  for (std::size_t s = 0; s < dataset_->scenes().size(); ++s) {
    const SceneInfo& scene = dataset_->scenes()[s];
    auto* sceneItem = new QTreeWidgetItem(browser_);
    sceneItem->setText(0, QString::fromStdString(scene.name));
    sceneItem->setText(1, QString::number(scene.views.size()));
    sceneItem->setData(0, Qt::UserRole, QPoint(int(s), -1));
    int sceneInstances = 0, sceneReview = 0;
    for (std::size_t v = 0; v < scene.views.size(); ++v) {
      const ViewSummary& vs = summary.perView[flat++];
      // Labels that need a look: none yet, or a fraction that contradicts the label.
      const auto unknown = vs.labels.find(VisibilityLabel::Unknown);
      const int review = unknown == vs.labels.end() ? 0 : unknown->second;
      auto* viewItem = new QTreeWidgetItem(sceneItem);
      viewItem->setText(0, QString("view %1").arg(scene.views[v].id));
      viewItem->setData(0, Qt::UserRole, QPoint(int(s), int(v)));
      viewItem->setText(2, QString::number(vs.instances));
      viewItem->setText(3, review ? QString::number(review) : QString());
      viewItem->setData(3, Qt::UserRole, review);
      viewItem->setToolTip(3,
                           "Labels still unknown (the instances the measurement flags are "
                           "counted once the view has been shown)");
      sceneInstances += vs.instances;
      sceneReview += review;
    }
    sceneItem->setText(2, QString::number(sceneInstances));
    sceneItem->setText(3, sceneReview ? QString::number(sceneReview) : QString());
  }
  browser_->expandToDepth(0);
}

void NavigationController::updateReviewCount() {
  // Once a view is built its measurement says which instances need review: those, and the
  // labels still unknown, replace the count of unknown labels alone.
  QTreeWidgetItem* item = currentBrowserItem();
  const auto bundle = context_.currentBundle();
  if (!item || !bundle) return;
  int review = 0;
  for (std::size_t i = 0; i < bundle->view->instances.size(); ++i)
    review += (i < bundle->needsReview.size() && bundle->needsReview[i]) ||
              bundle->view->instances[i].label == VisibilityLabel::Unknown;
  item->setText(3, review ? QString::number(review) : QString());
  item->setData(3, Qt::UserRole, review);
  item->setToolTip(3, "Instances that need review: flagged by the measurement or still unknown");
  QTreeWidgetItem* scene = item->parent();
  if (!scene) return;
  int sum = 0;
  for (int c = 0; c < scene->childCount(); ++c)
    sum += scene->child(c)->data(3, Qt::UserRole).toInt();
  scene->setText(3, sum ? QString::number(sum) : QString());
}

void NavigationController::onBrowserSelection() {
  const auto items = browser_->selectedItems();
  if (items.isEmpty()) return;
  const QPoint idx = items.front()->data(0, Qt::UserRole).toPoint();
  showView(idx.x(), idx.y() < 0 ? 0 : idx.y());
}

QTreeWidgetItem* NavigationController::currentBrowserItem() const {
  QTreeWidgetItem* sceneItem = browser_->topLevelItem(currentScene_);
  return sceneItem && currentViewIndex_ >= 0 && currentViewIndex_ < sceneItem->childCount()
             ? sceneItem->child(currentViewIndex_)
             : nullptr;
}

void NavigationController::markBrowserItem(const QString& error) {
  QTreeWidgetItem* item = currentBrowserItem();
  if (!item) return;
  for (int c = 0; c < browser_->columnCount(); ++c) {
    item->setForeground(c, error.isEmpty() ? browser_->palette().brush(QPalette::Text)
                                           : QBrush(QColor(200, 40, 40)));
    item->setToolTip(c, error.isEmpty() ? QString() : "Cannot be loaded: " + error);
  }
}

}  // namespace gts::ui
