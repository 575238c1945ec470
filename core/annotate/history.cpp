#include "gts/annotate/history.h"

#include <algorithm>

namespace gts {

History::History(AnnotationDocument& doc) : doc_(doc), clock_(&std::chrono::system_clock::now) {}

bool History::execute(std::unique_ptr<Command> command) {
  if (!command || command->empty()) return false;
  command->apply(doc_);  // throws before anything below changes
  const bool wasClean = isClean();
  if (clean_ > static_cast<long>(index_)) clean_ = -1;  // the saved state is in the dropped tail
  commands_.resize(index_);
  commands_.push_back(std::move(command));
  ++index_;
  log(*commands_.back(), "do", false);
  notify(Event::Executed, commands_.back().get());
  notifyCleanChange(wasClean);
  return true;
}

bool History::executeMerged(std::unique_ptr<Command> command) {
  if (!command || command->empty()) return false;
  if (index_ == 0 || index_ != commands_.size()) return execute(std::move(command));
  Command& last = *commands_[index_ - 1];
  last.revert(doc_);
  try {
    command->apply(doc_);
  } catch (...) {
    last.apply(doc_);  // as it was: the state `last` was applied in is the one it reverted to
    throw;
  }
  const bool wasClean = isClean();
  // The saved state was the one after `last`, which no longer exists.
  if (clean_ == static_cast<long>(index_)) clean_ = -1;
  // The log ends with `last`'s entries (its do, or its redo): they give way to the new ones.
  doc_.changeLog().dropLast(last.changes().size());
  commands_[index_ - 1] = std::move(command);
  log(*commands_[index_ - 1], "do", false);
  notify(Event::Merged, commands_[index_ - 1].get());
  notifyCleanChange(wasClean);
  return true;
}

void History::undo() {
  if (!canUndo()) return;
  const bool wasClean = isClean();
  Command& c = *commands_[index_ - 1];
  c.revert(doc_);
  --index_;
  log(c, "undo", true);
  notify(Event::Undone, &c);
  notifyCleanChange(wasClean);
}

void History::redo() {
  if (!canRedo()) return;
  const bool wasClean = isClean();
  Command& c = *commands_[index_];
  // The state is the one the command was first applied in, so it applies again unless the
  // document was changed behind the history's back; then the error says so.
  c.apply(doc_);
  ++index_;
  log(c, "redo", false);
  notify(Event::Redone, &c);
  notifyCleanChange(wasClean);
}

std::string History::undoText() const {
  return canUndo() ? commands_[index_ - 1]->description() : std::string();
}

std::string History::redoText() const {
  return canRedo() ? commands_[index_]->description() : std::string();
}

const Command* History::command(std::size_t i) const {
  return i < commands_.size() ? commands_[i].get() : nullptr;
}

void History::setClean() {
  const bool wasClean = isClean();
  clean_ = static_cast<long>(index_);
  notifyCleanChange(wasClean);
}

void History::clear() {
  const bool wasClean = isClean();
  commands_.clear();
  index_ = 0;
  clean_ = 0;
  notify(Event::Cleared, nullptr);
  notifyCleanChange(wasClean);
}

int History::addObserver(Observer observer) {
  observers_.emplace_back(nextObserverId_, std::move(observer));
  return nextObserverId_++;
}

void History::removeObserver(int id) {
  observers_.erase(std::remove_if(observers_.begin(), observers_.end(),
                                  [id](const auto& o) { return o.first == id; }),
                   observers_.end());
}

void History::log(const Command& command, const char* action, bool swapped) {
  const std::string time = isoUtc(clock_());
  const long step = doc_.changeLog().nextStep();  // one action, however many views it changed
  for (Change ch : command.changes()) {
    if (swapped) std::swap(ch.oldValue, ch.newValue);
    doc_.changeLog().append(
        ChangeEntry{time, action, std::move(ch), command.reason(), command.description(), step});
  }
}

void History::notify(Event event, const Command* command) {
  // A copy, so that an observer may add or remove observers while being called.
  const auto observers = observers_;
  for (const auto& o : observers)
    o.second(event, command);
}

void History::notifyCleanChange(bool wasClean) {
  if (wasClean != isClean()) notify(Event::CleanChanged, nullptr);
}

}  // namespace gts
