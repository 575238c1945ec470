#pragma once
// The corrections of the open dataset and their history: the document (labels, poses, added and
// removed instances), the undo stack that shows its history, and the Edit menu's label entries -
// keys 1-4 set the selected instance's label, Ctrl+L applies the automatic labels of the view.
// Every edit, undo and redo bumps the revision (a result computed for an older one is stale)
// and emits edited().
#include <QObject>
#include <memory>

#include "gts/dataset/types.h"

class QAction;
class QMenu;
class QUndoStack;

namespace gts {
class AnnotationDocument;
class Dataset;
class History;
struct Project;
namespace ui {

class UndoAdapter;
class WindowContext;

class AnnotationController : public QObject {
  Q_OBJECT
 public:
  AnnotationController(WindowContext& context, QObject* parent);
  ~AnnotationController() override;

  // Fresh corrections for `dataset` (none: nothing open), or those a project holds.
  void reset(const std::shared_ptr<Dataset>& dataset, const Project* project);
  AnnotationDocument* document() const { return document_.get(); }
  History* history() const { return history_.get(); }
  QUndoStack* undoStack() const { return undoStack_; }
  long revision() const { return revision_; }
  // The history as it is now is what was last saved.
  void markSaved();

  // Undo, Redo and the four labels.
  void addActions(QMenu* edit);
  // "Apply automatic labels to this view" (Ctrl+L).
  QAction* autoLabelAction();
  // The selected instance's label, as a manual, undoable edit.
  void setSelectedLabel(VisibilityLabel label);
  // The automatic labels of the view shown, as one undoable step; manual labels stay.
  void applyAutoLabels();

 Q_SIGNALS:
  void edited();  // after every edit, undo and redo

 private:
  WindowContext& context_;
  QUndoStack* undoStack_;
  std::shared_ptr<AnnotationDocument> document_;  // GUI thread only
  std::unique_ptr<History> history_;
  UndoAdapter* undoAdapter_ = nullptr;
  QAction* autoLabel_ = nullptr;
  long revision_ = 0;
};

}  // namespace ui
}  // namespace gts
