#include "gts/synth/scene_render.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace gts::synth {

namespace {

Eigen::Vector4i toBox(const cv::Rect& r) {
  return {r.x, r.y, r.width, r.height};
}

}  // namespace

Silhouette renderSilhouette(const Renderer& renderer, int mesh,
                            const Eigen::Isometry3d& modelToCamera,
                            const Eigen::AlignedBox3d& bounds, const CameraIntrinsics& k) {
  // The projection of a box in front of the camera lies inside the hull of its corners'
  // projections, so their bounding rectangle (plus a pixel of slack) holds the silhouette.
  double x0 = 1e18, y0 = 1e18, x1 = -1e18, y1 = -1e18;
  bool behind = false;
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d p =
        modelToCamera * bounds.corner(static_cast<Eigen::AlignedBox3d::CornerType>(c));
    if (p.z() < 1e-3) {
      behind = true;
      break;
    }
    const Eigen::Vector2d uv = k.project(p);
    x0 = std::min(x0, uv.x()), y0 = std::min(y0, uv.y());
    x1 = std::max(x1, uv.x()), y1 = std::max(y1, uv.y());
  }
  // Never more than one image size beyond each border: farther silhouette parts belong to an
  // object so close to the camera that it is no use as ground truth anyway.
  const int lo[2] = {-k.width, -k.height}, hi[2] = {2 * k.width, 2 * k.height};
  int rx0 = lo[0], ry0 = lo[1], rx1 = hi[0], ry1 = hi[1];
  if (!behind) {
    rx0 = std::max(lo[0], static_cast<int>(std::floor(x0)) - 1);
    ry0 = std::max(lo[1], static_cast<int>(std::floor(y0)) - 1);
    rx1 = std::min(hi[0], static_cast<int>(std::ceil(x1)) + 2);
    ry1 = std::min(hi[1], static_cast<int>(std::ceil(y1)) + 2);
  }
  Silhouette s;
  s.offset = {rx0, ry0};
  if (rx1 <= rx0 || ry1 <= ry0) {
    s.mask = cv::Mat(1, 1, CV_8U, cv::Scalar(0));
    return s;
  }
  // A crop of the canvas is the same camera with the principal point moved; cx, cy are
  // multiples of 0.5 and the shifts integers, so every ray is bit-identical to the full canvas's.
  CameraIntrinsics crop = k;
  crop.cx -= rx0;
  crop.cy -= ry0;
  crop.width = rx1 - rx0;
  crop.height = ry1 - ry0;
  RenderOptions opt;
  opt.depth = true;
  opt.instanceId = false;
  opt.threads = 1;  // small renders: threading costs more than it saves
  const RenderOutput out = renderer.render(crop, {RenderInstance{mesh, modelToCamera}}, opt);
  s.mask = out.depth > 0;
  s.pixels = cv::countNonZero(s.mask);
  return s;
}

SceneViewRender renderSceneView(const Renderer& renderer, const std::vector<RenderItem>& items,
                                const CameraIntrinsics& k, const Eigen::Isometry3d& cameraToScene,
                                bool shading) {
  SceneViewRender v;
  const Eigen::Isometry3d sceneToCamera = cameraToScene.inverse();
  std::vector<RenderInstance> instances;
  instances.reserve(items.size());
  for (const auto& it : items)
    instances.push_back({it.mesh, sceneToCamera * it.modelToScene});
  RenderOptions opt;
  opt.depth = opt.instanceId = true;
  opt.normals = opt.color = shading;
  v.clean = renderer.render(k, instances, opt);

  const cv::Rect image(0, 0, k.width, k.height);
  for (std::size_t i = 0; i < items.size(); ++i) {
    const RenderItem& it = items[i];
    if (!it.groundTruth) continue;
    const Silhouette sil = renderSilhouette(renderer, it.mesh, instances[i].pose, it.bounds, k);
    cv::Mat mask(k.height, k.width, CV_8U, cv::Scalar(0));
    const cv::Rect silRect(sil.offset, sil.mask.size());
    const cv::Rect inImage = silRect & image;
    if (inImage.area() > 0) sil.mask(inImage - sil.offset).copyTo(mask(inImage));
    // Visible = hit first by this instance in the full render. Anding with the alone mask only
    // guards the invariant visible <= all; the same rays hit the same triangles in both. Only
    // the silhouette's rectangle can hold such pixels, so only it is compared.
    cv::Mat visib(k.height, k.width, CV_8U, cv::Scalar(0));
    if (inImage.area() > 0) {
      cv::Mat roi = visib(inImage);
      cv::bitwise_and(v.clean.instanceId(inImage) == static_cast<int>(i), mask(inImage), roi);
    }

    VisibilityStats st;
    st.pxCountAll = sil.pixels;
    st.pxCountVisib = cv::countNonZero(visib);
    st.visibFract = st.pxCountAll > 0 ? double(st.pxCountVisib) / st.pxCountAll : 0.0;
    if (sil.pixels > 0) st.bboxObj = toBox(cv::boundingRect(sil.mask) + sil.offset);
    if (st.pxCountVisib > 0) st.bboxVisib = toBox(cv::boundingRect(visib));

    GtInstance g;
    g.objectId = it.objectId;
    g.instanceIndex = it.instanceIndex;
    g.pose = instances[i].pose;
    g.visibleFraction = st.visibFract;
    g.label = labelForFraction(st.visibFract);
    g.provenance = Provenance::Source;
    g.stats = st;
    v.gtItems.push_back(static_cast<int>(i));
    v.instances.push_back(g);
    v.masks.push_back(mask);
    v.masksVisib.push_back(visib);
  }
  return v;
}

void countValidDepth(SceneViewRender& view, const cv::Mat& depth) {
  const cv::Mat valid = depth > 0;
  for (std::size_t i = 0; i < view.instances.size(); ++i)
    view.instances[i].stats->pxCountValid = cv::countNonZero(view.masks[i] & valid);
}

VisibilityLabel labelForFraction(double f) {
  if (f < 0.01) return VisibilityLabel::FullyOccluded;
  if (f < 0.95) return VisibilityLabel::Partial;
  return VisibilityLabel::Visible;
}

}  // namespace gts::synth
