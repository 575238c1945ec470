#include "gts/detect/depth_reward.h"

#include <cmath>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "gts/common/error.h"

namespace gts::detect {

DepthReward::DepthReward(const Renderer& renderer, const CameraIntrinsics& camera, cv::Mat observed,
                         std::optional<Eigen::Vector4d> plane, cv::Rect region, RewardParams params)
    : renderer_(renderer), params_(params) {
  if (observed.type() != CV_32F || observed.cols != camera.width || observed.rows != camera.height)
    throw Error("the observed depth must be a float image of the camera's size");
  region_ = region & cv::Rect(0, 0, camera.width, camera.height);
  crop_ = camera;
  crop_.cx -= region_.x;
  crop_.cy -= region_.y;
  crop_.width = region_.width;
  crop_.height = region_.height;
  observed_ = observed(region_).clone();
  cv::patchNaNs(observed_, 0.0);
  table_ = cv::Mat::zeros(region_.size(), CV_32F);
  if (plane)
    for (int y = 0; y < table_.rows; ++y)
      for (int x = 0; x < table_.cols; ++x) {
        // The ray through the pixel, (u, v, 1) scaled by z, meets n.p + d = 0 at this z.
        const Eigen::Vector3d ray((x - crop_.cx) / crop_.fx, (y - crop_.cy) / crop_.fy, 1.0);
        const double along = plane->head<3>().dot(ray);
        const double z = std::fabs(along) > 1e-9 ? -(*plane)[3] / along : -1.0;
        if (z > 0 && z < 20) table_.at<float>(y, x) = float(z);
      }
  tableDelta_.create(region_.size(), CV_32F);
  for (int y = 0; y < table_.rows; ++y)
    for (int x = 0; x < table_.cols; ++x)
      tableDelta_.at<float>(y, x) =
          float(delta(table_.at<float>(y, x), observed_.at<float>(y, x), params_));
  cv::integral(tableDelta_, tableDeltaSum_, CV_64F);
  tableReward_ = region_.empty() ? 0.0 : tableDeltaSum_.at<double>(table_.rows, table_.cols);
}

int DepthReward::add(const PlacedModel& model) {
  Patch p;
  if (!region_.empty()) {
    RenderOptions options;
    options.instanceId = false;
    options.threads = 1;
    const cv::Mat depth =
        renderer_.render(crop_, {RenderInstance{model.mesh, model.pose}}, options).depth;
    p.rect = cv::boundingRect(depth > 0);
    if (!p.rect.empty()) p.depth = depth(p.rect).clone();
  }
  patches_.push_back(std::move(p));
  return int(patches_.size()) - 1;
}

double DepthReward::reward(const std::vector<int>& handles) const {
  cv::Rect cover;
  for (int h : handles) {
    const Patch& p = patches_.at(std::size_t(h));
    if (!p.rect.empty()) cover = cover.empty() ? p.rect : (cover | p.rect);
  }
  if (cover.empty()) return tableReward_;
  cv::Mat depth = table_(cover).clone();
  for (int h : handles) {
    const Patch& p = patches_[std::size_t(h)];
    if (p.rect.empty()) continue;
    const cv::Point at = p.rect.tl() - cover.tl();
    for (int y = 0; y < p.rect.height; ++y) {
      const float* o = p.depth.ptr<float>(y);
      float* d = depth.ptr<float>(y + at.y) + at.x;
      for (int x = 0; x < p.rect.width; ++x)
        if (o[x] > 0 && (d[x] <= 0 || o[x] < d[x])) d[x] = o[x];
    }
  }
  // The table's reward, with the covered rectangle's pixels compared again.
  const auto sum = [&](const cv::Rect& r) {
    return tableDeltaSum_.at<double>(r.br().y, r.br().x) -
           tableDeltaSum_.at<double>(r.y, r.br().x) - tableDeltaSum_.at<double>(r.br().y, r.x) +
           tableDeltaSum_.at<double>(r.y, r.x);
  };
  double covered = 0;
  for (int y = 0; y < depth.rows; ++y) {
    const float* d = depth.ptr<float>(y);
    const float* s = observed_.ptr<float>(y + cover.y) + cover.x;
    for (int x = 0; x < depth.cols; ++x)
      covered += delta(d[x], s[x], params_);
  }
  return tableReward_ - sum(cover) + covered;
}

double DepthReward::delta(float rendered, float observed, const RewardParams& p) {
  const bool r = rendered > 0, s = observed > 0;
  if (!r && !s) return 0;  // masked out: neither has depth
  const double diff = r && s ? std::fabs(double(rendered) - double(observed)) : INFINITY;
  if (p.kind == RewardKind::Delta1) return diff < p.tau ? 1.0 : -1.0;
  return diff < p.tau ? 1.0 - diff / p.tau : 0.0;
}

cv::Mat DepthReward::render(const std::vector<PlacedModel>& models) const {
  cv::Mat depth = table_.clone();
  if (models.empty() || region_.empty()) return depth;
  std::vector<RenderInstance> instances;
  for (const PlacedModel& m : models)
    instances.push_back({m.mesh, m.pose});
  RenderOptions options;
  options.depth = true;
  options.instanceId = false;
  options.threads = 1;  // views are verified in parallel
  const cv::Mat objects = renderer_.render(crop_, instances, options).depth;
  for (int y = 0; y < depth.rows; ++y) {
    const float* o = objects.ptr<float>(y);
    float* d = depth.ptr<float>(y);
    for (int x = 0; x < depth.cols; ++x)
      if (o[x] > 0 && (d[x] <= 0 || o[x] < d[x])) d[x] = o[x];
  }
  return depth;
}

double DepthReward::operator()(const std::vector<PlacedModel>& models) const {
  const cv::Mat rendered = render(models);
  double sum = 0;
  for (int y = 0; y < rendered.rows; ++y) {
    const float* r = rendered.ptr<float>(y);
    const float* s = observed_.ptr<float>(y);
    for (int x = 0; x < rendered.cols; ++x)
      sum += delta(r[x], s[x], params_);
  }
  return sum;
}

}  // namespace gts::detect
