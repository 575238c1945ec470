#include "gts/io/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include "file_exists.h"
#include "gts/common/error.h"
#include "gts/io/staged_folder.h"

namespace fs = std::filesystem;

namespace gts {

namespace {
// A temporary name in the target's folder (so the final rename stays on one file system) that
// no other writer in this or another process uses at the same time.
fs::path temporaryNameFor(const fs::path& target) {
  static std::atomic<unsigned> counter{0};
  return target.parent_path() / ("." + target.filename().string() + ".tmp" +
                                 std::to_string(::getpid()) + "_" + std::to_string(counter++));
}
// fsync of a file or folder; false when it cannot be opened or synced.
bool syncPath(const fs::path& p, bool folder) {
  const int fd = ::open(p.c_str(), (folder ? O_RDONLY | O_DIRECTORY : O_RDONLY) | O_CLOEXEC);
  if (fd < 0) return false;
  const bool ok = ::fsync(fd) == 0;
  ::close(fd);
  return ok;
}

}  // namespace

void syncFolder(const fs::path& folder) {
  if (!syncPath(folder.empty() ? fs::path(".") : folder, true))
    throw Error(folder, std::string("cannot sync the folder to disk: ") + std::strerror(errno));
}

void writeAtomically(const fs::path& target, const std::function<void(const fs::path&)>& write) {
  std::error_code ec;
  if (!target.parent_path().empty()) fs::create_directories(target.parent_path(), ec);
  if (ec) throw Error(target, "cannot create its folder: " + ec.message());
  const fs::path tmp = temporaryNameFor(target);
  try {
    write(tmp);
  } catch (...) {
    fs::remove(tmp, ec);
    throw;
  }
  if (!detail::fileExists(tmp)) throw Error(target, "the writer produced no file");
  const bool durableLater = insideStagedFolder(target);
  if (!durableLater && !syncPath(tmp, false)) {
    const std::string why = std::strerror(errno);
    fs::remove(tmp, ec);
    throw Error(target, "cannot flush the file to disk: " + why);
  }
  fs::rename(tmp, target, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw Error(target, "cannot replace the file: " + ec.message());
  }
  if (!durableLater) syncFolder(target.parent_path());
}

void writeTextAtomically(const fs::path& target, const std::string& text) {
  writeAtomically(target, [&](const fs::path& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    out.flush();
    if (!out) throw Error(target, "cannot write the file (disk full or no permission?)");
  });
}

std::string readTextFile(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    throw Error(file,
                detail::fileExists(file) ? "cannot be read (permission?)" : "file does not exist");
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void prepareOutputFolder(const fs::path& folder) {
  std::error_code ec;
  if (fs::exists(folder, ec)) {
    if (!fs::is_directory(folder, ec)) throw Error(folder, "exists and is not a folder");
    if (!fs::is_empty(folder, ec)) throw Error(folder, "output folder is not empty");
    return;
  }
  fs::create_directories(folder, ec);
  if (ec) throw Error(folder, "cannot create the folder: " + ec.message());
}

}  // namespace gts
