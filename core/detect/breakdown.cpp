#include "gts/detect/breakdown.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "gts/common/error.h"
#include "gts/common/numbers.h"
#include "gts/io/atomic_file.h"
#include "gts/io/bop_results.h"

namespace gts::detect {

namespace {

using nlohmann::json;

json number(double v) {
  return std::isfinite(v) ? json(v) : json(nullptr);
}
// An infinite ratio (no runner-up) is written as null and read back as infinity.
double numberOr(const json& j, double ifNull) {
  return j.is_null() ? ifNull : j.get<double>();
}

// Points to 0.1 mm: finer than any sensor here, and it keeps the file a third of the size.
double tenthMm(float v) {
  return std::round(double(v) * 1e4) / 1e4;
}

json poseJson(const Eigen::Isometry3d& p) {
  json r = json::array();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 4; ++j)
      r.push_back(p(i, j));
  return r;
}

Eigen::Isometry3d poseFrom(const json& j) {
  if (!j.is_array() || j.size() != 12) throw std::runtime_error("a pose needs 12 numbers");
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 4; ++k)
      p.matrix()(i, k) = j[std::size_t(i * 4 + k)].get<double>();
  return p;
}

Rule ruleFrom(const std::string& s) {
  for (Rule r : {Rule::Declared, Rule::NoCandidate, Rule::TooFewInliers, Rule::RatioTest,
                 Rule::ColorCheck, Rule::HalfOfScores, Rule::BlendThreshold, Rule::VerificationKept,
                 Rule::VerificationLeftOut})
    if (s == toString(r)) return r;
  throw std::runtime_error("unknown rule \"" + s + "\"");
}

// A cluster's mask as (start, length) runs of row-major pixel indices.
json maskRuns(const cv::Mat& mask) {
  json runs = json::array();
  const long n = long(mask.total());
  for (long i = 0; i < n;) {
    if (!mask.data[i]) {
      ++i;
      continue;
    }
    long j = i + 1;
    while (j < n && mask.data[j])
      ++j;
    runs.push_back(i);
    runs.push_back(j - i);
    i = j;
  }
  return runs;
}

json candidateJson(const CandidateResult& k) {
  json meta;
  for (int i = 0; i < kMetafeatures; ++i)
    meta[metafeatureName(i)] = k.metafeatures[std::size_t(i)];
  json inliers = json::array();
  for (const Correspondence& c : k.inliers)
    inliers.push_back({c.pixel.x(), c.pixel.y(), tenthMm(c.test.x()), tenthMm(c.test.y()),
                       tenthMm(c.test.z()), tenthMm(c.model.x()), tenthMm(c.model.y()),
                       tenthMm(c.model.z())});
  return {{"obj_id", k.objectId},
          {"ransac", k.ransac},
          {"sift", k.verification[0]},
          {"color", k.verification[1]},
          {"shape", k.verification[2]},
          {"color_on_surface", k.colorOnSurface},
          {"sift_angle_deg", k.siftAngle},
          {"pose_model_to_camera_3x4_m", poseJson(k.pose)},
          {"ransac_pose_3x4_m", poseJson(k.ransacPose)},
          {"metafeatures", meta},
          {"blended", number(k.blended)},
          {"resting_fit", std::isfinite(k.fitExplained)
                              ? json{{"explained", number(k.fitExplained)},
                                     {"seen_through", number(k.fitSeenThrough)}}
                              : json(nullptr)},
          {"inliers_px_camera_model_m", inliers}};
}

json verificationJson(const ViewVerification& v) {
  if (!v.ran) return nullptr;
  return {{"reward", v.reward},    {"iterations", v.iterations}, {"evaluations", v.evaluations},
          {"seconds", v.seconds},  {"physics", v.physics},       {"simulations", v.simulations},
          {"solution", v.solution}};
}

