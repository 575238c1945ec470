#include "gts/ui/instance_edit_controller.h"

#include <QAction>
#include <QInputDialog>
#include <QKeyEvent>
#include <QMenu>
#include <cmath>

#include "gts/annotate/document.h"
#include "gts/annotate/history.h"
#include "gts/annotate/scene_edits.h"
#include "gts/dataset/dataset.h"
#include "gts/eval/matching.h"
#include "gts/ui/image_view.h"
#include "gts/ui/view_bundle.h"
#include "gts/ui/window_context.h"

namespace gts::ui {

namespace {

// Model -> camera for a model placed with its bounding-box centre at `centre`: upright (model z
// against gravity) when `up` is known, else as the camera looks.
Eigen::Isometry3d placedPose(const Mesh& mesh, const Eigen::Vector3d& centre,
                             const std::optional<Eigen::Vector3d>& up) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  if (up)
    pose.linear() =
        Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), *up).toRotationMatrix();
  pose.translation() = centre - pose.linear() * boundingBoxCentre(mesh);
  return pose;
}

}  // namespace

InstanceEditController::InstanceEditController(WindowContext& context, ImageView* image,
                                               QWidget* dialogParent)
    : QObject(dialogParent), context_(context), image_(image), dialogParent_(dialogParent) {
  // While adding, the next click in the image is the new instance's place, not a selection.
  connect(image_, &ImageView::pixelClicked, this, [this](int u, int v) {
    if (adding_) placeAt(u, v);
  });
  image_->installEventFilter(this);  // Escape cancels adding
}

bool InstanceEditController::eventFilter(QObject* watched, QEvent* event) {
  if (adding_ && event->type() == QEvent::KeyPress &&
      static_cast<QKeyEvent*>(event)->key() == Qt::Key_Escape) {
    cancelAdding();
    return true;
  }
  return QObject::eventFilter(watched, event);
}

void InstanceEditController::addActions(QMenu* edit) {
  QAction* add = edit->addAction("A&dd instance…");
  add->setObjectName("actionAddInstance");
  add->setShortcut(Qt::Key_Insert);
  connect(add, &QAction::triggered, this, [this] { startAdding(); });
  QAction* del = edit->addAction("&Delete instance");
  del->setObjectName("actionDeleteInstance");
  del->setShortcut(Qt::Key_Delete);
  context_.scopeToViews(del);  // Delete stays with text fields elsewhere
  connect(del, &QAction::triggered, this, &InstanceEditController::deleteSelected);
  QAction* promote = edit->addAction("&Promote hypothesis to ground truth");
  promote->setObjectName("actionPromoteHypothesis");
  promote->setShortcut(Qt::CTRL | Qt::Key_Return);
  connect(promote, &QAction::triggered, this, &InstanceEditController::promoteSelected);
  QAction* all = edit->addAction("Promote this view's &declared detections");
  all->setObjectName("actionPromoteDeclared");
  all->setShortcut(Qt::CTRL | Qt::SHIFT | Qt::Key_Return);
  connect(all, &QAction::triggered, this, &InstanceEditController::promoteDeclared);
}

void InstanceEditController::startAdding() {
  const auto dataset = context_.openDatasetPtr();
  if (!dataset || !context_.currentBundle()) {
    context_.reportError("Nothing to add to: open a dataset and go to a view first");
    return;
  }
  QStringList items;
  std::vector<int> ids;
  for (const ObjectModel& m : dataset->models()) {
    if (m.meshFile.empty()) continue;  // without a mesh it could be neither placed nor snapped
    items << QString("%1 (object %2)").arg(QString::fromStdString(m.name)).arg(m.id);
    ids.push_back(m.id);
  }
  if (ids.empty()) {
    context_.reportError("The dataset has no object meshes to add instances of");
    return;
  }
  bool ok = false;
  const QString choice =
      QInputDialog::getItem(dialogParent_, "Add instance", "Object to add:", items, 0, false, &ok);
  if (ok) startAdding(ids[std::size_t(items.indexOf(choice))]);
}

bool InstanceEditController::startAdding(int objectId) {
  const auto dataset = context_.openDatasetPtr();
  const ObjectModel* model = dataset ? dataset->model(objectId) : nullptr;
  if (!model || model->meshFile.empty() || !context_.currentBundle()) return false;
  adding_ = objectId;
  context_.showStatus(QString("Click where %1 is in the image (Esc cancels)")
                          .arg(QString::fromStdString(model->name)));
  return true;
}

void InstanceEditController::cancelAdding() {
  if (!adding_) return;
  adding_.reset();
  context_.showStatus("Adding cancelled", 3000);
}

