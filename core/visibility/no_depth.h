#pragma once
// Internal to computeVisibility: resolving the occluder-aware rule's pixels without observed
// depth from the observations around them.
#include <cmath>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "gts/dataset/camera.h"

namespace gts::visibility_detail {

// Ray length of a pixel per unit of z, so distances compare like the BOP toolkit's. Evaluated
// only at the pixels that need it (a whole image's square roots would cost more than the rest).
class RayScale {
 public:
  explicit RayScale(const CameraIntrinsics& k) : x2_(k.width), y2_(k.height) {
    for (int u = 0; u < k.width; ++u)
      x2_[u] = ((u - k.cx) / k.fx) * ((u - k.cx) / k.fx);
    for (int v = 0; v < k.height; ++v)
      y2_[v] = ((v - k.cy) / k.fy) * ((v - k.cy) / k.fy);
  }
  float operator()(int u, int v) const {
    return static_cast<float>(std::sqrt(1.0 + x2_[u] + y2_[v]));
  }

 private:
  std::vector<double> x2_, y2_;
};

// Up to this many deltas (the main one first, then the sensitivity ones) are counted per pass.
constexpr int kMaxDeltas = 16;

// One instance's silhouette pixels inside the image, as the first pass leaves them.
enum Code : unsigned char { kOff = 0, kLabelledFront, kNoDepth, kDepth };
struct SilhouetteGrid {
  cv::Rect rect;  // image coordinates of the grid
  cv::Mat code;   // CV_8U Code
  cv::Mat model;  // CV_32F rendered z of the instance alone, where code != kOff
  cv::Mat diff;   // CV_32F model minus observed distance along the ray, where code == kDepth
};

// What the rest of the view shows.
struct ViewRefs {
  const cv::Mat& observed;  // CV_32F z, 0 = none
  const cv::Mat& frontId;   // CV_32S front-most labelled instance, -1 = none
  const RayScale& rayScale;
  int self;  // this instance's index
};

// Decides, for each delta, whether the silhouette pixel `p` (image coordinates; no observed
// depth, no labelled instance in front) is occluded. The evidence is the first observation met
// in each of 8 directions within maxDistance pixels, weighted by 1 / distance:
// - a pixel of the same silhouette with depth votes visible or occluded by its own comparison;
// - a pixel off the silhouette votes occluded when its surface is more than delta in front of
//   the model at `p`, and not at all otherwise: a background behind the model looks the same
//   whether `p` is hidden or not;
// - a pixel under another labelled instance ends the search in that direction (that occluder
//   does not cover `p`, so it says nothing about it).
// Without any vote `p` stays visible, as in BOP.
// `vote`, when given, receives how clear the decision at the main delta (deltas[0]) was.
struct NoDepthVote {
  float visible = 0, occluded = 0;  // summed weights for each side
  int nearest = 0;                  // pixels to the nearest voter (0: none voted)
};
void resolveNoDepth(const SilhouetteGrid& grid, const ViewRefs& view, cv::Point p, int maxDistance,
                    const float* deltas, int nDeltas, bool* occluded, NoDepthVote* vote = nullptr);

// True when the silhouette pixel `p` (no observed depth, model z `modelZ`) lies in the shadow
// that a structured-light projector `bf` = baseline * fx pixel-metres to the camera's +x casts
// from the first observation to its right: that observation is 2 or more pixels away (the pixel
// next to an occluder's edge is the occluder's own lost rim), more than `delta` nearer than the
// model, and near enough to hide p from the projector: u' - u <= bf (1/z' - 1/modelZ); and the
// first observation to the left of p is at the model's depth or behind (a depth edge).
bool inProjectorShadow(const cv::Mat& observed, cv::Point p, float modelZ, float bf, float delta);

}  // namespace gts::visibility_detail
