#include "gts/ui/bundle_builder.h"

#include <chrono>

#include <opencv2/core.hpp>

#include "gts/common/error.h"
#include "gts/detect/depth_reward.h"
#include "gts/detect/detector.h"
#include "gts/visibility/label_policy.h"
#include "gts/visibility/review.h"
#include "gts/visibility/sensitivity.h"

namespace gts::ui {

BundleBuilder::BundleBuilder(std::shared_ptr<const Dataset> dataset)
    : dataset_(std::move(dataset)) {}

int BundleBuilder::meshHandle(int objectId, std::shared_ptr<const Mesh>* mesh,
                              std::vector<std::string>* warnings) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = handles_.find(objectId);
  if (it == handles_.end()) {
    std::pair<int, std::shared_ptr<const Mesh>> entry{-1, nullptr};
    const ObjectModel* model = dataset_->model(objectId);
    if (model && !model->meshFile.empty()) {
      try {
        entry.second = dataset_->mesh(objectId);
        if (!entry.second->empty()) entry.first = renderer_.addMesh(entry.second);
      } catch (const std::exception& e) {
        if (warnings) warnings->push_back(e.what());
      }
    }
    it = handles_.emplace(objectId, entry).first;
  }
  *mesh = it->second.second;
  return it->second.first;
}

