#pragma once
// Training: per object, from its training views (an organized cloud, a colour image, the
// object's pixels and the view's pose in the object frame), the SIFT, colour and shape feature
// models, each view's features voxel-grid downsampled before they are merged, and the object's
// model cloud. Objects are trained in parallel. Every holdOutEvery-th view is also described as
// a test view would be and kept with the models: the detector learns its colour threshold from
// them, without any test scene.
#include <string>
#include <vector>

#include "gts/common/progress.h"
#include "gts/detect/models.h"
#include "gts/io/dataset_writer.h"

namespace gts::detect {

// Builds one object's models view by view (cameraToObject maps each view into the object
// frame), so that a view's images are released once its features are taken.
class ObjectTrainer {
 public:
  ObjectTrainer(int objectId, const std::string& name, const TrainingParams& params);
  void add(const TrainingViewData& view);
  TrainedObject finish();

 private:
  TrainingParams params_;
  TrainedObject object_;
  std::vector<Eigen::Vector3f> points_;  // the object's pixels with depth, object frame
  Eigen::Vector3f viewUpSum_ = Eigen::Vector3f::Zero();  // the views' image up, object frame
  std::vector<cv::Vec3b> colors_;
};

// One object from views already in memory.
TrainedObject trainObject(int objectId, const std::string& name,
                          const std::vector<TrainingViewData>& views, const TrainingParams& params);

struct TrainingRun {
  ModelSet models;
  int views = 0;                   // training views read
  std::vector<std::string> notes;  // objects that could not be trained, and why
  // Objects without training views trained on views rendered from their coloured mesh.
  std::vector<std::string> rendered;
};

// Every object of `dataset` that has training views (read with the dataset's reader; a view
// that cannot be read is an error naming its file), and every object without them whose mesh
// has colour, on TrainingParams::renderedViews views rendered from it (see rendered_views.h).
// Reports per view; cancellable.
TrainingRun trainModels(const Dataset& dataset, const TrainingParams& params,
                        ProgressSink& progress, int threads = 0);

}  // namespace gts::detect
