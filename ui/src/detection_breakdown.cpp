#include "gts/ui/detection_breakdown.h"

#include <QHeaderView>
#include <QLabel>
#include <QTreeWidget>
#include <QVBoxLayout>
#include <cmath>

#include "gts/dataset/dataset.h"
#include "gts/detect/detector.h"
#include "gts/ui/object_palette.h"
#include "gts/ui/view_bundle.h"
#include "number_text.h"

namespace gts::ui {

namespace {
enum Column {
  Rank,
  Object,
  Ransac,
  Sift,
  Color,
  Shape,
  OnSurface,
  Inliers,
  Turn,
  Decision,
  Columns
};

QString ratioText(double r) {
  // The rules compare with the best other candidate that passes the colour check.
  return std::isfinite(r) ? decimalText(r, 2)
                          : QString("∞ (no other candidate passes the colour check)");
}
}  // namespace

DetectionBreakdown::DetectionBreakdown(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  summary_ = new QLabel(this);
  summary_->setObjectName("BreakdownSummary");
  summary_->setWordWrap(true);
  summary_->setTextFormat(Qt::PlainText);
  tree_ = new QTreeWidget(this);
  tree_->setObjectName("BreakdownCandidates");
  tree_->setColumnCount(Columns);
  tree_->setHeaderLabels({"#", "Object", "RANSAC", "SIFT", "Colour", "Shape", "Colour on obj.",
                          "Inliers", "Turn", "Decision"});
  // An object lying on its side shows its print turned: its pose came from descriptors turned
  // as much (features.sift_orientations).
  tree_->headerItem()->setToolTip(
      Turn, "How far the SIFT descriptors whose matches gave this pose were turned (clockwise)");
  tree_->setRootIsDecorated(true);
  tree_->setUniformRowHeights(true);
  tree_->header()->setStretchLastSection(true);
  tree_->setSelectionMode(QAbstractItemView::SingleSelection);
  layout->addWidget(summary_);
  layout->addWidget(tree_, 1);
  connect(tree_, &QTreeWidget::itemSelectionChanged, this, [this] {
    if (cluster_ >= 0) Q_EMIT candidateSelected(cluster_, selectedCandidate());
  });
  show(nullptr, -1);
}

void DetectionBreakdown::show(std::shared_ptr<const ViewBundle> bundle, int hypothesis) {
  const QSignalBlocker block(tree_);
  bundle_ = std::move(bundle);
  tree_->clear();
  cluster_ = -1;
  if (!bundle_ || hypothesis < 0 || hypothesis >= int(bundle_->hypotheses.size())) {
    summary_->setText(bundle_ && bundle_->detections
                          ? QString("Select a hypothesis to see why the detector decided so.")
                          : QString("No detector breakdown: run the detector on this view "
                                    "(Detection menu) to see why each hypothesis was made."));
    return;
  }
  const int c = bundle_->hypotheses[std::size_t(hypothesis)].cluster;
  if (!bundle_->detections || c < 0 || c >= int(bundle_->detections->clusters.size())) {
    summary_->setText("Imported result: the file holds no breakdown of this hypothesis.");
    return;
  }
  cluster_ = c;
  const detect::ClusterResult& r = bundle_->detections->clusters[std::size_t(c)];
  const detect::Cluster& seg = bundle_->detections->segmentation.clusters[std::size_t(c)];
  const detect::RuleDecision& d = r.decision;
  summary_->setText(
      QString("Cluster %1: %2 px, %3 cm high; features SIFT %4, colour %5, shape %6.\n"
              "%7 — %8\nRatio to the best other plausible candidate %9; colour ratio %10; first in "
              "%11 of "
              "4 scores.")
          .arg(c + 1)
          .arg(seg.pixels.size())
          .arg(decimalText(seg.height * 100.0, 1))
          .arg(r.features[0])
          .arg(r.features[1])
          .arg(r.features[2])
          .arg(d.declared ? QString("Declared")
                          : "Rejected (" + QString(detect::toString(d.rule)) + ")")
          .arg(QString::fromStdString(d.reason))
          .arg(ratioText(d.ratio))
          .arg(decimalText(d.colorRatio, 3))
          .arg(d.firstIn));
  for (std::size_t k = 0; k < r.candidates.size(); ++k) {
    const detect::CandidateResult& cand = r.candidates[k];
    auto* item = new QTreeWidgetItem(tree_);
    item->setData(Rank, Qt::UserRole, int(k));
    item->setText(Rank, QString::number(k + 1));
    item->setText(Object, QString::number(cand.objectId));
    item->setData(Object, Qt::DecorationRole, objectColor(cand.objectId));
    item->setText(Ransac, QString::number(cand.ransac));
    item->setText(Sift, QString::number(cand.verification[0]));
    item->setText(Color, QString::number(cand.verification[1]));
    item->setText(Shape, QString::number(cand.verification[2]));
    item->setText(OnSurface, QString::number(cand.colorOnSurface));
    item->setText(Inliers, QString::number(cand.inliers.size()));
    if (std::isfinite(cand.fitExplained)) {
      // Posed by the cluster's shape, not by its descriptors (core resting_fit.h).
      item->setText(Turn, "fit");
      item->setToolTip(Turn, QString("Pose from the cluster's shape (resting on the table): it "
                                     "explains %1 % of the cluster's points; the sensor sees "
                                     "through %2 % of the posed model.")
                                 .arg(decimalText(100 * cand.fitExplained, 1))
                                 .arg(decimalText(100 * cand.fitSeenThrough, 1)));
    } else {
      item->setText(Turn, QString::number(std::lround(cand.siftAngle)) + QString::fromUtf8("°"));
    }
    for (int col = Ransac; col <= Turn; ++col)
      item->setTextAlignment(col, Qt::AlignRight | Qt::AlignVCenter);
    if (int(k) == d.object) {
      item->setText(Decision,
                    d.declared ? "declared" : "rejected: " + QString(detect::toString(d.rule)));
      item->setForeground(Decision, d.declared ? truePositiveColor() : falsePositiveColor());
      QFont bold = item->font(Object);
      bold.setBold(true);
      for (int col = 0; col < Columns; ++col)
        item->setFont(col, bold);
    }
    for (int m = 0; m < detect::kMetafeatures; ++m) {
      // One line across the row: the names are longer than any column.
      auto* meta = new QTreeWidgetItem(item);
      meta->setText(Rank, QString("%1 = %2")
                              .arg(QString::fromLatin1(detect::metafeatureName(m)))
                              .arg(generalText(cand.metafeatures[std::size_t(m)], 4)));
      meta->setData(Rank, Qt::UserRole, int(k));
      meta->setData(Rank, Qt::UserRole + 1, cand.metafeatures[std::size_t(m)]);
    }
  }
  for (int i = 0; i < tree_->topLevelItemCount(); ++i)
    for (int m = 0; m < tree_->topLevelItem(i)->childCount(); ++m)
      tree_->topLevelItem(i)->child(m)->setFirstColumnSpanned(true);
  for (int col = 0; col < Columns - 1; ++col)
    tree_->resizeColumnToContents(col);
}

std::shared_ptr<const CandidateOverlay> candidateOverlay(const ViewBundle& bundle,
                                                         const Dataset& dataset, int cluster,
                                                         int candidate) {
  if (!bundle.detections || cluster < 0 || cluster >= int(bundle.detections->clusters.size()))
    return nullptr;
  const detect::ClusterResult& r = bundle.detections->clusters[std::size_t(cluster)];
  if (candidate < 0 || candidate >= int(r.candidates.size())) return nullptr;
  const detect::CandidateResult& c = r.candidates[std::size_t(candidate)];
  auto out = std::make_shared<CandidateOverlay>();
  out->objectId = c.objectId;
  out->pose = c.pose;
  try {
    if (const ObjectModel* m = dataset.model(c.objectId); m && !m->meshFile.empty())
      out->mesh = dataset.mesh(c.objectId);
  } catch (const std::exception&) {
    // Without its mesh the candidate still shows its inliers.
  }
  for (const detect::Correspondence& x : c.inliers) {
    out->pixels.push_back(x.pixel);
    out->testPoints.push_back(x.test.cast<double>());
    out->modelPoints.push_back(c.ransacPose * x.model.cast<double>());
  }
  return out;
}

int DetectionBreakdown::selectedCandidate() const {
  const auto items = tree_->selectedItems();
  return items.isEmpty() ? -1 : items.front()->data(Rank, Qt::UserRole).toInt();
}

void DetectionBreakdown::selectCandidate(int candidate) {
  tree_->clearSelection();
  if (candidate >= 0 && candidate < tree_->topLevelItemCount())
    tree_->topLevelItem(candidate)->setSelected(true);
  else if (cluster_ >= 0)
    Q_EMIT candidateSelected(cluster_, -1);
}

}  // namespace gts::ui
