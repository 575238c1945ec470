#pragma once
// Training data of one object: views of it alone (background NaN) through the sensor model,
// and the merged, voxel-downsampled model cloud in the object frame.
#include <Eigen/Geometry>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "gts/io/dataset_writer.h"
#include "gts/render/renderer.h"
#include "gts/synth/objects.h"
#include "gts/synth/sensor_model.h"

namespace gts::synth {

// Camera -> object poses of an object's training views: rings around its centre, at a distance
// at which it fills about half the image (never nearer than the sensor's range allows).
std::vector<Eigen::Isometry3d> objectTrainingPoses(const ObjectSpec& object, int count);

// One training view: the object alone, rendered, shaded and measured by the sensor model.
// objectIndices are the object's pixels with a depth measurement.
TrainingViewData renderTrainingView(const Renderer& renderer, int mesh, const CameraIntrinsics& k,
                                    const Eigen::Isometry3d& cameraToObject,
                                    const SensorModel& sensor, Rng& rng);

// Accumulates the object points of training views in the object frame and downsamples them.
class ModelCloudBuilder {
 public:
  void add(const TrainingViewData& view);
  // N x 1 CV_32FC3 xyz and CV_8UC3 colour, voxel grid of `leaf` metres (PCL VoxelGrid).
  void build(double leaf, cv::Mat& xyz, cv::Mat& color) const;
  std::size_t rawPoints() const { return points_.size(); }

 private:
  std::vector<Eigen::Vector3f> points_;
  std::vector<cv::Vec3b> colors_;
};

}  // namespace gts::synth
