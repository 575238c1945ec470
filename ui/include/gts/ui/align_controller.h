#pragma once
// Aligning the selected instance to the observed cloud (Pose menu). "Snap" refines its pose by
// point-to-plane ICP as a background job and reports the residual before and after; "Place by
// points" collects pairs of clicks in the image - a point of the model's rendered surface, then
// the observed point where it belongs - and fits a rigid pose to three or more pairs. Both land
// as one undoable pose edit (in every view of the scene, as any pose edit).
#include <QObject>
#include <memory>

class QAction;
class QMenu;

namespace gts::ui {

class ImageView;
class PropertiesPanel;
class WindowContext;

class AlignController : public QObject {
  Q_OBJECT
 public:
  // The image view takes the placement's clicks and markers; the Properties dock has the Snap
  // and Place buttons and shows the residuals.
  AlignController(WindowContext& context, ImageView* image, PropertiesPanel* properties,
                  QObject* parent);
  // Snap (S), Place by point pairs (P), Apply (Enter) and Cancel (Esc) the placement.
  void addActions(QMenu* menu);

  void snapSelected();
  void startPlacement();
  // An image click while placing: a pick (returns whether it was taken).
  bool placementPick(int u, int v);
  bool applyPlacement();
  void cancelPlacement();
  bool isPlacing() const { return placement_ != nullptr; }

 Q_SIGNALS:
  void snapped(bool applied);
  void placementActive(bool on);  // picking point pairs began or ended

 private:
  void setPlacementActive(bool on);

  WindowContext& context_;
  ImageView* image_;
  PropertiesPanel* properties_;
  std::shared_ptr<struct Placement> placement_;  // point pairs being picked
  QAction* apply_ = nullptr;
  QAction* cancel_ = nullptr;
};

}  // namespace gts::ui
