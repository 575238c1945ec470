#include "gts/detect/detector.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include <opencv2/imgproc.hpp>

#include "gts/common/error.h"

namespace gts::detect {

namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// The index in `models` of the object with id `objectId`.
int modelIndexOf(const ModelSet& models, int objectId) {
  const auto at = std::find_if(models.objects.begin(), models.objects.end(),
                               [&](const TrainedObject& o) { return o.objectId == objectId; });
  return int(at - models.objects.begin());
}

// The cluster's points with depth, camera frame.
std::vector<Eigen::Vector3f> clusterPoints(const DetectionView& view, const Cluster& cluster) {
  std::vector<Eigen::Vector3f> points;
  points.reserve(cluster.pixels.size());
  for (int px : cluster.pixels) {
    const cv::Vec3f& q = view.cloud.at<cv::Vec3f>(px / view.cloud.cols, px % view.cloud.cols);
    if (std::isfinite(q[2])) points.emplace_back(q[0], q[1], q[2]);
  }
  return points;
}

}  // namespace

ImageMetafeatures imageMetafeatures(const cv::Mat& bgr) {
  ImageMetafeatures m;
  if (bgr.empty()) return m;
  cv::Mat hsv;
  cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV);
  int hist[256] = {};
  for (int y = 0; y < hsv.rows; ++y)
    for (int x = 0; x < hsv.cols; ++x)
      ++hist[hsv.at<cv::Vec3b>(y, x)[1]];
  const long half = long(hsv.total()) / 2;
  long seen = 0;
  for (int s = 0; s < 256; ++s)
    if ((seen += hist[s]) > half) {
      m.medianSaturation = s / 255.0;
      break;
    }
  cv::Mat grey, gx, gy, mag;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  cv::Sobel(grey, gx, CV_32F, 1, 0);
  cv::Sobel(grey, gy, CV_32F, 0, 1);
  cv::magnitude(gx, gy, mag);
  m.gradientShare = double(cv::countNonZero(mag > 10.0f)) / double(mag.total());
  return m;
}

const char* metafeatureName(int i) {
  static const char* names[kMetafeatures] = {"median_saturation", "gradient_share", "visible_ratio",
                                             "first_ransac",      "first_color",    "first_shape",
                                             "first_sift"};
  return i >= 0 && i < kMetafeatures ? names[i] : "?";
}

CandidateScores candidateScores(const CandidateResult& c, int index, double blended) {
  return {index,
          c.ransac,
          {c.verification[0], c.verification[1], c.verification[2]},
          c.colorOnSurface,
          blended,
          std::isfinite(c.fitExplained)};
}

RuleDecision decideCluster(ClusterResult& r, const RuleParams& rules, const Blender* blender) {
  std::vector<CandidateScores> scores;
  for (std::size_t i = 0; i < r.candidates.size(); ++i) {
    CandidateResult& c = r.candidates[i];
    c.blended = blender ? blender->score(blendFeatures(blender->method, c, r.features))
                        : std::numeric_limits<double>::quiet_NaN();
    scores.push_back(candidateScores(c, int(i), c.blended));
  }
  return blender ? applyBlendedRules(scores, r.features[1], rules)
                 : applyRules(scores, r.features[1], rules);
}

Detector::Detector(const ModelSet& models, DetectorParams params, const BlenderSet* blenders)
    : models_(models), params_(std::move(params)) {
  if (params_.blending != BlendMethod::None) {
    if (!blenders)
      throw Error(std::string("the method '") + toString(params_.blending) +
                  "' needs a trained blender (gtstudio-cli train --blender)");
    if (blenders->modelsHash != models_.inputHash)
      throw Error(
          "the blender was trained with other models (train it again with "
          "gtstudio-cli train --blender)");
    blender_ = *blenders->of(params_.blending);
  }
  // Test features must be described as the models' were: only where they are sampled is the
  // detector's own choice.
  params_.features = sampledAs(models_.params.features, params_.features);
  sift_ = std::make_unique<SiftIndex>(models_, params_.pose);
  verify_ = std::make_unique<VerifyIndex>(models_);
  tolerances_ = verify_->learnTolerances();
  refine_ = std::make_unique<RefineIndex>(models_);
  if (std::isnan(params_.rules.rColor))
    params_.rules.rColor =
        verify_->learnColorRatio(params_.pose.eps3d, tolerances_[int(Modality::Color)]);
}

