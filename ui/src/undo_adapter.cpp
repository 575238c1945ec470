#include "gts/ui/undo_adapter.h"

#include <QUndoCommand>
#include <QUndoStack>

#include "gts/annotate/history.h"

namespace gts::ui {

// One entry of the QUndoStack per executed core command. QUndoStack::push() calls redo() at
// once; the command was already applied by History::execute, so that first call does nothing.
class ForwardingCommand : public QUndoCommand {
 public:
  ForwardingCommand(UndoAdapter& adapter, const QString& text)
      : QUndoCommand(text), adapter_(adapter) {}
  void undo() override { forward(&History::undo); }
  void redo() override {
    if (first_) {
      first_ = false;
      return;
    }
    forward(&History::redo);
  }

 private:
  void forward(void (History::*step)()) {
    adapter_.forwarding_ = true;
    (adapter_.history_.*step)();
    adapter_.forwarding_ = false;
    if (adapter_.changed_) adapter_.changed_();
  }
  UndoAdapter& adapter_;
  bool first_ = true;
};

UndoAdapter::UndoAdapter(History& history, QUndoStack* stack, std::function<void()> changed,
                         QObject* parent)
    : QObject(parent), history_(history), stack_(stack), changed_(std::move(changed)) {
  stack_->clear();
  observer_ = history_.addObserver([this](History::Event event, const Command* command) {
    if (forwarding_) return;  // our own undo/redo: the stack already moved
    if (event == History::Event::Executed && command) {
      stack_->push(new ForwardingCommand(*this, QString::fromStdString(command->description())));
      if (changed_) changed_();
    } else if (event == History::Event::Merged && command) {
      // The top entry now stands for the merged command: same step, its newest text.
      if (stack_->count() > 0) {
        auto* top = const_cast<QUndoCommand*>(stack_->command(stack_->count() - 1));
        top->setText(QString::fromStdString(command->description()));
        // QUndoStack shows the undo text from its own signal: tell it the text moved.
        Q_EMIT stack_->undoTextChanged(stack_->undoText());
      }
      // Saved right after the step that was merged into: that state is gone.
      if (!history_.isClean() && stack_->isClean()) stack_->resetClean();
      if (changed_) changed_();
    } else if (event == History::Event::Cleared) {
      stack_->clear();
    }
  });
}

UndoAdapter::~UndoAdapter() {
  history_.removeObserver(observer_);
}

}  // namespace gts::ui