json viewJson(int sceneId, int viewId, const ViewDetections& d) {
  json clusters = json::array();
  for (std::size_t c = 0; c < d.clusters.size(); ++c) {
    const ClusterResult& r = d.clusters[c];
    const Cluster& seg = d.segmentation.clusters[c];
    json candidates = json::array();
    for (const CandidateResult& k : r.candidates)
      candidates.push_back(candidateJson(k));
    const int best = r.decision.object;
    clusters.push_back(
        // The mask's pixels (it closes small gaps in the cluster's points), which is what a
        // cluster read back has: a file written again from what was read is the same file.
        {{"pixels", seg.mask.empty() ? int(seg.pixels.size()) : cv::countNonZero(seg.mask)},
         {"mask_runs", maskRuns(seg.mask)},
         {"centroid_m", {seg.centroid.x(), seg.centroid.y(), seg.centroid.z()}},
         {"extent_m", {seg.extent.x(), seg.extent.y(), seg.extent.z()}},
         {"height_m", seg.height},
         {"features",
          {{"sift", r.features[0]}, {"color", r.features[1]}, {"shape", r.features[2]}}},
         {"candidates", candidates},
         {"best", best},
         {"best_obj_id",
          best >= 0 ? json(r.candidates[std::size_t(best)].objectId) : json(nullptr)},
         {"declared", r.decision.declared},
         {"rule", toString(r.decision.rule)},
         {"reason", r.decision.reason},
         {"ratio", number(r.decision.ratio)},
         {"color_ratio", number(r.decision.colorRatio)},
         {"blended", number(r.decision.blended)},
         {"first_in", r.decision.firstIn},
         {"split_from", r.splitFrom}});
  }
  const Segmentation& s = d.segmentation;
  const cv::Size size = s.clusters.empty() ? cv::Size() : s.clusters.front().mask.size();
  return {{"scene_id", sceneId},
          {"im_id", viewId},
          {"image_size", {size.width, size.height}},
          {"plane",
           s.hasPlane ? json({s.plane[0], s.plane[1], s.plane[2], s.plane[3]}) : json(nullptr)},
          {"plane_inliers", s.planeInliers},
          {"dropped_clusters", s.droppedClusters},
          {"seconds",
           {{"segmentation", d.times.segmentation},
            {"features", d.times.features},
            {"pose", d.times.pose},
            {"resting_fits", d.times.restingFits},
            {"verification", d.times.verification},
            {"total", d.times.total}}},
          {"verification", verificationJson(d.verification)},
          {"clusters", clusters}};
}

CandidateResult candidateFrom(const json& j) {
  CandidateResult k;
  k.objectId = j.at("obj_id").get<int>();
  k.ransac = j.at("ransac").get<int>();
  k.verification = {j.at("sift").get<int>(), j.at("color").get<int>(), j.at("shape").get<int>()};
  k.colorOnSurface = j.at("color_on_surface").get<int>();
  k.siftAngle = j.value("sift_angle_deg", 0.0);  // upright before orientations were tried
  k.pose = poseFrom(j.at("pose_model_to_camera_3x4_m"));
  k.ransacPose = poseFrom(j.at("ransac_pose_3x4_m"));
  k.blended = numberOr(j.value("blended", json(nullptr)), std::numeric_limits<double>::quiet_NaN());
  if (const json fit = j.value("resting_fit", json(nullptr)); fit.is_object()) {
    k.fitExplained = numberOr(fit.at("explained"), std::numeric_limits<double>::quiet_NaN());
    k.fitSeenThrough = numberOr(fit.at("seen_through"), std::numeric_limits<double>::quiet_NaN());
  }
  const json& meta = j.at("metafeatures");
  for (int i = 0; i < kMetafeatures; ++i)
    k.metafeatures[std::size_t(i)] = meta.at(metafeatureName(i)).get<double>();
  if (j.contains("inliers_px_camera_model_m"))
    for (const json& c : j["inliers_px_camera_model_m"]) {
      if (c.size() != 8) throw std::runtime_error("an inlier needs 8 numbers");
      k.inliers.push_back(
          {Eigen::Vector2i(c[0].get<int>(), c[1].get<int>()),
           Eigen::Vector3f(c[2].get<float>(), c[3].get<float>(), c[4].get<float>()),
           Eigen::Vector3f(c[5].get<float>(), c[6].get<float>(), c[7].get<float>())});
    }
  return k;
}

