// The Detection menu, results files (import, save, with the project) and the threshold.
#include "gts/ui/detection_controller.h"

#include <QAction>
#include <QActionGroup>
#include <QDir>
#include <QFileDialog>
#include <QFileInfo>
#include <QInputDialog>
#include <QMenu>
#include <QTimer>
#include <filesystem>
#include <tuple>

#include "detection_state.h"
#include "gts/dataset/hypothesis.h"
#include "gts/detect/blend.h"
#include "gts/detect/breakdown.h"
#include "gts/detect/global_verify.h"
#include "gts/io/bop_results.h"
#include "gts/ui/job_manager.h"
#include "gts/ui/window_context.h"
#include "run_in_background.h"

namespace gts::ui {

DetectionController::DetectionController(WindowContext& context, QWidget* dialogParent)
    : QObject(dialogParent), context_(context), dialogParent_(dialogParent) {
  drainTimer_ = new QTimer(this);
  // Finished views land in batches: often enough to watch them arrive, seldom enough that the
  // view and the scores are not rebuilt for every one of a fast run.
  drainTimer_->setInterval(150);
  connect(drainTimer_, &QTimer::timeout, this, &DetectionController::drainInbox);
  connect(&context_.jobManager(), &JobManager::cancelRequested, this,
          &DetectionController::endCancelledRun);
}

DetectionController::~DetectionController() = default;

void DetectionController::addActions(QMenu* menu) {
  auto add = [&](const char* name, const QString& text, auto slot) {
    QAction* a = menu->addAction(text);
    a->setObjectName(name);
    connect(a, &QAction::triggered, this, slot);
    actions_[name] = a;
    return a;
  };
  add("actionTrainModels", "&Train models…", [this] {
    // The dialog picks existing folders only: without this it opened in the working directory
    // with the cache folder's bare name typed in, and Choose stayed disabled.
    if (modelsFolder() == defaultModelsFolder() && !modelsFolder().isEmpty())
      QDir().mkpath(modelsFolder());
    const QString folder = QFileDialog::getExistingDirectory(
        dialogParent_, "Train models into (the dataset's cache folder by default)", modelsFolder());
    if (!folder.isEmpty()) trainModels(folder);
  });
  menu->addSeparator();
  add("actionDetectView", "Run on this &view", [this] {
    runDetection(Scope::View);
  })->setShortcut(Qt::Key_F5);  // Ctrl+D is a fine pose nudge
  add("actionDetectScene", "Run on this &scene", [this] {
    runDetection(Scope::Scene);
  })->setShortcut(Qt::SHIFT | Qt::Key_F5);
  add("actionDetectDataset", "Run on the &whole dataset", [this] { runDetection(Scope::Dataset); });
  add("actionCancelDetection", "&Cancel detection", [this] { cancelDetection(); });
  QMenu* methods = menu->addMenu("&Method");
  methods->setObjectName("menuDetectionMethod");
  auto* group = new QActionGroup(methods);
  for (const auto& [name, text, m] :
       {std::tuple{"actionMethodNone", "&No blending (the hand-set rules)",
                   detect::BlendMethod::None},
        std::tuple{"actionMethodBlending", "&Blending", detect::BlendMethod::Scores},
        std::tuple{"actionMethodBlendingMf", "Blending + &metafeatures",
                   detect::BlendMethod::ScoresAndMetafeatures}}) {
    QAction* a = methods->addAction(text);
    a->setObjectName(name);
    a->setCheckable(true);
    a->setChecked(m == method_);
    group->addAction(a);
    const detect::BlendMethod chosen = m;
    connect(a, &QAction::triggered, this, [this, chosen] { setMethod(chosen); });
    actions_[name] = a;
  }
  QMenu* verification = menu->addMenu("&Verification");
  verification->setObjectName("menuDetectionVerification");
  auto* verifyGroup = new QActionGroup(verification);
  for (const auto& [name, text, v, physics] :
       {std::tuple{"actionVerifyNone", "&None (each cluster decided alone)",
                   detect::VerifyMethod::None, false},
        std::tuple{"actionVerifyMcts", "&Global: the view's hypotheses together (MCTS)",
                   detect::VerifyMethod::Mcts, false},
        std::tuple{"actionVerifyMctsPhysics", "Global + &physics (poses settled on the table)",
                   detect::VerifyMethod::Mcts, true}}) {
    QAction* a = verification->addAction(text);
    a->setObjectName(name);
    a->setCheckable(true);
    a->setChecked(v == verify_ && physics == physics_);
    verifyGroup->addAction(a);
    const detect::VerifyMethod chosen = v;
    const bool settle = physics;
    connect(a, &QAction::triggered, this,
            [this, chosen, settle] { setVerification(chosen, settle); });
    actions_[name] = a;
  }
  QAction* rejected = add("actionShowRejected", "Show &rejected candidates",
                          [this](bool on) { setShowRejected(on); });
  rejected->setCheckable(true);
  rejected->setChecked(showRejected_);
  menu->addSeparator();
  QAction* import = add("actionImportResults", "&Import results (BOP CSV)…", [this] {
    const QString file = QFileDialog::getOpenFileName(dialogParent_, "Import detection results", {},
                                                      "BOP results (*.csv);;All files (*)");
    if (!file.isEmpty()) importResults(file);
  });
  import->setShortcut(Qt::CTRL | Qt::Key_I);
  import->setShortcutContext(Qt::ApplicationShortcut);
  add("actionSaveResults", "Save results &as…", [this] {
    const QString file = QFileDialog::getSaveFileName(
        dialogParent_, "Save detection results (a .json breakdown is written beside)", {},
        "BOP results (*.csv)");
    if (!file.isEmpty()) saveResultsInBackground(file.endsWith(".csv") ? file : file + ".csv");
  });
  add("actionScoreThreshold", "Score &threshold…", [this] {
    bool ok = false;
    const double t = QInputDialog::getDouble(
        dialogParent_, "Score threshold", "Hypotheses scoring below are dimmed and not counted:",
        scoreThreshold_ < -1e299 ? 0.0 : scoreThreshold_, -1e9, 1e9, 4, &ok);
    if (ok) setScoreThreshold(t);
  });
  add("actionClearHypotheses", "&Clear hypotheses", [this] {
    clear();
    Q_EMIT resultsChanged();
  });
  connect(&context_.jobManager(), &JobManager::changed, this, &DetectionController::updateActions);
  updateActions();
}

void DetectionController::setMethod(detect::BlendMethod method) {
  method_ = method;
  for (const auto& [name, m] :
       {std::pair{"actionMethodNone", detect::BlendMethod::None},
        std::pair{"actionMethodBlending", detect::BlendMethod::Scores},
        std::pair{"actionMethodBlendingMf", detect::BlendMethod::ScoresAndMetafeatures}})
    if (auto it = actions_.find(name); it != actions_.end()) it->second->setChecked(m == method);
  context_.showStatus(QString("Detection method: %1 (the next run uses it)")
                          .arg(QString::fromLatin1(detect::toString(method))),
                      5000);
}

void DetectionController::setVerification(detect::VerifyMethod method, bool physics) {
  verify_ = method;
  physics_ = method != detect::VerifyMethod::None && physics;
  for (const auto& [name, m, p] :
       {std::tuple{"actionVerifyNone", detect::VerifyMethod::None, false},
        std::tuple{"actionVerifyMcts", detect::VerifyMethod::Mcts, false},
        std::tuple{"actionVerifyMctsPhysics", detect::VerifyMethod::Mcts, true}})
    if (auto it = actions_.find(name); it != actions_.end())
      it->second->setChecked(m == verify_ && p == physics_);
  context_.showStatus(QString("Verification: %1 (the next run uses it)")
                          .arg(verify_ == detect::VerifyMethod::None ? "none"
                               : physics_                            ? "global (MCTS) with physics"
                                                                     : "global (MCTS)"),
                      5000);
}

void DetectionController::updateActions() {
  const bool detecting = isDetecting();
  if (auto it = actions_.find("actionCancelDetection"); it != actions_.end())
    it->second->setEnabled(detecting);
  if (auto it = actions_.find("actionSaveResults"); it != actions_.end())
    it->second->setEnabled(hypotheses_ != nullptr);
}

namespace {
struct Imported {
  std::shared_ptr<const HypothesisSet> set;
  std::map<std::pair<int, int>, std::shared_ptr<const detect::ViewDetections>> breakdowns;
  std::shared_ptr<const detect::DetectionRun> info;
  QString note;
};
}  // namespace

void DetectionController::importResults(const QString& file) {
  // A newer import supersedes this one (JobManager): only the newest file's results land.
  const JobPtr job = context_.jobManager().start(JobKind::Import, "Importing " + file, false);
  runJob<Imported>(
      this, &context_.jobManager(), job,
      [file](Job&) {
        auto out = std::make_shared<Imported>();
        const std::filesystem::path csv = file.toStdString();
        HypothesisSet set = readBopResults(csv).hypotheses;
        const std::filesystem::path json = detect::breakdownFileOf(csv);
        if (std::filesystem::exists(json)) {
          try {
            auto run = std::make_shared<detect::DetectionRun>(detect::readDetectionBreakdown(json));
            set = run->hypotheses();  // the declared ones and the rejected best candidates
            out->breakdowns = std::move(run->views);
            run->views.clear();
            out->info = std::move(run);
          } catch (const std::exception& e) {
            out->note =
                QString(" (its breakdown is not used: %1)").arg(QString::fromUtf8(e.what()));
          }
        }
        out->set = std::make_shared<const HypothesisSet>(std::move(set));
        return out;
      },
      [this, file](const Outcome<Imported>& result) {
        if (!result.value) {
          context_.reportError("Cannot import results: " + result.error);
          Q_EMIT importFailed(result.error);
          return;
        }
        runInfo_ = result.value->info;
        setResults(result.value->set, result.value->breakdowns, QStringList{file});
        context_.showStatus(QString("Imported %1 hypotheses from %2%3")
                                .arg(hypotheses_->size())
                                .arg(file, result.value->note),
                            8000);
        Q_EMIT resultsChanged();
        Q_EMIT hypothesesImported(int(hypotheses_->size()));
      });
}

void DetectionController::setResults(std::shared_ptr<const HypothesisSet> set,
                                     Breakdowns breakdowns, const QStringList& files) {
  hypotheses_ = std::move(set);
  breakdowns_ = std::move(breakdowns);
  resultFiles_ = files;
  unsavedRun_ = false;
  viewVersions_.clear();
  baseVersion_ = ++nextVersion_;
  queued_.clear();
  cancelled_.clear();
  failed_.clear();
  updateActions();
  Q_EMIT standingsChanged();
}

DetectionController::Standing DetectionController::standing(int sceneId, int viewId) const {
  Standing out;
  const ViewKey key{sceneId, viewId};
  if (queued_.count(key)) {
    out.state = Standing::State::Queued;
  } else if (hypotheses_ && hypotheses_->hasView(sceneId, viewId)) {
    out.state = Standing::State::Results;
    for (const Hypothesis& h : hypotheses_->forView(sceneId, viewId))
      ++(h.declared ? out.declared : out.rejected);
  } else if (cancelled_.count(key)) {
    out.state = Standing::State::Cancelled;
  } else if (failed_.count(key)) {
    out.state = Standing::State::Failed;
  }
  return out;
}

std::shared_ptr<const detect::DetectionRun> DetectionController::currentRun() const {
  if (breakdowns_.empty()) return nullptr;
  auto run = std::make_shared<detect::DetectionRun>(runInfo_ ? *runInfo_ : detect::DetectionRun{});
  run->views = breakdowns_;
  return run;
}

namespace {
// What a save writes, taken on the GUI thread: the views' results are shared, never changed.
struct ResultsSnapshot {
  std::shared_ptr<const HypothesisSet> hypotheses;
  std::shared_ptr<const detect::DetectionRun> run;  // null: imported results, the CSV is all
};

void writeResults(const std::filesystem::path& csv, const ResultsSnapshot& r) {
  if (r.run)
    detect::writeDetectionRun(csv, *r.run);
  else
    writeBopResults(csv, *r.hypotheses);
}
}  // namespace

bool DetectionController::saveResults(const QString& csv) {
  if (!hypotheses_) {
    context_.reportError("No results to save: run the detector or import results first");
    return false;
  }
  try {
    writeResults(csv.toStdString(), {hypotheses_, currentRun()});
  } catch (const std::exception& e) {
    context_.reportError("Cannot save the results: " + QString::fromUtf8(e.what()));
    return false;
  }
  resultFiles_ = QStringList{QFileInfo(csv).absoluteFilePath()};
  unsavedRun_ = false;
  context_.showStatus("Saved the results as " + csv, 5000);
  return true;
}

void DetectionController::saveResultsInBackground(const QString& csv) {
  if (!hypotheses_) {
    const QString why = "No results to save: run the detector or import results first";
    context_.reportError(why);
    Q_EMIT saveFailed(why);
    return;
  }
  QString refusal;
  const JobPtr job = context_.jobManager().start(
      JobKind::SaveResults, "Saving the results as " + QFileInfo(csv).fileName(), false, &refusal);
  if (!job) {
    const QString why = "Cannot save the results now: " + refusal;
    context_.reportError(why);
    Q_EMIT saveFailed(why);
    return;
  }
  const ResultsSnapshot snapshot{hypotheses_, currentRun()};
  const long savedAt = nextVersion_;
  runJob<bool>(
      this, &context_.jobManager(), job,
      [csv, snapshot](Job&) {
        writeResults(csv.toStdString(), snapshot);
        return std::make_shared<bool>(true);
      },
      [this, csv, savedAt](const Outcome<bool>& result) {
        if (!result.value) {
          context_.reportError("Cannot save the results: " + result.error);
          Q_EMIT saveFailed(result.error);
          return;
        }
        // Results that landed meanwhile are not in the file.
        const bool current = nextVersion_ == savedAt;
        if (current) {
          resultFiles_ = QStringList{QFileInfo(csv).absoluteFilePath()};
          unsavedRun_ = false;
        }
        context_.showStatus("Saved the results as " + csv +
                                (current ? QString() : " (without the results that came since)"),
                            current ? 5000 : 10000);
        Q_EMIT resultsSaved(csv);
      });
}

bool DetectionController::storeWithProject(const QString& projectFile) {
  if (!unsavedRun_) return true;
  const QFileInfo p(projectFile);
  return saveResults(p.absolutePath() + "/" + p.completeBaseName() + ".detections.csv");
}

std::shared_ptr<const detect::ViewDetections> DetectionController::breakdown(int sceneId,
                                                                             int viewId) const {
  const auto it = breakdowns_.find({sceneId, viewId});
  return it == breakdowns_.end() ? nullptr : it->second;
}

long DetectionController::version(int sceneId, int viewId) const {
  const auto it = viewVersions_.find({sceneId, viewId});
  return it == viewVersions_.end() ? baseVersion_ : it->second;
}

void DetectionController::setShowRejected(bool show) {
  if (show == showRejected_) return;
  showRejected_ = show;
  if (auto it = actions_.find("actionShowRejected"); it != actions_.end())
    it->second->setChecked(show);
  Q_EMIT resultsChanged();
}

void DetectionController::setScoreThreshold(double minScore) {
  scoreThreshold_ = minScore;
  Q_EMIT resultsChanged();
}

void DetectionController::clear() {
  cancelDetection();
  setResults(nullptr, {}, {});
  runInfo_.reset();
}

}  // namespace gts::ui