Detector::~Detector() = default;

void Detector::setMeshes(const VerifyMeshOf& meshOf) {
  GlobalVerifyParams p = params_.verify;
  p.minColorRatio = std::max(p.minColorRatio, params_.rules.rColor);
  verifier_ = std::make_unique<GlobalVerifier>(models_, meshOf, p);
}

ViewDetections Detector::detect(const DetectionView& view, const ProgressSink* cancel) const {
  auto checkCancel = [cancel] {
    if (cancel) cancel->throwIfCancelled();
  };
  ViewDetections out;
  const auto start = Clock::now();
  auto t = Clock::now();
  out.segmentation = segmentTabletop(view, params_.segment, cancel);
  out.times.segmentation = since(t);
  const ImageMetafeatures image = imageMetafeatures(view.color);
  std::vector<Cluster>& clusters = out.segmentation.clusters;
  // Per cluster: the objects declared in the clusters it is the rest of, and which one it is
  // the rest of.
  std::vector<int> objectsBefore(clusters.size(), 0), splitFrom(clusters.size(), -1);
  // Rests are appended as they are found, so this loop reaches them too.
  for (std::size_t i = 0; i < clusters.size(); ++i) {
    checkCancel();
    ClusterResult r = detectCluster(view, clusters[i], image, out.times, cancel);
    r.splitFrom = splitFrom[i];
    if (r.decision.declared && objectsBefore[i] + 1 < params_.split.maxObjects) {
      const CandidateResult& d = r.candidates[std::size_t(r.decision.object)];
      const auto t = Clock::now();
      std::vector<Cluster> rest =
          restOfCluster(view, out.segmentation.plane, clusters[i], *refine_,
                        modelIndexOf(models_, d.objectId), d.pose, params_.split);
      out.times.segmentation += since(t);
      for (Cluster& part : rest) {
        clusters.push_back(std::move(part));
        objectsBefore.push_back(objectsBefore[i] + 1);
        splitFrom.push_back(int(i));
      }
    }
    out.clusters.push_back(std::move(r));
  }
  if (params_.verify.method != VerifyMethod::None) {
    if (!verifier_)
      throw Error("the global verification needs the objects' meshes, and the detector has none");
    std::vector<int> before;
    for (const ClusterResult& r : out.clusters)
      before.push_back(r.decision.object);
    verifier_->verify(view, out, cancel);
    // A candidate the verification chose in place of the best one still has RANSAC's pose;
    // with physics, the settled poses are the output (the simulation started from RANSAC's).
    for (std::size_t i = 0; i < out.clusters.size() && !params_.verify.physics; ++i) {
      ClusterResult& r = out.clusters[i];
      if (!r.decision.declared || r.decision.object == before[i]) continue;
      checkCancel();
      CandidateResult& c = r.candidates[std::size_t(r.decision.object)];
      c.pose = refine_->refine(modelIndexOf(models_, c.objectId), c.ransacPose,
                               clusterPoints(view, clusters[i]), params_.refine, cancel);
    }
  }
  out.times.total = since(start);
  return out;
}

