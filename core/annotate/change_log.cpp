#include "gts/annotate/change_log.h"

#include <algorithm>
#include <ctime>

#include "gts/common/csv.h"

namespace gts {

long ChangeLog::nextStep() const {
  long last = 0;
  for (const ChangeEntry& e : entries_)
    last = std::max(last, e.step);
  return last + 1;
}

std::size_t ChangeLog::actionCount() const {
  std::size_t n = 0;
  const ChangeEntry* previous = nullptr;
  for (const ChangeEntry& e : entries_) {
    const bool same = previous && (e.step != 0 ? e.step == previous->step
                                               : previous->step == 0 && e.time == previous->time &&
                                                     e.action == previous->action &&
                                                     e.command == previous->command);
    n += !same;
    previous = &e;
  }
  return n;
}

std::string ChangeLog::toCsv() const {
  std::string out = "time,action,step,scene,view,object,index,field,old,new,reason,command\n";
  for (const ChangeEntry& e : entries_) {
    const Change& c = e.change;
    out += csvField(e.time) + "," + csvField(e.action) + "," + std::to_string(e.step) + "," +
           std::to_string(c.sceneId) + "," + std::to_string(c.viewId) + "," +
           std::to_string(c.objectId) + "," + std::to_string(c.index) + "," + csvField(c.field) +
           "," + csvField(c.oldValue) + "," + csvField(c.newValue) + "," + csvField(e.reason) +
           "," + csvField(e.command) + "\n";
  }
  return out;
}

std::string isoUtc(std::chrono::system_clock::time_point t) {
  const std::time_t seconds = std::chrono::system_clock::to_time_t(t);
  std::tm utc{};
  gmtime_r(&seconds, &utc);  // POSIX; thread-safe unlike std::gmtime
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return buf;
}

}  // namespace gts
