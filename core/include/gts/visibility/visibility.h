#pragma once
// Visibility of ground-truth instances from rendering versus observed depth.
//
// Two rules are computed for every instance of a view:
// - the BOP rule (as in the BOP toolkit's calc_gt_info, "bop19" mode): a pixel of the object
//   rendered alone is visible where the observed depth is missing or the model surface is at most
//   delta behind the observed surface (compared as distances along the ray); px_count_all is
//   counted on a canvas three times the image size so off-image parts of the silhouette count;
// - an occluder-aware rule: every silhouette pixel is classed as visible, occluded by another
//   labelled instance (which renders in front, whether or not the sensor saw it), occluded by
//   something unlabelled (observed surface more than delta in front), or without depth. Its
//   fraction counts a pixel without depth as visible unless the observations around it show an
//   unlabelled occluder (see VisibilityOptions::fillRadius).
// Both rules can also be counted at further deltas in the same pass over the pixels
// (VisibilityOptions::sensitivityDeltas), which is how the sensitivity to delta is measured.
#include <vector>

#include <opencv2/core/mat.hpp>

#include "gts/dataset/types.h"
#include "gts/render/renderer.h"

namespace gts {

struct VisibilityOptions {
  double delta = 0.015;   // metres (BOP: 15 mm)
  bool keepMasks = true;  // fill the per-instance masks and pixel classes
  // Further deltas (metres) at which both rules' visible pixels are counted as well, in the same
  // pass: InstanceVisibility::sensitivity holds one entry per delta, in this order.
  std::vector<double> sensitivityDeltas;
  // A silhouette pixel without observed depth and no labelled instance in front counts visible
  // for the occluder-aware rule when the model's own surface there is steeper than grazingDeg
  // to the ray (a depth sensor loses such surfaces, so the missing depth is explained). Else it
  // is resolved from the first observation met in each of 8 directions within fillRadius
  // pixels, weighted by 1 / distance: a pixel of the same silhouette votes by its own
  // comparison, one off the silhouette votes occluded when it is more than delta in front of the
  // model there, and one under another labelled instance ends that direction (details in
  // core/visibility/no_depth.h). A sensor loses depth along every depth edge and on an
  // occluder's steep or too close faces, so without this an object hidden behind an unlabelled
  // occluder keeps a visible rim or patch there. fillRadius 0 = off (no depth counts visible,
  // as in BOP).
  int fillRadius = 16;
  double grazingDeg = 75.0;  // 90 = never explained by the model's steepness
  // A structured-light sensor's projector sits this far (metres) to the camera's +x (Kinect:
  // 7.5 cm), so the surface left of a nearer one is seen by the camera but not lit: such a
  // silhouette pixel without depth, whose first observation to the right (2 or more pixels
  // away) is nearer than the model by more than delta and close enough to cast the shadow
  // (u' - u <= baseline * fx * (1/z' - 1/z_model)), and whose first observation to the left is
  // at the model's depth or behind (a depth edge, not a hole in a nearer surface), counts
  // visible. 0 = not such a sensor.
  double projectorBaseline = 0.075;
  int renderThreads = 0;  // per render() call; 0 = all hardware threads
};

// Pixel classes of the occluder-aware rule (values of InstanceVisibility::classes).
enum class PixelClass : unsigned char {
  Outside = 0,  // not on the instance's silhouette
  Visible = 1,
  OccludedByLabelled = 2,  // another ground-truth instance renders in front
  OccludedByUnlabelled = 3,
  NoDepth = 4,  // nothing in front among the labels, and no observed depth
};

// Visible pixels of both rules at one of the sensitivity deltas.
struct DeltaCounts {
  double delta = 0;
  int bopVisib = 0, occluderAwareVisib = 0;
  double bopFraction = 0, occluderAwareFraction = 0;  // over px_count_all
};

struct InstanceVisibility {
  VisibilityStats bop;  // the BOP rule's counts, bboxes and visib_fract
  // (visible + no-depth - no-depth resolved as occluded) / px_count_all
  double occluderAwareFraction = 0;
  int pxOccludedByLabelled = 0, pxOccludedByUnlabelled = 0, pxNoDepth = 0, pxVisible = 0;
  int pxNoDepthOccluded = 0;  // of pxNoDepth: resolved as occluded by their neighbours
  int pxNoDepthGrazing = 0;   // of pxNoDepth: explained by the model's steep surface (visible)
  int pxNoDepthShadow = 0;  // of pxNoDepth: in the projector's shadow of a nearer surface (visible)
  // Of pxNoDepth: resolved on thin evidence - no observation around voted, the vote went one way
  // by less than 2:1, or the nearest voter is more than 4 pixels away. What the fraction is
  // least sure of (see reviewInstance).
  int pxNoDepthUncertain = 0;
  std::vector<DeltaCounts> sensitivity;  // one per VisibilityOptions::sensitivityDeltas
  cv::Mat mask;       // CV_8U 255 where the object alone renders inside the image (BOP mask)
  cv::Mat maskVisib;  // CV_8U 255 where BOP counts it visible (BOP mask_visib)
  cv::Mat classes;    // CV_8U PixelClass per image pixel
};

struct ViewVisibility {
  std::vector<InstanceVisibility> instances;  // in the order of View::instances
  cv::Mat renderedDepth;                      // CV_32F all instances together (0 = none)
  cv::Mat renderedId;                         // CV_32S front-most instance index, -1 = none
};

// `meshOfInstance[i]` is the renderer's mesh handle for view.instances[i]. The view's observed
// depth (CV_32F metres, 0 = none) must have the intrinsics' size. Throws gts::Error otherwise.
ViewVisibility computeVisibility(const Renderer& renderer, const View& view,
                                 const std::vector<int>& meshOfInstance,
                                 const VisibilityOptions& options = {});

}  // namespace gts
