#pragma once
// Images of the BOP layout (private to core/io): PNG writing through an atomic replace, reading
// with errors that name the file, and BOP's uint16 depth <-> the core's float metres.
#include <filesystem>

#include <opencv2/core/mat.hpp>

#include "image_file.h"

namespace gts::bop {

// Encodes `image` as PNG (whatever the extension of `file`) and writes it atomically.
void writePng(const std::filesystem::path& file, const cv::Mat& image);
using detail::imageTypeText;
using detail::readImage;

struct BopDepth {
  cv::Mat counts;     // CV_16U, counts * depthScale = mm, 0 = no measurement
  double depthScale;  // mm per count
};
// Metres (CV_32F, 0 / NaN / negative = none) to BOP counts at kDepthScale, or kFarDepthScale
// when the farthest measurement would not fit into 16 bits at the finer unit.
BopDepth depthToBop(const cv::Mat& metres);
// BOP counts to metres; 0 stays 0.
cv::Mat depthFromBop(const cv::Mat& counts, double depthScale);

// 0/255 CV_8U mask of any non-zero pixel of `mask` (BOP's mask convention).
cv::Mat binaryMask(const cv::Mat& mask);

}  // namespace gts::bop
