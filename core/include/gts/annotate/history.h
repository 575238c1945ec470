#pragma once
// The undo history of an AnnotationDocument, Qt-free. It runs every edit command, keeps them for
// undo and redo, writes the document's change log, and tracks the clean state (the index at the
// last save). The GUI mirrors it in a QUndoStack through an observer: the semantics follow
// QUndoStack's (index = number of applied commands, pushing drops the redo tail, a clean index
// in the dropped tail becomes unreachable).
#include <chrono>
#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "gts/annotate/commands.h"
#include "gts/annotate/document.h"

namespace gts {

class History {
 public:
  enum class Event {
    Executed,      // a new command was applied and pushed
    Undone,        // the command at index() was reverted
    Redone,        // the command at index() - 1 was applied again
    Cleared,       // the history was emptied (the document keeps its state)
    CleanChanged,  // isClean() changed
    Merged,        // a command replaced the last one, as one step (executeMerged)
  };
  // `command` is the command concerned (nullptr for Cleared and CleanChanged).
  using Observer = std::function<void(Event event, const Command* command)>;
  using Clock = std::function<std::chrono::system_clock::time_point()>;

  // The document must outlive the history.
  explicit History(AnnotationDocument& doc);

  // Applies `command`, pushes it and drops the redo tail. An empty command (Command::empty) is
  // not applied or recorded and false is returned. Throws the command's gts::Error, leaving
  // document and history as they were.
  bool execute(std::unique_ptr<Command> command);
  // Like execute, but `command` joins the last command into one step when that one is on top
  // (nothing to redo): the last is reverted, `command` applied in its place, and the change log
  // holds `command`'s entries instead of the last's. `command` must cover what the last changed
  // (a run of nudges of one instance: each pose replaces the one before). The caller decides
  // which commands belong together. Falls back to execute when there is nothing to join.
  bool executeMerged(std::unique_ptr<Command> command);
  // No-ops when there is nothing to undo / redo.
  void undo();
  void redo();

  bool canUndo() const { return index_ > 0; }
  bool canRedo() const { return index_ < commands_.size(); }
  // Descriptions of the command undo() / redo() would run; empty when there is none.
  std::string undoText() const;
  std::string redoText() const;

  std::size_t count() const { return commands_.size(); }
  std::size_t index() const { return index_; }  // commands applied
  const Command* command(std::size_t i) const;  // nullptr when out of range

  // Marks the current state as saved.
  void setClean();
  bool isClean() const { return clean_ == static_cast<long>(index_); }
  bool isModified() const { return !isClean(); }
  long cleanIndex() const { return clean_; }  // -1 when the saved state cannot be reached

  // Forgets every command (e.g. after loading another project); the current state is clean.
  void clear();

  // Observers are called after each change, in the order they were added.
  int addObserver(Observer observer);
  void removeObserver(int id);
  // Where change-log times come from (tests fix it); the system clock by default.
  void setClock(Clock clock) { clock_ = std::move(clock); }

  AnnotationDocument& document() { return doc_; }

 private:
  void log(const Command& command, const char* action, bool swapped);
  void notify(Event event, const Command* command);
  void notifyCleanChange(bool wasClean);

  AnnotationDocument& doc_;
  std::vector<std::unique_ptr<Command>> commands_;
  std::size_t index_ = 0;
  long clean_ = 0;
  std::vector<std::pair<int, Observer>> observers_;
  int nextObserverId_ = 1;
  Clock clock_;
};

}  // namespace gts
