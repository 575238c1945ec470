#include "bop_images.h"

#include <cmath>
#include <fstream>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "gts/common/error.h"
#include "gts/io/atomic_file.h"
#include "gts/io/bop_format.h"

namespace fs = std::filesystem;

namespace gts::bop {

void writePng(const fs::path& file, const cv::Mat& image) {
  // Encoded to memory first: cv::imwrite picks the codec from the extension, and the atomic
  // writer's temporary name does not end in .png.
  std::vector<uchar> bytes;
  if (image.empty() || !cv::imencode(".png", image, bytes))
    throw Error(file, "cannot encode the image as PNG");
  writeAtomically(file, [&](const fs::path& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
    out.flush();
    if (!out) throw Error(file, "cannot write the file (disk full or no permission?)");
  });
}

BopDepth depthToBop(const cv::Mat& metres) {
  CV_Assert(metres.type() == CV_32F);
  double farthest = 0;
  for (int r = 0; r < metres.rows; ++r)
    for (int c = 0; c < metres.cols; ++c) {
      const float z = metres.at<float>(r, c);
      if (std::isfinite(z) && z > farthest) farthest = z;
    }
  BopDepth d;
  d.depthScale = farthest * 1000.0 / kDepthScale <= 65535.0 ? kDepthScale : kFarDepthScale;
  d.counts = cv::Mat::zeros(metres.size(), CV_16U);
  const double countsPerMetre = 1000.0 / d.depthScale;
  for (int r = 0; r < metres.rows; ++r)
    for (int c = 0; c < metres.cols; ++c) {
      const float z = metres.at<float>(r, c);
      if (!std::isfinite(z) || z <= 0) continue;
      const double n = std::round(z * countsPerMetre);
      // Beyond 65.5 m is no plausible RGB-D measurement; dropping it beats wrapping around.
      if (n >= 1 && n <= 65535) d.counts.at<uint16_t>(r, c) = uint16_t(n);
    }
  return d;
}

cv::Mat depthFromBop(const cv::Mat& counts, double depthScale) {
  cv::Mat metres;
  counts.convertTo(metres, CV_32F, depthScale / 1000.0);
  return metres;
}

cv::Mat binaryMask(const cv::Mat& mask) {
  cv::Mat gray = mask;
  if (mask.channels() != 1) cv::extractChannel(mask, gray, 0);
  cv::Mat out = cv::Mat::zeros(mask.size(), CV_8U);
  out.setTo(255, gray != 0);
  return out;
}

}  // namespace gts::bop
