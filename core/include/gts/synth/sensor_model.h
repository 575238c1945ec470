#pragma once
// A Kinect-like structured-light sensor applied to a noise-free render: axial depth noise
// growing with z^2 and the incidence angle, partly spatially correlated; disparity
// quantization; missing depth at silhouette edges, in the projector's shadow, at grazing angles,
// and in clusters that favour dark surfaces; colour with Lambertian shading and gain noise.
#include <Eigen/Core>
#include <opencv2/core/mat.hpp>
#include <string>

#include "gts/dataset/camera.h"
#include "gts/render/renderer.h"
#include "gts/synth/rng.h"

namespace gts::synth {

struct SensorModel {
  // Disparity d = baseline * focal / z in pixels of the IR camera, quantized to 1 / subpixel.
  double baseline = 0.075, disparityFocal = 580.0, subpixel = 8.0;
  double minRange = 0.4, maxRange = 4.0;
  // Depth noise is disparity noise: sigma_z = sigma_d * z^2 / (baseline * disparityFocal), with
  // sigma_d = sqrt(disparitySigma^2 + (signalLoss * z^2 / cos(theta))^2) pixels, theta the
  // angle between the ray and the surface normal: the matcher errs more where less projected
  // light comes back (farther, more oblique). Calibrated with `gtstudio-cli sensor-stats`
  // against the real Kinect floor of the milk scene (tests/core/synth/test_sensor_calibration).
  double disparitySigma = 0.165, signalLoss = 0.019;
  // Share of the noise variance that is spatially correlated (the block matcher's window makes
  // neighbouring pixels err together), and that correlation's length in pixels.
  double correlatedShare = 0.5, correlationPx = 4.0;
  double grazingDeg = 78.0;  // no depth where the surface is steeper than this to the ray
  double edgeJump = 0.03;    // a depth step > edgeJump * z between neighbours is an edge
  // Background seen by the camera but hidden from the projector (baseline to the camera's +x)
  // gets no depth: the shadow left of every foreground edge, as wide as the disparity step.
  bool projectorShadow = true;
  // Holes come in clusters: where a smooth random field exceeds a level, lowered on dark
  // albedo (below darkLevel grey) and towards grazing angles. holeShare is the area share on
  // bright, fronto-parallel surfaces; holeSizePx the clusters' scale.
  double holeShare = 0.004, holeSizePx = 6.0;
  double darkLevel = 40.0, darkBoost = 2.0, grazingBoost = 1.5, grazingStartDeg = 65.0;
  double dropout = 0.0;  // isolated random missing pixels (a real sensor has hardly any)
  double ambient = 0.35, diffuse = 0.75;
  double gainSigma = 0.025;  // per-pixel multiplicative noise
  double readNoise = 1.5;    // per-channel additive noise, grey levels

  // The default: a Kinect-class structured-light sensor.
  static SensorModel kinect() { return {}; }
  // Exact geometry for tests: no depth noise, no quantization, no missing depth beyond range.
  static SensorModel clean();
  // "kinect" or "clean"; throws gts::Error on anything else.
  static SensorModel byName(const std::string& name);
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
