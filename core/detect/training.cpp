#include "gts/detect/training.h"

#include <atomic>
#include <map>
#include <memory>
#include <mutex>

#include "gts/common/error.h"
#include "gts/common/parallel.h"
#include "gts/dataset/dataset.h"
#include "gts/detect/rendered_views.h"
#include "gts/io/pcd_io.h"
#include "gts/io/training_view.h"

namespace gts::detect {

namespace {

cv::Mat maskOf(const TrainingViewData& v) {
  cv::Mat mask = cv::Mat::zeros(v.cloud.rows, v.cloud.cols, CV_8U);
  for (int idx : v.objectIndices)
    if (idx >= 0 && idx < int(mask.total())) mask.data[idx] = 255;
  return mask;
}

}  // namespace

ObjectTrainer::ObjectTrainer(int objectId, const std::string& name, const TrainingParams& params)
    : params_(params) {
  object_.objectId = objectId;
  object_.name = name;
}

void ObjectTrainer::add(const TrainingViewData& v) {
  ++object_.trainingViews;
  const cv::Mat mask = maskOf(v);
  const cv::Mat color =
      v.color.empty() ? cv::Mat(v.cloud.size(), CV_8UC3, cv::Scalar(128, 128, 128)) : v.color;
  const FeatureInput in{color, v.cloud, mask, v.intrinsics};
  const Eigen::Isometry3f toObject = v.cameraToObject.cast<float>();
  viewUpSum_ += toObject.linear() * Eigen::Vector3f(0, -1, 0);
  if (params_.holdOutEvery > 0 && (object_.trainingViews - 1) % params_.holdOutEvery == 0) {
    TrainedObject::HeldOutView h;
    h.color =
        computeFeatures(Modality::Color, in, sampledAs(params_.features, testFeatureParams()));
    transformPoints(h.color, toObject);
    h.begin = object_.features[int(Modality::Color)].size();
    object_.heldOut.push_back(std::move(h));
  }
  for (int m = 0; m < kModalities; ++m) {
    Features f = computeFeatures(Modality(m), in, params_.features);
    transformPoints(f, toObject);
    object_.features[m].append(voxelDownsample(f, params_.leaf));
  }
  if (!object_.heldOut.empty() && object_.heldOut.back().end == 0)
    object_.heldOut.back().end = object_.features[int(Modality::Color)].size();
  for (int idx : v.objectIndices) {
    if (idx < 0 || idx >= int(v.cloud.total())) continue;
    const int y = idx / v.cloud.cols, x = idx % v.cloud.cols;
    const cv::Vec3f& p = v.cloud.at<cv::Vec3f>(y, x);
    if (!std::isfinite(p[2])) continue;
    points_.push_back(toObject * Eigen::Vector3f(p[0], p[1], p[2]));
    colors_.push_back(color.at<cv::Vec3b>(y, x));
  }
}

// The model cloud on a voxel grid (PCL's, which averages each voxel's points and colours:
// right for a cloud, unlike for descriptors).
TrainedObject ObjectTrainer::finish() {
  // Views rolled every way (a hand-held camera) have no common up: zero, and the detector then
  // takes every turn of the print as possible.
  object_.viewUp = viewUpSum_.norm() >= 0.5f * float(std::max(1, object_.trainingViews))
                       ? viewUpSum_.normalized()
                       : Eigen::Vector3f::Zero();
  const OrganizedCloud c = voxelGridCloud(points_, colors_, params_.leaf);
  for (int i = 0; i < c.xyz.rows; ++i) {
    const cv::Vec3f& p = c.xyz.at<cv::Vec3f>(i, 0);
    object_.cloud.emplace_back(p[0], p[1], p[2]);
    object_.cloudColor.push_back(c.color.at<cv::Vec3b>(i, 0));
  }
  points_.clear();
  colors_.clear();
  return std::move(object_);
}

TrainedObject trainObject(int objectId, const std::string& name,
                          const std::vector<TrainingViewData>& views,
                          const TrainingParams& params) {
  ObjectTrainer t(objectId, name, params);
  for (const TrainingViewData& v : views)
    t.add(v);
  return t.finish();
}

TrainingRun trainModels(const Dataset& dataset, const TrainingParams& params,
                        ProgressSink& progress, int threads) {
  TrainingRun run;
  run.models.dataset = dataset.root();
  run.models.params = params;
  run.models.inputHash = trainingInputHash(dataset, params);
  std::vector<const ObjectModel*> todo;
  // Objects without training views but with a coloured mesh are trained on rendered views.
  std::map<int, std::shared_ptr<RenderedViews>> rendered;
  int totalViews = 0;
  for (const ObjectModel& m : dataset.models()) {
    if (m.trainingViews.empty()) {
      std::shared_ptr<const Mesh> mesh;
      try {
        mesh = dataset.mesh(m.id);
      } catch (const Error&) {
      }
      const std::string what = "object " + std::to_string(m.id) + " (" + m.name + ")";
      if (!mesh) {
        run.notes.push_back(what + " has neither training views nor a mesh: not trained");
        continue;
      }
      if (!hasColour(*mesh)) {
        run.notes.push_back(what +
                            " has no training views and its mesh no texture or vertex colours: "
                            "not trained");
        continue;
      }
      auto views = std::make_shared<RenderedViews>(mesh, params.renderedViews, unsigned(m.id));
      run.rendered.push_back(what + " has no training views: trained on " +
                             std::to_string(views->count()) + " views rendered from its mesh");
      totalViews += views->count();
      rendered[m.id] = std::move(views);
      todo.push_back(&m);
      continue;
    }
    todo.push_back(&m);
    totalViews += int(m.trainingViews.size());
  }
  std::vector<TrainedObject> trained(todo.size());
  std::atomic<int> done{0};
  std::mutex reportMutex;
  progress.report(0.0, "training");
  parallelFor(
      0, todo.size(),
      [&](std::size_t i) {
        const ObjectModel& m = *todo[i];
        ObjectTrainer trainer(m.id, m.name, params);
        const auto r = rendered.find(m.id);
        const int views = r != rendered.end() ? r->second->count() : int(m.trainingViews.size());
        for (int v = 0; v < views; ++v) {
          progress.throwIfCancelled();
          trainer.add(r != rendered.end() ? r->second->view(v)
                                          : readTrainingView(m.trainingViews[std::size_t(v)]));
          const int n = ++done;
          std::lock_guard<std::mutex> lock(reportMutex);
          progress.report(0.98 * n / std::max(1, totalViews),
                          "training " + m.name + " (" + std::to_string(n) + " of " +
                              std::to_string(totalViews) + " views)");
        }
        trained[i] = trainer.finish();
      },
      threads);
  run.views = totalViews;
  run.models.objects = std::move(trained);
  progress.report(1.0, "trained");
  return run;
}

}  // namespace gts::detect
