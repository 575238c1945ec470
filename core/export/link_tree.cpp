#include "link_tree.h"

#include <string>
#include <system_error>

#include "gts/common/error.h"
#include "gts/io/atomic_file.h"

namespace fs = std::filesystem;

namespace gts::detail {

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
