// Detection -> Train models…: the detector's models from the open dataset, as a background job.
#include <QCryptographicHash>
#include <QDir>
#include <QFileInfo>
#include <QStandardPaths>
#include <filesystem>

#include "detection_state.h"
#include "gts/dataset/dataset.h"
#include "gts/detect/training.h"
#include "gts/ui/detection_controller.h"
#include "gts/ui/job_manager.h"
#include "gts/ui/window_context.h"
#include "run_in_background.h"

namespace gts::ui {

QString DetectionController::defaultModelsFolder() const {
  const auto dataset = context_.openDatasetPtr();
  if (!dataset) return {};
  const QString root = QString::fromStdString(dataset->root().string());
  // Named after the dataset, told apart from another dataset of the same name by its path.
  const QString tag =
      QString::fromLatin1(QCryptographicHash::hash(QFileInfo(root).absoluteFilePath().toUtf8(),
                                                   QCryptographicHash::Sha1)
                              .toHex()
                              .left(10));
  return QStandardPaths::writableLocation(QStandardPaths::CacheLocation) + "/models/" +
         QFileInfo(root).fileName() + "-" + tag;
}

QString DetectionController::modelsFolder() const {
  return modelsFolder_.isEmpty() ? defaultModelsFolder() : modelsFolder_;
}

void DetectionController::setModelsFolder(const QString& folder) {
  if (folder == modelsFolder_) return;
  modelsFolder_ = folder;
  detector_.reset();  // built from the old folder's models
}

namespace {
struct Trained {
  int objects = 0, views = 0;
  QStringList notes;
};
}  // namespace

void DetectionController::trainModels(const QString& folder) {
  const std::shared_ptr<Dataset> dataset = context_.openDatasetPtr();
  if (!dataset) {
    context_.reportError("Nothing to train from: open a dataset first");
    Q_EMIT trainFailed("no dataset");
    return;
  }
  try {
    detect::requireOutsideDataset(folder.toStdString(), dataset->root());
  } catch (const std::exception& e) {
    context_.reportError("Cannot train there: " + QString::fromUtf8(e.what()));
    Q_EMIT trainFailed(QString::fromUtf8(e.what()));
    return;
  }
  // Models replace models; anything else in a folder is the user's and stays.
  const QDir dir(folder);
  const bool holdsModels = QFileInfo::exists(dir.filePath("models.json"));
  if (dir.exists() && !dir.isEmpty() && !holdsModels) {
    const QString why = folder + " is not empty and holds no models; pick an empty folder";
    context_.reportError("Cannot train there: " + why);
    Q_EMIT trainFailed(why);
    return;
  }
  QString refusal;
  const JobPtr job =
      context_.jobManager().start(JobKind::Train, "Training models into " + folder, true, &refusal);
  if (!job) {
    context_.reportError("Cannot train now: " + refusal);
    Q_EMIT trainFailed(refusal);
    return;
  }
  runJob<Trained>(
      this, &context_.jobManager(), job,
      [dataset, folder](Job& progress) {
        detect::TrainingRun run = detect::trainModels(*dataset, {}, progress);
        progress.throwIfCancelled();
        // Staged beside the folder and renamed in once complete: old models stay until then.
        detect::writeModelSet(run.models, folder.toStdString(), true);
        auto out = std::make_shared<Trained>();
        out->objects = int(run.models.objects.size());
        out->views = run.views;
        for (const std::string& n : run.notes)
          out->notes << QString::fromStdString(n);
        return out;
      },
      [this, folder](const Outcome<Trained>& result) {
        if (!result.value) {
          if (!result.error.startsWith("cancelled"))
            context_.reportError("Cannot train the models: " + result.error);
          else
            context_.showStatus("Training cancelled; the models folder is as it was", 8000);
          Q_EMIT trainFailed(result.error);
          return;
        }
        modelsFolder_ = folder;
        detector_.reset();
        context_.showStatus(QString("Trained %1 objects from %2 views into %3%4")
                                .arg(result.value->objects)
                                .arg(result.value->views)
                                .arg(folder, result.value->notes.isEmpty()
                                                 ? QString()
                                                 : " (" + result.value->notes.join("; ") + ")"),
                            10000);
        Q_EMIT modelsTrained(folder);
      });
}

}  // namespace gts::ui
