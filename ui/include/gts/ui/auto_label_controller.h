#pragma once
// Edit → Apply automatic labels to the whole dataset: the corrected instances of every view
// (edited poses included) are taken from the document on the GUI thread; a background job
// renders them view by view against the observed depth, with progress and Cancel; the labels
// then land as one undoable step that leaves every manual label alone.
#include <QObject>

class QAction;

namespace gts::ui {

class WindowContext;

class AutoLabelController : public QObject {
  Q_OBJECT
 public:
  AutoLabelController(WindowContext& context, QObject* parent);
  QAction* datasetAction() const { return datasetAction_; }  // Ctrl+Shift+L
  void labelDataset();

 Q_SIGNALS:
  void datasetLabelled(int changed);  // changed labels, or -1 on failure

 private:
  WindowContext& context_;
  QAction* datasetAction_;
};

}  // namespace gts::ui
