#include "staged_folder.h"

#include <unistd.h>

#include <atomic>
#include <string>
#include <system_error>

#include "gts/common/error.h"
#include "gts/io/atomic_file.h"

namespace fs = std::filesystem;

namespace gts::detail {
namespace {

// "out/" and "out/." name the folder "out": the sibling names need its own name.
fs::path normalized(const fs::path& p) {
  fs::path n = fs::absolute(p).lexically_normal();
  if (!n.has_filename()) n = n.parent_path();
  return n;
}

// A hidden sibling name no other export (of this or another process) uses.
fs::path siblingName(const fs::path& out, const char* what) {
  static std::atomic<unsigned> counter{0};
  return out.parent_path() / ("." + out.filename().string() + "." + what + "-" +
                              std::to_string(::getpid()) + "-" + std::to_string(counter++));
}

}  // namespace

StagedFolder::StagedFolder(const fs::path& out, bool force) : out_(normalized(out)), force_(force) {
  std::error_code ec;
  if (fs::exists(out_, ec)) {
    if (!fs::is_directory(out_, ec)) throw Error(out_, "exists and is not a folder");
    if (!force && !fs::is_empty(out_, ec))
      throw Error(out_, "output folder is not empty (use --force to replace it)");
  }
  fs::create_directories(out_.parent_path(), ec);
  if (ec) throw Error(out_.parent_path(), "cannot create the folder: " + ec.message());
  staging_ = siblingName(out_, "export");
  fs::create_directory(staging_, ec);
  if (ec) throw Error(staging_, "cannot create the export's working folder: " + ec.message());
}

StagedFolder::~StagedFolder() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);  // best effort: a destructor must not throw
}

void StagedFolder::commit() {
  std::error_code ec;
  fs::path previous;
  if (!force_) {
    // Not asked to replace anything: rename onto OUT, which the system refuses when OUT is not
    // empty, so files that appeared there during a long export (another export, say) stay.
    fs::rename(staging_, out_, ec);
    if (ec)
      throw Error(out_, "cannot move the finished export into place (" + ec.message() +
                            "); was the folder filled meanwhile? Use --force to replace it");
    committed_ = true;
    return;
  }
  if (fs::exists(out_, ec)) {
    previous = siblingName(out_, "previous");
    fs::rename(out_, previous, ec);
    if (ec) throw Error(out_, "cannot move the previous content aside: " + ec.message());
  }
  fs::rename(staging_, out_, ec);
  if (ec) {
    const std::string why = ec.message();
    if (!previous.empty()) fs::rename(previous, out_, ec);
    throw Error(out_, "cannot move the finished export into place: " + why);
  }
  committed_ = true;
  // The new export is complete in place; the old one is only removed now, so at no point is
  // there neither.
  if (!previous.empty()) fs::remove_all(previous, ec);
}

LinkCounts linkTree(const fs::path& from, const fs::path& to) {
  LinkCounts counts;
  std::error_code ec;
  fs::create_directories(to, ec);
  if (ec) throw Error(to, "cannot create the folder: " + ec.message());
  for (auto it = fs::recursive_directory_iterator(from, ec); !ec && it != fs::end(it);
       it.increment(ec)) {
    const fs::path target = to / fs::relative(it->path(), from);
    if (it->is_directory()) {
      fs::create_directories(target, ec);
      if (ec) throw Error(target, "cannot create the folder: " + ec.message());
      continue;
    }
    if (!it->is_regular_file()) continue;
    fs::create_hard_link(it->path(), target, ec);
    if (!ec) {
      ++counts.linked;
      continue;
    }
    // File systems without hard links (FAT, some network shares) get a copy.
    ec.clear();
    const fs::path source = it->path();
    writeAtomically(target, [&](const fs::path& tmp) {
      std::error_code copyError;
      fs::copy_file(source, tmp, fs::copy_options::overwrite_existing, copyError);
      if (copyError) throw Error(source, "cannot copy the file: " + copyError.message());
    });
    ++counts.copied;
  }
  if (ec) throw Error(from, "cannot list the folder: " + ec.message());
  return counts;
}

}  // namespace gts::detail
