#pragma once
// The Instances dock's table: the current view's ground-truth instances with object, visibility
// label, visible fraction (from the dataset and as rendered now), provenance and an edited
// marker. Sortable; the selection is mapped back to instance indices of the view.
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
  enum Column { Index, Object, Label, Fraction, Rendered, Provenance, Edited, ColumnCount };
  explicit InstanceTableModel(QObject* parent = nullptr);
  void setBundle(std::shared_ptr<const ViewBundle> bundle, const Dataset* dataset);

  int rowCount(const QModelIndex& parent = {}) const override;
  int columnCount(const QModelIndex& parent = {}) const override;
  QVariant data(const QModelIndex& index, int role) const override;
  QVariant headerData(int section, Qt::Orientation o, int role) const override;

 private:
  std::shared_ptr<const ViewBundle> bundle_;
  const Dataset* dataset_ = nullptr;
};

class InstanceTable : public QTableView {
  Q_OBJECT
 public:
  explicit InstanceTable(QWidget* parent = nullptr);
  void setBundle(std::shared_ptr<const ViewBundle> bundle, const Dataset* dataset);
  // Selects the row of instance `index` (-1 clears) without emitting instanceSelected.
  void selectInstance(int index);
  int selectedInstance() const;
  InstanceTableModel* tableModel() const { return model_; }

 Q_SIGNALS:
  void instanceSelected(int index);

 private:
  InstanceTableModel* model_;
  QSortFilterProxyModel* proxy_;
  bool updating_ = false;
};

}  // namespace ui
}  // namespace gts