void Detector::setMetafeatures(ClusterResult& r, const Cluster& cluster,
                               const ImageMetafeatures& image,
                               const std::vector<PoseCandidate>& poses) const {
  // Table II, per candidate.
  auto first = [&](auto score, const CandidateResult& c) {
    return std::none_of(r.candidates.begin(), r.candidates.end(),
                        [&](const CandidateResult& o) { return score(o) > score(c); });
  };
  for (std::size_t i = 0; i < r.candidates.size(); ++i) {
    CandidateResult& c = r.candidates[i];
    const int modelSize = models_.objects[std::size_t(poses[i].object)].of(Modality::Sift).size();
    c.metafeatures = {image.medianSaturation,
                      image.gradientShare,
                      modelSize > 0 ? double(cluster.pixels.size()) / modelSize : 0.0,
                      double(first([](const CandidateResult& o) { return o.ransac; }, c)),
                      double(first([](const CandidateResult& o) { return o.verification[1]; }, c)),
                      double(first([](const CandidateResult& o) { return o.verification[2]; }, c)),
                      double(first([](const CandidateResult& o) { return o.verification[0]; }, c))};
  }
}

std::vector<PoseCandidate> Detector::candidates(ClusterResult& r, const std::vector<Features>& sift,
                                                std::vector<std::vector<PoseCandidate>>& perSet,
                                                const std::array<Features, kModalities>& f,
                                                const CameraIntrinsics& camera,
                                                const Cluster& cluster,
                                                const ImageMetafeatures& image, StageTimes& times,
                                                const ProgressSink* cancel) const {
  auto t = Clock::now();
  while (perSet.size() < sift.size())
    perSet.push_back(estimatePoses(*sift_, sift[perSet.size()], params_.pose, cancel,
                                   cluster.plane.head<3>().isZero() ? nullptr : &cluster.plane));
  std::vector<PoseCandidate> poses = bestOverOrientations(*sift_, perSet, camera, params_.pose);
  times.pose += since(t);
  if (int(poses.size()) > params_.verifyTop) poses.resize(std::size_t(params_.verifyTop));
  verifyCandidates(r, poses, sift, f, cluster, image, times, cancel);
  return poses;
}

void Detector::verifyCandidates(ClusterResult& r, const std::vector<PoseCandidate>& poses,
                                const std::vector<Features>& sift,
                                const std::array<Features, kModalities>& f, const Cluster& cluster,
                                const ImageMetafeatures& image, StageTimes& times,
                                const ProgressSink* cancel) const {
  const auto t = Clock::now();
  // A cluster is verified again after the turned descriptors or the resting fits; a candidate
  // they left where it was (same object, pose and descriptor set) keeps its scores, which the
  // same input would give again. Most of them are: without this, the second pass verified all
  // 16 again, and with 35 models that was a fifth of the verification.
  const std::vector<CandidateResult> before = std::move(r.candidates);
  r.candidates.clear();
  for (const PoseCandidate& p : poses) {
    if (cancel) cancel->throwIfCancelled();
    const Features& siftOf = sift[std::size_t(p.orientation)];
    const std::array<const Features*, kModalities> test{&siftOf, &f[1], &f[2]};
    CandidateResult c;
    c.objectId = models_.objects[std::size_t(p.object)].objectId;
    c.ransac = p.score;
    c.pose = c.ransacPose = p.pose;
    c.siftAngle = 360.0 * p.orientation / double(sift.size());
    const auto known = std::find_if(before.begin(), before.end(), [&](const CandidateResult& b) {
      return b.objectId == c.objectId && b.siftAngle == c.siftAngle &&
             b.ransacPose.matrix() == p.pose.matrix();
    });
    if (known != before.end()) {
      c.verification = known->verification;
      c.colorOnSurface = known->colorOnSurface;
    } else {
      std::array<int, kModalities> onSurface{};
      c.verification =
          verify_->verify(p.object, p.pose, test, params_.pose.eps3d, tolerances_, &onSurface);
      c.colorOnSurface = onSurface[1];
    }
    c.fitExplained = p.fitExplained;
    c.fitSeenThrough = p.fitSeenThrough;
    const Features& model = models_.objects[std::size_t(p.object)].of(Modality::Sift);
    c.inliers.reserve(p.inliers.size());
    for (std::size_t k = 0; k < p.inliers.size(); ++k) {
      const std::size_t i = std::size_t(p.inliers[k]);
      const cv::Point px = siftOf.pixels[i];
      c.inliers.push_back({Eigen::Vector2i(px.x, px.y), siftOf.points[i],
                           model.points[std::size_t(p.modelInliers[k])]});
    }
    r.candidates.push_back(c);
  }
  times.verification += since(t);
  // The metafeatures first: the blended score is made of them (rank metafeatures are over the
  // verified candidates).
  setMetafeatures(r, cluster, image, poses);
  r.decision = decideCluster(r, params_.rules, blender());
}

