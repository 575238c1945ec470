#pragma once
// The Instances dock's table: the current view's ground-truth instances with object, visibility
// label, visible fraction (from the labels, and as the rendering computes it now), how much that
// fraction moves across the sensitivity deltas, provenance and an edited marker. Sortable; the
// selection is mapped back to instance indices of the view. The label is edited in place with a
// combo box (double-click, or F2); the table does not change the label itself but emits
// labelEdited for the window to run as an undoable edit.
#include <QAbstractTableModel>
#include <QTableView>
#include <memory>

#include "gts/ui/view_bundle.h"

class QSortFilterProxyModel;

namespace gts {
class Dataset;
namespace ui {

class InstanceTableModel : public QAbstractTableModel {
  Q_OBJECT
 public:
  enum Column {
    Index,
    Object,
    Label,
    Fraction,
    Rendered,
    Sensitivity,
    Provenance,
    Edited,
    ColumnCount
  };
  explicit InstanceTableModel(QObject* parent = nullptr);
  void setBundle(std::shared_ptr<const ViewBundle> bundle, std::shared_ptr<const Dataset> dataset);

  int rowCount(const QModelIndex& parent = {}) const override;
  int columnCount(const QModelIndex& parent = {}) const override;
  QVariant data(const QModelIndex& index, int role) const override;
  QVariant headerData(int section, Qt::Orientation o, int role) const override;
  Qt::ItemFlags flags(const QModelIndex& index) const override;
  // A label chosen in the editor: emits labelEdited, the bundle stays as it is.
  bool setData(const QModelIndex& index, const QVariant& value, int role) override;

 Q_SIGNALS:
  void labelEdited(int instance, int label);  // label: a VisibilityLabel

 private:
  std::shared_ptr<const ViewBundle> bundle_;
  // Shared, not borrowed: the rows of the view shown paint until the next view replaces them,
  // which may be after the window has opened another dataset and let this one go.
  std::shared_ptr<const Dataset> dataset_;
};

class InstanceTable : public QTableView {
  Q_OBJECT
 public:
  explicit InstanceTable(QWidget* parent = nullptr);
  void setBundle(std::shared_ptr<const ViewBundle> bundle, std::shared_ptr<const Dataset> dataset);
  // Selects the row of instance `index` (-1 clears) without emitting instanceSelected.
  void selectInstance(int index);
  int selectedInstance() const;
  InstanceTableModel* tableModel() const { return model_; }
  // The width (frame and scroll bar included) that shows every column up to and including
  // `column` whole, at the columns' present widths.
  int widthShowing(int column) const;

 Q_SIGNALS:
  void instanceSelected(int index);
  void labelEdited(int index, VisibilityLabel label);

 private:
  InstanceTableModel* model_;
  QSortFilterProxyModel* proxy_;
  bool updating_ = false;
};

}  // namespace ui
}  // namespace gts
