#pragma once
// Shows the core's edit history (gts::History, Qt-free) through a QUndoStack, so the Edit menu,
// Ctrl+Z / Ctrl+Shift+Z and an undo view work as in any Qt application. The core history stays
// the one source of truth: every QUndoCommand here only forwards undo/redo to it.
#include <QObject>
#include <functional>

class QUndoStack;

namespace gts {
class History;
namespace ui {

class UndoAdapter : public QObject {
  Q_OBJECT
 public:
  // `changed` runs after every execute, undo and redo (to refresh the views).
  UndoAdapter(History& history, QUndoStack* stack, std::function<void()> changed,
              QObject* parent = nullptr);
  ~UndoAdapter() override;

 private:
  History& history_;
  QUndoStack* stack_;
  std::function<void()> changed_;
  int observer_ = -1;
  bool forwarding_ = false;  // true while a QUndoCommand drives the history
  friend class ForwardingCommand;
};

}  // namespace ui
}  // namespace gts