bool Detector::withRestingFits(const DetectionView& view, const Cluster& cluster,
                               std::vector<PoseCandidate>& poses,
                               const std::vector<std::vector<PoseCandidate>>& perSet,
                               const std::vector<Features>& sift,
                               const std::array<Features, kModalities>& f, StageTimes& times,
                               const ProgressSink* cancel) const {
  const auto t = Clock::now();
  const std::vector<Eigen::Vector3f> sample =
      restingFitSample(clusterPoints(view, cluster), params_.restingFit.points);
  const std::vector<RestingFit> fits =
      fitResting(view, cluster, sample, *sift_, *refine_, params_.restingFit, cancel);
  const std::vector<PoseCandidate> ranked =
      bestOverOrientations(*sift_, perSet, view.camera, params_.pose);
  // What the object looks like at a pose: the upright SIFT and the colour features Algorithm 2
  // confirms there. Not the shape features: the shape's own score is the fit's, and verifying
  // them at every twin of every fit was a third of the resting fits' time.
  const std::array<const Features*, kModalities> test{&sift[0], &f[1], nullptr};
  const Eigen::Vector3d up = cluster.plane.head<3>().normalized();
  bool changed = false;
  for (const RestingFit& shaped : fits) {
    if (cancel) cancel->throwIfCancelled();
    auto same = std::find_if(poses.begin(), poses.end(),
                             [&](const PoseCandidate& p) { return p.object == shaped.object; });
    // A candidate of the same object keeps its pose unless the fit scores `margin` more.
    double mustBeat = -std::numeric_limits<double>::infinity();
    if (same != poses.end())
      mustBeat =
          judgeFit(view, models_, *refine_, same->object, same->pose, sample, params_.restingFit)
              .score() +
          params_.restingFit.margin;
    const RestingFit fit = turnedByAppearance(
        shaped, view, sample, *sift_, *refine_, up, params_.restingFit,
        [&](const Eigen::Isometry3d& pose) {
          const std::array<int, kModalities> v =
              verify_->verify(shaped.object, pose, test, params_.pose.eps3d, tolerances_);
          return double(v[0] + v[1]);
        },
        mustBeat);
    if (same != poses.end()) {
      if (!(fit.score() > mustBeat)) continue;
    } else {
      // Left out of the ranking: its RANSAC score stays what Algorithm 1 gave it.
      const auto ranking = std::find_if(ranked.begin(), ranked.end(), [&](const PoseCandidate& p) {
        return p.object == fit.object;
      });
      PoseCandidate c;
      if (ranking != ranked.end()) c = *ranking;
      c.object = fit.object;
      poses.push_back(c);
      same = poses.end() - 1;
    }
    // The fit's pose, whose consensus is the shape's: RANSAC's inliers are not its.
    same->pose = fit.pose;
    same->inliers.clear();
    same->modelInliers.clear();
    same->orientation = 0;
    same->fitExplained = fit.explained;
    same->fitSeenThrough = fit.seenThrough;
    changed = true;
  }
  const double seconds = since(t);
  times.pose += seconds;
  times.restingFits += seconds;
  return changed;
}

