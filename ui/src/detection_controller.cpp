#include "gts/ui/detection_controller.h"

#include <QAction>
#include <QFileDialog>
#include <QInputDialog>
#include <QMenu>

#include "gts/dataset/hypothesis.h"
#include "gts/io/bop_results.h"
#include "gts/ui/job_manager.h"
#include "gts/ui/window_context.h"
#include "run_in_background.h"

namespace gts::ui {

DetectionController::DetectionController(WindowContext& context, QWidget* dialogParent)
    : QObject(dialogParent), context_(context), dialogParent_(dialogParent) {}

void DetectionController::addActions(QMenu* menu) {
  QAction* import = menu->addAction("&Import results (BOP CSV)…");
  import->setObjectName("actionImportResults");
  import->setShortcut(Qt::CTRL | Qt::Key_I);
  import->setShortcutContext(Qt::ApplicationShortcut);
  connect(import, &QAction::triggered, this, [this] {
    const QString file = QFileDialog::getOpenFileName(dialogParent_, "Import detection results", {},
                                                      "BOP results (*.csv);;All files (*)");
    if (!file.isEmpty()) importResults(file);
  });
  QAction* threshold = menu->addAction("Score &threshold…");
  threshold->setObjectName("actionScoreThreshold");
  connect(threshold, &QAction::triggered, this, [this] {
    bool ok = false;
    const double t = QInputDialog::getDouble(
        dialogParent_, "Score threshold", "Hypotheses scoring below are dimmed and not counted:",
        scoreThreshold_ < -1e299 ? 0.0 : scoreThreshold_, -1e9, 1e9, 4, &ok);
    if (ok) setScoreThreshold(t);
  });
  QAction* clearAll = menu->addAction("&Clear hypotheses");
  clearAll->setObjectName("actionClearHypotheses");
  connect(clearAll, &QAction::triggered, this, [this] {
    clear();
    Q_EMIT resultsChanged();
  });
}

void DetectionController::importResults(const QString& file) {
  // A newer import supersedes this one (JobManager): only the newest file's results land.
  const JobPtr job = context_.jobManager().start(JobKind::Import, "Importing " + file, false);
  runJob<HypothesisSet>(
      this, &context_.jobManager(), job,
      [file](Job&) {
        return std::make_shared<HypothesisSet>(readBopResults(file.toStdString()).hypotheses);
      },
      [this, file](const Outcome<HypothesisSet>& result) {
        if (!result.value) {
          context_.reportError("Cannot import results: " + result.error);
          Q_EMIT importFailed(result.error);
          return;
        }
        hypotheses_ = result.value;
        resultFiles_ = QStringList{file};
        context_.showStatus(
            QString("Imported %1 hypotheses from %2").arg(hypotheses_->size()).arg(file), 8000);
        Q_EMIT resultsChanged();
        Q_EMIT hypothesesImported(int(hypotheses_->size()));
      });
}

void DetectionController::setScoreThreshold(double minScore) {
  scoreThreshold_ = minScore;
  Q_EMIT resultsChanged();
}

void DetectionController::clear() {
  hypotheses_.reset();
  resultFiles_.clear();
}

}  // namespace gts::ui
