#include "gts/ui/instance_table.h"

#include <QHeaderView>
#include <QItemSelectionModel>
#include <QSortFilterProxyModel>

#include "gts/dataset/dataset.h"
#include "gts/ui/object_palette.h"

namespace gts::ui {

namespace {
QString labelText(VisibilityLabel l) {
  switch (l) {
    case VisibilityLabel::Visible:
      return "visible";
    case VisibilityLabel::Partial:
      return "partly visible";
    case VisibilityLabel::FullyOccluded:
      return "fully occluded";
    case VisibilityLabel::Ignore:
      return "ignore";
    case VisibilityLabel::Unknown:
      break;
  }
  return "unknown";
}
}  // namespace

InstanceTableModel::InstanceTableModel(QObject* parent) : QAbstractTableModel(parent) {}

void InstanceTableModel::setBundle(std::shared_ptr<const ViewBundle> bundle,
                                   const Dataset* dataset) {
  beginResetModel();
  bundle_ = std::move(bundle);
  dataset_ = dataset;
  endResetModel();
}

int InstanceTableModel::rowCount(const QModelIndex& parent) const {
  if (parent.isValid() || !bundle_ || !bundle_->view) return 0;
  return int(bundle_->view->instances.size());
}

int InstanceTableModel::columnCount(const QModelIndex& parent) const {
  return parent.isValid() ? 0 : ColumnCount;
}

QVariant InstanceTableModel::headerData(int section, Qt::Orientation o, int role) const {
  if (o != Qt::Horizontal || role != Qt::DisplayRole) return {};
  switch (section) {
    case Index:
      return "#";
    case Object:
      return "Object";
    case Label:
      return "Label";
    case Fraction:
      return "Visible";
    case Rendered:
      return "Rendered";
    case Provenance:
      return "Source";
    case Edited:
      return "Edited";
  }
  return {};
}

QVariant InstanceTableModel::data(const QModelIndex& index, int role) const {
  if (!bundle_ || !index.isValid()) return {};
  const GtInstance& g = bundle_->view->instances[index.row()];
  const ObjectModel* m = dataset_ ? dataset_->model(g.objectId) : nullptr;
  const bool haveRendered = bundle_->visibility &&
                            index.row() < int(bundle_->visibility->instances.size()) &&
                            bundle_->visibility->instances[index.row()].bop.pxCountAll > 0;
  // Sorting uses Qt::UserRole: numbers sort as numbers.
  if (role == Qt::UserRole) {
    switch (index.column()) {
      case Index:
        return index.row();
      case Object:
        return g.objectId;
      case Label:
        return int(g.label);
      case Fraction:
        return g.visibleFraction ? *g.visibleFraction : -1.0;
      case Rendered:
        return haveRendered ? bundle_->visibility->instances[index.row()].bop.visibFract : -1.0;
      default:
        return data(index, Qt::DisplayRole);
    }
  }
  if (role == Qt::DecorationRole && index.column() == Object) return objectColor(g.objectId);
  if (role == Qt::ToolTipRole && index.column() == Rendered && haveRendered) {
    const auto& v = bundle_->visibility->instances[index.row()];
    return QString("BOP rule: %1 of %2 pixels visible; occluder-aware: %3 %")
        .arg(v.bop.pxCountVisib)
        .arg(v.bop.pxCountAll)
        .arg(v.occluderAwareFraction * 100.0, 0, 'f', 1);
  }
  const bool review =
      index.row() < int(bundle_->needsReview.size()) && bundle_->needsReview[index.row()];
  if (role == Qt::ToolTipRole && index.column() == Label && review)
    return "needs review: " + QString::fromStdString(bundle_->reviewReason[index.row()]);
  if (role == Qt::ForegroundRole && index.column() == Label && review) return QColor(230, 140, 0);
  if (role == Qt::TextAlignmentRole && (index.column() == Fraction || index.column() == Rendered))
    return int(Qt::AlignRight | Qt::AlignVCenter);
  if (role != Qt::DisplayRole) return {};
  switch (index.column()) {
    case Index:
      return index.row();
    case Object:
      return m && !m->name.empty()
                 ? QString("%1  %2").arg(g.objectId).arg(QString::fromStdString(m->name))
                 : QString::number(g.objectId);
    case Label:
      return review ? labelText(g.label) + "  (review)" : labelText(g.label);
    case Fraction:
      return g.visibleFraction ? QString("%1 %").arg(*g.visibleFraction * 100.0, 0, 'f', 1)
                               : QString("—");
    case Rendered:
      return haveRendered ? QString("%1 %").arg(
                                bundle_->visibility->instances[index.row()].bop.visibFract * 100.0,
                                0, 'f', 1)
                          : QString("—");
    case Provenance:
      return QString(toString(g.provenance));
    case Edited:
      return index.row() < int(bundle_->edited.size()) && bundle_->edited[index.row()]
                 ? QString("edited")
                 : QString();
  }
  return {};
}

InstanceTable::InstanceTable(QWidget* parent) : QTableView(parent) {
  model_ = new InstanceTableModel(this);
  proxy_ = new QSortFilterProxyModel(this);
  proxy_->setSourceModel(model_);
  proxy_->setSortRole(Qt::UserRole);
  setModel(proxy_);
  setSortingEnabled(true);
  sortByColumn(InstanceTableModel::Index, Qt::AscendingOrder);
  setSelectionBehavior(QAbstractItemView::SelectRows);
  setSelectionMode(QAbstractItemView::SingleSelection);
  setEditTriggers(QAbstractItemView::NoEditTriggers);
  verticalHeader()->setVisible(false);
  horizontalHeader()->setStretchLastSection(true);
  setAlternatingRowColors(true);
  connect(selectionModel(), &QItemSelectionModel::selectionChanged, this, [this] {
    if (!updating_) Q_EMIT instanceSelected(selectedInstance());
  });
}

void InstanceTable::setBundle(std::shared_ptr<const ViewBundle> bundle, const Dataset* dataset) {
  updating_ = true;
  model_->setBundle(std::move(bundle), dataset);
  resizeColumnsToContents();
  updating_ = false;
}

void InstanceTable::selectInstance(int index) {
  updating_ = true;
  if (index < 0 || index >= model_->rowCount()) {
    clearSelection();
  } else {
    const QModelIndex row = proxy_->mapFromSource(model_->index(index, 0));
    selectionModel()->select(row, QItemSelectionModel::ClearAndSelect | QItemSelectionModel::Rows);
    scrollTo(row);
  }
  updating_ = false;
}

int InstanceTable::selectedInstance() const {
  const auto rows = selectionModel()->selectedRows();
  if (rows.isEmpty()) return -1;
  return proxy_->mapToSource(rows.front()).row();
}

}  // namespace gts::ui