ClusterResult Detector::detectCluster(const DetectionView& view, const Cluster& cluster,
                                      const ImageMetafeatures& image, StageTimes& times,
                                      const ProgressSink* cancel, Refine refine,
                                      Turned turned) const {
  auto checkCancel = [cancel] {
    if (cancel) cancel->throwIfCancelled();
  };
  ClusterResult r;
  auto t = Clock::now();
  const FeatureInput in{view.color, view.cloud, cluster.mask, view.camera};
  std::array<Features, kModalities> f;
  for (int m = 0; m < kModalities; ++m) {
    f[std::size_t(m)] = computeFeatures(Modality(m), in, params_.features);
    r.features[std::size_t(m)] = f[std::size_t(m)].size();
  }
  times.features += since(t);
  checkCancel();

  // Upright descriptors first, as the paper does. Only a cluster they do not declare is described
  // again at the other orientations and decided over all of them: an object lying on its side
  // is matched there, and what the upright ones declare is not put in doubt by chance
  // consensus at other turns (nor paid for: the turned sets cost 7 times the matching).
  std::vector<Features> sift{f[0]};
  std::vector<std::vector<PoseCandidate>> perSet;  // the upright set's RANSAC serves both passes
  std::vector<PoseCandidate> poses =
      candidates(r, sift, perSet, f, view.camera, cluster, image, times, cancel);
  if (turned == Turned::Tried && !r.decision.declared && params_.features.siftOrientations > 1 &&
      f[0].size() > 0) {
    t = Clock::now();
    std::vector<double> angles;
    for (int k = 1; k < params_.features.siftOrientations; ++k)
      angles.push_back(360.0 * k / params_.features.siftOrientations);
    for (Features& turned : siftFeaturesAt(in, params_.features, angles))
      sift.push_back(std::move(turned));
    times.features += since(t);
    checkCancel();
    poses = candidates(r, sift, perSet, f, view.camera, cluster, image, times, cancel);
  }
  // Shape alone, for what no descriptor placed (resting_fit.h).
  if (!r.decision.declared && params_.restingFit.enabled &&
      withRestingFits(view, cluster, poses, perSet, sift, f, times, cancel))
    verifyCandidates(r, poses, sift, f, cluster, image, times, cancel);
  // The best candidate's pose is refined even when it is not declared: a threshold changed on
  // the stored run (decideCluster) may declare it, and the window shows its pose either way.
  // With the verification over the ratio test, the candidate RANSAC ranked best is refined
  // too, for the same reason.
  if (r.decision.object >= 0 && refine == Refine::BestPose) {
    t = Clock::now();
    const int passedOver = r.decision.passedOver != r.decision.object ? r.decision.passedOver : -1;
    for (const int i : {r.decision.object, passedOver}) {
      if (i < 0) continue;
      checkCancel();
      CandidateResult& d = r.candidates[std::size_t(i)];
      d.pose = refine_->refine(poses[std::size_t(i)].object, d.ransacPose,
                               clusterPoints(view, cluster), params_.refine, cancel);
    }
    times.pose += since(t);
  }
  return r;
}

std::vector<Hypothesis> toHypotheses(const ViewDetections& d, int sceneId, int viewId) {
  std::vector<Hypothesis> out;
  for (const ClusterResult& r : d.clusters) {
    if (r.decision.object < 0) continue;
    const CandidateResult& c = r.candidates[std::size_t(r.decision.object)];
    Hypothesis h;
    h.sceneId = sceneId;
    h.viewId = viewId;
    h.objectId = c.objectId;
    h.pose = c.pose;
    h.score = std::isfinite(c.blended) ? c.blended : double(c.ransac);
    h.declared = r.decision.declared;
    h.time = d.times.total;
    h.source = HypothesisSource::BuiltIn;
    h.origin = "gtstudio detector";
    h.modalityScores = {
        {"ransac", double(c.ransac)},           {"sift", double(c.verification[0])},
        {"color", double(c.verification[1])},   {"shape", double(c.verification[2])},
        {"color_ratio", r.decision.colorRatio}, {"ratio", r.decision.ratio}};
    if (std::isfinite(c.blended)) h.modalityScores["blended"] = c.blended;
    for (int i = 0; i < kMetafeatures; ++i)
      h.metafeatures[metafeatureName(i)] = c.metafeatures[std::size_t(i)];
    out.push_back(std::move(h));
  }
  return out;
}

}  // namespace gts::detect
