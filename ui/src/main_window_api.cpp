// Main window: its operations, each forwarded to the controller that owns it, and what the
// controllers see of the window (WindowContext).
#include <QAction>
#include <QStatusBar>

#include "gts/annotate/document.h"
#include "gts/dataset/dataset.h"
#include "gts/ui/align_controller.h"
#include "gts/ui/annotation_controller.h"
#include "gts/ui/auto_label_controller.h"
#include "gts/ui/cloud_view.h"
#include "gts/ui/detection_controller.h"
#include "gts/ui/export_controller.h"
#include "gts/ui/image_view.h"
#include "gts/ui/main_window.h"
#include "gts/ui/navigation_controller.h"
#include "gts/ui/pose_edit_controller.h"
#include "gts/ui/project_controller.h"
#include "gts/ui/score_controller.h"
#include "gts/ui/view_bundle.h"
#include "pending_selection.h"

namespace gts::ui {

// --- Navigation, projects and autosave -----------------------------------------------------
void MainWindow::openDataset(const QString& path) {
  navigation_->openDataset(path);
}
void MainWindow::showView(int sceneIndex, int viewIndex) {
  navigation_->showView(sceneIndex, viewIndex);
}
void MainWindow::selectNextNeedingReview() {
  navigation_->selectNextNeedingReview();
}
void MainWindow::openProject(const QString& file) {
  projects_->openProject(file);
}
bool MainWindow::saveProject(const QString& file) {
  return projects_->saveProject(file);
}
QString MainWindow::projectFile() const {
  return projects_->projectFile();
}
bool MainWindow::hasUnsavedChanges() const {
  return projects_->hasUnsavedChanges();
}
void MainWindow::setAutosaveInterval(int ms) {
  projects_->setAutosaveInterval(ms);
}
int MainWindow::autosaveInterval() const {
  return projects_->autosaveInterval();
}
QString MainWindow::autosaveFile() const {
  return projects_->autosaveFile();
}
bool MainWindow::autosaveNow() {
  return projects_->autosaveNow();
}
QString MainWindow::recoverableAutosave() {
  return ProjectController::recoverableAutosave();
}
QString MainWindow::autosaveOf(const QString& projectFile) {
  return ProjectController::autosaveOf(projectFile);
}
bool MainWindow::restoreAutosave(const QString& file) {
  return projects_->restoreAutosave(file);
}
bool MainWindow::offerRecovery(const QString& file) {
  return projects_->offerRecovery(file);
}

// --- Annotation: labels, poses, alignment ---------------------------------------------------
void MainWindow::setSelectedLabel(VisibilityLabel label) {
  annotation_->setSelectedLabel(label);
}
void MainWindow::applyAutoLabels() {
  annotation_->applyAutoLabels();
}
void MainWindow::autoLabelDataset() {
  autoLabels_->labelDataset();
}
bool MainWindow::setSelectedPose(const Eigen::Isometry3d& pose, const QString& why) {
  return poseEdits_->setSelectedPose(pose, why);
}
void MainWindow::nudgeSelected(const Eigen::Vector3d& translation,
                               const Eigen::Vector3d& rotation) {
  poseEdits_->nudgeSelected(translation, rotation);
}
void MainWindow::setNudgeRunInterval(int ms) {
  poseEdits_->setNudgeRunInterval(ms);
}
void MainWindow::previewPose(const Eigen::Isometry3d& pose) {
  poseEdits_->previewPose(pose);
}
int MainWindow::livePreviewCount() const {
  return poseEdits_->livePreviewCount();
}
double MainWindow::livePreviewSeconds() const {
  return poseEdits_->livePreviewSeconds();
}
void MainWindow::snapSelected() {
  align_->snapSelected();
}
void MainWindow::startPlacement() {
  align_->startPlacement();
}
bool MainWindow::placementPick(int u, int v) {
  return align_->placementPick(u, v);
}
bool MainWindow::applyPlacement() {
  return align_->applyPlacement();
}
void MainWindow::cancelPlacement() {
  align_->cancelPlacement();
}
bool MainWindow::isPlacing() const {
  return align_->isPlacing();
}

// --- Export, results and scores -------------------------------------------------------------
void MainWindow::exportDataset(const QString& format, const QString& folder, bool force) {
  exports_->exportDataset(format, folder, force);
}
void MainWindow::exportCorrected(const QString& folder, bool willow, bool bop, bool force) {
  exports_->exportCorrected(folder, willow, bop, force);
}
void MainWindow::importResults(const QString& file) {
  detection_->importResults(file);
}
void MainWindow::setScoreThreshold(double minScore) {
  detection_->setScoreThreshold(minScore);
}
double MainWindow::scoreThreshold() const {
  return detection_->scoreThreshold();
}
const HypothesisSet* MainWindow::hypotheses() const {
  return detection_->hypotheses().get();
}
void MainWindow::rescore() {
  scoring_->rescore();
}

// --- What is open ---------------------------------------------------------------------------
const Dataset* MainWindow::dataset() const {
  return navigation_->dataset().get();
}
const AnnotationDocument* MainWindow::document() const {
  return annotation_->document();
}
History* MainWindow::history() const {
  return annotation_->history();
}
QUndoStack* MainWindow::undoStack() const {
  return annotation_->undoStack();
}
std::shared_ptr<const View> MainWindow::currentView() const {
  return bundle_ ? bundle_->view : nullptr;
}

// --- WindowContext --------------------------------------------------------------------------
std::shared_ptr<Dataset> MainWindow::openDatasetPtr() const {
  return navigation_->dataset();
}
AnnotationDocument* MainWindow::openDocument() const {
  return annotation_->document();
}
long MainWindow::revision() const {
  return annotation_->revision();
}
std::shared_ptr<const HypothesisSet> MainWindow::loadedHypotheses() const {
  return detection_->hypotheses();
}

std::optional<InstanceKey> MainWindow::selectedKey() const {
  const AnnotationDocument* document = annotation_->document();
  if (!document || !bundle_ || selectedInstance_ < 0) return std::nullopt;
  const auto keys = document->keys(bundle_->sceneIndex, bundle_->viewIndex);
  if (selectedInstance_ >= int(keys.size())) return std::nullopt;
  return keys[std::size_t(selectedInstance_)];
}

Eigen::Isometry3d MainWindow::selectedPose() const {
  // The document's, not the bundle's: the bundle of the last edit may still be being built,
  // and a quick second nudge must start where the first one ended.
  const auto key = selectedKey();
  const auto inst = key ? annotation_->document()->instance(*key) : std::nullopt;
  return inst ? inst->pose : bundle_->view->instances[std::size_t(selectedInstance_)].pose;
}

void MainWindow::selectWhenShown(const InstanceKey& key, bool snap) {
  pending_->instanceWhenShown(key, snap);
}

void MainWindow::selectHypothesisWhenShown(int sceneId, int viewId, int setIndex) {
  pending_->hypothesisWhenShown(sceneId, viewId, setIndex);
  if (bundle_ && bundle_->view->sceneId == sceneId && bundle_->view->viewId == viewId)
    selectPendingHypothesis();  // shown already
}

void MainWindow::scopeToViews(QAction* action) {
  // Pose keys act while the 3D or the 2D view has the focus (click into one): bare letters and
  // arrows must stay with the tables, the browser and the number fields everywhere else.
  action->setShortcutContext(Qt::WidgetWithChildrenShortcut);
  cloudView_->addAction(action);
  imageView_->addAction(action);
}

void MainWindow::showStatus(const QString& message, int milliseconds) {
  statusBar()->showMessage(message, milliseconds);
}

}  // namespace gts::ui
