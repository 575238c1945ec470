#include "gts/detect/run.h"

#include <atomic>
#include <mutex>

#include "gts/common/error.h"
#include "gts/common/parallel.h"

namespace gts::detect {

DetectionView detectionInput(const Dataset& dataset, const View& view) {
  std::optional<Eigen::Vector3d> gravity;
  if (dataset.gravity && view.cameraToScene)
    gravity = view.cameraToScene->linear().transpose() * *dataset.gravity;
  return {view.color, view.cloud, view.intrinsics, gravity};
}

DetectViewsResult detectViews(
    const Dataset& dataset, const Detector& detector, const std::vector<ViewIndex>& views,
    ProgressSink& progress,
    const std::function<void(const ViewIndex&, int, int, ViewDetections&&)>& onView, int threads) {
  DetectViewsResult result;
  std::mutex mutex;  // one onView, report and failure at a time
  std::atomic<int> finished{0};
  const std::string total = std::to_string(views.size());
  parallelFor(
      0, views.size(),
      [&](std::size_t i) {
        if (progress.cancelled()) return;
        const ViewIndex& it = views[i];
        const auto& info = dataset.scenes()[it.scene];
        try {
          const auto view = dataset.view(it.scene, it.view);
          ViewDetections d = detector.detect(detectionInput(dataset, *view), &progress);
          std::lock_guard<std::mutex> lock(mutex);
          onView(it, view->sceneId, view->viewId, std::move(d));
          ++result.done;
        } catch (const Cancelled&) {
          return;  // reported once, in the result
        } catch (const std::exception& e) {
          // gts::Error names the file; OpenCV's or PCL's own are still one view's failure.
          std::lock_guard<std::mutex> lock(mutex);
          const bool named = dynamic_cast<const Error*>(&e) != nullptr;
          result.failures.push_back(named ? std::string(e.what())
                                          : "scene " + std::to_string(info.id) + " view " +
                                                std::to_string(info.views[it.view].id) + ": " +
                                                e.what());
        }
        const int n = ++finished;
        std::lock_guard<std::mutex> lock(mutex);
        progress.report(double(n) / double(views.size()),
                        "detecting (" + std::to_string(n) + " of " + total + " views)");
      },
      threads);
  result.cancelled =
      progress.cancelled() && result.done + int(result.failures.size()) < int(views.size());
  return result;
}

}  // namespace gts::detect
