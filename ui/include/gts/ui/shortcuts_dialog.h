#pragma once
// Help → Keyboard shortcuts: every action that has a key, in a table that scrolls inside a
// dialog no taller than the screen, with a filter box (type "pose" to see the pose keys).
#include <QDialog>
#include <QList>

class QAction;
class QLineEdit;
class QTableWidget;

namespace gts::ui {

class ShortcutsDialog : public QDialog {
  Q_OBJECT
 public:
  ShortcutsDialog(const QList<QAction*>& actions, QWidget* parent);
  QLineEdit* filter() const { return filter_; }
  QTableWidget* table() const { return table_; }
  int visibleRows() const;  // rows the filter leaves

 private:
  void applyFilter(const QString& text);

  QLineEdit* filter_;
  QTableWidget* table_;
};

}  // namespace gts::ui