bool InstanceEditController::placeAt(int u, int v) {
  const auto bundle = context_.currentBundle();
  const auto dataset = context_.openDatasetPtr();
  AnnotationDocument* doc = context_.openDocument();
  if (!adding_ || !bundle || !dataset || !doc) return false;
  const View& view = *bundle->view;
  if (view.cloud.empty() || u < 0 || v < 0 || u >= view.cloud.cols || v >= view.cloud.rows)
    return false;
  const cv::Vec3f p = view.cloud.at<cv::Vec3f>(v, u);
  if (!std::isfinite(p[2]) || p[2] <= 0) {
    context_.showStatus("No depth at that pixel: click on the object's surface", 5000);
    return false;
  }
  const int objectId = *adding_;
  std::shared_ptr<const Mesh> mesh;
  try {
    mesh = dataset->mesh(objectId);
  } catch (const std::exception& e) {
    context_.reportError("Cannot add the object: " + QString::fromUtf8(e.what()));
    adding_.reset();
    return false;
  }
  // The click is on the surface facing the camera: the centre lies about half the object's
  // depth behind it, along the ray.
  const Eigen::Vector3d surface(p[0], p[1], p[2]);
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e9f), hi = -lo;
  for (const Eigen::Vector3f& x : mesh->vertices)
    lo = lo.cwiseMin(x), hi = hi.cwiseMax(x);
  const double halfDepth = mesh->vertices.empty() ? 0.0 : 0.5 * double((hi - lo).mean());
  const Eigen::Vector3d centre = surface + surface.normalized() * halfDepth;
  std::optional<Eigen::Vector3d> up;
  if (dataset->gravity && view.cameraToScene)
    up = -(view.cameraToScene->linear().transpose() * *dataset->gravity).normalized();
  GtInstance g;
  g.objectId = objectId;
  g.pose = placedPose(*mesh, centre, up);
  g.label = VisibilityLabel::Visible;
  g.provenance = Provenance::Manual;
  adding_.reset();
  try {
    context_.history()->execute(
        makeAddToSceneCommand(*doc, view.sceneId, view.viewId, g, "added by hand"));
    // The index the batch gave it: free in every view of the scene, so the largest in this one.
    int chosen = 0;
    for (const InstanceKey& k :
         doc->keys(std::size_t(bundle->sceneIndex), std::size_t(bundle->viewIndex)))
      if (k.objectId == objectId) chosen = std::max(chosen, k.instanceIndex);
    Q_EMIT added(objectId, chosen, true);
  } catch (const std::exception& e) {
    context_.reportError("Cannot add the object: " + QString::fromUtf8(e.what()));
    return false;
  }
  return true;
}

void InstanceEditController::deleteSelected() {
  AnnotationDocument* doc = context_.openDocument();
  const std::optional<InstanceKey> key = context_.selectedKey();
  if (!doc || !key) return;
  try {
    context_.history()->execute(makeRemoveFromSceneCommand(*doc, *key, "deleted by hand"));
  } catch (const std::exception& e) {
    context_.reportError("Cannot delete the instance: " + QString::fromUtf8(e.what()));
  }
}

void InstanceEditController::promoteSelected() {
  const auto bundle = context_.currentBundle();
  const auto set = context_.loadedHypotheses();
  AnnotationDocument* doc = context_.openDocument();
  const int selected = context_.selectedHypothesis();
  if (!bundle || !set || !doc || selected < 0 || selected >= int(bundle->hypotheses.size())) {
    context_.showStatus("Select a hypothesis to promote first", 4000);
    return;
  }
  const int index = bundle->hypotheses[std::size_t(selected)].setIndex;
  const auto& hyps = set->forView(bundle->view->sceneId, bundle->view->viewId);
  if (index < 0 || index >= int(hyps.size())) return;
  promote({{hyps[std::size_t(index)], index}}, "promoted",
          "That hypothesis is ground truth already", QString());
}

void InstanceEditController::promoteDeclared() {
  const auto bundle = context_.currentBundle();
  const auto set = context_.loadedHypotheses();
  AnnotationDocument* doc = context_.openDocument();
  if (!bundle || !set || !doc) return;
  const auto& hyps = set->forView(bundle->view->sceneId, bundle->view->viewId);
  std::vector<std::pair<Hypothesis, int>> declared;
  for (const HypothesisOverlay& o : bundle->hypotheses)
    if (o.declared && o.setIndex >= 0 && o.setIndex < int(hyps.size()))
      declared.emplace_back(hyps[std::size_t(o.setIndex)], o.setIndex);
  promote(declared, "promoted with the view's detections",
          "No declared detection here that is not ground truth already",
          QString("Promoted %1 detections to ground truth").arg(declared.size()));
}

bool InstanceEditController::promote(const std::vector<std::pair<Hypothesis, int>>& hypotheses,
                                     const char* reason, const QString& nothingToDo,
                                     const QString& done) {
  AnnotationDocument* doc = context_.openDocument();
  try {
    auto cmd = makePromoteToSceneCommand(*doc, hypotheses, reason);
    if (cmd->empty()) {
      context_.showStatus(nothingToDo, 4000);
      return false;
    }
    context_.history()->execute(std::move(cmd));
  } catch (const std::exception& e) {
    context_.reportError("Cannot promote: " + QString::fromUtf8(e.what()));
    return false;
  }
  if (!done.isEmpty()) context_.showStatus(done, 5000);
  return true;
}

}  // namespace gts::ui
