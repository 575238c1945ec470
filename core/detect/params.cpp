#include "gts/detect/params.h"

#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>
#include <variant>

#include <nlohmann/json.hpp>

#include "gts/common/error.h"

namespace gts::detect {

namespace {

// One named parameter: where it lives and the range of values that make sense.
struct Field {
  const char* key;
  std::variant<int*, double*, unsigned*> value;
  double min;
  double max = std::numeric_limits<double>::infinity();
};
struct Section {
  const char* key;
  std::vector<Field> fields;
};

std::vector<Section> sectionsOf(DetectorParams& p) {
  return {
      {"features",
       {{"stride", &p.features.stride, 1},
        {"min_features", &p.features.minFeatures, 0},
        {"min_stride", &p.features.minStride, 1},
        // Each orientation is another SIFT description and match of a cluster.
        {"sift_orientations", &p.features.siftOrientations, 1, 36}}},
      {"segment",
       {{"plane_threshold", &p.segment.planeThreshold, 1e-4},
        {"gravity_eps_deg", &p.segment.gravityEpsDeg, 0},
        {"max_planes", &p.segment.maxPlanes, 1},
        {"plane_sample_points", &p.segment.planeSamplePoints, 300},
        {"min_plane_share", &p.segment.minPlaneShare, 0},
        {"min_support_of_best", &p.segment.minSupportOfBest, 0},
        {"min_height", &p.segment.minHeight, 0},
        {"max_height", &p.segment.maxHeight, 0},
        {"cluster_tolerance", &p.segment.clusterTolerance, 1e-4},
        {"cluster_voxel", &p.segment.clusterVoxel, 1e-4},
        {"min_cluster_points", &p.segment.minClusterPoints, 1},
        {"max_cluster_extent", &p.segment.maxClusterExtent, 0},
        {"max_distance", &p.segment.maxDistance, 0},
        {"max_float", &p.segment.maxFloat, 0},
        {"support_margin", &p.segment.supportMargin, 0}}},
      {"pose",
       {{"neighbours", &p.pose.neighbours, 1},
        {"checks", &p.pose.checks, 1},
        {"iterations", &p.pose.iterations, 1},
        {"eps3d", &p.pose.eps3d, 1e-4},
        {"min_correspondences", &p.pose.minCorrespondences, 3},
        {"orientation_slack_deg", &p.pose.orientationSlackDeg, 0},
        {"resting_iterations", &p.pose.restingIterations, 0},
        {"resting_gap", &p.pose.restingGap, 1e-4},
        {"seed", &p.pose.seed, 0}}},
      {"refine",
       {{"max_distance", &p.refine.maxDistance, 1e-4},
        {"iterations", &p.refine.iterations, 0},
        {"max_points", &p.refine.maxPoints, 10}}},
      {"resting_fit",
       {{"enabled", &p.restingFit.enabled, 0, 1},
        {"height_tolerance", &p.restingFit.heightTolerance, 1e-4},
        // Bounded so that a Cancel still waits no longer than one object's faces.
        {"turns", &p.restingFit.turns, 1, 36},
        {"points", &p.restingFit.points, 10, 5000},
        {"coarse_points", &p.restingFit.coarsePoints, 3, 1000},
        {"coarse_iterations", &p.restingFit.coarseIterations, 1, 50},
        {"settle_iterations", &p.restingFit.settleIterations, 1, 50},
        {"capture_distance", &p.restingFit.captureDistance, 1e-4},
        {"radius", &p.restingFit.radius, 1e-4},
        {"through_depth", &p.restingFit.throughDepth, 1e-4},
        {"min_explained", &p.restingFit.minExplained, 0, 1},
        {"max_seen_through", &p.restingFit.maxSeenThrough, 0, 1},
        {"margin", &p.restingFit.margin, 0},
        {"twins", &p.restingFit.twins, 0, 1},
        {"twin_margin", &p.restingFit.twinMargin, 0, 1},
        {"round_turns", &p.restingFit.roundTurns, 0, 72}}},
      {"split",
       {{"max_objects", &p.split.maxObjects, 1},
        {"radius", &p.split.radius, 1e-4},
        {"min_points", &p.split.minPoints, 1}}},
      {"rules",
       {{"r_nn", &p.rules.rNN, 0},
        {"r_color", &p.rules.rColor, 0},
        {"min_ransac", &p.rules.minRansac, 0},
        {"lead_over_ratio", &p.rules.leadOverRatio, 0},
        {"score_tie", &p.rules.scoreTie, 0, 1},
        {"blend_threshold", &p.rules.blendThreshold, -std::numeric_limits<double>::infinity()}}},
      // The constrained physics of the global verification (switched by verification.physics).
      {"physics",
       {{"gravity", &p.verify.simulation.gravity, 0},
        {"time_step", &p.verify.simulation.timeStep, 1e-5},
        {"steps", &p.verify.simulation.steps, 0},
        {"com_lowering", &p.verify.simulation.comLowering, 0},
        {"anchors", &p.verify.simulation.anchors, 0},
        {"anchor_force", &p.verify.simulation.anchorForce, 0},
        {"anchor_tolerance", &p.verify.simulation.anchorTolerance, 1e-5},
        {"friction", &p.verify.simulation.friction, 0},
        {"concavity", &p.verify.simulation.concavity, 0},
        {"max_parts", &p.verify.simulation.maxParts, 1}}},
  };
}

// The global verification's numbers; its method and reward kind are words, read apart.
std::vector<Field> verifyFields(DetectorParams& p) {
  return {{"top_k", &p.verify.topK, 1},
          {"iterations", &p.verify.mcts.iterations, 0},
          {"exploration", &p.verify.mcts.exploration, 0},
          {"seed", &p.verify.mcts.seed, 0},
          {"augment_confidence", &p.verify.mcts.augmentConfidence, 0},
          {"refine_passes", &p.verify.mcts.refinePasses, 0},
          {"tau", &p.verify.reward.tau, 1e-4},
          {"margin", &p.verify.margin, 0}};
}

std::string knownKeys(const std::vector<Field>& fields) {
  std::string s;
  for (const Field& f : fields)
    s += (s.empty() ? "" : ", ") + std::string(f.key);
  return s;
}

void assign(const Field& f, const nlohmann::json& v, const std::filesystem::path& source,
            const std::string& where) {
  if (!v.is_number())
    throw Error(source, where + " must be a number, not " + std::string(v.type_name()));
  const double d = v.get<double>();
  if (!(d >= f.min))
    throw Error(source, where + " must be at least " + nlohmann::json(f.min).dump());
  if (!(d <= f.max))
    throw Error(source, where + " must be at most " + nlohmann::json(f.max).dump());
  std::visit(
      [&](auto* target) {
        using T = std::remove_pointer_t<decltype(target)>;
        if (!std::is_same_v<T, double> && (!v.is_number_integer() || d > 1e9))
          throw Error(source, where + " must be a whole number");
        *target = T(d);
      },
      f.value);
}

}  // namespace

DetectorParams storedRunParams(const std::string& text, const std::filesystem::path& source) {
  DetectorParams before;
  before.rules.leadOverRatio = 5;    // runs made before the rule existed
  before.restingFit.enabled = 0;     // and before the resting fits
  before.restingFit.twins = 0;       // and their twins
  before.restingFit.roundTurns = 0;  // and before a can's turns about its axis
  before.rules.scoreTie = 0;         // and before scores a few features apart tied
  return parseDetectorParams(text, source, before);
}

DetectorParams parseDetectorParams(const std::string& text, const std::filesystem::path& source,
                                   DetectorParams base) {
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw Error(source, std::string("is not valid JSON: ") + e.what());
  }
  if (!doc.is_object()) throw Error(source, "must be a JSON object of parameter groups");
  std::vector<Section> sections = sectionsOf(base);
  for (const auto& [key, value] : doc.items()) {
    if (key == "verify_top") {
      assign({"verify_top", &base.verifyTop, 1}, value, source, "verify_top");
      continue;
    }
    if (key == "verification") {
      if (!value.is_object()) throw Error(source, "\"verification\" must be an object");
      const std::vector<Field> fields = verifyFields(base);
      for (const auto& [name, v] : value.items()) {
        try {
          if (name == "method") {
            if (!v.is_string()) throw Error("verification.method must be \"none\" or \"mcts\"");
            base.verify.method = verifyMethodFromString(v.get<std::string>());
          } else if (name == "reward") {
            if (v != "delta1" && v != "delta2")
              throw Error("verification.reward must be \"delta1\" or \"delta2\"");
            base.verify.reward.kind = v == "delta1" ? RewardKind::Delta1 : RewardKind::Delta2;
          } else if (name == "clusters") {
            if (v != "all" && v != "declared")
              throw Error("verification.clusters must be \"all\" or \"declared\"");
            base.verify.declaredOnly = v == "declared";
          } else if (name == "physics") {
            if (!v.is_boolean()) throw Error("verification.physics must be true or false");
            base.verify.physics = v.get<bool>();
          } else {
            auto f = std::find_if(fields.begin(), fields.end(),
                                  [&](const Field& x) { return name == x.key; });
            if (f == fields.end())
              throw Error("unknown parameter \"verification." + name +
                          "\" (known in verification: method, reward, physics, clusters, " +
                          knownKeys(fields) + ")");
            assign(*f, v, source, "verification." + name);
          }
        } catch (const Error& e) {
          if (std::string(e.what()).find(source.string()) != std::string::npos) throw;
          throw Error(source, e.what());
        }
      }
      continue;
    }
    if (key == "blending") {
      if (!value.is_string())
        throw Error(source, "blending must be \"none\", \"blending\" or \"blending+mf\"");
      try {
        base.blending = blendMethodFromString(value.get<std::string>());
      } catch (const Error& e) {
        throw Error(source, e.what());
      }
      continue;
    }
    auto s = std::find_if(sections.begin(), sections.end(),
                          [&](const Section& x) { return key == x.key; });
    if (s == sections.end())
      throw Error(
          source,
          "unknown parameter group \"" + key +
              "\" (known: features, segment, pose, refine, split, rules, physics, verify_top, "
              "blending, verification)");
    if (!value.is_object()) throw Error(source, "\"" + key + "\" must be an object");
    for (const auto& [name, v] : value.items()) {
      auto f = std::find_if(s->fields.begin(), s->fields.end(),
                            [&](const Field& x) { return name == x.key; });
      if (f == s->fields.end())
        throw Error(source, "unknown parameter \"" + key + "." + name + "\" (known in " + key +
                                ": " + knownKeys(s->fields) + ")");
      assign(*f, v, source, key + "." + name);
    }
  }
  return base;
}

