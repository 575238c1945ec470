#include "gts/visibility/visibility.h"

#include <algorithm>
#include <cmath>

#include "gts/common/error.h"
#include "no_depth.h"

namespace gts {

using namespace visibility_detail;

namespace {

// A no-depth pixel whose nearest voter is further away than this (pixels) is resolved on thin
// evidence: the observation may belong to another surface.
constexpr int kFarVoter = 4;

constexpr int kSmallCrop = 128 * 128;
constexpr double kPi = 3.14159265358979323846;

// BOP's bounding box of a pixel set: [x, y, w, h] with w = max - min (no +1), as in its toolkit.
struct BoxAccumulator {
  int minX = INT32_MAX, minY = INT32_MAX, maxX = INT32_MIN, maxY = INT32_MIN;
  void add(int x, int y) {
    minX = std::min(minX, x);
    minY = std::min(minY, y);
    maxX = std::max(maxX, x);
    maxY = std::max(maxY, y);
  }
  Eigen::Vector4i box() const {
    if (minX == INT32_MAX) return {-1, -1, -1, -1};
    return {minX, minY, maxX - minX, maxY - minY};
  }
};

// The part of BOP's canvas (three times the image, the image in the middle) that can hold the
// instance's silhouette: the projection of its mesh's bounding box, clipped to the canvas.
// Rendering only that crop casts exactly the rays of the full canvas there, at a fraction of the
// cost. Returns the crop's camera and its top-left corner in image pixel coordinates.
CameraIntrinsics silhouetteCrop(const CameraIntrinsics& k, const Mesh& mesh,
                                const Eigen::Isometry3d& pose, int* x0, int* y0) {
  const int minX = -k.width, minY = -k.height, maxX = 2 * k.width, maxY = 2 * k.height;
  int bx0 = minX, by0 = minY, bx1 = maxX, by1 = maxY;
  const Eigen::Vector3f lo = mesh.minCorner(), hi = mesh.maxCorner();
  bool inFront = true;
  double u0 = 1e30, v0 = 1e30, u1 = -1e30, v1 = -1e30;
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d corner((c & 1) ? hi.x() : lo.x(), (c & 2) ? hi.y() : lo.y(),
                                 (c & 4) ? hi.z() : lo.z());
    const Eigen::Vector3d p = pose * corner;
    if (p.z() < 1e-3) {
      inFront = false;  // the box crosses the camera plane: its projection is unbounded
      break;
    }
    const Eigen::Vector2d uv = k.project(p);
    u0 = std::min(u0, uv.x());
    v0 = std::min(v0, uv.y());
    u1 = std::max(u1, uv.x());
    v1 = std::max(v1, uv.y());
  }
  if (inFront) {
    bx0 = std::clamp(int(std::floor(u0)) - 1, minX, maxX);
    by0 = std::clamp(int(std::floor(v0)) - 1, minY, maxY);
    bx1 = std::clamp(int(std::ceil(u1)) + 2, minX, maxX);
    by1 = std::clamp(int(std::ceil(v1)) + 2, minY, maxY);
  }
  *x0 = bx0;
  *y0 = by0;
  return CameraIntrinsics{
      k.fx, k.fy, k.cx - bx0, k.cy - by0, std::max(1, bx1 - bx0), std::max(1, by1 - by0)};
}

// Whether a surface with camera-frame normal n at pixel (u, v) is steeper than the angle whose
// cosine is cosLimit to the pixel's ray.
bool grazing(const cv::Vec3f& n, const CameraIntrinsics& k, int u, int v, float cosLimit) {
  const float rx = static_cast<float>((u - k.cx) / k.fx),
              ry = static_cast<float>((v - k.cy) / k.fy);
  const float dot = std::fabs(n[0] * rx + n[1] * ry + n[2]);
  return dot < cosLimit * std::sqrt(rx * rx + ry * ry + 1.0f);
}

}  // namespace

