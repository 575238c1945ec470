#pragma once
// The detector's three kinds of local feature, computed densely inside an image mask, each with
// the 3D point (camera frame) of the pixel it was computed at (section V-A/B of the paper):
// - SIFT descriptors on a regular grid of keypoints (OpenCV's SIFT), upright, their patch
//   scaled by the pixel's depth so that a patch covers the same few centimetres of surface near
//   and far;
// - colour (OpenCV's L*a*b* conversion), averaged over a 3x3 neighbourhood against sensor
//   noise: the paper's L*a*b*, or by default the same with the light's strength divided out;
// - shape context (Belongie et al.): a log-polar histogram of the edge points around a point,
//   with distances measured in metres (pixel distance times depth over focal length), so the
//   histogram does not depend on how far the object is.
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "gts/dataset/camera.h"

namespace gts::detect {

enum class Modality { Sift = 0, Color = 1, Shape = 2 };
constexpr int kModalities = 3;
const char* toString(Modality m);

// Descriptors (one CV_32F row each) and their points, row i with points[i].
struct Features {
  cv::Mat descriptors;  // N x D, CV_32F
  std::vector<Eigen::Vector3f> points;
  std::vector<cv::Point> pixels;  // where each was computed (image coordinates)
  int size() const { return static_cast<int>(points.size()); }
  void append(const Features& other);
};

struct FeatureParams {
  int stride = 20;  // pixels between features (the paper: 20 at test time)
  // A mask too small for minFeatures features at `stride` is sampled more finely (down to
  // minStride): at 20 px a can 1 m away gets a dozen features, too few for a 3-point RANSAC to
  // find a consensus. 0 keeps the stride fixed.
  int minFeatures = 0;
  int minStride = 4;
  // The SIFT descriptors' orientation in the image, degrees (0: upright, as the models are
  // trained).
  double siftAngle = 0;
  // At test time, SIFT is described at this many orientations, 360 / n degrees apart, each set
  // matched on its own (pose.h): the print of an object lying on its side is turned in the
  // image, and its upright descriptors match nothing the upright training views hold.
  int siftOrientations = 1;
  // Width on the surface of the patch a SIFT descriptor describes (its 4 x 4 cells span six
  // times OpenCV's keypoint size), kept within [min, max] pixels.
  double siftPatchMetres = 0.04;
  double minSiftPatchPx = 12.0, maxSiftPatchPx = 72.0;
  double shapeRadiusMetres = 0.06;  // outer radius of the shape context
  int shapeRadialBins = 5, shapeAngularBins = 12;
  double edgeLow = 40, edgeHigh = 120;  // Canny thresholds on the grey image
  int edgeStride = 2;                   // keep every edgeStride-th edge pixel in each direction
  // The colour descriptor. Lab: the paper's L*a*b* values. Shading-invariant Lab: the a* and b*
  // of the colour at full light, and the logarithm of its lightness, which shading only shifts
  // (shadingInvariantLab in features.cpp); the default for new models. Models trained before
  // it have Lab.
  enum class ColorSpace { Lab, ShadingInvariantLab };
  ColorSpace colorSpace = ColorSpace::ShadingInvariantLab;
};

// "lab" or "lab_shading_invariant", as models.json writes them; fromString throws on others.
const char* toString(FeatureParams::ColorSpace c);
FeatureParams::ColorSpace colorSpaceFromString(const std::string& s);

// At test time: the paper's 20 px stride, finer where a cluster would get fewer than 150;
// SIFT at 8 orientations.
inline FeatureParams testFeatureParams() {
  FeatureParams p;
  p.minFeatures = 150;
  p.siftOrientations = 8;
  return p;
}

// Features described as `described` says (descriptors, colour space), sampled where `sampling`
// says (stride, minimum count, SIFT orientations): a test view's, against models trained with
// `described`.
inline FeatureParams sampledAs(FeatureParams described, const FeatureParams& sampling) {
  described.stride = sampling.stride;
  described.minFeatures = sampling.minFeatures;
  described.minStride = sampling.minStride;
  described.siftOrientations = sampling.siftOrientations;
  return described;
}

// One view's input: colour, organized cloud (camera frame, NaN = no depth), a mask of the pixels
// that belong to the object or cluster (CV_8U, non-zero = in), and the camera.
struct FeatureInput {
  const cv::Mat& color;  // BGR8
  const cv::Mat& cloud;  // CV_32FC3
  const cv::Mat& mask;   // CV_8U
  const CameraIntrinsics& camera;
};

// Features of one modality at the grid pixels (every stride-th, in both directions) inside the
// mask that have depth. Throws gts::Error when the images do not match in size.
Features computeFeatures(Modality m, const FeatureInput& in, const FeatureParams& p);

// SIFT features described at each of `angles` (degrees; p.siftAngle is not used), one set per
// angle, as computeFeatures would give each. One description builds the scale pyramid once for
// all of them.
std::vector<Features> siftFeaturesAt(const FeatureInput& in, const FeatureParams& p,
                                     const std::vector<double>& angles);

// Keeps one feature per cubic voxel of `leaf` metres (the first met), as the paper's training
// does with a leaf size of 0.5 cm. (PCL's VoxelGrid averages the points of a voxel; a descriptor
// must stay one that was really observed, so this keeps a representative instead.)
Features voxelDownsample(const Features& f, double leaf);

// Moves every point by `t` (e.g. from the camera frame into the object frame).
void transformPoints(Features& f, const Eigen::Isometry3f& t);

}  // namespace gts::detect
