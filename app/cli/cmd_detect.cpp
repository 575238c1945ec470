// gtstudio-cli detect: the built-in detector on a dataset's test views, with trained models.
#include <atomic>
#include <chrono>
#include <cmath>
#include <iostream>
#include <mutex>
#include <set>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "gts/common/error.h"
#include "gts/common/numbers.h"
#include "gts/common/parallel.h"
#include "gts/dataset/dataset.h"
#include "gts/detect/detector.h"
#include "gts/detect/params.h"
#include "gts/io/atomic_file.h"
#include "gts/io/bop_results.h"
#include "gts/io/open_dataset.h"
#include "stderr_progress.h"

namespace fs = std::filesystem;

namespace gts::cli {

namespace {

nlohmann::json number(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

nlohmann::json poseJson(const Eigen::Isometry3d& p) {
  nlohmann::json r = nlohmann::json::array();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 4; ++j)
      r.push_back(p(i, j));
  return r;
}

nlohmann::json breakdown(const detect::ViewDetections& d) {
  nlohmann::json clusters = nlohmann::json::array();
  for (std::size_t c = 0; c < d.clusters.size(); ++c) {
    const detect::ClusterResult& r = d.clusters[c];
    const detect::Cluster& seg = d.segmentation.clusters[c];
    nlohmann::json candidates = nlohmann::json::array();
    for (const detect::CandidateResult& k : r.candidates) {
      nlohmann::json meta;
      for (int i = 0; i < detect::kMetafeatures; ++i)
        meta[detect::metafeatureName(i)] = k.metafeatures[std::size_t(i)];
      candidates.push_back({{"obj_id", k.objectId},
                            {"ransac", k.ransac},
                            {"sift", k.verification[0]},
                            {"color", k.verification[1]},
                            {"shape", k.verification[2]},
                            {"color_on_surface", k.colorOnSurface},
                            {"pose_model_to_camera_3x4_m", poseJson(k.pose)},
                            {"ransac_pose_3x4_m", poseJson(k.ransacPose)},
                            {"metafeatures", meta}});
    }
    const int best = r.decision.object;
    clusters.push_back(
        {{"pixels", seg.pixels.size()},
         {"centroid_m", {seg.centroid.x(), seg.centroid.y(), seg.centroid.z()}},
         {"features",
          {{"sift", r.features[0]}, {"color", r.features[1]}, {"shape", r.features[2]}}},
         {"candidates", candidates},
         {"best_obj_id", best >= 0 ? nlohmann::json(r.candidates[std::size_t(best)].objectId)
                                   : nlohmann::json(nullptr)},
         {"declared", r.decision.declared},
         {"rule", detect::toString(r.decision.rule)},
         {"reason", r.decision.reason},
         {"ratio", number(r.decision.ratio)},
         {"color_ratio", number(r.decision.colorRatio)},
         {"first_in", r.decision.firstIn}});
  }
  return {{"plane", d.segmentation.hasPlane
                        ? nlohmann::json({d.segmentation.plane[0], d.segmentation.plane[1],
                                          d.segmentation.plane[2], d.segmentation.plane[3]})
                        : nlohmann::json(nullptr)},
          {"dropped_clusters", d.segmentation.droppedClusters},
          {"seconds",
           {{"segmentation", d.times.segmentation},
            {"features", d.times.features},
            {"pose", d.times.pose},
            {"verification", d.times.verification},
            {"total", d.times.total}}},
          {"clusters", clusters}};
}

}  // namespace

void addDetectCommand(CLI::App& app, int& exitCode) {
  struct Args {
    std::string dataset, models, out, params;
    std::vector<int> scenes;
    int threads = 0;
    bool force = false, quiet = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "detect", "Run the built-in detector on the test views (BOP results CSV + JSON breakdown)");
  cmd->add_option("dataset", args->dataset, "Dataset folder")->required();
  cmd->add_option("--models,-m", args->models, "Models folder made by `train` on this dataset")
      ->required();
  cmd->add_option("--out,-o", args->out, "Results file RESULTS.csv (RESULTS.json beside it)")
      ->required();
  cmd->add_option("--scenes", args->scenes, "Only these scene ids");
  cmd->add_option("--params", args->params,
                  "JSON file overriding detector parameters (the paper's values are the "
                  "defaults; unknown keys are an error)");
  cmd->add_option("--threads", args->threads, "Views detected at once (0 = all cores)")
      ->check(CLI::Range(0, 256));
  cmd->add_flag("--force", args->force, "Replace existing results files");
  cmd->add_flag("--quiet,-q", args->quiet, "No progress on stderr");
  cmd->callback([args, &exitCode]() {
    const fs::path csv = args->out;
    const fs::path json = fs::path(csv).replace_extension(".json");
    for (const fs::path& f : {csv, json})
      if (fs::exists(f) && !args->force) throw Error(f, "exists; pass --force to replace it");
    const detect::DetectorParams params =
        args->params.empty() ? detect::DetectorParams{} : detect::readDetectorParams(args->params);
    StderrProgress progress(args->quiet);
    const auto dataset = openDataset(args->dataset);
    const detect::ModelSet models = detect::readModelSet(args->models);
    detect::requireCurrent(models, *dataset, args->models);
    const detect::Detector detector(models, params);

    struct Item {
      std::size_t scene, view;
    };
    std::vector<Item> items;
    const std::set<int> wanted(args->scenes.begin(), args->scenes.end());
    for (std::size_t s = 0; s < dataset->scenes().size(); ++s) {
      if (!wanted.empty() && !wanted.count(dataset->scenes()[s].id)) continue;
      for (std::size_t v = 0; v < dataset->scenes()[s].views.size(); ++v)
        items.push_back({s, v});
    }
    HypothesisSet results;
    nlohmann::json views = nlohmann::json::array();
    std::vector<std::string> failures;
    std::mutex mutex;
    std::atomic<int> done{0};
    const auto start = std::chrono::steady_clock::now();
    parallelFor(
        0, items.size(),
        [&](std::size_t i) {
          if (progress.cancelled()) return;
          const Item& it = items[i];
          try {
            const auto view = dataset->view(it.scene, it.view);
            std::optional<Eigen::Vector3d> gravity;
            if (dataset->gravity && view->cameraToScene)
              gravity = view->cameraToScene->linear().transpose() * *dataset->gravity;
            const detect::ViewDetections d =
                detector.detect({view->color, view->cloud, view->intrinsics, gravity}, &progress);
            std::lock_guard<std::mutex> lock(mutex);
            results.setView(view->sceneId, view->viewId,
                            detect::toHypotheses(d, view->sceneId, view->viewId));
            nlohmann::json v = breakdown(d);
            v["scene_id"] = view->sceneId;
            v["im_id"] = view->viewId;
            views.push_back(std::move(v));
          } catch (const Cancelled&) {
            return;  // reported once below
          } catch (const Error& e) {
            std::lock_guard<std::mutex> lock(mutex);
            failures.push_back(e.what());
          } catch (const std::exception& e) {  // OpenCV's or PCL's own: still one view's failure
            std::lock_guard<std::mutex> lock(mutex);
            const auto& v = dataset->scenes()[it.scene].views[it.view];
            failures.push_back("scene " + std::to_string(dataset->scenes()[it.scene].id) +
                               " view " + std::to_string(v.id) + ": " + e.what());
          }
          const int n = ++done;
          std::lock_guard<std::mutex> lock(mutex);
          progress.report(double(n) / double(items.size()),
                          "detecting (" + std::to_string(n) + " of " +
                              std::to_string(items.size()) + " views)");
        },
        args->threads);
    progress.done();
    if (progress.cancelled()) {
      std::cerr << "cancelled; nothing written\n";
      exitCode = kFailed;
      return;
    }
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::sort(views.begin(), views.end(), [](const nlohmann::json& a, const nlohmann::json& b) {
      return std::make_pair(a["scene_id"].get<int>(), a["im_id"].get<int>()) <
             std::make_pair(b["scene_id"].get<int>(), b["im_id"].get<int>());
    });
    const nlohmann::json doc = {
        {"models", args->models},
        {"dataset", args->dataset},
        {"params", nlohmann::json::parse(detect::detectorParamsJson(detector.params()))},
        {"tolerances",
         {{"sift", detector.tolerances()[0]},
          {"color", detector.tolerances()[1]},
          {"shape", detector.tolerances()[2]}}},
        {"views", views}};
    writeBopResults(csv, results);
    writeTextAtomically(json, doc.dump(1) + "\n");
    int declared = 0, rejected = 0;
    for (const auto& [key, hyps] : results.byView())
      for (const Hypothesis& h : hyps)
        ++(h.declared ? declared : rejected);
    std::cout << "detected " << declared << " objects in " << items.size() - failures.size()
              << " views (" << rejected << " best candidates rejected) in "
              << formatFixed(seconds, 1) << " s ("
              << formatFixed(items.empty() ? 0.0 : seconds / double(items.size()), 2)
              << " s per view)\nwrote " << csv.string() << " and " << json.string() << "\n";
    for (const std::string& f : failures)
      std::cerr << "error: " << f << "\n";
    exitCode = failures.empty() ? kOk : kIncomplete;
  });
}

}  // namespace gts::cli
