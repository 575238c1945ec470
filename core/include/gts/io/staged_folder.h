#pragma once
// An output folder built beside its final place and swapped in when complete, so that a user
// never finds a half-written dataset under the name they asked for, and `--force` never
// destroys the old content before the new one is complete.
#include <filesystem>
#include <string>
#include <vector>

namespace gts {

// Refuses a non-empty `out` unless `force` (gts::Error naming it), then creates a hidden sibling
// folder (.NAME.<purpose>-PID-N, on the same file system, so the final rename is one step) to
// build in. commit() makes everything written there durable (syncfs), renames it to `out`
// (moving a previous `out` aside first and deleting it once the new one is in place) and syncs
// the parent folder; without commit() the destructor deletes the sibling, so a cancelled or
// failed run leaves `out` as it was.
//
// Runs that were killed leave their siblings behind. The constructor cleans up after any whose
// process is gone: a working folder is deleted, and the previous content of a forced run killed
// between its two renames is put back where `out` was (or deleted when the new `out` did land).
// notes() says what was done.
class StagedFolder {
 public:
  StagedFolder(const std::filesystem::path& out, bool force, const std::string& purpose);
  ~StagedFolder();
  StagedFolder(const StagedFolder&) = delete;
  StagedFolder& operator=(const StagedFolder&) = delete;

  const std::filesystem::path& path() const { return staging_; }  // build here
  const std::filesystem::path& out() const { return out_; }
  const std::vector<std::string>& notes() const { return notes_; }
  // Throws gts::Error naming `out` when the rename fails (the previous `out` is then put back).
  void commit();

 private:
  std::filesystem::path out_, staging_;
  bool force_ = false;
  bool committed_ = false;
  std::vector<std::string> notes_;
};

// Whether `file` lies inside the working folder of a StagedFolder of this process that is not
// committed yet. The atomic file writer syncs each file it writes, except there: commit() syncs
// the whole folder at once, which costs one call instead of one per file.
bool insideStagedFolder(const std::filesystem::path& file);

}  // namespace gts
