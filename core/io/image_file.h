#pragma once
// Reading an image file (private to core/io) with errors that name it.
#include <filesystem>
#include <string>

#include <opencv2/core/mat.hpp>

namespace gts::detail {

// cv::imread with `flags`; a missing, undecodable or implausibly large file -> gts::Error naming
// it (OpenCV's own exceptions, e.g. for a header claiming 100000x100000, included).
cv::Mat readImage(const std::filesystem::path& file, int flags);
// "16-bit 1-channel", "8-bit 3-channel", ... for messages.
std::string imageTypeText(const cv::Mat& image);

}  // namespace gts::detail