DetectorParams readDetectorParams(const std::filesystem::path& file, DetectorParams base) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw Error(file, "cannot be read");
  std::ostringstream text;
  text << in.rdbuf();
  return parseDetectorParams(text.str(), file, std::move(base));
}

std::string detectorParamsJson(const DetectorParams& params) {
  DetectorParams p = params;
  nlohmann::json doc = nlohmann::json::object();
  for (const Section& s : sectionsOf(p)) {
    nlohmann::json group = nlohmann::json::object();
    for (const Field& f : s.fields)
      std::visit(
          [&](auto* v) {
            // A value still to be learnt (r_color before the detector has its models) is left
            // out, so that reading the document back leaves it to be learnt.
            if (std::isfinite(double(*v))) group[f.key] = *v;
          },
          f.value);
    doc[s.key] = group;
  }
  doc["verify_top"] = p.verifyTop;
  doc["blending"] = toString(p.blending);
  nlohmann::json verification = {
      {"method", toString(p.verify.method)},
      {"reward", p.verify.reward.kind == RewardKind::Delta1 ? "delta1" : "delta2"},
      {"physics", p.verify.physics},
      {"clusters", p.verify.declaredOnly ? "declared" : "all"}};
  for (const Field& f : verifyFields(p))
    std::visit(
        [&](auto* v) {
          if (std::isfinite(double(*v))) verification[f.key] = *v;
        },
        f.value);
  doc["verification"] = verification;
  return doc.dump(1);
}

}  // namespace gts::detect
