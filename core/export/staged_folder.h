#pragma once
// The output folder of an export, built beside its final place and swapped in when complete, and
// the sharing of files between the exported datasets by hard links.
#include <cstddef>
#include <filesystem>

namespace gts::detail {

// Refuses a non-empty `out` unless `force` (gts::Error naming it), then creates a hidden
// sibling folder (.NAME.export-PID-N, on the same file system, so the final rename is one
// step) to build in. commit() renames it to `out`, moving a previous `out` aside first and
// deleting it once the new one is in place; without commit() the destructor deletes the
// sibling, so a cancelled or failed export leaves `out` as it was.
class StagedFolder {
 public:
  StagedFolder(const std::filesystem::path& out, bool force);
  ~StagedFolder();
  StagedFolder(const StagedFolder&) = delete;
  StagedFolder& operator=(const StagedFolder&) = delete;

  const std::filesystem::path& path() const { return staging_; }  // build here
  const std::filesystem::path& out() const { return out_; }
  // Throws gts::Error naming `out` when the rename fails (the previous `out` is then put back).
  void commit();

 private:
  std::filesystem::path out_, staging_;
  bool force_ = false;
  bool committed_ = false;
};

struct LinkCounts {
  std::size_t linked = 0, copied = 0;
};

// Recreates the tree of `from` under `to`: folders are created, files hard-linked, or copied
// (atomically) where the file system refuses a link. Throws gts::Error naming the file.
LinkCounts linkTree(const std::filesystem::path& from, const std::filesystem::path& to);

}  // namespace gts::detail