ViewVisibility computeVisibility(const Renderer& renderer, const View& view,
                                 const std::vector<int>& meshOfInstance,
                                 const VisibilityOptions& options) {
  const CameraIntrinsics& k = view.intrinsics;
  if (view.depth.empty() || view.depth.type() != CV_32F || view.depth.cols != k.width ||
      view.depth.rows != k.height)
    throw Error("view " + std::to_string(view.viewId) + " of scene " +
                std::to_string(view.sceneId) + ": observed depth missing or not " +
                std::to_string(k.width) + "x" + std::to_string(k.height) + " CV_32F");
  if (meshOfInstance.size() != view.instances.size())
    throw Error("computeVisibility: one mesh handle per instance is needed");
  const int nDeltas = 1 + static_cast<int>(options.sensitivityDeltas.size());
  if (nDeltas > kMaxDeltas)
    throw Error("computeVisibility: at most " + std::to_string(kMaxDeltas - 1) +
                " sensitivity deltas");
  float deltas[kMaxDeltas];
  deltas[0] = static_cast<float>(options.delta);
  for (int d = 1; d < nDeltas; ++d)
    deltas[d] = static_cast<float>(options.sensitivityDeltas[d - 1]);

  ViewVisibility out;
  std::vector<RenderInstance> all;
  for (std::size_t i = 0; i < view.instances.size(); ++i)
    all.push_back({meshOfInstance[i], view.instances[i].pose});
  RenderOptions depthAndId;
  depthAndId.threads = options.renderThreads;
  const RenderOutput together = renderer.render(k, all, depthAndId);
  out.renderedDepth = together.depth;
  out.renderedId = together.instanceId;
  RenderOptions depthOnly = depthAndId;
  depthOnly.instanceId = false;
  // The instance's own normals tell whether its surface explains a pixel's missing depth.
  const bool resolve = options.fillRadius > 0;
  depthOnly.normals = resolve;
  const float cosGrazing = static_cast<float>(std::cos(options.grazingDeg * kPi / 180.0));

  const RayScale scale(k);
  const float bfShadow = static_cast<float>(options.projectorBaseline * k.fx);
  const cv::Rect image(0, 0, k.width, k.height);
  for (std::size_t i = 0; i < view.instances.size(); ++i) {
    int cropX = 0, cropY = 0;
    const CameraIntrinsics canvas =
        silhouetteCrop(k, *renderer.mesh(all[i].mesh), all[i].pose, &cropX, &cropY);
    // Starting threads costs more than a small crop's rays: those render on this thread.
    RenderOptions cropOptions = depthOnly;
    if (canvas.width * canvas.height < kSmallCrop) cropOptions.threads = 1;
    const RenderOutput alone = renderer.render(canvas, {all[i]}, cropOptions);
    // The crop's part inside the image, where the observed depth can be compared: what each
    // pixel there showed, for resolving the pixels without depth afterwards.
    SilhouetteGrid grid;
    grid.rect = cv::Rect(cropX, cropY, canvas.width, canvas.height) & image;
    const cv::Size gridSize(std::max(1, grid.rect.width), std::max(1, grid.rect.height));
    grid.code = cv::Mat::zeros(gridSize, CV_8U);
    grid.model.create(gridSize, CV_32F);
    grid.diff.create(gridSize, CV_32F);
    std::vector<cv::Point> noDepth;  // image coordinates

    InstanceVisibility iv;
    if (options.keepMasks) {
      iv.mask = cv::Mat::zeros(k.height, k.width, CV_8U);
      iv.maskVisib = cv::Mat::zeros(k.height, k.width, CV_8U);
      iv.classes = cv::Mat::zeros(k.height, k.width, CV_8U);
    }
    BoxAccumulator boxAll, boxVisib;
    int countAll = 0, countValid = 0;
    int bopVisib[kMaxDeltas] = {}, awareVisib[kMaxDeltas] = {};
    for (int y = 0; y < canvas.height; ++y) {
      const float* dm = alone.depth.ptr<float>(y);
      const int v = y + cropY;
      const bool rowInside = v >= 0 && v < k.height;
      for (int x = 0; x < canvas.width; ++x) {
        if (dm[x] <= 0) continue;
        ++countAll;
        const int u = x + cropX;
        boxAll.add(u, v);
        if (!rowInside || u < 0 || u >= k.width) continue;
        const float observed = view.depth.at<float>(v, u);
        const bool valid = observed > 0 && std::isfinite(observed);
        const float d = valid ? (dm[x] - observed) * scale(u, v) : 0.0f;
        countValid += valid;
        for (int j = 0; j < nDeltas; ++j)
          bopVisib[j] += !valid || d <= deltas[j];
        const bool bopVisible = !valid || d <= deltas[0];
        if (bopVisible) boxVisib.add(u, v);

        const int front = together.instanceId.at<int>(v, u);
        const int gx = u - grid.rect.x, gy = v - grid.rect.y;
        unsigned char& code = grid.code.at<unsigned char>(gy, gx);
        grid.model.at<float>(gy, gx) = dm[x];
        PixelClass c;
        if (front != static_cast<int>(i) && front >= 0) {
          c = PixelClass::OccludedByLabelled;
          code = kLabelledFront;
          ++iv.pxOccludedByLabelled;
        } else if (!valid) {
          c = PixelClass::NoDepth;
          code = kNoDepth;
          for (int j = 0; j < nDeltas; ++j)
            ++awareVisib[j];  // until resolved otherwise below
          if (resolve && !grazing(alone.normals.at<cv::Vec3f>(y, x), k, u, v, cosGrazing))
            noDepth.emplace_back(u, v);
          else if (resolve)
            ++iv.pxNoDepthGrazing;
          ++iv.pxNoDepth;
        } else {
          code = kDepth;
          grid.diff.at<float>(gy, gx) = d;
          for (int j = 0; j < nDeltas; ++j)
            awareVisib[j] += d <= deltas[j];
          c = d > deltas[0] ? PixelClass::OccludedByUnlabelled : PixelClass::Visible;
          ++(c == PixelClass::Visible ? iv.pxVisible : iv.pxOccludedByUnlabelled);
        }
        if (options.keepMasks) {
          iv.mask.at<unsigned char>(v, u) = 255;
          if (bopVisible) iv.maskVisib.at<unsigned char>(v, u) = 255;
          iv.classes.at<unsigned char>(v, u) = static_cast<unsigned char>(c);
        }
      }
    }
    // No-depth pixels count visible for the occluder-aware rule unless the model's steepness
    // explains them or the observations around them say otherwise (VisibilityOptions).
    const ViewRefs refs{view.depth, together.instanceId, scale, static_cast<int>(i)};
    for (const cv::Point& p : noDepth) {
      if (inProjectorShadow(view.depth, p,
                            grid.model.at<float>(p.y - grid.rect.y, p.x - grid.rect.x), bfShadow,
                            deltas[0])) {
        ++iv.pxNoDepthShadow;
        continue;
      }
      bool occluded[kMaxDeltas] = {};
      NoDepthVote vote;
      resolveNoDepth(grid, refs, p, options.fillRadius, deltas, nDeltas, occluded, &vote);
      const bool noVote = vote.visible + vote.occluded <= 0;
      const bool weak =
          std::max(vote.visible, vote.occluded) < 2 * std::min(vote.visible, vote.occluded);
      iv.pxNoDepthUncertain += noVote || weak || vote.nearest > kFarVoter;
      for (int j = 0; j < nDeltas; ++j)
        awareVisib[j] -= occluded[j];
      iv.pxNoDepthOccluded += occluded[0];
    }

    auto fraction = [countAll](int n) { return countAll > 0 ? double(n) / countAll : 0.0; };
    iv.bop.pxCountAll = countAll;
    iv.bop.pxCountValid = countValid;
    iv.bop.pxCountVisib = bopVisib[0];
    iv.bop.visibFract = fraction(bopVisib[0]);
    iv.bop.bboxObj = boxAll.box();
    iv.bop.bboxVisib = boxVisib.box();
    iv.occluderAwareFraction = fraction(awareVisib[0]);
    for (int j = 1; j < nDeltas; ++j)
      iv.sensitivity.push_back({options.sensitivityDeltas[j - 1], bopVisib[j], awareVisib[j],
                                fraction(bopVisib[j]), fraction(awareVisib[j])});
    out.instances.push_back(std::move(iv));
  }
  return out;
}

}  // namespace gts
