#include "gts/ui/shortcuts_dialog.h"

#include <QAction>
#include <QDialogButtonBox>
#include <QGuiApplication>
#include <QHeaderView>
#include <QLineEdit>
#include <QScreen>
#include <QTableWidget>
#include <QVBoxLayout>
#include <algorithm>

namespace gts::ui {

ShortcutsDialog::ShortcutsDialog(const QList<QAction*>& actions, QWidget* parent)
    : QDialog(parent), filter_(new QLineEdit(this)), table_(new QTableWidget(this)) {
  setWindowTitle("Keyboard shortcuts");
  setObjectName("ShortcutsDialog");
  filter_->setPlaceholderText("Filter (a key or a word of the action)");
  filter_->setClearButtonEnabled(true);
  table_->setColumnCount(2);
  table_->setHorizontalHeaderLabels({"Key", "Action"});
  table_->verticalHeader()->setVisible(false);
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->horizontalHeader()->setStretchLastSection(true);
  table_->verticalHeader()->setDefaultSectionSize(table_->fontMetrics().height() + 8);  // compact
  table_->setShowGrid(false);
  table_->setAlternatingRowColors(true);
  for (QAction* a : actions) {
    if (a->shortcut().isEmpty() || a->text().isEmpty()) continue;
    // Every key of the action (Enter has two), as the platform writes them.
    QStringList keys;
    for (const QKeySequence& k : a->shortcuts())
      keys << k.toString(QKeySequence::NativeText);
    const int row = table_->rowCount();
    table_->insertRow(row);
    table_->setItem(row, 0, new QTableWidgetItem(keys.join(", ")));
    table_->setItem(row, 1, new QTableWidgetItem(a->text().remove('&')));
  }
  table_->resizeColumnsToContents();
  connect(filter_, &QLineEdit::textChanged, this, &ShortcutsDialog::applyFilter);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Close, this);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(filter_);
  layout->addWidget(table_, 1);
  layout->addWidget(buttons);
  // As tall as the list needs, but never taller than 80 % of the screen: the table scrolls.
  const QScreen* screen =
      parent && parent->screen() ? parent->screen() : QGuiApplication::primaryScreen();
  const int available = screen ? screen->availableGeometry().height() : 800;
  const int wanted = table_->verticalHeader()->length() + table_->horizontalHeader()->height() +
                     filter_->sizeHint().height() + buttons->sizeHint().height() + 60;
  resize(std::max(480, table_->horizontalHeader()->length() + 60),
         std::min(wanted, int(0.8 * available)));
}

int ShortcutsDialog::visibleRows() const {
  int n = 0;
  for (int r = 0; r < table_->rowCount(); ++r)
    n += !table_->isRowHidden(r);
  return n;
}

void ShortcutsDialog::applyFilter(const QString& text) {
  for (int r = 0; r < table_->rowCount(); ++r) {
    const bool match = text.isEmpty() ||
                       table_->item(r, 0)->text().contains(text, Qt::CaseInsensitive) ||
                       table_->item(r, 1)->text().contains(text, Qt::CaseInsensitive);
    table_->setRowHidden(r, !match);
  }
}

}  // namespace gts::ui
