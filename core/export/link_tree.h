#pragma once
// The sharing of files between the exported datasets by hard links.
#include <cstddef>
#include <filesystem>

namespace gts::detail {

struct LinkCounts {
  std::size_t linked = 0, copied = 0;
};

// Recreates the tree of `from` under `to`: folders are created, files hard-linked, or copied
// (atomically) where the file system refuses a link. Throws gts::Error naming the file.
LinkCounts linkTree(const std::filesystem::path& from, const std::filesystem::path& to);

}  // namespace gts::detail