std::shared_ptr<ViewBundle> BundleBuilder::build(int sceneIndex, int viewIndex,
                                                 const HypothesisInput& input,
                                                 std::vector<std::string>* warnings,
                                                 Dataset::CacheUse cacheUse) {
  auto bundle = std::make_shared<ViewBundle>();
  bundle->sceneIndex = sceneIndex;
  bundle->viewIndex = viewIndex;
  bundle->view = dataset_->view(sceneIndex, viewIndex, cacheUse);
  if (input.instances) {
    // A shallow copy (images are shared) carrying the corrected ground truth.
    auto corrected = std::make_shared<View>(*bundle->view);
    corrected->instances = *input.instances;
    corrected->masks.clear();  // the source's masks belong to the source's instances
    corrected->masksVisib.clear();
    bundle->view = corrected;
  }
  const View& view = *bundle->view;

  // Visibility is rendered for the instances that have meshes, in a view made of just those.
  View withMeshes;
  withMeshes.sceneId = view.sceneId;
  withMeshes.viewId = view.viewId;
  withMeshes.intrinsics = view.intrinsics;
  withMeshes.depth = view.depth;
  std::vector<int> handles, indexOf;
  bundle->meshes.resize(view.instances.size());
  for (std::size_t i = 0; i < view.instances.size(); ++i) {
    const int h = meshHandle(view.instances[i].objectId, &bundle->meshes[i], warnings);
    if (h < 0) continue;
    handles.push_back(h);
    indexOf.push_back(int(i));
    withMeshes.instances.push_back(view.instances[i]);
  }
  if (!handles.empty() && !view.depth.empty()) {
    VisibilityOptions options;
    options.sensitivityDeltas = defaultSensitivityDeltas();
    ViewVisibility vis = computeVisibility(renderer_, withMeshes, handles, options);
    // Back to one entry per instance of the view; instances without a mesh get empty entries.
    ViewVisibility full;
    full.renderedDepth = vis.renderedDepth;
    full.renderedId = cv::Mat(vis.renderedId.size(), CV_32S, cv::Scalar(-1));
    for (int y = 0; y < vis.renderedId.rows; ++y)
      for (int x = 0; x < vis.renderedId.cols; ++x) {
        const int k = vis.renderedId.at<int>(y, x);
        if (k >= 0) full.renderedId.at<int>(y, x) = indexOf[k];
      }
    full.instances.resize(view.instances.size());
    for (std::size_t k = 0; k < indexOf.size(); ++k)
      full.instances[indexOf[k]] = std::move(vis.instances[k]);
    bundle->visibility = std::make_shared<const ViewVisibility>(std::move(full));
  }
  // What the automatic labeller says of each instance, for the Instances dock and "apply auto
  // labels"; the same rule and policy as `gtstudio-cli visibility` uses by default.
  const LabelPolicy policy;
  bundle->autoLabel.assign(view.instances.size(), VisibilityLabel::Unknown);
  bundle->autoFraction.assign(view.instances.size(), -1.0);
  bundle->needsReview.assign(view.instances.size(), false);
  bundle->reviewReason.assign(view.instances.size(), std::string());
  bundle->contradicted.assign(view.instances.size(), false);
  if (bundle->visibility) {
    for (std::size_t i = 0; i < view.instances.size(); ++i) {
      const InstanceVisibility& iv = bundle->visibility->instances[i];
      if (iv.bop.pxCountAll <= 0 && !bundle->meshes[i]) continue;
      const double f = fractionOf(iv, VisibilityRule::OccluderAware);
      bundle->autoFraction[i] = f;
      bundle->autoLabel[i] = policy.labelFor(f);
      const ReviewDecision review = reviewInstance(f, reviewEvidence(iv), policy);
      bundle->needsReview[i] = review.needsReview;
      bundle->reviewReason[i] = review.reason;
      // A label set by hand that the measurement contradicts: two answers for one object.
      const std::string contradiction = manualLabelContradiction(view.instances[i], f, policy);
      if (!contradiction.empty()) {
        bundle->needsReview[i] = true;
        bundle->contradicted[i] = true;
        bundle->reviewReason[i] += (review.needsReview ? "; " : "") + contradiction;
      }
    }
  }
  bundle->missed.assign(view.instances.size(), false);
  bundle->edited = input.edited;
  bundle->edited.resize(view.instances.size(), false);
  if (input.hypotheses) {
    const std::vector<Hypothesis>& hyps = input.hypotheses->forView(view.sceneId, view.viewId);
    MatchOptions options = input.match;
    for (std::size_t i = 0; i < view.instances.size(); ++i)
      if (bundle->meshes[i] && !options.modelCentres.count(view.instances[i].objectId))
        options.modelCentres[view.instances[i].objectId] = boundingBoxCentre(*bundle->meshes[i]);
    const ViewMatch match = matchView(view.instances, hyps, options, input.labels);
    // The detector gives one hypothesis per cluster with a candidate, in cluster order.
    std::vector<int> clusterOf;
    if (input.detections)
      for (std::size_t c = 0; c < input.detections->clusters.size(); ++c)
        if (input.detections->clusters[c].decision.object >= 0) clusterOf.push_back(int(c));
    if (clusterOf.size() != hyps.size()) clusterOf.assign(hyps.size(), -1);
    for (std::size_t h = 0; h < hyps.size(); ++h) {
      if (!input.showRejected && !hyps[h].declared) continue;
      HypothesisOverlay o;
      o.setIndex = int(h);
      o.cluster = clusterOf[h];
      o.objectId = hyps[h].objectId;
      o.pose = hyps[h].pose;
      o.score = hyps[h].score;
      o.status = match.hypotheses[h].status;
      o.declared = o.status != HypothesisStatus::NotDeclared;
      o.matchedInstance = match.hypotheses[h].matchedGt;
      o.translationError = match.hypotheses[h].translationError;
      const int handle = meshHandle(o.objectId, &o.mesh, warnings);
      cv::Mat mask;
      if (handle >= 0) {
        RenderOptions idOnly;
        idOnly.depth = false;
        const RenderOutput r = renderer_.render(view.intrinsics, {{handle, o.pose}}, idOnly);
        mask = r.instanceId >= 0;
      }
      bundle->hypothesisMasks.push_back(mask);
      bundle->hypotheses.push_back(std::move(o));
    }
    // Missed only where the results cover the view: a view a partial run did not reach (or an
    // imported file has no row for) misses nothing, as the Scores dock counts it.
    if (input.hypotheses->hasView(view.sceneId, view.viewId))
      for (std::size_t i = 0; i < view.instances.size(); ++i)
        bundle->missed[i] = match.instances[i].status == GtStatus::Missed;
  }

  bundle->detections = input.detections;
  // The table plane: the one the detector found, else where the scene frame is known to be the
  // table's (z up, gravity -z).
  if (input.detections && input.detections->segmentation.hasPlane) {
    bundle->tablePlane = input.detections->segmentation.plane;
    bundle->tablePlaneDetected = true;
  } else if (view.cameraToScene && dataset_->gravity) {
    const Eigen::Isometry3d sceneToCamera = view.cameraToScene->inverse();
    const Eigen::Vector3d up = -dataset_->gravity->normalized();
    const Eigen::Vector3d n = sceneToCamera.linear() * up;
    const Eigen::Vector3d p = sceneToCamera.translation();  // scene origin lies on the table
    bundle->tablePlane = Eigen::Vector4d(n.x(), n.y(), n.z(), -n.dot(p));
  }
  if (input.detections) bundle->solutionDepth = solutionDepth(view, *input.detections, warnings);
  return bundle;
}

