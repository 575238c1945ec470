#include "gts/visibility/dataset_visibility.h"

#include <algorithm>
#include <chrono>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include "gts/common/error.h"
#include "gts/common/parallel.h"

namespace gts {

namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

struct ViewTask {
  std::size_t scene = 0, view = 0;
};

ViewResult computeView(const Dataset& dataset, const Renderer& renderer,
                       const std::map<int, int>& handles, const ViewTask& task,
                       const DatasetVisibilityOptions& options, int renderThreads) {
  const Clock::time_point start = Clock::now();
  const std::shared_ptr<const View> view = dataset.view(task.scene, task.view);
  const double loadSeconds = secondsSince(start);
  ViewResult r;
  try {
    r = computeInstancesVisibility(*view, view->instances, renderer, handles, options,
                                   renderThreads);
  } catch (const Error& e) {
    if (!e.file().empty()) throw;
    // The renderer knows no files: say which view it was rendering.
    const ViewInfo& info = dataset.scenes()[task.scene].views[task.view];
    throw Error(!info.cloud.empty() ? info.cloud : info.depth, e.what());
  }
  r.sceneIndex = task.scene;
  r.viewIndex = task.view;
  r.loadSeconds = loadSeconds;
  return r;
}

}  // namespace

int DatasetVisibility::instanceCount() const {
  int n = 0;
  for (const ViewResult& v : views)
    for (const InstanceResult& i : v.instances)
      n += i.computed;
  return n;
}

int DatasetVisibility::skippedInstanceCount() const {
  int n = 0;
  for (const ViewResult& v : views)
    for (const InstanceResult& i : v.instances)
      n += !i.computed;
  return n;
}

int DatasetVisibility::needsReviewCount() const {
  int n = 0;
  for (const ViewResult& v : views)
    for (const InstanceResult& i : v.instances)
      n += i.computed && i.needsReview;
  return n;
}

// The meshes of every model that has one, added once to the renderer that all threads share.
std::map<int, int> addDatasetMeshes(const Dataset& dataset, Renderer& renderer,
                                    std::vector<std::string>& notes) {
  std::map<int, int> handles;
  for (const ObjectModel& m : dataset.models()) {
    try {
      handles[m.id] = renderer.addMesh(dataset.mesh(m.id));
    } catch (const Error& e) {
      notes.push_back("object " + std::to_string(m.id) + " (" + m.name +
                      ") has no usable mesh, its instances are skipped: " + e.what());
    }
  }
  return handles;
}

ViewResult computeInstancesVisibility(const View& view, const std::vector<GtInstance>& instances,
                                      const Renderer& renderer, const std::map<int, int>& handles,
                                      const DatasetVisibilityOptions& options, int renderThreads,
                                      std::vector<InstanceVisibility>* visibility) {
  const Clock::time_point start = Clock::now();
  ViewResult r;
  r.sceneId = view.sceneId;
  r.viewId = view.viewId;
  if (visibility) visibility->assign(instances.size(), InstanceVisibility());
  // Only the instances with a mesh take part (as occluders too), as in the GUI.
  View withMeshes;
  withMeshes.sceneId = view.sceneId;
  withMeshes.viewId = view.viewId;
  withMeshes.intrinsics = view.intrinsics;
  withMeshes.depth = view.depth;
  std::vector<int> meshOf, indexOf;
  for (std::size_t i = 0; i < instances.size(); ++i) {
    const GtInstance& g = instances[i];
    InstanceResult ir;
    ir.objectId = g.objectId;
    ir.instanceIndex = g.instanceIndex;
    ir.sourceFraction = g.visibleFraction;
    ir.sourceLabel = g.label;
    ir.sourceProvenance = g.provenance;
    r.instances.push_back(ir);
    auto it = handles.find(g.objectId);
    if (it == handles.end()) continue;
    meshOf.push_back(it->second);
    indexOf.push_back(static_cast<int>(i));
    withMeshes.instances.push_back(g);
  }
  if (!meshOf.empty()) {
    VisibilityOptions vo;
    vo.delta = options.delta;
    vo.keepMasks = visibility != nullptr;
    vo.sensitivityDeltas = options.sensitivityDeltas;
    vo.fillRadius = options.fillRadius;
    vo.grazingDeg = options.grazingDeg;
    vo.renderThreads = renderThreads;
    ViewVisibility vis = computeVisibility(renderer, withMeshes, meshOf, vo);
    for (std::size_t k = 0; k < indexOf.size(); ++k) {
      r.instances[indexOf[k]] =
          makeInstanceResult(instances[indexOf[k]], vis.instances[k], options);
      if (visibility) (*visibility)[indexOf[k]] = std::move(vis.instances[k]);
    }
  }
  r.computeSeconds = secondsSince(start);
  return r;
}

