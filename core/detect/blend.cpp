#include "gts/detect/blend.h"

#include <linear.h>

#include <cmath>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>

#include "gts/common/error.h"
#include "gts/detect/detector.h"
#include "gts/io/atomic_file.h"

namespace gts::detect {

namespace {

constexpr const char* kFormat = "gtstudio-blender";
constexpr int kVersion = 1;
const char* const kScoreNames[kBlendScores] = {"ransac", "sift", "color", "shape"};

double share(int score, int features) {
  return features > 0 ? double(score) / double(features) : 0.0;
}

void silenceLiblinear() {
  static std::once_flag once;
  std::call_once(once, [] { set_print_string_function([](const char*) {}); });
}

}  // namespace

const char* toString(BlendMethod m) {
  switch (m) {
    case BlendMethod::None:
      return "none";
    case BlendMethod::Scores:
      return "blending";
    case BlendMethod::ScoresAndMetafeatures:
      return "blending+mf";
  }
  return "?";
}

BlendMethod blendMethodFromString(const std::string& s) {
  for (BlendMethod m : {BlendMethod::None, BlendMethod::Scores, BlendMethod::ScoresAndMetafeatures})
    if (s == toString(m)) return m;
  throw Error("unknown blending method '" + s + "' (expected none, blending or blending+mf)");
}

int blendFeatureCount(BlendMethod m) {
  switch (m) {
    case BlendMethod::None:
      return 0;
    case BlendMethod::Scores:
      return kBlendScores;
    case BlendMethod::ScoresAndMetafeatures:
      return kBlendScores * (1 + kMetafeatures);
  }
  return 0;
}

std::string blendFeatureName(BlendMethod m, int i) {
  if (i < 0 || i >= blendFeatureCount(m)) return "?";
  const int meta = i / kBlendScores - 1, score = i % kBlendScores;
  if (meta < 0) return kScoreNames[score];
  return std::string(metafeatureName(meta)) + "*" + kScoreNames[score];
}

std::array<double, kBlendScores> blendScores(const CandidateResult& c,
                                             const std::array<int, kModalities>& clusterFeatures) {
  const int sift = clusterFeatures[int(Modality::Sift)];
  return {share(c.ransac, sift), share(c.verification[0], sift),
          share(c.verification[1], clusterFeatures[int(Modality::Color)]),
          share(c.verification[2], clusterFeatures[int(Modality::Shape)])};
}

std::vector<double> blendFeatures(BlendMethod m, const CandidateResult& c,
                                  const std::array<int, kModalities>& clusterFeatures) {
  std::vector<double> phi;
  if (m == BlendMethod::None) return phi;
  const auto s = blendScores(c, clusterFeatures);
  phi.assign(s.begin(), s.end());  // the constant metafeature 1
  if (m == BlendMethod::ScoresAndMetafeatures)
    for (int i = 0; i < kMetafeatures; ++i)
      for (int k = 0; k < kBlendScores; ++k)
        phi.push_back(c.metafeatures[std::size_t(i)] * s[std::size_t(k)]);
  return phi;
}

double Blender::score(const std::vector<double>& phi) const {
  double s = 0;
  for (std::size_t i = 0; i < phi.size() && i < weights.size(); ++i)
    s += weights[i] * phi[i];
  return s;
}

Blender trainBlender(BlendMethod m, const std::vector<BlendExample>& examples,
                     const BlendTrainParams& params) {
  if (m == BlendMethod::None) throw Error("the method 'none' has no blender to train");
  const int dims = blendFeatureCount(m);
  // liblinear wants sparse rows ending with index -1; each difference goes in twice, as +d
  // labelled +1 and -d labelled -1, since a two-class SVM without bias needs both classes (the
  // symmetric pair leaves the solution that of the one-sided ranking constraints).
  std::vector<std::vector<feature_node>> rows;
  std::vector<double> labels;
  auto addPair = [&](const std::vector<double>& win, const std::vector<double>* lose) {
    for (double sign : {1.0, -1.0}) {
      std::vector<feature_node> row;
      for (int i = 0; i < dims; ++i) {
        const double d = sign * (win[std::size_t(i)] - (lose ? (*lose)[std::size_t(i)] : 0.0));
        if (d != 0.0) row.push_back({i + 1, d});
      }
      row.push_back({-1, 0.0});
      rows.push_back(std::move(row));
      labels.push_back(sign);
    }
  };
  Blender b;
  b.method = m;
  for (const BlendExample& e : examples) {
    if (e.truth < 0 || e.truth >= int(e.candidates.size())) continue;
    for (const auto& phi : e.candidates)
      if (int(phi.size()) != dims)
        throw Error("a blending example has " + std::to_string(phi.size()) +
                    " features; the method '" + toString(m) + "' has " + std::to_string(dims));
    ++b.examples;
    const auto& win = e.candidates[std::size_t(e.truth)];
    for (std::size_t j = 0; j < e.candidates.size(); ++j)
      if (int(j) != e.truth) addPair(win, &e.candidates[j]);
    addPair(win, nullptr);
  }
  if (b.examples == 0)
    throw Error("no blending example has its true object among the candidates: nothing to learn");
  b.pairs = int(rows.size() / 2);

  std::vector<feature_node*> x;
  x.reserve(rows.size());
  for (auto& r : rows)
    x.push_back(r.data());
  problem prob{};
  prob.l = int(rows.size());
  prob.n = dims;
  prob.y = labels.data();
  prob.x = x.data();
  prob.bias = -1;
  parameter param{};
  param.solver_type = L2R_L1LOSS_SVC_DUAL;
  param.C = params.C;
  param.eps = params.epsilon;
  if (const char* problem = check_parameter(&prob, &param))
    throw Error(std::string("the ranking SVM refused its parameters: ") + problem);
  silenceLiblinear();
  model* trained = train(&prob, &param);
  // liblinear's w decides for its first label, which is the first row's: +1.
  const double sign = trained->label[0] == 1 ? 1.0 : -1.0;
  b.weights.resize(std::size_t(dims));
  for (int i = 0; i < dims; ++i)
    b.weights[std::size_t(i)] = sign * trained->w[i];
  free_and_destroy_model(&trained);

  int right = 0;
  for (const BlendExample& e : examples) {
    if (e.truth < 0 || e.truth >= int(e.candidates.size())) continue;
    const double truth = b.score(e.candidates[std::size_t(e.truth)]);
    bool first = truth > 0;
    for (std::size_t j = 0; j < e.candidates.size() && first; ++j)
      if (int(j) != e.truth && b.score(e.candidates[j]) >= truth) first = false;
    right += first;
  }
  b.trainingAccuracy = double(right) / double(b.examples);
  return b;
}

const Blender* BlenderSet::of(BlendMethod m) const {
  if (m == BlendMethod::Scores) return &scores;
  if (m == BlendMethod::ScoresAndMetafeatures) return &scoresAndMetafeatures;
  return nullptr;
}

std::filesystem::path blenderFileOf(const std::filesystem::path& modelsFolder) {
  return modelsFolder / "blender.json";
}

namespace {

nlohmann::json toJson(const Blender& b) {
  nlohmann::json names = nlohmann::json::array();
  for (int i = 0; i < blendFeatureCount(b.method); ++i)
    names.push_back(blendFeatureName(b.method, i));
  return {{"method", toString(b.method)},
          {"features", names},
          {"weights", b.weights},
          {"examples", b.examples},
          {"pairs", b.pairs},
          {"training_accuracy", b.trainingAccuracy}};
}

Blender blenderFrom(const nlohmann::json& j, BlendMethod expected, const std::filesystem::path& f) {
  Blender b;
  b.method = blendMethodFromString(j.at("method").get<std::string>());
  if (b.method != expected)
    throw Error(f, std::string("holds '") + toString(b.method) + "' where '" + toString(expected) +
                       "' belongs");
  b.weights = j.at("weights").get<std::vector<double>>();
  if (int(b.weights.size()) != blendFeatureCount(b.method))
    throw Error(f, std::string("'") + toString(b.method) + "' has " +
                       std::to_string(b.weights.size()) + " weights, expected " +
                       std::to_string(blendFeatureCount(b.method)));
  for (double w : b.weights)
    if (!std::isfinite(w)) throw Error(f, "a blending weight is not a finite number");
  b.examples = j.value("examples", 0);
  b.pairs = j.value("pairs", 0);
  b.trainingAccuracy = j.value("training_accuracy", 0.0);
  return b;
}

}  // namespace

void writeBlenderSet(const BlenderSet& set, const std::filesystem::path& file) {
  const nlohmann::json j = {{"format", kFormat},
                            {"version", kVersion},
                            {"models_hash", set.modelsHash},
                            {"occlusions", set.occlusions},
                            {"seconds", set.seconds},
                            {"blending", toJson(set.scores)},
                            {"blending+mf", toJson(set.scoresAndMetafeatures)}};
  writeTextAtomically(file, j.dump(2) + "\n");
}

BlenderSet readBlenderSet(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw Error(file, "cannot be read (train a blender with gtstudio-cli train --blender)");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw Error(file, std::string("is not valid JSON: ") + e.what());
  }
  BlenderSet set;
  try {
    if (!j.is_object() || j.value("format", "") != kFormat)
      throw Error(file, "is not a GT Studio blender file");
    if (j.at("version").get<int>() != kVersion)
      throw Error(file, "was written by blender version " +
                            std::to_string(j.at("version").get<int>()) + "; this is version " +
                            std::to_string(kVersion) + " (train the blender again)");
    set.modelsHash = j.at("models_hash").get<std::string>();
    set.occlusions = j.value("occlusions", 0);
    set.seconds = j.value("seconds", 0.0);
    set.scores = blenderFrom(j.at("blending"), BlendMethod::Scores, file);
    set.scoresAndMetafeatures =
        blenderFrom(j.at("blending+mf"), BlendMethod::ScoresAndMetafeatures, file);
  } catch (const nlohmann::json::exception& e) {
    throw Error(file, std::string("is missing a field or has a wrong one: ") + e.what());
  } catch (const Error& e) {
    if (!e.file().empty()) throw;
    throw Error(file, e.what());
  }
  return set;
}

}  // namespace gts::detect
