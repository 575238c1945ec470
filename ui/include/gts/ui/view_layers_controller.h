#pragma once
// View -> Layers and View -> Cloud colour: one toggle per layer of the 3D and the 2D view (with
// number-free shortcuts: 1-4 are kept for labelling) and the cloud's colouring.
#include <QObject>

class QMenu;

namespace gts::ui {

class CloudView;
class ImageView;

class ViewLayersController : public QObject {
  Q_OBJECT
 public:
  ViewLayersController(CloudView* cloud, ImageView* image, QObject* parent);
  // Adds the Layers and Cloud colour submenus to `view`, and shows the 2D layers that are on by
  // default.
  void addActions(QMenu* view);

 private:
  CloudView* cloud_;
  ImageView* image_;
};

}  // namespace gts::ui
