#pragma once
// Writing files without ever leaving a half-written one behind: everything is written to a
// temporary file in the same folder and renamed over the target only when complete.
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

// Prepares an output folder: creates it, or when it exists and is not empty refuses with a
// gts::Error unless `force`, in which case its content is removed first.
void prepareOutputFolder(const std::filesystem::path& folder, bool force);

}  // namespace gts
