#include "image_file.h"

#include <opencv2/imgcodecs.hpp>

#include "file_exists.h"
#include "gts/common/error.h"

namespace fs = std::filesystem;

namespace gts::detail {

cv::Mat readImage(const fs::path& file, int flags) {
  if (!detail::fileExists(file)) throw Error(file, "file does not exist");
  cv::Mat m;
  try {
    m = cv::imread(file.string(), flags);
  } catch (const cv::Exception& e) {
    // OpenCV refuses images over its pixel limit (2^30) with an assertion of its own.
    throw Error(file, "cannot be decoded as an image (too large or corrupt: " + e.msg + ")");
  }
  if (m.empty()) throw Error(file, "cannot be decoded as an image");
  return m;
}

std::string imageTypeText(const cv::Mat& image) {
  const int depth = image.depth();
  const char* bits = depth == CV_8U || depth == CV_8S     ? "8-bit"
                     : depth == CV_16U || depth == CV_16S ? "16-bit"
                     : depth == CV_32F                    ? "32-bit float"
                                                          : "other";
  return std::string(bits) + " " + std::to_string(image.channels()) + "-channel";
}

}  // namespace gts::detail
