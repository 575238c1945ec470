#pragma once
// A Kinect-like structured-light sensor applied to a noise-free render: depth noise growing
// with z^2, disparity quantization, missing depth at silhouette edges, at grazing angles and in
// random dropouts; colour with Lambertian shading and gain noise.
#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

#include "gts/dataset/camera.h"
#include "gts/render/renderer.h"
#include "gts/synth/rng.h"

namespace gts::synth {

struct SensorModel {
  // Disparity d = baseline * focal / z in pixels of the IR camera, quantized to 1 / subpixel.
  double baseline = 0.075, disparityFocal = 580.0, subpixel = 8.0;
  double minRange = 0.4, maxRange = 4.0;
  // Axial noise sigma(z) = sigma0 + sigma2 * (z - 0.4)^2 metres.
  double sigma0 = 0.0012, sigma2 = 0.0019;
  double grazingDeg = 78.0;  // no depth where the surface is steeper than this to the ray
  double edgeJump = 0.03;    // a depth step > edgeJump * z between neighbours is an edge
  double edgeShadow = 0.5;   // chance that an edge pixel's background neighbour is lost too
  double dropout = 0.003;    // random missing pixels
  double ambient = 0.35, diffuse = 0.75;
  double gainSigma = 0.025;  // per-pixel multiplicative noise
  double readNoise = 1.5;    // per-channel additive noise, grey levels
};

// Noisy depth (CV_32F metres, 0 = missing) from a clean render with depth and normals.
cv::Mat simulateDepth(const RenderOutput& clean, const CameraIntrinsics& k, const SensorModel& s,
                      Rng& rng);

// Shaded, noisy colour from a clean render with colour and normals. lightInCamera: unit vector
// towards the light in the camera frame. Pixels that hit nothing get `background`, with sensor
// noise when noisyBackground (a real room), exactly otherwise (a masked-out training view).
cv::Mat shadeColor(const RenderOutput& clean, const Eigen::Vector3d& lightInCamera,
                   const SensorModel& s, double exposure, const cv::Vec3b& background,
                   bool noisyBackground, Rng& rng);

// Depth after quantizing z's disparity (exposed for tests).
double quantizeDepth(double z, const SensorModel& s);

}  // namespace gts::synth
