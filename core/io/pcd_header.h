#pragma once
// Our own reading of a PCD header, done before a file is handed to PCL: PCL 1.13 crashes on some
// malformed headers and maps truncated binary bodies past the end of the file, so every file is
// checked here first and rejected with a gts::Error that names it.
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace gts::detail {

struct PcdHeaderText {
  std::vector<std::string> fields;
  std::vector<int> sizes;   // bytes per element of each field
  std::vector<char> types;  // 'F', 'I' or 'U'
  std::vector<int> counts;  // elements per field
  long long width = 0, height = 1, points = 0;
  std::string data;               // "ascii", "binary" or "binary_compressed"
  std::size_t bodyOffset = 0;     // first byte after the DATA line
  std::size_t pointSize() const;  // bytes of one point in a binary body
};

// Parses the header; throws gts::Error naming `file` when it is missing or not a PCD header.
PcdHeaderText parsePcdHeader(const std::filesystem::path& file);
// Checks that a binary or compressed body holds every point the header promises; throws
// gts::Error naming `file` when it is truncated. ASCII bodies are checked after reading.
void checkPcdBody(const std::filesystem::path& file, const PcdHeaderText& header);

}  // namespace gts::detail
