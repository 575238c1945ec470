#pragma once
// Where the generator's cameras go: looking at a target with the world's z axis up.
#include <Eigen/Geometry>
#include <vector>

#include "gts/dataset/camera.h"

namespace gts::synth {

// Camera -> world pose of a camera at `eye` looking at `target` (OpenCV axes: x right, y down,
// z forward), with world +z appearing up in the image, rotated by `roll` about its optical axis.
// Looking straight down, world +y appears up.
Eigen::Isometry3d lookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                         double roll = 0.0);

// `count` camera -> object poses around an object: 3 elevation rings (or 1 below 7 views) and
// one view from the top, at `distance` from `target`.
std::vector<Eigen::Isometry3d> trainingViewPoses(int count, const Eigen::Vector3d& target,
                                                 double distance);

// The Kinect-like test camera scaled to width x height (525 px focal at 640 x 480, centred).
CameraIntrinsics testIntrinsics(int width, int height);

}  // namespace gts::synth
