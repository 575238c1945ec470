#pragma once
// The detector facade: one view (colour, organized cloud, camera, gravity: no ground truth) and
// the trained models in; per cluster of the view, every candidate object with its RANSAC score
// and pose, its three verification scores and the metafeatures of Table II, and the rule that
// declared or rejected the best candidate. The stages are the files beside this one.
#include <array>
#include <limits>
#include <memory>
#include <vector>

#include "gts/dataset/hypothesis.h"
#include "gts/detect/blend.h"
#include "gts/detect/features.h"
#include "gts/detect/global_verify.h"
#include "gts/detect/models.h"
#include "gts/detect/pose.h"
#include "gts/detect/refine.h"
#include "gts/detect/resting_fit.h"
#include "gts/detect/rules.h"
#include "gts/detect/segment.h"
#include "gts/detect/split.h"
#include "gts/detect/verify.h"

namespace gts::detect {

struct DetectorParams {
  FeatureParams features = testFeatureParams();  // descriptors as the models were trained
  SegmentParams segment;
  PoseParams pose;
  RuleParams rules;
  RefineParams refine;          // of the declared candidate's pose
  SplitParams split;            // further objects in the rest of a cluster
  RestingFitParams restingFit;  // poses from the cluster's shape, for clusters left undeclared
  // Candidates per cluster verified (best RANSAC scores first): a look-alike or two can push
  // the right object down the RANSAC ranking, and verification is cheap. (16 since SIFT is
  // matched at 8 orientations, each giving the wrong objects another chance.)
  int verifyTop = 16;
  // The paper's three methods: the hand-set rules, or a trained blender (blend.h) with its
  // threshold rules.blendThreshold.
  BlendMethod blending = BlendMethod::None;
  // Global verification of each view's hypotheses after the rules or blending (needs the
  // objects' meshes: Detector::setMeshes).
  GlobalVerifyParams verify;
};

// Table II of the paper, for one candidate of one cluster.
constexpr int kMetafeatures = 7;
const char* metafeatureName(int i);

// One RANSAC inlier: a test feature and the model feature it matched.
struct Correspondence {
  Eigen::Vector2i pixel = Eigen::Vector2i::Zero();  // the test feature's pixel (x, y)
  Eigen::Vector3f test = Eigen::Vector3f::Zero();   // its point, camera frame, metres
  Eigen::Vector3f model = Eigen::Vector3f::Zero();  // the model feature's point, object frame
};

struct CandidateResult {
  int objectId = 0;
  // s_NN of Algorithm 1: the object's best RANSAC consensus in the cluster (kept when the pose
  // is its resting fit's: the texture's evidence for the object, which the rules compare).
  int ransac = 0;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // model -> camera (refined if declared)
  // As RANSAC found it, or the resting fit (fitExplained finite) before refinement.
  Eigen::Isometry3d ransacPose = Eigen::Isometry3d::Identity();
  std::array<int, kModalities> verification{};  // sift, color, shape
  int colorOnSurface = 0;  // colour features the pose puts on the object (colorShare)
  double siftAngle = 0;    // degrees: the orientation of the SIFT descriptors that matched
  std::array<double, kMetafeatures> metafeatures{};
  std::vector<Correspondence> inliers;  // the SIFT correspondences the RANSAC pose explains
  // When the pose is a resting fit's (resting_fit.h): the share of the cluster it explains and
  // the share of the model the sensor sees through; NaN for RANSAC's pose.
  double fitExplained = std::numeric_limits<double>::quiet_NaN();
  double fitSeenThrough = std::numeric_limits<double>::quiet_NaN();
  double blended = std::numeric_limits<double>::quiet_NaN();  // w . phi; NaN without blending
};

struct ClusterResult {
  std::array<int, kModalities> features{};  // test features of the cluster per modality
  std::vector<CandidateResult> candidates;  // best RANSAC score first
  RuleDecision decision;                    // decision.object indexes `candidates`
  // -1 for a cluster of the segmentation; else the index of the cluster whose rest it is (what
  // the object declared there did not explain, split.h).
  int splitFrom = -1;
};

// Seconds per stage of one view, as the paper's Table VIII lists them.
struct StageTimes {
  double segmentation = 0, features = 0, pose = 0, verification = 0, total = 0;
  // Of `pose`: the resting fits (resting_fit.h), which grow with the number of models whose
  // face heights match a cluster, where RANSAC's matching grows with their descriptors.
  double restingFits = 0;
};

// Metafeatures 1 and 2 of Table II: properties of the whole test image.
struct ImageMetafeatures {
  double medianSaturation = 0;  // HSV saturation in [0, 1]
  double gradientShare = 0;     // pixels with gradient magnitude > 10 (grey levels)
};
ImageMetafeatures imageMetafeatures(const cv::Mat& bgr);

// What the rules see of candidate `index` of a cluster, with its blended score (NaN: none).
CandidateScores candidateScores(const CandidateResult& c, int index, double blended);

// Sets every candidate's blended score (with a blender) and decides the cluster by the rules or
// the blended rules, from its scores alone: a threshold can be changed on a stored run without
// detecting again.
RuleDecision decideCluster(ClusterResult& cluster, const RuleParams& rules, const Blender* blender);

struct ViewDetections {
  Segmentation segmentation;
  std::vector<ClusterResult> clusters;  // one per segmentation cluster, same order
  StageTimes times;
  ViewVerification verification;  // what the global verification did, when it ran
};

class Detector {
 public:
  // Builds the indices (SIFT nearest neighbours, verification kd-trees) and learns the
  // descriptor tolerances from the models. `models` must outlive the detector. Blending
  // (params.blending) takes its blender from `blenders`; without one it is a gts::Error.
  Detector(const ModelSet& models, DetectorParams params = {},
           const BlenderSet* blenders = nullptr);
  ~Detector();
  const Tolerances& tolerances() const { return tolerances_; }
  const DetectorParams& params() const { return params_; }
  const ModelSet& models() const { return models_; }
  const RefineIndex& refineIndex() const { return *refine_; }
  // Every cluster of the segmentation, then the rests of clusters with a declared object
  // (appended to the segmentation's clusters, ClusterResult::splitFrom naming their origin).
  // Thread-safe: several views may be detected at once. Throws gts::Cancelled soon (between
  // stages, clusters and candidates: well within 200 ms) once `cancel` is cancelled.
  ViewDetections detect(const DetectionView& view, const ProgressSink* cancel = nullptr) const;
  // Whether detectCluster refines the best candidate's pose by ICP. Training the blender needs
  // only the scores, which do not depend on the refined pose, and skips it.
  enum class Refine { BestPose, No };
  // Whether a cluster the upright SIFT descriptors do not declare is tried at the other
  // orientations (features.siftOrientations). The blender's simulated occlusions are of the
  // training views' upright poses, where the turned descriptors would only add the time of
  // matching them (4.4 times the simulation's).
  enum class Turned { Tried, No };
  // The stages after segmentation for one cluster of `view` (features, RANSAC, verification,
  // metafeatures, rules or blending, refinement of the best pose), adding to `times`.
  ClusterResult detectCluster(const DetectionView& view, const Cluster& cluster,
                              const ImageMetafeatures& image, StageTimes& times,
                              const ProgressSink* cancel = nullptr,
                              Refine refine = Refine::BestPose,
                              Turned turned = Turned::Tried) const;
  // The objects' meshes, which the global verification renders (params.verify). Without them a
  // detection asking for it is a gts::Error.
  void setMeshes(const VerifyMeshOf& meshOf);
  const Blender* blender() const {
    return blender_.method == BlendMethod::None ? nullptr : &blender_;
  }