ViewDetections viewFrom(const json& v) {
  ViewDetections d;
  const json& size = v.at("image_size");
  const int width = size.at(0).get<int>(), height = size.at(1).get<int>();
  if (width < 0 || height < 0 || double(width) * height > 1e9)
    throw std::runtime_error("image_size out of range");
  if (!v.at("plane").is_null()) {
    d.segmentation.hasPlane = true;
    for (int i = 0; i < 4; ++i)
      d.segmentation.plane[i] = v["plane"].at(std::size_t(i)).get<double>();
  }
  d.segmentation.planeInliers = v.value("plane_inliers", 0);
  d.segmentation.droppedClusters = v.at("dropped_clusters").get<int>();
  const json& t = v.at("seconds");
  d.times = {t.at("segmentation").get<double>(), t.at("features").get<double>(),
             t.at("pose").get<double>(), t.at("verification").get<double>(),
             t.at("total").get<double>(),
             // Part of pose; runs written before it was timed apart have none.
             t.value("resting_fits", 0.0)};
  // Runs written before the global verification existed have none.
  if (v.contains("verification") && !v["verification"].is_null()) {
    const json& g = v["verification"];
    d.verification.ran = true;
    d.verification.reward = g.at("reward").get<double>();
    d.verification.iterations = g.at("iterations").get<int>();
    d.verification.evaluations = g.at("evaluations").get<int>();
    d.verification.seconds = g.at("seconds").get<double>();
    d.verification.solution = g.at("solution").get<std::vector<int>>();
    d.verification.physics = g.value("physics", false);  // absent before physics existed
    d.verification.simulations = g.value("simulations", 0);
    if (d.verification.solution.size() != v.at("clusters").size())
      throw std::runtime_error("the verification's solution needs one entry per cluster");
  }
  for (const json& c : v.at("clusters")) {
    Cluster seg;
    const json& runs = c.at("mask_runs");
    if (runs.size() % 2) throw std::runtime_error("mask_runs needs (start, length) pairs");
    seg.mask = cv::Mat(height, width, CV_8U, cv::Scalar(0));
    const long total = long(width) * height;
    for (std::size_t i = 0; i < runs.size(); i += 2) {
      const long start = runs[i].get<long>(), length = runs[i + 1].get<long>();
      if (start < 0 || length < 0 || start + length > total)
        throw std::runtime_error("a pixel run lies outside the image");
      for (long p = start; p < start + length; ++p) {
        seg.pixels.push_back(int(p));  // read back, a cluster's pixels are its mask's
        seg.mask.data[p] = 255;
      }
    }
    const json& centroid = c.at("centroid_m");
    seg.centroid = {centroid.at(0).get<float>(), centroid.at(1).get<float>(),
                    centroid.at(2).get<float>()};
    const json& extent = c.at("extent_m");
    seg.extent = {extent.at(0).get<float>(), extent.at(1).get<float>(), extent.at(2).get<float>()};
    seg.height = c.at("height_m").get<float>();
    d.segmentation.clusters.push_back(std::move(seg));

    ClusterResult r;
    const json& f = c.at("features");
    r.features = {f.at("sift").get<int>(), f.at("color").get<int>(), f.at("shape").get<int>()};
    for (const json& k : c.at("candidates"))
      r.candidates.push_back(candidateFrom(k));
    r.decision.object = c.at("best").get<int>();
    if (r.decision.object < -1 || r.decision.object >= int(r.candidates.size()))
      throw std::runtime_error("best candidate out of range");
    r.decision.declared = c.at("declared").get<bool>();
    r.decision.rule = ruleFrom(c.at("rule").get<std::string>());
    r.decision.reason = c.at("reason").get<std::string>();
    r.decision.ratio = numberOr(c.at("ratio"), INFINITY);
    r.decision.colorRatio = numberOr(c.at("color_ratio"), 0.0);
    r.decision.blended =
        numberOr(c.value("blended", json(nullptr)), std::numeric_limits<double>::quiet_NaN());
    r.decision.firstIn = c.at("first_in").get<int>();
    // Runs written before clusters were split have none.
    r.splitFrom = c.value("split_from", -1);
    if (r.splitFrom < -1 || r.splitFrom >= int(d.clusters.size()))
      throw std::runtime_error("split_from must name an earlier cluster");
    d.clusters.push_back(std::move(r));
  }
  return d;
}

}  // namespace

HypothesisSet DetectionRun::hypotheses() const {
  HypothesisSet set;
  for (const auto& [key, d] : views)
    set.setView(key.first, key.second, toHypotheses(*d, key.first, key.second));
  return set;
}