cv::Mat BundleBuilder::solutionDepth(const View& view, const detect::ViewDetections& d,
                                     std::vector<std::string>* warnings) {
  const detect::ViewVerification& v = d.verification;
  if (!v.ran || v.solution.size() != d.clusters.size() || view.depth.type() != CV_32F ||
      view.depth.cols != view.intrinsics.width || view.depth.rows != view.intrinsics.height)
    return {};
  std::vector<detect::PlacedModel> models;
  for (std::size_t c = 0; c < d.clusters.size(); ++c) {
    const int k = v.solution[c];
    if (k < 0 || k >= int(d.clusters[c].candidates.size())) continue;
    const detect::CandidateResult& cand = d.clusters[c].candidates[std::size_t(k)];
    std::shared_ptr<const Mesh> mesh;
    const int handle = meshHandle(cand.objectId, &mesh, warnings);
    if (handle >= 0) models.push_back({handle, cand.pose});
  }
  // The same composition the verification scored: the kept objects in front of the table.
  const detect::DepthReward reward(
      renderer_, view.intrinsics, view.depth,
      d.segmentation.hasPlane ? std::optional(d.segmentation.plane) : std::nullopt,
      cv::Rect(0, 0, view.intrinsics.width, view.intrinsics.height));
  return reward.render(models);
}

BundleBuilder::CacheKey BundleBuilder::keyOf(int sceneIndex, int viewIndex,
                                             const HypothesisInput& input) {
  return {sceneIndex,           viewIndex,         input.hypothesesVersion, input.showRejected,
          input.match.minScore, int(input.labels), input.revision};
}

std::shared_ptr<const ViewBundle> BundleBuilder::ready(int sceneIndex, int viewIndex,
                                                       const HypothesisInput& input) {
  std::lock_guard<std::mutex> lock(cacheMutex_);
  const auto it = cache_.find(keyOf(sceneIndex, viewIndex, input));
  if (it == cache_.end() ||
      it->second.wait_for(std::chrono::seconds(0)) != std::future_status::ready)
    return nullptr;
  try {
    return it->second.get();
  } catch (...) {
    return nullptr;  // a failed build: the load that asks again reports it
  }
}

std::shared_ptr<const ViewBundle> BundleBuilder::cached(int sceneIndex, int viewIndex,
                                                        const HypothesisInput& input) {
  const CacheKey key = keyOf(sceneIndex, viewIndex, input);
  std::promise<std::shared_ptr<const ViewBundle>> promise;
  std::shared_future<std::shared_ptr<const ViewBundle>> future;
  bool owner = false;
  {
    std::lock_guard<std::mutex> lock(cacheMutex_);
    auto it = cache_.find(key);
    if (it != cache_.end()) {
      future = it->second;
    } else {
      future = promise.get_future().share();
      cache_.emplace(key, future);
      cacheOrder_.push_back(key);
      while (cacheOrder_.size() > kCacheSize) {
        cache_.erase(cacheOrder_.front());
        cacheOrder_.pop_front();
      }
      owner = true;
    }
  }
  if (owner) {
    try {
      promise.set_value(build(sceneIndex, viewIndex, input));
    } catch (...) {
      // A failed build is not cached: the next request tries again (the file may be fixed).
      {
        std::lock_guard<std::mutex> lock(cacheMutex_);
        cache_.erase(key);
      }
      promise.set_exception(std::current_exception());
    }
  }
  return future.get();
}

}  // namespace gts::ui
