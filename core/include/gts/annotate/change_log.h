#pragma once
// The change log of a project: every edit a user made, undid or redid, with what it changed from
// and to, when and why. It is kept in the project file, so it outlives the undo history (which
// ends with the session) and lets a dataset's corrections be audited.
#include <chrono>
#include <cstddef>
#include <string>
#include <vector>

namespace gts {

// One field of one thing changed by a command.
struct Change {
  int sceneId = 0, viewId = 0, objectId = 0;
  // The instance index K, or for field "hypothesis" the hypothesis's index in its view.
  int index = 0;
  // "label", "pose", "instance" (present / absent) or "hypothesis" (pending / rejected /
  // promoted).
  std::string field;
  std::string oldValue, newValue;
};

struct ChangeEntry {
  std::string time;     // UTC, ISO 8601: 2024-05-01T12:34:56Z
  std::string action;   // "do", "undo" or "redo"
  Change change;        // for "undo", old and new are swapped: it says what the undo did
  std::string reason;   // the free text given with the command, often empty
  std::string command;  // the command's description, e.g. "Set label to visible"
  // The user's action it belongs to: every entry of one do, undo or redo of one command shares
  // it (a pose edit in every view of a scene is one action of several entries, one per view).
  // Increasing through the log; 0 in logs written before steps were kept.
  long step = 0;
};

class ChangeLog {
 public:
  void append(ChangeEntry entry) { entries_.push_back(std::move(entry)); }
  const std::vector<ChangeEntry>& entries() const { return entries_; }
  std::size_t size() const { return entries_.size(); }
  bool empty() const { return entries_.empty(); }
  void clear() { entries_.clear(); }
  // Drops the last n entries (all when there are fewer).
  void dropLast(std::size_t n) { entries_.resize(n < entries_.size() ? entries_.size() - n : 0); }
  // The step the next action's entries get.
  long nextStep() const;
  // How many user actions the log holds (do, undo and redo each count once, however many views
  // they changed). Entries without a step (older logs) count by runs of the same time, action
  // and command.
  std::size_t actionCount() const;

  // One header line, then one line per entry:
  // time,action,step,scene,view,object,index,field,old,new,reason,command (RFC 4180 quoting).
  std::string toCsv() const;

 private:
  std::vector<ChangeEntry> entries_;
};

// "2024-05-01T12:34:56Z": whole seconds, because the log's order already orders edits.
std::string isoUtc(std::chrono::system_clock::time_point t);

}  // namespace gts
