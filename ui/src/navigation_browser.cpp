// The Dataset dock: scenes and views, their instances and the count that needs review
// (navigation_controller.h).
#include <QSignalBlocker>
#include <QTreeWidget>

#include "gts/dataset/dataset.h"
#include "gts/dataset/summary.h"
#include "gts/ui/detection_controller.h"
#include "gts/ui/navigation_controller.h"
#include "gts/ui/review_survey.h"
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
                           "counted once the view has been measured, in the background)");
      sceneInstances += vs.instances;
      sceneReview += review;
    }
    sceneItem->setText(2, QString::number(sceneInstances));
    sceneItem->setText(3, sceneReview ? QString::number(sceneReview) : QString());
  }
  browser_->expandToDepth(0);
  updateDetectedColumn();
}

void NavigationController::updateDetectedColumn() {
  // Where the detector's results stand, view by view: how many it declared, which views a
  // running detection has still to do, and which a cancelled or failed run did not reach (its
  // other views' results are kept).
  if (!dataset_) return;
  using State = DetectionController::Standing::State;
  const QColor grey(120, 120, 120), amber(190, 110, 0), red(200, 40, 40);
  for (int s = 0; s < browser_->topLevelItemCount() && s < int(dataset_->scenes().size()); ++s) {
    QTreeWidgetItem* sceneItem = browser_->topLevelItem(s);
    const SceneInfo& scene = dataset_->scenes()[std::size_t(s)];
    int declared = 0, withResults = 0, open = 0;
    for (int v = 0; v < sceneItem->childCount() && v < int(scene.views.size()); ++v) {
      QTreeWidgetItem* item = sceneItem->child(v);
      const auto st = detection_.standing(scene.id, scene.views[std::size_t(v)].id);
      QString text, tip;
      QColor colour = browser_->palette().color(QPalette::Text);
      switch (st.state) {
        case State::None:
          break;
        case State::Results:
          text = QString::number(st.declared);
          tip = QString("%1 declared, %2 rejected").arg(st.declared).arg(st.rejected);
          declared += st.declared;
          ++withResults;
          break;
        case State::Queued:
          text = "queued";
          tip = "The running detection has still to do this view";
          colour = grey;
          ++open;
          break;
        case State::Cancelled:
          text = "cancelled";
          tip = "The detection was cancelled before this view: run it again to detect here";
          colour = amber;
          ++open;
          break;
        case State::Failed:
          text = "failed";
          tip = "The detection failed on this view (the status line said why)";
          colour = red;
          ++open;
          break;
      }
      if (item->text(4) == text && item->toolTip(4) == tip) continue;
      item->setText(4, text);
      item->setToolTip(4, tip);
      item->setForeground(4, colour);
    }
    sceneItem->setText(4, withResults || open ? QString::number(declared) +
                                                    (open ? QString(" (%1 to do)").arg(open) : "")
                                              : QString());
  }
}

void NavigationController::updateReviewCount() {
  // Once a view is built its measurement says which instances need review: those, and the
  // labels still unknown, replace the count of unknown labels alone.
  QTreeWidgetItem* item = currentBrowserItem();
  const auto bundle = context_.currentBundle();
  if (!item || !bundle) return;
  const ReviewCount count = reviewCountOf(*bundle);
  setReviewCell(item, count.review, count.contradicted);
}

void NavigationController::setReviewCell(QTreeWidgetItem* item, int review, int contradicted) {
  // A manual label the measurement contradicts is flagged apart: it is a decision a person made
  // that the data disputes, not just work still to do.
  item->setText(3, !review        ? QString()
                   : contradicted ? QString::fromUtf8("%1 ⚠").arg(review)
                                  : QString::number(review));
  item->setData(3, Qt::UserRole, review);
  item->setData(3, Qt::UserRole + 1, contradicted);
  item->setForeground(
      3, contradicted ? QBrush(QColor(200, 90, 0)) : browser_->palette().brush(QPalette::Text));
  item->setToolTip(
      3, QString("Instances that need review: flagged by the measurement or still unknown") +
             (contradicted ? QString("\n%1 manual label%2 contradicted by the computed visible "
                                     "fraction")
                                 .arg(contradicted)
                                 .arg(contradicted == 1 ? " is" : "s are")
                           : QString()));
  QTreeWidgetItem* scene = item->parent();
  if (!scene) return;
  int sum = 0, sumContradicted = 0;
  for (int c = 0; c < scene->childCount(); ++c) {
    sum += scene->child(c)->data(3, Qt::UserRole).toInt();
    sumContradicted += scene->child(c)->data(3, Qt::UserRole + 1).toInt();
  }
  scene->setText(3, !sum              ? QString()
                    : sumContradicted ? QString::fromUtf8("%1 ⚠").arg(sum)
                                      : QString::number(sum));
  scene->setForeground(
      3, sumContradicted ? QBrush(QColor(200, 90, 0)) : browser_->palette().brush(QPalette::Text));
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
