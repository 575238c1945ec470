#pragma once
// Edit -> Add instance…, Delete instance, Promote hypothesis, Promote this view's detections: the
// ground-truth instances a user adds, removes or accepts from the detector. Each is one undoable
// step that covers every view of the scene with a camera pose (gts/annotate/scene_edits.h) and
// lands in the change log and the export's change summary.
//
// Adding: pick the object among the dataset's models, then click where it is in the image; it is
// placed standing on the table (upright against gravity, when the dataset knows it) with its
// centre behind the clicked surface point, selected, and snapped to the observed points.
#include <QObject>
#include <QString>
#include <optional>
#include <utility>
#include <vector>

#include "gts/dataset/hypothesis.h"

class QAction;
class QMenu;
class QWidget;

namespace gts::ui {

class ImageView;
class WindowContext;

class InstanceEditController : public QObject {
  Q_OBJECT
 public:
  InstanceEditController(WindowContext& context, ImageView* image, QWidget* dialogParent);
  void addActions(QMenu* edit);

  // Add instance…: asks for the object, then takes the next image click as its place.
  void startAdding();
  // Starts adding `objectId` without asking (tests, scripts); false without a view or model.
  bool startAdding(int objectId);
  bool isAdding() const { return adding_.has_value(); }
  void cancelAdding();
  // Places the object being added at image pixel (u, v): false (reported) without depth there.
  bool placeAt(int u, int v);
  // Delete: the selected instance, from every view of the scene.
  void deleteSelected();
  // Promote: the selected hypothesis, or every declared one of the view, becomes ground truth.
  void promoteSelected();
  void promoteDeclared();

 Q_SIGNALS:
  // An instance was added (or promoted) in the view shown; the window selects it once the view
  // shows it, and with `snap` snaps it.
  void added(int objectId, int instanceIndex, bool snap);

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  // One undo step making `hypotheses` ground truth; `nothingToDo` when all are already.
  bool promote(const std::vector<std::pair<Hypothesis, int>>& hypotheses, const char* reason,
               const QString& nothingToDo, const QString& done);

  WindowContext& context_;
  ImageView* image_;
  QWidget* dialogParent_;
  std::optional<int> adding_;  // the object being added, until its click
};

}  // namespace gts::ui
