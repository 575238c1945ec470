// PNG images as the BOP reader takes them: depth (16-bit), masks (grey), colour; and the
// conversions applied to what it returns.
#include <opencv2/imgcodecs.hpp>

#include "bop_images.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gts;
  const auto file = fuzz::writeInput("input.png", data, size);
  fuzz::refusedOnlyWithError([&] {
    const cv::Mat depth = bop::readImage(file, cv::IMREAD_UNCHANGED);
    (void)bop::imageTypeText(depth);
    if (depth.type() == CV_16UC1) bop::depthFromBop(depth, 0.1);
  });
  fuzz::refusedOnlyWithError([&] { bop::binaryMask(bop::readImage(file, cv::IMREAD_GRAYSCALE)); });
  fuzz::refusedOnlyWithError([&] { bop::readImage(file, cv::IMREAD_COLOR); });
  return 0;
}
