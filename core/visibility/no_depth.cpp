#include "no_depth.h"

#include <algorithm>

#include <cmath>

namespace gts::visibility_detail {

namespace {

struct Evidence {
  bool onSilhouette = false;
  float value = 0;  // own diff (on the silhouette), or model at p minus observed there
  float weight = 0;
};

}  // namespace

void resolveNoDepth(const SilhouetteGrid& grid, const ViewRefs& view, cv::Point p, int maxDistance,
                    const float* deltas, int nDeltas, bool* occluded, NoDepthVote* vote) {
  static const int kDirs[8][2] = {{1, 0}, {-1, 0}, {0, 1},  {0, -1},
                                  {1, 1}, {-1, 1}, {1, -1}, {-1, -1}};
  const int gx = p.x - grid.rect.x, gy = p.y - grid.rect.y;
  const float modelAtP = grid.model.at<float>(gy, gx);
  const float scaleAtP = view.rayScale(p.x, p.y);
  Evidence found[8];
  int nFound = 0;
  int nearest = 0;
  for (int d = 0; d < 8; ++d) {
    const int dx = kDirs[d][0], dy = kDirs[d][1];
    const float stepLength = (dx != 0 && dy != 0) ? 1.41421356f : 1.0f;
    for (int s = 1; s <= maxDistance; ++s) {
      const int u = p.x + s * dx, v = p.y + s * dy;
      if (u < 0 || v < 0 || u >= view.observed.cols || v >= view.observed.rows) break;
      const int front = view.frontId.at<int>(v, u);
      if (front >= 0 && front != view.self) break;
      const int qx = u - grid.rect.x, qy = v - grid.rect.y;
      const bool inGrid = qx >= 0 && qy >= 0 && qx < grid.rect.width && qy < grid.rect.height;
      const unsigned char c =
          inGrid ? grid.code.at<unsigned char>(qy, qx) : static_cast<unsigned char>(kOff);
      if (c == kNoDepth) continue;
      if (c == kDepth) {
        found[nFound++] = {true, grid.diff.at<float>(qy, qx), 1.0f / (s * stepLength)};
        if (!nearest || s < nearest) nearest = s;
        break;
      }
      if (c == kLabelledFront) break;  // not reached: frontId covers it; kept for clarity
      const float observed = view.observed.at<float>(v, u);
      if (!(observed > 0) || !std::isfinite(observed)) continue;
      found[nFound++] = {false, (modelAtP - observed) * scaleAtP, 1.0f / (s * stepLength)};
      if (!nearest || s < nearest) nearest = s;
      break;
    }
  }
  for (int k = 0; k < nDeltas; ++k) {
    float forOccluded = 0, forVisible = 0;
    for (int e = 0; e < nFound; ++e) {
      if (found[e].value > deltas[k])
        forOccluded += found[e].weight;
      else if (found[e].onSilhouette)
        forVisible += found[e].weight;
    }
    occluded[k] = forOccluded > forVisible;
    if (k == 0 && vote) *vote = {forVisible, forOccluded, nearest};
  }
}

bool inProjectorShadow(const cv::Mat& observed, cv::Point p, float modelZ, float bf, float delta) {
  if (bf <= 0 || modelZ <= 0) return false;
  const float* row = observed.ptr<float>(p.y);
  // The widest shadow a surface at the sensor's nearest range (0.4 m) can cast on the model.
  const int reach = std::min(observed.cols - 1 - p.x, int(bf * (1 / 0.4f - 1 / modelZ)) + 1);
  auto measured = [](float z) { return z > 0 && std::isfinite(z); };
  for (int du = 1; du <= reach; ++du) {
    const float z = row[p.x + du];
    if (!measured(z)) continue;
    if (du < 2 || z >= modelZ - delta || float(du) > bf * (1 / z - 1 / modelZ) + 0.5f) return false;
    // A shadow is a gap at a depth edge: on its left the camera sees something at the model's
    // depth or behind it. A hole inside a nearer surface (a dark patch of an occluder) is not.
    for (int dl = 1; dl <= reach && p.x - dl >= 0; ++dl) {
      const float zl = row[p.x - dl];
      if (measured(zl)) return zl >= modelZ - delta;
    }
    return false;
  }
  return false;
}

}  // namespace gts::visibility_detail
