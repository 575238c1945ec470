#pragma once
// Global hypothesis verification of a detected view, after the rules or blending: the top
// candidates of every cluster, their confidences and the rendered-depth reward go to the tree
// search (mcts.h, depth_reward.h), and the solution it returns replaces the clusters' decisions:
// a cluster's chosen candidate is declared (Rule::VerificationKept), a cluster left empty
// declares nothing (Rule::VerificationLeftOut when the rules had declared something there).
// Objects without a mesh cannot be rendered: their clusters keep the rules' decision. With
// physics, the kept hypotheses' poses are the settled ones.
#include <functional>
#include <limits>
#include <memory>
#include <vector>

#include "gts/common/progress.h"
#include "gts/dataset/mesh.h"
#include "gts/detect/depth_reward.h"
#include "gts/detect/mcts.h"
#include "gts/detect/models.h"
#include "gts/detect/physics.h"

namespace gts::detect {

struct DetectionView;
struct ViewDetections;

enum class VerifyMethod { None, Mcts };
const char* toString(VerifyMethod m);
VerifyMethod verifyMethodFromString(const std::string& s);  // gts::Error when unknown

struct GlobalVerifyParams {
  VerifyMethod method = VerifyMethod::None;
  int topK = 5;  // candidates per cluster (the paper: 5 on YCB-Video)
  MctsParams mcts;
  RewardParams reward;  // delta1 with tau 1 cm (the paper on LINEMOD); or delta2, 3 cm
  int margin = 16;      // pixels around the clusters' boxes that are compared
  // Only candidates whose colour check passes are offered to the search (the detector sets this
  // to its rules' r_color): the depth tells where an object is, not which one, and an imposter
  // or look-alike explains the depth as well as the object.
  double minColorRatio = 0;
  // Which clusters the search may decide: every one with a plausible candidate (it may declare
  // what the rules turned down), or only those the rules or blending declared (it may only
  // leave out or swap: precision first).
  bool declaredOnly = false;
  // Constrained physics (physics.h): each candidate solution is settled before its reward is
  // computed, and the chosen hypotheses take their settled poses.
  bool physics = false;
  PhysicsParams simulation;
};

struct ViewVerification {
  bool ran = false;
  std::vector<int> solution;  // per cluster: the candidate kept, -1 none (or not verified)
  double reward = 0;
  int iterations = 0, evaluations = 0;
  double seconds = 0;
  bool physics = false;  // the solution's poses are settled ones
  int simulations = 0;   // groups of hypotheses settled
};

// An object's mesh by id; null when it has none.
using VerifyMeshOf = std::function<std::shared_ptr<const Mesh>(int objectId)>;

class GlobalVerifier {
 public:
  GlobalVerifier(const ModelSet& models, const VerifyMeshOf& meshOf, GlobalVerifyParams params);
  ~GlobalVerifier();
  const GlobalVerifyParams& params() const { return params_; }
  // Verifies `d` (the detections of `view`) in place and records what it did in
  // d.verification. Thread-safe.
  void verify(const DetectionView& view, ViewDetections& d,
              const ProgressSink* cancel = nullptr) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  GlobalVerifyParams params_;
};

}  // namespace gts::detect
