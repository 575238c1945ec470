#pragma once
// Whether a path names something, without throwing (private to core/io).
#include <filesystem>
#include <system_error>

namespace gts::detail {

// std::filesystem::exists(path) throws on a name the system refuses (longer than NAME_MAX, a
// component that is a file, ...) — and such names come from the files we read: a PLY's
// TextureFile, an OBJ's mtllib and map_Kd. Callers report "does not exist" with the name instead.
inline bool fileExists(const std::filesystem::path& path) noexcept {
  std::error_code ec;
  return std::filesystem::exists(path, ec) && !ec;
}

}  // namespace gts::detail
