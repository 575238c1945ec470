// Main window: File -> Export, writing the open dataset in another layout off the GUI thread
// with progress and Cancel. The source dataset is never written (convertDataset refuses an output
// inside it).
#include <QCheckBox>
#include <QComboBox>
#include <QDialog>
#include <QDialogButtonBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLineEdit>
#include <QProgressBar>
#include <QPushButton>
#include <QStatusBar>

#include "gts/common/error.h"
#include "gts/dataset/dataset.h"
#include "gts/io/convert.h"
#include "gts/ui/gui_progress.h"
#include "gts/ui/main_window.h"
#include "run_in_background.h"

namespace gts::ui {

void MainWindow::exportDataset(const QString& format, const QString& folder, bool force) {
  if (!dataset_ || exporting_) {
    const QString why = dataset_ ? "an export is already running" : "open a dataset first";
    reportError("Cannot export: " + why);
    Q_EMIT exportFailed(why);
    return;
  }
  exporting_ = true;
  auto token = std::make_shared<CancelToken>();
  cancelToken_ = token;
  auto progress = std::make_shared<GuiProgress>(progress_, token);
  setBusy("Exporting to " + folder + " …", true);
  auto dataset = dataset_;
  runInBackground<QString>(
      this,
      [dataset, format, folder, force, progress] {
        try {
          convertDataset(*dataset, datasetFormatFromString(format.toStdString()),
                         folder.toStdString(), WriterOptions{force}, *progress);
        } catch (const Cancelled&) {
          throw Error("cancelled (the output folder is incomplete)");
        }
        return std::make_shared<QString>(folder);
      },
      [this, folder](const Outcome<QString>& result) {
        exporting_ = false;
        setIdle();
        if (!result.value) {
          reportError("Export failed: " + result.error);
          Q_EMIT exportFailed(result.error);
          return;
        }
        statusBar()->showMessage("Exported to " + folder, 8000);
        Q_EMIT exported(folder);
      });
}

void MainWindow::showExportDialog() {
  if (!dataset_) {
    reportError("Open a dataset first");
    return;
  }
  QDialog dialog(this);
  dialog.setWindowTitle("Export dataset");
  auto* form = new QFormLayout(&dialog);
  auto* format = new QComboBox(&dialog);
  format->addItem("BOP (models, scene_gt, scene_gt_info, masks)", "bop");
  format->addItem("Willow / TUW layout (annotations, occlusion files)", "willow");
  form->addRow("Format", format);
  auto* folder = new QLineEdit(&dialog);
  auto* browse = new QPushButton("Browse…", &dialog);
  auto* row = new QHBoxLayout;
  row->addWidget(folder, 1);
  row->addWidget(browse);
  form->addRow("Output folder", row);
  auto* force = new QCheckBox("Replace the content of a non-empty folder", &dialog);
  form->addRow(force);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, &dialog);
  buttons->button(QDialogButtonBox::Ok)->setText("Export");
  form->addRow(buttons);
  connect(browse, &QPushButton::clicked, &dialog, [&] {
    const QString dir = QFileDialog::getExistingDirectory(&dialog, "Export to folder");
    if (!dir.isEmpty()) folder->setText(dir);
  });
  connect(buttons, &QDialogButtonBox::accepted, &dialog, &QDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, &dialog, &QDialog::reject);
  if (dialog.exec() != QDialog::Accepted || folder->text().isEmpty()) return;
  exportDataset(format->currentData().toString(), folder->text(), force->isChecked());
}

}  // namespace gts::ui
