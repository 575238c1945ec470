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
    } else if (event == History::Event::Cleared) {
      stack_->clear();
    }
  });
}

UndoAdapter::~UndoAdapter() {
  history_.removeObserver(observer_);
}

}  // namespace gts::ui
