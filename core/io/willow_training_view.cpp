// Training views of a TUW object (models/object_NN/views/), in both spellings: indices as text
// (one pixel index per line) or as a PCD with an `idx` field; poses with 16 numbers or 17 (a
// leading extra number).
#include <cmath>
#include <opencv2/imgcodecs.hpp>

#include "gts/common/error.h"
#include "gts/io/pcd_io.h"
#include "gts/io/willow_format.h"
#include "image_file.h"
#include "willow_layout.h"

namespace fs = std::filesystem;

namespace gts {
namespace {

std::vector<int> readIndices(const fs::path& file, int pixelCount) {
  std::vector<int> indices;
  if (file.extension() == ".pcd") {
    indices = readPcdIntField(file, "idx");
  } else {
    for (double v : detail::readNumbers(file)) {
      if (v != std::floor(v) || std::abs(v) > 2e9)
        throw Error(file, "index " + std::to_string(v) + " is not a pixel index");
      indices.push_back(int(v));
    }
  }
  for (int i : indices)
    if (i < 0 || i >= pixelCount)
      throw Error(file, "pixel index " + std::to_string(i) + " is outside the view's " +
                            std::to_string(pixelCount) + " pixels");
  return indices;
}

}  // namespace

TrainingViewData readWillowTrainingView(const TrainingView& view) {
  if (view.cloud.empty()) throw Error("training view has no cloud file");
  TrainingViewData data;
  OrganizedCloud cloud = readOrganizedPcd(view.cloud);
  data.intrinsics = intrinsicsFromCloud(cloud.xyz, view.cloud);
  data.cloud = std::move(cloud.xyz);
  data.color = std::move(cloud.color);
  if (!view.color.empty()) {
    cv::Mat png = detail::readImage(view.color, cv::IMREAD_COLOR);
    if (png.size() != data.cloud.size())
      throw Error(view.color,
                  "image is " + std::to_string(png.cols) + "x" + std::to_string(png.rows) +
                      " but its cloud " + view.cloud.filename().string() + " is " +
                      std::to_string(data.cloud.cols) + "x" + std::to_string(data.cloud.rows));
    data.color = png;
  }
  if (view.indices.empty())
    throw Error(view.cloud, "training view has no object_indices file beside it");
  data.objectIndices = readIndices(view.indices, data.cloud.rows * data.cloud.cols);
  if (view.pose.empty()) throw Error(view.cloud, "training view has no pose file beside it");
  data.cameraToObject = detail::readPoseFile(view.pose, /*leadingExtra=*/true);
  return data;
}

}  // namespace gts
