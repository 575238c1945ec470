#pragma once
// The reward of a candidate solution (equations 1-2 of the MCTS verification paper): the
// solution's objects rendered at their poses over the table plane, compared pixel by pixel with
// the observed depth, over the pixels where either has depth:
//   delta1: +1 where |d_R - d_S| < tau, -1 elsewhere (tau 1 cm in the paper, on LINEMOD);
//   delta2: 1 - |d_R - d_S| / tau where below tau, 0 elsewhere (tau 3 cm, on YCB-Video).
// The table is part of the rendered scene (as the segmentation found it), so an object placed
// where the sensor sees the table costs the pixels it covers instead of changing nothing.
// Only the region the hypotheses can cover is rendered and compared: the same region for every
// solution of a view, so that their rewards compare.
#include <Eigen/Geometry>
#include <optional>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "gts/dataset/camera.h"
#include "gts/render/renderer.h"

namespace gts::detect {

enum class RewardKind { Delta1, Delta2 };

struct RewardParams {
  RewardKind kind = RewardKind::Delta1;
  double tau = 0.01;  // metres
};

struct PlacedModel {
  int mesh = 0;                                            // Renderer handle
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // model -> camera
};

class DepthReward {
 public:
  // `observed`: CV_32F depth in metres, 0 or NaN without a measurement. `plane` (n.p + d = 0 in
  // the camera frame), when known, is rendered behind the objects. `region` is clipped to the
  // image. The renderer must outlive this.
  DepthReward(const Renderer& renderer, const CameraIntrinsics& camera, cv::Mat observed,
              std::optional<Eigen::Vector4d> plane, cv::Rect region, RewardParams params = {});

  double operator()(const std::vector<PlacedModel>& models) const;

  // Hypotheses whose pose the search does not change (no physics) are rendered once each: the
  // depth of a set of objects is the nearest of their depths alone at every pixel, so a
  // solution's depth is composed from its hypotheses' renders, and only the pixels they cover
  // are compared again. Returns the hypothesis's handle for reward(handles).
  int add(const PlacedModel& model);
  // The reward of the added hypotheses `handles` together; equal to operator() of their models.
  double reward(const std::vector<int>& handles) const;
  // The rendered depth of `models` over the region (0 where nothing), for showing residuals.
  cv::Mat render(const std::vector<PlacedModel>& models) const;
  const cv::Rect& region() const { return region_; }
  // Pixel-wise delta of a rendered region against the observation (what operator() sums).
  static double delta(float rendered, float observed, const RewardParams& p);

 private:
  // Where in the region a model can appear (its bounds projected), empty when nowhere.
  cv::Rect footprint(const PlacedModel& model) const;
  // The depth of `models` rendered over `rect` of the region.
  cv::Mat renderIn(const cv::Rect& rect, const std::vector<PlacedModel>& models) const;
  // The table and `models` over the rectangle they can cover (set in `cover`; empty: none).
  cv::Mat composed(const std::vector<PlacedModel>& models, cv::Rect& cover) const;
  // The region's reward when its depth over `cover` is `depth` and the table elsewhere.
  double rewardOver(const cv::Rect& cover, const cv::Mat& depth) const;
  const Renderer& renderer_;
  CameraIntrinsics crop_;  // the camera cropped to the region
  cv::Mat observed_;       // the region's observed depth, 0 without a measurement
  cv::Mat table_;          // the region's table depth, 0 where the ray misses the plane
  cv::Rect region_;
  RewardParams params_;
  // Per pixel of the region, the delta of the table alone; its sum; the integral image of it.
  cv::Mat tableDelta_;
  double tableReward_ = 0;
  cv::Mat tableDeltaSum_;  // CV_64F, (rows + 1) x (cols + 1)
  struct Patch {
    cv::Rect rect;  // in region coordinates; empty when the model is not seen
    cv::Mat depth;  // CV_32F, 0 where the model is not hit
  };
  std::vector<Patch> patches_;
};

}  // namespace gts::detect