InstanceResult makeInstanceResult(const GtInstance& source, const InstanceVisibility& v,
                                  const DatasetVisibilityOptions& options) {
  InstanceResult r;
  r.objectId = source.objectId;
  r.instanceIndex = source.instanceIndex;
  r.sourceFraction = source.visibleFraction;
  r.sourceLabel = source.label;
  r.sourceProvenance = source.provenance;
  r.computed = true;
  r.bop = v.bop;
  r.occluderAwareFraction = v.occluderAwareFraction;
  r.pxVisible = v.pxVisible;
  r.pxOccludedByLabelled = v.pxOccludedByLabelled;
  r.pxOccludedByUnlabelled = v.pxOccludedByUnlabelled;
  r.pxNoDepth = v.pxNoDepth;
  r.pxNoDepthOccluded = v.pxNoDepthOccluded;
  r.pxNoDepthGrazing = v.pxNoDepthGrazing;
  r.pxNoDepthShadow = v.pxNoDepthShadow;
  r.pxNoDepthUncertain = v.pxNoDepthUncertain;
  r.fraction = fractionOf(v, options.rule);
  r.fractionAtDelta = fractionsAtDeltas(v, options.rule);
  r.bopFractionAtDelta = fractionsAtDeltas(v, VisibilityRule::Bop);
  r.occluderAwareFractionAtDelta = fractionsAtDeltas(v, VisibilityRule::OccluderAware);
  r.autoLabel = options.policy.labelFor(r.fraction);
  const ReviewDecision review = reviewInstance(r.fraction, reviewEvidence(v), options.policy);
  r.needsReview = review.needsReview;
  r.reviewReason = review.reason;
  // A label set by hand that the measurement contradicts is worth a second look too.
  const std::string contradiction = manualLabelContradiction(source, r.fraction, options.policy);
  if (!contradiction.empty()) {
    r.reviewReason += (r.needsReview ? "; " : "") + contradiction;
    r.needsReview = true;
  }
  return r;
}

int applyAutoLabels(std::vector<GtInstance>& instances, const ViewResult& result,
                    const LabelPolicy& policy) {
  if (instances.size() != result.instances.size())
    throw Error("applyAutoLabels: the view has " + std::to_string(instances.size()) +
                " instances but the result " + std::to_string(result.instances.size()));
  int changed = 0;
  for (std::size_t i = 0; i < instances.size(); ++i)
    if (result.instances[i].computed)
      changed += applyPolicy(instances[i], result.instances[i].fraction, policy);
  return changed;
}

DatasetVisibility computeDatasetVisibility(const Dataset& dataset,
                                           const DatasetVisibilityOptions& options,
                                           ProgressSink& progress) {
  options.policy.validate();
  if (!(options.delta > 0)) throw Error("visibility: delta must be positive");
  const Clock::time_point start = Clock::now();
  DatasetVisibility out;
  out.options = options;
  progress.report(0.0, "visibility: loading meshes");
  Renderer renderer;
  const std::map<int, int> handles = addDatasetMeshes(dataset, renderer, out.notes);
  progress.throwIfCancelled();

  std::vector<ViewTask> tasks;
  std::set<int> only;
  if (options.onlyScenes) only.insert(options.onlyScenes->begin(), options.onlyScenes->end());
  for (std::size_t s = 0; s < dataset.scenes().size(); ++s)
    if (!options.onlyScenes || only.count(dataset.scenes()[s].id))
      for (std::size_t v = 0; v < dataset.scenes()[s].views.size(); ++v)
        tasks.push_back({s, v});
  out.views.resize(tasks.size());
  const int hardware = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  const int threads = std::clamp(options.threads > 0 ? options.threads : hardware, 1,
                                 std::max(1, static_cast<int>(tasks.size())));
  out.threads = threads;
  // Views in parallel share the cores: each view's renders get what is left per worker (one
  // core when there are as many workers as cores; threads within a view would only contend).
  const int renderThreads = threads > 1 ? std::max(1, hardware / threads) : 0;

  // Views on the core's loop; a worker reports under the lock (a sink takes one report at a
  // time) and each view checks for cancel before it starts.
  std::mutex reportMutex;
  std::size_t done = 0;
  parallelFor(
      0, tasks.size(),
      [&](std::size_t t) {
        progress.throwIfCancelled();
        out.views[t] = computeView(dataset, renderer, handles, tasks[t], options, renderThreads);
        std::lock_guard<std::mutex> lock(reportMutex);
        ++done;
        progress.report(
            double(done) / double(tasks.size()),
            "visibility: view " + std::to_string(done) + "/" + std::to_string(tasks.size()));
      },
      options.threads > 0 ? threads : 0);
  // A request seen before this returns always ends in gts::Cancelled, never in a result.
  progress.throwIfCancelled();
  out.seconds = secondsSince(start);
  progress.report(1.0, "visibility: done");
  return out;
}

}  // namespace gts
