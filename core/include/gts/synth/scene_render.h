#pragma once
// Rendering one test view of a synthetic scene and its exact ground truth: instance masks (the
// object alone), visible masks (with every occluder, from the noise-free render) and BOP-style
// statistics, with the visible fraction counted against the object's whole silhouette, including
// the part outside the image.
#include <Eigen/Geometry>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "gts/dataset/types.h"
#include "gts/render/renderer.h"

namespace gts::synth {

// One posed mesh of a scene: a training object, an imposter or the table.
struct RenderItem {
  int mesh = 0;  // Renderer handle
  Eigen::Isometry3d modelToScene = Eigen::Isometry3d::Identity();
  Eigen::AlignedBox3d bounds;  // model-frame bounds of the mesh
  bool groundTruth = false;    // a training-object instance (imposters and table: false)
  int objectId = 0, instanceIndex = 0;
};

// An object's silhouette rendered alone. `mask` covers only the silhouette's bounding rectangle
// on an unbounded canvas; `offset` is the image position of mask(0, 0) (may be negative).
struct Silhouette {
  cv::Mat mask;  // CV_8U, 255 = object
  cv::Point offset;
  int pixels = 0;
};

// Renders the mesh alone through the crop of an unbounded canvas holding its projected bounds
// (the same rays as CameraIntrinsics::padded() with a large enough pad would cast for those
// pixels, at a fraction of the cost). Falls back to a canvas padded by one image size on each
// side when the bounds reach behind the camera.
Silhouette renderSilhouette(const Renderer& renderer, int mesh,
                            const Eigen::Isometry3d& modelToCamera,
                            const Eigen::AlignedBox3d& bounds, const CameraIntrinsics& k);

struct SceneViewRender {
  RenderOutput clean;        // all items: depth, instance id (= item index), normals, colour
  std::vector<int> gtItems;  // the item index of each ground-truth instance
  std::vector<GtInstance> instances;  // pose, label, fraction, stats (pxCountValid: see below)
  std::vector<cv::Mat> masks;         // per instance, image-sized CV_8U
  std::vector<cv::Mat> masksVisib;
};

// Renders the view and the ground truth of every item with groundTruth set, in item order.
// `shading` also renders normals and texture colour (needed for a sensor image).
SceneViewRender renderSceneView(const Renderer& renderer, const std::vector<RenderItem>& items,
                                const CameraIntrinsics& k, const Eigen::Isometry3d& cameraToScene,
                                bool shading = true);

// Fills stats->pxCountValid: instance-mask pixels where the (noisy) depth has a measurement.
void countValidDepth(SceneViewRender& view, const cv::Mat& depth);

// The generator's label policy on the exact visible fraction f: FullyOccluded when f < 0.01,
// Partial when f < 0.95, else Visible. (Willow-Vis drops fully occluded objects; the 0.95 bar
// keeps a grazing touch by a neighbour from making an object "partial".)
VisibilityLabel labelForFraction(double f);

}  // namespace gts::synth
