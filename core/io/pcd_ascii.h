#pragma once
// The body of an ASCII PCD file, read by us rather than by PCL: PCL 1.13 turns a token that is
// not a number into 0 without a word (through atof, which also follows the C locale, so a
// comma-decimal locale reads "0.5" as 0), and skips lines with the wrong number of values.
#include <cstdint>
#include <filesystem>
#include <vector>

#include "pcd_header.h"

namespace gts::detail {

struct PcdAsciiBody {
  std::vector<std::uint8_t> data;  // points packed field after field (offsets as in the header)
  bool dense = true;               // no NaN in any floating-point value
};

// Reads every point the header promises; throws gts::Error naming `file` and the line of the
// first value that is not a number of its field's type, a line with too few or too many values,
// a missing point or extra points.
PcdAsciiBody readPcdAsciiBody(const std::filesystem::path& file, const PcdHeaderText& header);

}  // namespace gts::detail
