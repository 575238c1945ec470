#include "gts/io/staged_folder.h"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <mutex>
#include <optional>
#include <regex>
#include <set>
#include <system_error>

#include "gts/common/error.h"
#include "gts/common/numbers.h"
#include "gts/io/atomic_file.h"

namespace fs = std::filesystem;

namespace gts {
namespace {

// "out/" and "out/." name the folder "out": the sibling names need its own name.
fs::path normalized(const fs::path& p) {
  fs::path n = fs::absolute(p).lexically_normal();
  if (!n.has_filename()) n = n.parent_path();
  return n;
}

// A hidden sibling name no other run (of this or another process) uses.
fs::path siblingName(const fs::path& out, const std::string& what) {
  static std::atomic<unsigned> counter{0};
  return out.parent_path() / ("." + out.filename().string() + "." + what + "-" +
                              std::to_string(::getpid()) + "-" + std::to_string(counter++));
}

bool processAlive(long long pid) {
  if (pid <= 0 || pid > 0x7fffffff) return false;
  return ::kill(pid_t(pid), 0) == 0 || errno == EPERM;  // EPERM: alive, someone else's
}

std::mutex registryMutex;
std::set<fs::path>& activeStagings() {
  static std::set<fs::path> paths;
  return paths;
}

// Flushes every file of the file system that holds `folder`, then the folder entry itself.
void syncFileSystemOf(const fs::path& folder) {
  const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) throw Error(folder, "cannot open the folder to sync it");
  const int rc = ::syncfs(fd);
  ::close(fd);
  if (rc != 0) throw Error(folder, "cannot sync the written files to disk (disk full or failing?)");
}

// The siblings that runs killed before commit left beside `out`: working folders are deleted;
// "previous" folders hold the old content of a forced run killed between its two renames.
void cleanStale(const fs::path& out, std::vector<std::string>& notes) {
  const std::string name = out.filename().string();
  const std::regex pattern(
      "^\\." + std::regex_replace(name, std::regex(R"([.^$|()\[\]{}*+?\\])"), R"(\$&)") +
      R"(\.([a-z]+)-(\d{1,10})-(\d{1,10})$)");
  std::error_code ec;
  std::vector<std::pair<fs::path, std::string>> stale;
  for (const auto& e : fs::directory_iterator(out.parent_path(), ec)) {
    const std::string n = e.path().filename().string();
    std::smatch m;
    if (!std::regex_match(n, m, pattern)) continue;
    const std::optional<long long> pid = parseInteger(m[2].str());
    if (pid && processAlive(*pid)) continue;  // another run is still writing it
    stale.emplace_back(e.path(), m[1].str());
  }
  for (const auto& [path, kind] : stale) {
    if (kind == "previous" && !fs::exists(out, ec)) {
      fs::rename(path, out, ec);
      if (!ec) {
        notes.push_back("put back " + out.string() + ": a forced run was killed after moving it " +
                        "aside as " + path.filename().string() + " and before its own output " +
                        "was in place");
        continue;
      }
    }
    fs::remove_all(path, ec);
    if (ec)
      notes.push_back("could not remove " + path.string() +
                      " (left by a killed run): " + ec.message());
    else
      notes.push_back("removed " + path.filename().string() + " beside " + out.string() +
                      ", left incomplete by a run that was killed");
  }
}

}  // namespace

bool insideStagedFolder(const fs::path& file) {
  const fs::path f = fs::absolute(file).lexically_normal();
  std::lock_guard<std::mutex> lock(registryMutex);
  for (const fs::path& s : activeStagings()) {
    auto i = f.begin();
    bool inside = true;
    for (auto p = s.begin(); p != s.end(); ++p, ++i)
      if (i == f.end() || *i != *p) {
        inside = false;
        break;
      }
    if (inside) return true;
  }
  return false;
}

StagedFolder::StagedFolder(const fs::path& out, bool force, const std::string& purpose)
    : out_(normalized(out)), force_(force) {
  std::error_code ec;
  fs::create_directories(out_.parent_path(), ec);
  if (ec) throw Error(out_.parent_path(), "cannot create the folder: " + ec.message());
  cleanStale(out_, notes_);
  if (fs::exists(out_, ec)) {
    if (!fs::is_directory(out_, ec)) throw Error(out_, "exists and is not a folder");
    if (!force && !fs::is_empty(out_, ec))
      throw Error(out_, "output folder is not empty (use --force to replace it)");
  }
  staging_ = siblingName(out_, purpose);
  fs::create_directory(staging_, ec);
  if (ec) throw Error(staging_, "cannot create the working folder: " + ec.message());
  std::lock_guard<std::mutex> lock(registryMutex);
  activeStagings().insert(staging_);
}

StagedFolder::~StagedFolder() {
  {
    std::lock_guard<std::mutex> lock(registryMutex);
    activeStagings().erase(staging_);
  }
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);  // best effort: a destructor must not throw
}

void StagedFolder::commit() {
  // Durable before visible: a crash after the rename must not show a folder of empty files.
  syncFileSystemOf(staging_);
  std::error_code ec;
  fs::path previous;
  if (!force_) {
    // Not asked to replace anything: rename onto OUT, which the system refuses when OUT is not
    // empty, so files that appeared there during a long run (another run, say) stay.
    fs::rename(staging_, out_, ec);
    if (ec)
      throw Error(out_, "cannot move the finished output into place (" + ec.message() +
                            "); was the folder filled meanwhile? Use --force to replace it");
  } else {
    if (fs::exists(out_, ec)) {
      previous = siblingName(out_, "previous");
      fs::rename(out_, previous, ec);
      if (ec) throw Error(out_, "cannot move the previous content aside: " + ec.message());
    }
    fs::rename(staging_, out_, ec);
    if (ec) {
      const std::string why = ec.message();
      if (!previous.empty()) fs::rename(previous, out_, ec);
      throw Error(out_, "cannot move the finished output into place: " + why);
    }
  }
  committed_ = true;
  syncFolder(out_.parent_path());
  // The new output is complete in place; the old one is only removed now, so at no point is
  // there neither.
  if (!previous.empty()) fs::remove_all(previous, ec);
}

}  // namespace gts
