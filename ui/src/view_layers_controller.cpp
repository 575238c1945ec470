#include "gts/ui/view_layers_controller.h"

#include <QAction>
#include <QActionGroup>
#include <QKeySequence>
#include <QMenu>
#include <utility>

#include "gts/ui/cloud_view.h"
#include "gts/ui/image_view.h"
#include "menu_action.h"

namespace gts::ui {

ViewLayersController::ViewLayersController(CloudView* cloud, ImageView* image, QObject* parent)
    : QObject(parent), cloud_(cloud), image_(image) {}

void ViewLayersController::addActions(QMenu* view) {
  QMenu* layers = view->addMenu("&Layers");
  struct Layer3 {
    const char* name;
    const char* text;
    SceneLayer layer;
    QKeySequence key;
  };
  const Layer3 layers3[] = {
      {"actionLayerCloud", "3D: &cloud", SceneLayer::Cloud, Qt::SHIFT | Qt::Key_C},
      {"actionLayerMeshes", "3D: ground-truth &meshes", SceneLayer::GroundTruth,
       Qt::SHIFT | Qt::Key_M},
      {"actionLayerHypotheses3d", "3D: &hypotheses", SceneLayer::Hypotheses, Qt::SHIFT | Qt::Key_H},
      {"actionLayerFrustum", "3D: camera &frustum", SceneLayer::Frustum, {}},
      {"actionLayerTable", "3D: &table plane", SceneLayer::TablePlane, {}},
  };
  for (const auto& l : layers3) {
    QAction* a = addMenuAction(layers, l.name, l.text, l.key);
    a->setCheckable(true);
    a->setChecked(true);
    const SceneLayer layer = l.layer;
    connect(a, &QAction::toggled, this,
            [this, layer](bool on) { cloud_->setLayerVisible(layer, on); });
  }
  layers->addSeparator();
  struct Layer2 {
    const char* name;
    const char* text;
    ImageLayer layer;
    QKeySequence key;
    bool on;
  };
  const Layer2 layers2[] = {
      {"actionLayerContours", "2D: &contours", ImageLayer::Contours, Qt::SHIFT | Qt::Key_O, true},
      {"actionLayerVisible", "2D: &visible / occluded parts", ImageLayer::VisibleParts,
       Qt::SHIFT | Qt::Key_V, true},
      {"actionLayerBoxes", "2D: &boxes", ImageLayer::Boxes, Qt::SHIFT | Qt::Key_B, true},
      {"actionLayerLabels", "2D: &labels", ImageLayer::Labels, Qt::SHIFT | Qt::Key_L, true},
      {"actionLayerResidual", "2D: depth &residual", ImageLayer::Residual, Qt::SHIFT | Qt::Key_R,
       false},
      {"actionLayerHypotheses2d", "2D: h&ypotheses", ImageLayer::Hypotheses, Qt::SHIFT | Qt::Key_Y,
       true},
      {"actionLayerClusters", "2D: detector's cl&usters", ImageLayer::Clusters,
       Qt::SHIFT | Qt::Key_U, false},
      {"actionLayerSolutionResidual", "2D: verification res&idual (the kept hypotheses' depth)",
       ImageLayer::SolutionResidual, Qt::SHIFT | Qt::Key_I, false},
  };
  for (const auto& l : layers2) {
    QAction* a = addMenuAction(layers, l.name, l.text, l.key);
    a->setCheckable(true);
    a->setChecked(l.on);
    image_->setLayerVisible(l.layer, l.on);
    const ImageLayer layer = l.layer;
    connect(a, &QAction::toggled, this,
            [this, layer](bool on) { image_->setLayerVisible(layer, on); });
  }
  QMenu* colour = view->addMenu("Cloud &colour");
  auto* group = new QActionGroup(this);
  const std::pair<const char*, CloudColorMode> modes[] = {
      {"By &RGB", CloudColorMode::Rgb},
      {"By &depth", CloudColorMode::Depth},
      {"By &height above table", CloudColorMode::Height}};
  for (const auto& [text, mode] : modes) {
    QAction* a = colour->addAction(text);
    a->setCheckable(true);
    a->setChecked(mode == CloudColorMode::Rgb);
    group->addAction(a);
    const CloudColorMode m = mode;
    connect(a, &QAction::triggered, this, [this, m] { cloud_->setColorMode(m); });
  }
}

}  // namespace gts::ui
