#include "gts/ui/instance_table.h"

#include <QScrollBar>

#include <QComboBox>
#include <QHeaderView>
#include <QItemSelectionModel>
#include <QSortFilterProxyModel>
#include <QStandardItemModel>
#include <QStyledItemDelegate>

#include "gts/dataset/dataset.h"
#include "gts/ui/object_palette.h"
#include "label_text.h"
#include "number_text.h"

namespace gts::ui {

namespace {
constexpr VisibilityLabel kEditableLabels[] = {VisibilityLabel::Visible, VisibilityLabel::Partial,
                                               VisibilityLabel::FullyOccluded,
                                               VisibilityLabel::Ignore};

// The Label column's editor: the four labels keys 1-4 set, in that order.
class LabelDelegate : public QStyledItemDelegate {
 public:
  using QStyledItemDelegate::QStyledItemDelegate;
  QWidget* createEditor(QWidget* parent, const QStyleOptionViewItem&,
                        const QModelIndex&) const override {
    auto* combo = new QComboBox(parent);
    combo->setObjectName("labelEditor");
    for (VisibilityLabel l : kEditableLabels)
      combo->addItem(labelText(l), int(l));
    combo->addItem(labelText(VisibilityLabel::Unknown), int(VisibilityLabel::Unknown));
    // "unknown" is shown for labels not yet set, but cannot be chosen.
    qobject_cast<QStandardItemModel*>(combo->model())->item(combo->count() - 1)->setEnabled(false);
    // A choice is an edit: commit it at once instead of waiting for the editor to lose focus.
    connect(combo, QOverload<int>::of(&QComboBox::activated), this, [this, combo] {
      auto* self = const_cast<LabelDelegate*>(this);
      Q_EMIT self->commitData(combo);
      Q_EMIT self->closeEditor(combo);
    });
    return combo;
  }
  void setEditorData(QWidget* editor, const QModelIndex& index) const override {
    auto* combo = static_cast<QComboBox*>(editor);
    const int at = combo->findData(index.data(Qt::EditRole));
    combo->setCurrentIndex(at < 0 ? 0 : at);
  }
  void setModelData(QWidget* editor, QAbstractItemModel* model,
                    const QModelIndex& index) const override {
    model->setData(index, static_cast<QComboBox*>(editor)->currentData(), Qt::EditRole);
  }
};

// The occluder-aware fraction at each sensitivity delta, as "5 mm: 41.2 %" lines.
QString sensitivityTooltip(const InstanceVisibility& v) {
  QStringList lines;
  for (const DeltaCounts& d : v.sensitivity)
    lines << QString("δ = %1 mm: %2 % visible (BOP rule %3 %)")
                 .arg(decimalText(d.delta * 1000, 0))
                 .arg(decimalText(d.occluderAwareFraction * 100, 1))
                 .arg(decimalText(d.bopFraction * 100, 1));
  return lines.join("\n");
}

// How far the fraction moves across the deltas (max - min), or -1 when not computed.
double sensitivitySpread(const InstanceVisibility& v) {
  if (v.sensitivity.empty()) return -1.0;
  double lo = 1.0, hi = 0.0;
  for (const DeltaCounts& d : v.sensitivity) {
    lo = std::min(lo, d.occluderAwareFraction);
    hi = std::max(hi, d.occluderAwareFraction);
  }
  return hi - lo;
}
}  // namespace

InstanceTableModel::InstanceTableModel(QObject* parent) : QAbstractTableModel(parent) {}

void InstanceTableModel::setBundle(std::shared_ptr<const ViewBundle> bundle,
                                   std::shared_ptr<const Dataset> dataset) {
  beginResetModel();
  bundle_ = std::move(bundle);
  dataset_ = std::move(dataset);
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
      return "Computed";
    case Sensitivity:
      return "δ spread";
    case Provenance:
      return "Source";
    case Edited:
      return "Edited";
  }
  return {};
}

Qt::ItemFlags InstanceTableModel::flags(const QModelIndex& index) const {
  Qt::ItemFlags f = QAbstractTableModel::flags(index);
  if (index.isValid() && index.column() == Label) f |= Qt::ItemIsEditable;
  return f;
}

bool InstanceTableModel::setData(const QModelIndex& index, const QVariant& value, int role) {
  if (!bundle_ || !index.isValid() || index.column() != Label || role != Qt::EditRole) return false;
  // An editor closed without a choice (focus moved away) hands back the label as it was: no
  // edit, so a Source or Auto label does not silently become Manual.
  if (value.toInt() == int(bundle_->view->instances[index.row()].label)) return false;
  Q_EMIT labelEdited(index.row(), value.toInt());
  return true;
}

