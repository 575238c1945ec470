#pragma once
// Text fields in the CSV files the core writes (change logs, evaluation reports).
#include <string>
#include <string_view>

namespace gts {

// `text` as one CSV field (RFC 4180): quoted when it holds a comma, a quote or a line break,
// with its quotes doubled.
std::string csvField(std::string_view text);

}  // namespace gts
