#pragma once
// Writing files without ever leaving a half-written one behind: everything is written to a
// temporary file in the same folder, flushed to disk (fsync), renamed over the target only when
// complete, and the folder synced so that the rename itself survives a power cut. Inside the
// working folder of a StagedFolder the per-file syncs are left to its commit(), which syncs
// the whole folder in one call.
#include <filesystem>
#include <functional>
#include <string>

namespace gts {

// Calls write(tmpPath) and renames tmpPath to `target` when it returns; on an exception the
// temporary file is removed and the target is untouched. Throws gts::Error naming the target.
void writeAtomically(const std::filesystem::path& target,
                     const std::function<void(const std::filesystem::path& tmp)>& write);
// Writes `text` to `target` atomically.
void writeTextAtomically(const std::filesystem::path& target, const std::string& text);
// Reads a whole text file; throws gts::Error naming it when it is missing or unreadable.
std::string readTextFile(const std::filesystem::path& file);

// fsync of a folder, so that the renames and new entries in it are on disk. Throws gts::Error.
void syncFolder(const std::filesystem::path& folder);

// Prepares an output folder: creates it, or refuses with a gts::Error naming it when it exists
// and is not empty. It never deletes anything: output that replaces a folder is built in a
// StagedFolder (gts/io/staged_folder.h) and swapped in when complete.
void prepareOutputFolder(const std::filesystem::path& folder);

}  // namespace gts
