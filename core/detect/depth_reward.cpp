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

cv::Rect DepthReward::footprint(const PlacedModel& model) const {
  const cv::Rect all(0, 0, region_.width, region_.height);
  const auto mesh = renderer_.mesh(model.mesh);
  if (!mesh || mesh->empty()) return {};
  const Eigen::Vector3f lo = mesh->minCorner(), hi = mesh->maxCorner();
  double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d corner(c & 1 ? hi.x() : lo.x(), c & 2 ? hi.y() : lo.y(),
                                 c & 4 ? hi.z() : lo.z());
    const Eigen::Vector3d p = model.pose * corner;
    if (!(p.z() > 1e-3)) return all;  // reaches behind the camera: no bound from projecting
    const double u = crop_.fx * p.x() / p.z() + crop_.cx, v = crop_.fy * p.y() / p.z() + crop_.cy;
    x0 = std::min(x0, u), x1 = std::max(x1, u), y0 = std::min(y0, v), y1 = std::max(y1, v);
  }
  if (!(x1 - x0 < 1e5 && y1 - y0 < 1e5)) return all;
  const cv::Rect box(int(std::floor(x0)) - 1, int(std::floor(y0)) - 1, int(std::ceil(x1 - x0)) + 3,
                     int(std::ceil(y1 - y0)) + 3);
  return box & all;
}

cv::Mat DepthReward::renderIn(const cv::Rect& rect, const std::vector<PlacedModel>& models) const {
  CameraIntrinsics k = crop_;
  k.cx -= rect.x;
  k.cy -= rect.y;
  k.width = rect.width;
  k.height = rect.height;
  std::vector<RenderInstance> instances;
  for (const PlacedModel& m : models)
    instances.push_back({m.mesh, m.pose});
  RenderOptions options;
  options.depth = true;
  options.instanceId = false;
  options.threads = 1;  // views are verified in parallel
  return renderer_.render(k, instances, options).depth;
}

int DepthReward::add(const PlacedModel& model) {
  Patch p;
  const cv::Rect box = footprint(model);
  if (!box.empty()) {
    const cv::Mat depth = renderIn(box, {model});
    p.rect = cv::boundingRect(depth > 0);
    if (!p.rect.empty()) {
      p.depth = depth(p.rect).clone();
      p.rect += box.tl();
    }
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
  return rewardOver(cover, depth);
}

double DepthReward::rewardOver(const cv::Rect& cover, const cv::Mat& depth) const {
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

cv::Mat DepthReward::composed(const std::vector<PlacedModel>& models, cv::Rect& cover) const {
  // Only where the models can appear.
  cover = {};
  for (const PlacedModel& m : models) {
    const cv::Rect box = footprint(m);
    if (!box.empty()) cover = cover.empty() ? box : (cover | box);
  }
  if (cover.empty()) return {};
  cv::Mat depth = table_(cover).clone();
  const cv::Mat objects = renderIn(cover, models);
  for (int y = 0; y < cover.height; ++y) {
    const float* o = objects.ptr<float>(y);
    float* d = depth.ptr<float>(y);
    for (int x = 0; x < cover.width; ++x)
      if (o[x] > 0 && (d[x] <= 0 || o[x] < d[x])) d[x] = o[x];
  }
  return depth;
}

cv::Mat DepthReward::render(const std::vector<PlacedModel>& models) const {
  cv::Mat depth = table_.clone();
  cv::Rect cover;
  const cv::Mat objects = composed(models, cover);
  if (!cover.empty()) objects.copyTo(depth(cover));
  return depth;
}

double DepthReward::operator()(const std::vector<PlacedModel>& models) const {
  cv::Rect cover;
  const cv::Mat depth = composed(models, cover);
  return cover.empty() ? tableReward_ : rewardOver(cover, depth);
}

}  // namespace gts::detect
