#include "gts/io/atomic_file.h"

#include <unistd.h>
#include <atomic>
#include <fstream>
#include <sstream>

#include "gts/common/error.h"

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
}  // namespace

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
  if (!fs::exists(tmp)) throw Error(target, "the writer produced no file");
  fs::rename(tmp, target, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw Error(target, "cannot replace the file: " + ec.message());
  }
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
    throw Error(file, fs::exists(file) ? "cannot be read (permission?)" : "file does not exist");
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void prepareOutputFolder(const fs::path& folder, bool force) {
  std::error_code ec;
  if (fs::exists(folder, ec)) {
    if (!fs::is_directory(folder, ec)) throw Error(folder, "exists and is not a folder");
    if (!fs::is_empty(folder, ec)) {
      if (!force)
        throw Error(folder, "output folder is not empty (use --force to replace its content)");
      for (const auto& entry : fs::directory_iterator(folder))
        fs::remove_all(entry.path(), ec);
      if (ec) throw Error(folder, "cannot empty the folder: " + ec.message());
    }
    return;
  }
  fs::create_directories(folder, ec);
  if (ec) throw Error(folder, "cannot create the folder: " + ec.message());
}

}  // namespace gts
