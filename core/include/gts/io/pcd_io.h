#pragma once
// Organized XYZRGB(A) point clouds in PCD files, read and written with PCL, exchanged with the
// rest of the core as OpenCV matrices (so no PCL header leaks out of core/io).
#include <filesystem>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "gts/dataset/camera.h"

namespace gts {

struct OrganizedCloud {
  cv::Mat xyz;    // CV_32FC3, NaN where there is no measurement
  cv::Mat color;  // BGR8
};

enum class PcdEncoding { Ascii, Binary, BinaryCompressed };

// Throws gts::Error naming the file when it is missing, truncated, unorganized or lacks x/y/z.
OrganizedCloud readOrganizedPcd(const std::filesystem::path& file);
// Unorganized XYZ(RGB) cloud, e.g. a TUW 3D_model.pcd: returns N x 1 matrices.
OrganizedCloud readPcdPoints(const std::filesystem::path& file);
// Writes atomically. An N x 1 cloud is written unorganized.
void writePcd(const std::filesystem::path& file, const OrganizedCloud& cloud,
              PcdEncoding encoding = PcdEncoding::BinaryCompressed);

// Depth (CV_32F, z, 0 = none) of an organized cloud.
cv::Mat depthFromCloud(const cv::Mat& xyz);
// Organized cloud of a depth image through the pinhole model.
cv::Mat cloudFromDepth(const cv::Mat& depth, const CameraIntrinsics& k);

// Least-squares pinhole intrinsics of an organized cloud: u = fx x/z + cx, v = fy y/z + cy over
// all valid points. Throws gts::Error (naming `file`, for the message) with fewer than 100 points.
CameraIntrinsics intrinsicsFromCloud(const cv::Mat& xyz, const std::filesystem::path& file = {});

}  // namespace gts