QVariant InstanceTableModel::data(const QModelIndex& index, int role) const {
  if (!bundle_ || !index.isValid()) return {};
  const GtInstance& g = bundle_->view->instances[index.row()];
  const ObjectModel* m = dataset_ ? dataset_->model(g.objectId) : nullptr;
  const bool haveRendered = bundle_->visibility &&
                            index.row() < int(bundle_->visibility->instances.size()) &&
                            bundle_->visibility->instances[index.row()].bop.pxCountAll > 0;
  if (role == Qt::EditRole && index.column() == Label) return int(g.label);
  const std::size_t row = std::size_t(index.row());
  const bool haveAuto = row < bundle_->autoFraction.size() && bundle_->autoFraction[row] >= 0;
  const double spread =
      haveRendered ? sensitivitySpread(bundle_->visibility->instances[row]) : -1.0;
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
        return haveAuto ? bundle_->autoFraction[row] : -1.0;
      case Sensitivity:
        return spread;
      default:
        return data(index, Qt::DisplayRole);
    }
  }
  if (role == Qt::DecorationRole && index.column() == Object) return objectColor(g.objectId);
  if (role == Qt::ToolTipRole && index.column() == Rendered && haveRendered) {
    const auto& v = bundle_->visibility->instances[index.row()];
    return QString(
               "Occluder-aware rule (drives the automatic label): %1 %\nBOP rule: %2 of %3 "
               "pixels visible (%4 %)")
        .arg(decimalText(v.occluderAwareFraction * 100.0, 1))
        .arg(v.bop.pxCountVisib)
        .arg(v.bop.pxCountAll)
        .arg(decimalText(v.bop.visibFract * 100.0, 1));
  }
  if (role == Qt::ToolTipRole && index.column() == Sensitivity && haveRendered)
    return sensitivityTooltip(bundle_->visibility->instances[row]);
  const bool review =
      index.row() < int(bundle_->needsReview.size()) && bundle_->needsReview[index.row()];
  if (role == Qt::ToolTipRole && index.column() == Label && review)
    return "needs review: " + QString::fromStdString(bundle_->reviewReason[index.row()]);
  if (role == Qt::ForegroundRole && index.column() == Label && review) return QColor(230, 140, 0);
  if (role == Qt::TextAlignmentRole &&
      (index.column() == Fraction || index.column() == Rendered || index.column() == Sensitivity))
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
      // A compact flag keeps the column narrow: ⚠ the label contradicts the measurement,
      // ⚑ the measurement asks for a look (the tooltip says why).
      if (!review) return labelText(g.label);
      return labelText(g.label) + (std::size_t(index.row()) < bundle_->contradicted.size() &&
                                           bundle_->contradicted[std::size_t(index.row())]
                                       ? QString::fromUtf8("  ⚠")
                                       : QString::fromUtf8("  ⚑"));
    case Fraction:
      return g.visibleFraction ? QString("%1 %").arg(decimalText(*g.visibleFraction * 100.0, 1))
                               : QString("—");
    case Rendered:
      return haveAuto ? QString("%1 %").arg(decimalText(bundle_->autoFraction[row] * 100.0, 1))
                      : QString("—");
    case Sensitivity:
      return spread >= 0 ? QString("±%1 %").arg(decimalText(spread * 50.0, 1)) : QString("—");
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
  setEditTriggers(QAbstractItemView::DoubleClicked | QAbstractItemView::EditKeyPressed);
  setItemDelegateForColumn(InstanceTableModel::Label, new LabelDelegate(this));
  connect(model_, &InstanceTableModel::labelEdited, this,
          [this](int row, int label) { Q_EMIT labelEdited(row, VisibilityLabel(label)); });
  verticalHeader()->setVisible(false);
  horizontalHeader()->setStretchLastSection(true);
  setAlternatingRowColors(true);
  connect(selectionModel(), &QItemSelectionModel::selectionChanged, this, [this] {
    if (!updating_) Q_EMIT instanceSelected(selectedInstance());
  });
}

void InstanceTable::setBundle(std::shared_ptr<const ViewBundle> bundle,
                              std::shared_ptr<const Dataset> dataset) {
  updating_ = true;
  model_->setBundle(std::move(bundle), std::move(dataset));
  resizeColumnsToContents();
  updating_ = false;
}

int InstanceTable::widthShowing(int column) const {
  int width = 2 * frameWidth() + verticalScrollBar()->sizeHint().width();
  for (int c = 0; c <= column && c < model_->columnCount(); ++c)
    if (!isColumnHidden(c)) width += columnWidth(c);
  return width;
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
