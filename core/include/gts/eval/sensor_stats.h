#pragma once
// How noisy and how holey a depth sensor is, measured on one organized cloud: the depth residual
// about the dominant plane (a floor or a table top) per depth bin, the spacing of the depth
// values the sensor can produce near 1 m, and where its missing pixels are (isolated specks,
// clusters, projector shadows at depth edges). Run on real Kinect clouds and on generated
// views side by side, it is how the generator's sensor model is calibrated.
#include <Eigen/Core>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

namespace gts {

struct DepthBinStats {
  double zMin = 0, zMax = 0;  // metres
  long points = 0;            // plane points in the bin after trimming outliers
  // Sums of squared residuals, m^2 (sums, so that several clouds pool): distances to the bin's
  // fitted plane, and depth residuals along the viewing ray (the sensor's axial error, which
  // grows on surfaces seen at a grazing angle).
  double sumSquares = 0, sumSquaresAlongRay = 0;
  double rms() const { return points > 0 ? std::sqrt(sumSquares / double(points)) : 0.0; }
  double rmsAlongRay() const {
    return points > 0 ? std::sqrt(sumSquaresAlongRay / double(points)) : 0.0;
  }
};

struct MissingDepthStats {
  long pixels = 0, missing = 0;
  int components = 0;  // 8-connected regions of missing pixels
  // Missing pixels in regions of 1-2 pixels (specks), of at least 10 pixels (clusters), in
  // regions whose valid neighbours differ in depth by more than 5 % (a depth edge: shadow or
  // silhouette), and in regions with no valid neighbour at all or larger than 1 % of the image
  // (out of range).
  long inSpecks = 0, inClusters = 0, atDepthEdges = 0, outOfRange = 0;
  // Along image rows, runs of missing pixels between two valid pixels more than 5 % apart in
  // depth: pixels in runs whose nearer side is to the right (the shadow of a projector to the
  // camera's +x, as on a Kinect) and to the left.
  long gapsLeftOfNearer = 0, gapsRightOfNearer = 0;
};

struct SensorStats {
  Eigen::Vector4d plane = Eigen::Vector4d::Zero();  // n.p + d = 0, |n| = 1, normal to camera
  long planePoints = 0;                             // within the RANSAC band
  std::vector<DepthBinStats> bins;                  // consecutive, binWidth wide, from 0
  // Mean spacing of the distinct depth values between 0.95 and 1.05 m (the sensor's depth step
  // near 1 m); empty when too few points lie there.
  std::optional<double> depthStepNear1m;
  long distinctDepthsNear1m = 0;
  MissingDepthStats missing;
};

struct SensorStatsOptions {
  double binWidth = 0.10;      // metres of depth per bin
  double planeBand = 0.04;     // metres either side of the RANSAC plane kept for the bins
  double trimSigmas = 3.0;     // per-bin plane refits drop residuals beyond this many RMS
  long minPointsPerBin = 200;  // bins with fewer plane points are left out
};

// Measures one organized cloud (CV_32FC3, NaN = no measurement). Throws gts::Error (with
// `name` in the message) when the cloud has no plane of at least 1000 points.
SensorStats measureSensor(const cv::Mat& xyz, const std::string& name,
                          const SensorStatsOptions& options = {});

// Pools several clouds' figures (bins by index, counts summed; the depth step averaged over the
// clouds that have one).
SensorStats poolSensorStats(const std::vector<SensorStats>& all);

}  // namespace gts
