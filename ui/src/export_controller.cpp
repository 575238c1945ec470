// File -> Export. The corrected ground truth (the project's corrections applied, visibility
// recomputed on the corrected poses) goes out as Willow / Willow-Vis / Willow-20 and BOP with a
// change summary (gts/export); or the dataset as it is in one other layout.
#include "gts/ui/export_controller.h"

#include <QAction>
#include <QButtonGroup>
#include <QCheckBox>
#include <QComboBox>
#include <QDialog>
#include <QDialogButtonBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLineEdit>
#include <QPushButton>
#include <QRadioButton>

#include "gts/annotate/document.h"
#include "gts/common/error.h"
#include "gts/dataset/dataset.h"
#include "gts/export/export.h"
#include "gts/io/convert.h"
#include "gts/ui/job_manager.h"
#include "gts/ui/window_context.h"
#include "number_text.h"
#include "run_in_background.h"

namespace gts::ui {

ExportController::ExportController(WindowContext& context, QWidget* dialogParent)
    : QObject(dialogParent), context_(context), dialogParent_(dialogParent) {
  exportAction_ = new QAction("&Export…", this);
  exportAction_->setObjectName("actionExport");
  exportAction_->setShortcut(Qt::CTRL | Qt::Key_E);
  exportAction_->setShortcutContext(Qt::ApplicationShortcut);
  connect(exportAction_, &QAction::triggered, this, &ExportController::showDialog);
}

JobPtr ExportController::begin(const QString& refusal, const QString& what) {
  QString why = refusal;
  JobPtr job;
  if (why.isEmpty()) job = context_.jobManager().start(JobKind::Export, what, true, &why);
  if (!job) {
    context_.reportError("Cannot export: " + why);
    Q_EMIT exportFailed(why);
  }
  return job;
}

void ExportController::exportDataset(const QString& format, const QString& folder, bool force) {
  auto dataset = context_.openDatasetPtr();
  const auto progress =
      begin(dataset ? QString() : "open a dataset first", "Exporting to " + folder);
  if (!progress) return;
  runJob<QString>(
      this, &context_.jobManager(), progress,
      [dataset, format, folder, force](Job& progress) {
        std::vector<std::string> notes;
        try {
          notes = convertDataset(*dataset, datasetFormatFromString(format.toStdString()),
                                 folder.toStdString(), WriterOptions{force}, progress);
        } catch (const Cancelled&) {
          throw Error("cancelled (nothing was written to the output folder)");
        }
        QString message = "Exported to " + folder;
        for (const std::string& n : notes)
          message += "; " + QString::fromStdString(n);
        return std::make_shared<QString>(message);
      },
      [this, folder](const Outcome<QString>& result) {
        if (!result.value) {
          context_.reportError("Export failed: " + result.error);
          Q_EMIT exportFailed(result.error);
          return;
        }
        context_.showStatus(*result.value, 8000);
        Q_EMIT exported(folder);
      });
}

void ExportController::exportCorrected(const QString& folder, bool willow, bool bop, bool force) {
  const AnnotationDocument* document = context_.openDocument();
  const auto progress = begin(!document         ? "open a dataset first"
                              : !willow && !bop ? "choose Willow or BOP"
                                                : "",
                              "Exporting the corrected ground truth to " + folder);
  if (!progress) return;
  // The document is the GUI thread's: the worker gets its own copy of the corrections.
  auto doc = std::make_shared<const AnnotationDocument>(*document);
  ExportOptions options;
  options.willow = willow;
  options.bop = bop;
  options.force = force;
  runJob<ExportReport>(
      this, &context_.jobManager(), progress,
      [doc, folder, options](Job& progress) {
        return std::make_shared<ExportReport>(
            gts::exportCorrected(*doc, folder.toStdString(), options, progress));
      },
      [this, folder](const Outcome<ExportReport>& result) {
        if (!result.value) {
          context_.reportError("Export failed: " + result.error +
                               (result.error == "cancelled" ? " (nothing was written)" : ""));
          Q_EMIT exportFailed(result.error);
          return;
        }
        const ChangeCounts& t = result.value->summary.total;
        QString message = QString(
                              "Exported to %1: %2 instances (Vis %3, 20 %4) in %5 s; "
                              "changes in %6")
                              .arg(folder)
                              .arg(t.original)
                              .arg(t.vis)
                              .arg(t.twenty)
                              .arg(decimalText(result.value->seconds, 1))
                              .arg(ExportLayout::kChangesMd);
        for (const std::string& n : result.value->cleanup)
          message += "; " + QString::fromStdString(n);
        context_.showStatus(message, 15000);
        Q_EMIT exported(folder);
      });
}

void ExportController::showDialog() {
  if (!context_.openDatasetPtr()) {
    context_.reportError("Open a dataset first");
    return;
  }
  QDialog dialog(dialogParent_);
  dialog.setWindowTitle("Export");
  auto* form = new QFormLayout(&dialog);
  // What: the corrected label sets (the usual case), or the dataset as it is in another layout.
  auto* corrected = new QRadioButton(
      "Corrected ground truth: the label sets with visibility recomputed, and a change summary",
      &dialog);
  auto* plain = new QRadioButton("The dataset as it is, in one layout", &dialog);
  corrected->setChecked(true);
  auto* kind = new QButtonGroup(&dialog);
  kind->addButton(corrected);
  kind->addButton(plain);
  form->addRow(corrected);
  auto* willow = new QCheckBox(
      "Willow / TUW: willow/, willow-vis/ (fully occluded removed), "
      "willow-20/ (at least 20 % visible)",
      &dialog);
  auto* bop = new QCheckBox("BOP: bop/ with scene_gt, scene_gt_info, masks", &dialog);
  willow->setChecked(true);
  bop->setChecked(true);
  form->addRow("", willow);
  form->addRow("", bop);
  form->addRow(plain);
  auto* format = new QComboBox(&dialog);
  format->addItem("BOP (models, scene_gt, scene_gt_info, masks)", "bop");
  format->addItem("Willow / TUW layout (annotations, occlusion files)", "willow");
  form->addRow("Format", format);
  const auto sync = [=] {
    willow->setEnabled(corrected->isChecked());
    bop->setEnabled(corrected->isChecked());
    format->setEnabled(plain->isChecked());
  };
  connect(corrected, &QRadioButton::toggled, &dialog, sync);
  sync();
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
  if (corrected->isChecked())
    exportCorrected(folder->text(), willow->isChecked(), bop->isChecked(), force->isChecked());
  else
    exportDataset(format->currentData().toString(), folder->text(), force->isChecked());
}

}  // namespace gts::ui