std::filesystem::path breakdownFileOf(const std::filesystem::path& csv) {
  return std::filesystem::path(csv).replace_extension(".json");
}

void writeDetectionRun(const std::filesystem::path& csv, const DetectionRun& run) {
  json views = json::array();
  for (const auto& [key, d] : run.views)
    views.push_back(viewJson(key.first, key.second, *d));
  json params = run.paramsJson.empty() ? json(nullptr) : json::parse(run.paramsJson);
  const json doc = {
      {"format", "gtstudio-detections"},
      {"version", 2},
      {"models", run.models},
      {"dataset", run.dataset},
      {"params", params},
      {"tolerances",
       {{"sift", run.tolerances[0]}, {"color", run.tolerances[1]}, {"shape", run.tolerances[2]}}},
      {"views", views}};
  json out = doc;
  // Only a shard says so: a single run's file stays as it was.
  if (!run.shard.whole())
    out["shard"] = {{"index", run.shard.index},
                    {"count", run.shard.count},
                    {"scenes", run.shardSceneIds},
                    {"run_scenes", run.runSceneIds}};
  writeBopResults(csv, run.hypotheses());
  // Compact: with indentation the file is twice the size (inliers and mask runs are long arrays).
  writeTextAtomically(breakdownFileOf(csv), out.dump() + "\n");
}

DetectionRun readDetectionBreakdown(const std::filesystem::path& file) {
  const std::string text = readTextFile(file);
  DetectionRun run;
  try {
    const json doc = json::parse(text);
    if (!doc.is_object() || !doc.contains("views"))
      throw std::runtime_error("not a detection breakdown (no \"views\")");
    if (doc.value("format", "") != "gtstudio-detections" || doc.value("version", 0) != 2)
      throw std::runtime_error(
          "not a breakdown this version writes (run the detection again to explain it)");
    run.models = doc.value("models", "");
    run.dataset = doc.value("dataset", "");
    if (doc.contains("params") && !doc["params"].is_null()) run.paramsJson = doc["params"].dump();
    const json& tol = doc.at("tolerances");
    run.tolerances = {tol.at("sift").get<double>(), tol.at("color").get<double>(),
                      tol.at("shape").get<double>()};
    for (const json& v : doc.at("views")) {
      const DetectionRun::ViewKey key{v.at("scene_id").get<int>(), v.at("im_id").get<int>()};
      run.views[key] = std::make_shared<const ViewDetections>(viewFrom(v));
    }
    if (doc.contains("shard")) {
      const json& sh = doc["shard"];
      run.shard = {sh.at("index").get<int>(), sh.at("count").get<int>()};
      if (run.shard.count < 1 || run.shard.index < 1 || run.shard.index > run.shard.count)
        throw std::runtime_error("its shard is not K of N with 1 <= K <= N");
      run.shardSceneIds = sh.at("scenes").get<std::vector<int>>();
      run.runSceneIds = sh.at("run_scenes").get<std::vector<int>>();
    }
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    throw Error(file, std::string("cannot read the detection breakdown: ") + e.what());
  }
  return run;
}

DetectionRun mergeDetectionShards(
    const std::vector<std::pair<std::filesystem::path, DetectionRun>>& shards) {
  std::vector<ShardRecord> records;
  for (const auto& [file, run] : shards) {
    std::string parameters = run.paramsJson;
    for (double t : run.tolerances)
      parameters += " " + formatGeneral(t, 17);
    records.push_back(
        {file,
         run.shard,
         run.runSceneIds,
         run.shardSceneIds,
         {{"models", run.models}, {"datasets", run.dataset}, {"detector parameters", parameters}}});
  }
  const std::map<int, int> owner = checkShardSet(records);
  const DetectionRun& first = shards.front().second;
  DetectionRun merged;
  merged.models = first.models;
  merged.dataset = first.dataset;
  merged.paramsJson = first.paramsJson;
  merged.tolerances = first.tolerances;
  for (const auto& [file, run] : shards)
    for (const auto& [key, d] : run.views) {
      const auto at = owner.find(key.first);
      if (at == owner.end() || at->second != run.shard.index)
        throw Error(file, "holds scene " + std::to_string(key.first) + ", which is not in shard " +
                              toString(run.shard));
      merged.views[key] = d;
    }
  return merged;
}

}  // namespace gts::detect
