#include "gts/detect/global_verify.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <numeric>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "gts/common/error.h"
#include "gts/common/numbers.h"
#include "gts/common/parallel.h"
#include "gts/detect/detector.h"
#include "gts/detect/settled_reward.h"
#include "gts/detect/verify.h"
#include "gts/render/renderer.h"

namespace gts::detect {

const char* toString(VerifyMethod m) {
  return m == VerifyMethod::Mcts ? "mcts" : "none";
}

VerifyMethod verifyMethodFromString(const std::string& s) {
  if (s == "none") return VerifyMethod::None;
  if (s == "mcts") return VerifyMethod::Mcts;
  throw Error("unknown verification \"" + s + "\" (known: none, mcts)");
}

struct GlobalVerifier::Impl {
  Renderer renderer;
  std::map<int, int> meshOf;           // object id -> renderer handle
  std::map<int, ConvexParts> partsOf;  // object id -> its convex parts (with physics)
};

GlobalVerifier::GlobalVerifier(const ModelSet& models, const VerifyMeshOf& meshOf,
                               GlobalVerifyParams params)
    : impl_(std::make_unique<Impl>()), params_(std::move(params)) {
  std::vector<std::pair<int, std::shared_ptr<const Mesh>>> meshes;
  for (const TrainedObject& o : models.objects) {
    std::shared_ptr<const Mesh> mesh;
    try {
      mesh = meshOf(o.objectId);
    } catch (const Error&) {
    }
    if (mesh && !mesh->triangles.empty()) {
      impl_->meshOf[o.objectId] = impl_->renderer.addMesh(mesh);
      if (params_.physics) {
        impl_->partsOf[o.objectId] = ConvexParts{};  // filled below, one object per task
        meshes.push_back({o.objectId, mesh});
      }
    }
  }
  // The decompositions once per model set.
  parallelFor(0, meshes.size(), [&](std::size_t i) {
    impl_->partsOf.at(meshes[i].first) = decompose(*meshes[i].second, params_.simulation);
  });
}

GlobalVerifier::~GlobalVerifier() = default;

namespace {

// How sure the detector is of a candidate, in [0, 1]: the mean share of the cluster's features
// its pose confirms per modality. Not the blended score: the ranking SVM's w . phi ranks the
// candidates of a cluster but is no probability (on the default dataset every declared one is
// above 3.7, above 0.97 through a logistic, so the augmentation would add back all of them); with
// blending it chooses which candidates are offered.
double confidenceOf(const CandidateResult& c, const ClusterResult& r) {
  double sum = 0;
  for (int m = 0; m < kModalities; ++m)
    sum += double(c.verification[std::size_t(m)]) / std::max(1, r.features[std::size_t(m)]);
  return std::clamp(sum / kModalities, 0.0, 1.0);
}

}  // namespace

void GlobalVerifier::verify(const DetectionView& view, ViewDetections& d,
                            const ProgressSink* cancel) const {
  const auto start = std::chrono::steady_clock::now();
  ViewVerification& out = d.verification;
  out = {};
  out.solution.assign(d.clusters.size(), -1);
  if (params_.method == VerifyMethod::None || d.clusters.empty() || view.cloud.empty()) return;
  // Per cluster, its verifiable candidates (with a mesh), most confident first, at most topK.
  std::vector<std::vector<int>> options(d.clusters.size());
  std::vector<std::vector<double>> conf(d.clusters.size());
  cv::Rect region;
  for (std::size_t c = 0; c < d.clusters.size(); ++c) {
    const ClusterResult& r = d.clusters[c];
    if (params_.declaredOnly && !r.decision.declared) continue;  // the rules' "no" stands
    std::vector<int> order(r.candidates.size());
    std::iota(order.begin(), order.end(), 0);
    std::vector<double> all, rank;
    for (const CandidateResult& k : r.candidates) {
      all.push_back(confidenceOf(k, r));
      rank.push_back(std::isfinite(k.blended) ? k.blended : all.back());
    }
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return rank[std::size_t(a)] > rank[std::size_t(b)]; });
    for (int k : order)
      if (int(options[c].size()) < params_.topK &&
          impl_->meshOf.count(r.candidates[std::size_t(k)].objectId) &&
          colorShare(r.candidates[std::size_t(k)].verification[1],
                     r.candidates[std::size_t(k)].colorOnSurface,
                     r.features[1]) > params_.minColorRatio) {
        options[c].push_back(k);
        conf[c].push_back(all[std::size_t(k)]);
      }
    if (!options[c].empty()) {
      const cv::Rect box = cv::boundingRect(d.segmentation.clusters[c].mask);
      region = region.empty() ? box : (region | box);
    }
  }
  if (region.empty()) return;
  region = cv::Rect(region.x - params_.margin, region.y - params_.margin,
                    region.width + 2 * params_.margin, region.height + 2 * params_.margin);
  cv::Mat observed;  // the cloud's z; DepthReward takes NaN for no measurement
  cv::extractChannel(view.cloud, observed, 2);
  const std::optional<Eigen::Vector4d> plane =
      d.segmentation.hasPlane ? std::optional(d.segmentation.plane) : std::nullopt;
  DepthReward reward(impl_->renderer, view.camera, observed, plane, region, params_.reward);
  // Without physics a hypothesis is rendered once at its pose; with it, settled (alone, and
  // with the hypotheses it can touch) before it is rendered.
  std::optional<SettledReward> settled;
  if (params_.physics) settled.emplace(reward, plane, params_.simulation);
  std::vector<std::vector<int>> handles(d.clusters.size());
  for (std::size_t c = 0; c < d.clusters.size(); ++c)
    for (int k : options[c]) {
      if (cancel) cancel->throwIfCancelled();
      const CandidateResult& cand = d.clusters[c].candidates[std::size_t(k)];
      const int mesh = impl_->meshOf.at(cand.objectId);
      if (!settled) {
        handles[c].push_back(reward.add({mesh, cand.pose}));
        continue;
      }
      std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> pairs;
      for (const Correspondence& m : cand.inliers)
        pairs.emplace_back(m.model.cast<double>(), m.test.cast<double>());
      handles[c].push_back(
          settled->add({mesh, &impl_->partsOf.at(cand.objectId), cand.pose,
                        anchorsFrom(pairs, cand.pose, params_.simulation.anchorTolerance)}));
    }
  const auto activeOf = [&](const Solution& s) {
    std::vector<int> active;
    for (std::size_t c = 0; c < s.size(); ++c)
      if (s[c] >= 0) active.push_back(handles[c][std::size_t(s[c])]);
    return active;
  };
  int calls = 0;
  const MctsResult result = searchHypotheses(
      conf,
      [&](const Solution& s) {
        if (cancel && ++calls % 32 == 0) cancel->throwIfCancelled();
        return settled ? settled->reward(activeOf(s)) : reward.reward(activeOf(s));
      },
      params_.mcts);
  // With physics, the chosen hypotheses (after augmentation) take the poses they settle to.
  std::vector<Eigen::Isometry3d> settledPoses;
  if (settled) settledPoses = settled->settled(activeOf(result.solution));
  std::size_t nextSettled = 0;
  out.ran = true;
  out.reward = result.reward;
  out.iterations = result.iterations;
  out.evaluations = result.evaluations;
  out.physics = bool(settled);
  out.simulations = settled ? settled->simulations() : 0;
  for (std::size_t c = 0; c < d.clusters.size(); ++c) {
    if (options[c].empty()) continue;  // nothing to render: the rules' decision stands
    RuleDecision& dec = d.clusters[c].decision;
    const int chosen = result.solution[c] >= 0 ? options[c][std::size_t(result.solution[c])] : -1;
    out.solution[c] = chosen;
    if (result.solution[c] >= 0 && settled) {
      CandidateResult& cand = d.clusters[c].candidates[std::size_t(chosen)];
      cand.pose = settledPoses[nextSettled++];
    }
    if (chosen >= 0) {
      dec.object = chosen;
      dec.declared = true;
      dec.rule = Rule::VerificationKept;
      dec.reason = "kept by the global verification (confidence " +
                   formatFixed(conf[c][std::size_t(result.solution[c])], 2) + ")";
    } else if (dec.declared) {
      dec.declared = false;
      dec.rule = Rule::VerificationLeftOut;
      dec.reason = "left out by the global verification: the view is explained better without it";
    }
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace gts::detect
