#pragma once
// Organized XYZRGB(A) point clouds in PCD files, read and written with PCL, exchanged with the
// rest of the core as OpenCV matrices (so no PCL header leaks out of core/io).
#include <Eigen/Core>
#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "gts/dataset/camera.h"

namespace gts {

struct OrganizedCloud {
  cv::Mat xyz;    // CV_32FC3, NaN where there is no measurement
  cv::Mat color;  // BGR8; empty when the file has no rgb/rgba field
};

enum class PcdEncoding { Ascii, Binary, BinaryCompressed };

// Throws gts::Error naming the file when it is missing, truncated, unorganized or lacks x/y/z.
OrganizedCloud readOrganizedPcd(const std::filesystem::path& file);
// The finite points of any XYZ(RGB) cloud, e.g. a TUW 3D_model.pcd, as N x 1 matrices.
OrganizedCloud readPcdPoints(const std::filesystem::path& file);
// Writes atomically. An N x 1 cloud is written unorganized.
void writePcd(const std::filesystem::path& file, const OrganizedCloud& cloud,
              PcdEncoding encoding = PcdEncoding::BinaryCompressed);

// What a PCD header says, read without the points (cheap enough to list a folder of clouds).
struct PcdHeader {
  int width = 0, height = 0;
  std::vector<std::string> fields;
  bool organized() const { return height > 1; }
  bool has(const std::string& field) const {
    return std::find(fields.begin(), fields.end(), field) != fields.end();
  }
};
// Throws gts::Error naming the file when it is missing or its header is not PCD.
PcdHeader readPcdHeader(const std::filesystem::path& file);
// One integer field of every point, e.g. the `idx` field of the object-index PCDs of the
// distributed TUW datasets. Throws gts::Error naming the file when the field is missing.
std::vector<int> readPcdIntField(const std::filesystem::path& file, const std::string& field);

// Depth (CV_32F, z, 0 = none) of an organized cloud.
cv::Mat depthFromCloud(const cv::Mat& xyz);
// Organized cloud of a depth image through the pinhole model.
cv::Mat cloudFromDepth(const cv::Mat& depth, const CameraIntrinsics& k);

// Least-squares pinhole intrinsics of an organized cloud: u = fx x/z + cx, v = fy y/z + cy over
// all valid points. Throws gts::Error (naming `file`, for the message) with fewer than 100 points.
CameraIntrinsics intrinsicsFromCloud(const cv::Mat& xyz, const std::filesystem::path& file = {});

// Coloured points (BGR) on a voxel grid of `leaf` metres (PCL's VoxelGrid: each voxel's mean
// point and colour), as N x 1 matrices: an object's model cloud from its views' points.
OrganizedCloud voxelGridCloud(const std::vector<Eigen::Vector3f>& points,
                              const std::vector<cv::Vec3b>& colors, double leaf);

}  // namespace gts
