#include "gts/detect/split.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace gts::detect {

std::vector<Cluster> restOfCluster(const DetectionView& view, const Eigen::Vector4d& plane,
                                   const Cluster& cluster, const RefineIndex& models, int object,
                                   const Eigen::Isometry3d& pose, const SplitParams& params) {
  const cv::Mat& xyz = view.cloud;
  std::vector<int> withDepth;
  std::vector<Eigen::Vector3f> points;
  withDepth.reserve(cluster.pixels.size());
  points.reserve(cluster.pixels.size());
  for (int px : cluster.pixels) {
    const cv::Vec3f& q = xyz.at<cv::Vec3f>(px / xyz.cols, px % xyz.cols);
    if (!std::isfinite(q[2]) || q[2] <= 0) continue;
    withDepth.push_back(px);
    points.emplace_back(q[0], q[1], q[2]);
  }
  if (int(points.size()) < params.minPoints) return {};
  const std::vector<char> explained = models.nearModel(object, pose, points, params.radius);
  cv::Mat rest(xyz.size(), CV_8U, cv::Scalar(0));
  int left = 0;
  for (std::size_t i = 0; i < points.size(); ++i)
    if (!explained[i]) rest.data[withDepth[i]] = 255, ++left;
  if (left < params.minPoints) return {};
  // The declared object's outline leaves a rim a pixel or two wide (mixed depths, the pose's
  // last millimetres): an opening removes it so that it neither bridges two parts nor makes
  // one of its own.
  cv::morphologyEx(rest, rest, cv::MORPH_OPEN,
                   cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(5, 5)));
  cv::Mat labels;
  const int n = cv::connectedComponents(rest, labels, 8, CV_32S);
  std::vector<std::vector<int>> parts(std::size_t(std::max(0, n)));
  for (int px : withDepth) {
    const int l = labels.at<int>(px / xyz.cols, px % xyz.cols);
    if (l > 0) parts[std::size_t(l)].push_back(px);
  }
  std::sort(parts.begin(), parts.end(), [](const std::vector<int>& a, const std::vector<int>& b) {
    return a.size() > b.size();
  });
  std::vector<Cluster> out;
  for (std::vector<int>& part : parts)
    if (int(part.size()) >= params.minPoints)
      out.push_back(makeCluster(view, plane, std::move(part)));
  return out;
}

}  // namespace gts::detect