 private:
  void setMetafeatures(ClusterResult& r, const Cluster& cluster, const ImageMetafeatures& image,
                       const std::vector<PoseCandidate>& poses) const;
  // RANSAC over the SIFT sets `sift` (orientations, upright first; `perSet` holds the
  // candidates of the sets estimated already and gets the others'), the best verifyTop
  // candidates verified into r.candidates with their metafeatures, and r.decision; returns their
  // poses, in r.candidates' order.
  std::vector<PoseCandidate> candidates(ClusterResult& r, const std::vector<Features>& sift,
                                        std::vector<std::vector<PoseCandidate>>& perSet,
                                        const std::array<Features, kModalities>& f,
                                        const CameraIntrinsics& camera, const Cluster& cluster,
                                        const ImageMetafeatures& image, StageTimes& times,
                                        const ProgressSink* cancel) const;
  // `poses` verified into r.candidates (in that order) with their metafeatures, and r.decision.
  void verifyCandidates(ClusterResult& r, const std::vector<PoseCandidate>& poses,
                        const std::vector<Features>& sift,
                        const std::array<Features, kModalities>& f, const Cluster& cluster,
                        const ImageMetafeatures& image, StageTimes& times,
                        const ProgressSink* cancel) const;
  // The resting fits of the cluster's shape (resting_fit.h) into `poses`: an object's pose is
  // replaced where its fit explains the cluster better, and objects the ranking left out are
  // added with their fits. A fit's box twins compete on the test features `sift` (upright
  // first) and `f` (turnedByAppearance). Whether any was.
  bool withRestingFits(const DetectionView& view, const Cluster& cluster,
                       std::vector<PoseCandidate>& poses,
                       const std::vector<std::vector<PoseCandidate>>& perSet,
                       const std::vector<Features>& sift,
                       const std::array<Features, kModalities>& f, StageTimes& times,
                       const ProgressSink* cancel) const;

  const ModelSet& models_;
  DetectorParams params_;
  Tolerances tolerances_{};
  std::unique_ptr<SiftIndex> sift_;
  std::unique_ptr<VerifyIndex> verify_;
  std::unique_ptr<RefineIndex> refine_;
  Blender blender_;
  std::unique_ptr<GlobalVerifier> verifier_;
};

// The hypotheses of one view: the best candidate of every cluster (declared or not, so the GUI
// can show why), scored by its blended score with blending and else its RANSAC score, with its
// verification scores and metafeatures.
std::vector<Hypothesis> toHypotheses(const ViewDetections& d, int sceneId, int viewId);

}  // namespace gts::detect
