#pragma once
// Our own reading of a PCD header, done before a file is handed to PCL: PCL 1.13 crashes on some
// malformed headers and maps truncated binary bodies past the end of the file, so every file is
// checked here first and rejected with a gts::Error that names it.
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace gts::detail {

constexpr long long kMaxPcdPoints = 2147483647;  // PCL indexes points with int32
constexpr int kMaxPcdCount = 1 << 20;            // elements of one field (a histogram is 308)
constexpr std::size_t kMaxPcdPointBytes = 1 << 24;

struct PcdHeaderText {
  std::vector<std::string> fields;
  std::vector<int> sizes;   // bytes per element of each field
  std::vector<char> types;  // 'F', 'I' or 'U'
  std::vector<int> counts;  // elements per field
  long long width = 0, height = 1, points = 0;
  std::string data;               // "ascii", "binary" or "binary_compressed"
  std::size_t bodyOffset = 0;     // first byte after the DATA line
  std::size_t headerLines = 0;    // lines up to and including DATA
  std::size_t pointSize() const;  // bytes of one point in a binary body
};

// Parses the header; throws gts::Error naming `file` when it is missing or not a PCD header.
// The sizes it accepts cannot overflow: SIZE is 1, 2, 4 or 8, COUNT at most kMaxPcdCount,
// WIDTH x HEIGHT at most kMaxPcdPoints, a point at most kMaxPcdPointBytes, so points x
// pointSize() fits in 64 bits.
PcdHeaderText parsePcdHeader(const std::filesystem::path& file);
// Checks that a binary or compressed body holds every point the header promises; throws
// gts::Error naming `file` when it is truncated. ASCII bodies are checked after reading.
void checkPcdBody(const std::filesystem::path& file, const PcdHeaderText& header);

}  // namespace gts::detail
