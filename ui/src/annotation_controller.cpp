// The corrections and their history (annotation_controller.h).
#include "gts/ui/annotation_controller.h"

#include <QAction>
#include <QMenu>
#include <QUndoStack>

#include "gts/annotate/commands.h"
#include "gts/annotate/document.h"
#include "gts/annotate/history.h"
#include "gts/annotate/project.h"
#include "gts/ui/undo_adapter.h"
#include "gts/ui/view_bundle.h"
#include "gts/ui/window_context.h"
#include "menu_action.h"

namespace gts::ui {

AnnotationController::AnnotationController(WindowContext& context, QObject* parent)
    : QObject(parent), context_(context), undoStack_(new QUndoStack(this)) {}

AnnotationController::~AnnotationController() {
  delete undoAdapter_;  // before the history it observes
}

void AnnotationController::reset(const std::shared_ptr<Dataset>& dataset, const Project* project) {
  // The adapter observes the history, and the history edits the document: tear down in order.
  delete undoAdapter_;
  undoAdapter_ = nullptr;
  history_.reset();
  document_.reset();
  ++revision_;
  if (!dataset) return;
  document_ =
      project
          ? std::make_shared<AnnotationDocument>(AnnotationDocument::fromProject(dataset, *project))
          : std::make_shared<AnnotationDocument>(dataset);
  history_ = std::make_unique<History>(*document_);
  undoAdapter_ = new UndoAdapter(
      *history_, undoStack_,
      [this] {
        ++revision_;
        Q_EMIT edited();
      },
      this);
}

void AnnotationController::markSaved() {
  if (history_) history_->setClean();
  undoStack_->setClean();
}

void AnnotationController::addActions(QMenu* edit) {
  QAction* undo = undoStack_->createUndoAction(this, "&Undo");
  undo->setObjectName("actionUndo");
  undo->setShortcut(QKeySequence::Undo);
  QAction* redo = undoStack_->createRedoAction(this, "&Redo");
  redo->setObjectName("actionRedo");
  redo->setShortcut(QKeySequence::Redo);
  edit->addAction(undo);
  edit->addAction(redo);
  edit->addSeparator();
  // Keys 1-4 set the selected instance's visibility label (a manual, undoable edit).
  struct Entry {
    const char* name;
    const char* text;
    VisibilityLabel label;
  };
  const Entry labels[] = {
      {"actionLabelVisible", "Label &visible", VisibilityLabel::Visible},
      {"actionLabelPartial", "Label &partly visible", VisibilityLabel::Partial},
      {"actionLabelOccluded", "Label &fully occluded", VisibilityLabel::FullyOccluded},
      {"actionLabelIgnore", "Label &ignore", VisibilityLabel::Ignore}};
  for (int i = 0; i < 4; ++i) {
    QAction* a = addMenuAction(edit, labels[i].name, labels[i].text, Qt::Key_1 + i);
    const VisibilityLabel label = labels[i].label;
    connect(a, &QAction::triggered, this, [this, label] { setSelectedLabel(label); });
  }
}

QAction* AnnotationController::autoLabelAction() {
  if (autoLabel_) return autoLabel_;
  autoLabel_ = new QAction("Apply &automatic labels to this view", this);
  autoLabel_->setObjectName("actionApplyAutoLabels");
  autoLabel_->setShortcut(Qt::CTRL | Qt::Key_L);
  autoLabel_->setShortcutContext(Qt::ApplicationShortcut);
  connect(autoLabel_, &QAction::triggered, this, &AnnotationController::applyAutoLabels);
  return autoLabel_;
}

void AnnotationController::setSelectedLabel(VisibilityLabel label) {
  const auto key = context_.selectedKey();
  if (!history_ || !key) return;
  try {
    history_->execute(std::make_unique<SetLabelCommand>(*key, label, Provenance::Manual));
  } catch (const std::exception& e) {
    context_.reportError("Cannot change the label: " + QString::fromUtf8(e.what()));
  }
}

void AnnotationController::applyAutoLabels() {
  const auto bundle = context_.currentBundle();
  if (!document_ || !bundle) return;
  const auto keys = document_->keys(bundle->sceneIndex, bundle->viewIndex);
  std::vector<AutoLabel> labels;
  for (std::size_t i = 0; i < keys.size() && i < bundle->autoLabel.size(); ++i)
    if (bundle->autoLabel[i] != VisibilityLabel::Unknown)
      labels.push_back({keys[i], bundle->autoLabel[i], bundle->autoFraction[i]});
  try {
    history_->execute(makeAutoLabelCommand(*document_, labels, "automatic visibility"));
  } catch (const std::exception& e) {
    context_.reportError("Cannot apply the automatic labels: " + QString::fromUtf8(e.what()));
  }
}

}  // namespace gts::ui
