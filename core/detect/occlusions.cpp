#include "gts/detect/occlusions.h"

#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>

#include "gts/common/error.h"
#include "gts/common/parallel.h"
#include "gts/detect/rendered_views.h"
#include "gts/io/pcd_io.h"
#include "gts/render/renderer.h"
#include "gts/synth/camera_poses.h"
#include "gts/synth/meshes.h"
#include "gts/synth/objects.h"
#include "gts/synth/rng.h"
#include "gts/synth/scene_render.h"
#include "gts/synth/sensor_model.h"
#include "gts/synth/textures.h"

namespace gts::detect {

namespace {

constexpr double kPi = 3.14159265358979323846;
// The occluder set's generator seed: far from any dataset's (which count up from 1), so no
// occluder is one of the trained objects.
constexpr std::uint64_t kOccluderSeed = 0x0cc1d3;
constexpr int kPlacementTries = 6;

struct Subject {
  std::size_t trained = 0;  // index into ModelSet::objects
  int mesh = -1;            // renderer handle
  Eigen::AlignedBox3d bounds;
  std::vector<Eigen::Isometry3d> poses;  // camera -> object, at unit distance
};

struct Occluder {
  int mesh = -1;
  double radius = 0;  // of its footprint
};

// Everything the samples share; read-only once built, so samples render in parallel.
struct Stage {
  Renderer renderer;
  std::vector<Subject> subjects;
  std::vector<Occluder> occluders;
  int table = -1;
  CameraIntrinsics camera = synth::testIntrinsics(640, 480);
  synth::SensorModel sensor = synth::SensorModel::kinect();
};

Eigen::Isometry3d aboutZ(double angle, const Eigen::Vector3d& through) {
  return Eigen::Translation3d(through) * Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()) *
         Eigen::Translation3d(-through);
}

// One simulated occlusion of subject `s` from its view `v`; false when no placement leaves
// enough of it in sight.
struct Timing {
  double render = 0, detect = 0;
  StageTimes stages;
};

double secondsSince(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

bool simulate(const Stage& stage, const Detector& detector, const Subject& s, int v,
              const OcclusionParams& p, synth::Rng& rng, OcclusionSample& out, Timing& timing,
              const ProgressSink* cancel) {
  const auto start = std::chrono::steady_clock::now();
  const Eigen::Vector3d target = s.bounds.center();
  const double base = s.bounds.min().z();
  // Around the training pose: a turn of the turntable, a tabletop distance.
  Eigen::Isometry3d cameraToObject = s.poses[std::size_t(v)];
  const Eigen::Vector3d away = (cameraToObject.translation() - target).normalized();
  cameraToObject.translation() = target + away * rng.uniform(p.minDistance, p.maxDistance);
  cameraToObject = aboutZ(rng.uniform(-0.25, 0.25), target) * cameraToObject;
  const Eigen::Isometry3d objectToCamera = cameraToObject.inverse();

  Eigen::Vector2d towards = (cameraToObject.translation() - target).head<2>();
  if (towards.norm() < 1e-6) towards = Eigen::Vector2d(std::cos(rng.uniform(0, 2 * kPi)), 1.0);
  towards.normalize();
  const Eigen::Vector2d side(-towards.y(), towards.x());
  const double radius = 0.5 * std::max(s.bounds.sizes().x(), s.bounds.sizes().y());
  const Eigen::Isometry3d tableToObject(Eigen::Translation3d(target.x(), target.y(), base));
  const synth::Silhouette silhouette =
      synth::renderSilhouette(stage.renderer, s.mesh, objectToCamera, s.bounds, stage.camera);
  const int alone = silhouette.pixels;
  const cv::Rect image(0, 0, stage.camera.width, stage.camera.height);
  const cv::Rect onImage = cv::Rect(silhouette.offset, silhouette.mask.size()) & image;
  if (alone <= 0 || onImage.empty()) return false;
  // Only the object's neighbourhood is rendered, through a crop of the camera (the same rays as
  // the full view's pixels there): the detector looks at the object's cluster alone, and its
  // features at most a few dozen pixels around it. On the full image, making the views took
  // half of a simulated occlusion's 65 ms; on the crop the whole occlusion takes 25 ms.
  const int margin = std::max(48, (3 * std::max(onImage.width, onImage.height)) / 4);
  const cv::Rect roi = cv::Rect(onImage.x - margin, onImage.y - margin, onImage.width + 2 * margin,
                                onImage.height + 2 * margin) &
                       image;
  CameraIntrinsics camera = stage.camera;
  camera.cx -= roi.x;
  camera.cy -= roi.y;
  camera.width = roi.width;
  camera.height = roi.height;

  RenderOptions options;
  options.depth = options.instanceId = options.normals = options.color = true;
  options.threads = 1;  // the samples themselves run in parallel
  for (int attempt = 0; attempt < kPlacementTries; ++attempt) {
    const Occluder& o =
        stage.occluders[std::size_t(rng.uniformInt(0, int(stage.occluders.size()) - 1))];
    // Stood on the table between the object and the camera, touching to well apart, and across
    // from hiding one edge to hiding the middle.
    const double reach = radius + o.radius;
    const Eigen::Vector2d at = target.head<2>() + towards * reach * rng.uniform(1.0, 2.5) +
                               side * reach * rng.uniform(-0.9, 0.9);
    const Eigen::Isometry3d occluderToObject =
        Eigen::Translation3d(at.x(), at.y(), base) *
        Eigen::AngleAxisd(rng.uniform(0, 2 * kPi), Eigen::Vector3d::UnitZ());
    const RenderOutput clean =
        stage.renderer.render(camera,
                              {RenderInstance{s.mesh, objectToCamera},
                               RenderInstance{o.mesh, objectToCamera * occluderToObject},
                               RenderInstance{stage.table, objectToCamera * tableToObject}},
                              options);
    const int visible = cv::countNonZero(clean.instanceId == 0);
    const double fraction = double(visible) / double(alone);
    if (fraction < p.minVisible) continue;

    const cv::Mat depth = synth::simulateDepth(clean, camera, stage.sensor, rng);
    const Eigen::Vector3d light = Eigen::Vector3d(rng.uniform(-0.5, 0.5), -0.8, -1.0).normalized();
    DetectionView view;
    view.camera = camera;
    view.color = synth::shadeColor(clean, light, stage.sensor, rng.uniform(0.8, 1.2),
                                   cv::Vec3b(52, 45, 40), true, rng);
    view.cloud = cloudFromDepth(depth, camera);
    view.gravity = objectToCamera.linear() * Eigen::Vector3d(0, 0, -1);
    // The table it stands on, as segmentation would give it at test time (RANSAC then also
    // draws poses resting on it), and the cluster made as segmentation makes one: its height
    // above the table, which the resting fits compare with the objects', included.
    const Eigen::Vector3d up = objectToCamera.linear() * Eigen::Vector3d::UnitZ();
    Eigen::Vector4d plane;
    plane << up, -up.dot(objectToCamera * Eigen::Vector3d(target.x(), target.y(), base));
    std::vector<int> pixels;
    for (int y = 0; y < depth.rows; ++y) {
      const int* id = clean.instanceId.ptr<int>(y);
      const float* d = depth.ptr<float>(y);
      for (int x = 0; x < depth.cols; ++x)
        if (id[x] == 0 && d[x] > 0) pixels.push_back(y * depth.cols + x);
    }
    const Cluster cluster = makeCluster(view, plane, std::move(pixels));
    if (cluster.pixels.empty()) continue;
    out.visibleFraction = std::min(1.0, fraction);
    timing.render += secondsSince(start);
    const auto detectStart = std::chrono::steady_clock::now();
    out.cluster =
        detector.detectCluster(view, cluster, imageMetafeatures(view.color), timing.stages, cancel,
                               Detector::Refine::No, Detector::Turned::No);
    timing.detect += secondsSince(detectStart);
    return true;
  }
  timing.render += secondsSince(start);
  return false;
}

}  // namespace

int OcclusionSample::truth() const {
  for (std::size_t i = 0; i < cluster.candidates.size(); ++i)
    if (cluster.candidates[i].objectId == objectId) return int(i);
  return -1;
}

OcclusionRun simulateOcclusions(const Dataset& dataset, const Detector& detector,
                                const OcclusionParams& params, ProgressSink& progress,
                                int threads) {
  return simulateOcclusions([&](int id) { return dataset.mesh(id); }, detector, params, progress,
                            threads);
}

OcclusionRun simulateOcclusions(const MeshOf& meshOf, const Detector& detector,
                                const OcclusionParams& params, ProgressSink& progress,
                                int threads) {
  const auto start = std::chrono::steady_clock::now();
  OcclusionRun run;
  auto stage = std::make_unique<Stage>();
  const ModelSet& models = detector.models();
  for (std::size_t i = 0; i < models.objects.size(); ++i) {
    const TrainedObject& t = models.objects[i];
    const std::string what = "object " + std::to_string(t.objectId) + " (" + t.name + ")";
    std::shared_ptr<const Mesh> mesh;
    try {
      mesh = meshOf(t.objectId);
    } catch (const Error&) {
    }
    if (!mesh || !hasColour(*mesh)) {
      run.notes.push_back(what + " has no coloured mesh to render occlusions of: left out");
      continue;
    }
    Subject s;
    s.trained = i;
    s.bounds =
        Eigen::AlignedBox3d(mesh->minCorner().cast<double>(), mesh->maxCorner().cast<double>());
    s.mesh = stage->renderer.addMesh(mesh);
    s.poses = synth::trainingViewPoses(params.viewsPerObject, s.bounds.center(), 1.0);
    stage->subjects.push_back(std::move(s));
  }
  if (stage->subjects.empty())
    throw Error("no trained object has a coloured mesh to simulate occlusions with");

  SynthOptions occluderOptions;
  occluderOptions.seed = kOccluderSeed + params.seed;
  occluderOptions.objects = std::max(1, params.occluders);
  occluderOptions.imposters = 0;
  for (const synth::ObjectSpec& spec :
       synth::buildCatalogue(occluderOptions, synth::PhotoLibrary())) {
    progress.throwIfCancelled();
    stage->occluders.push_back(
        {stage->renderer.addMesh(spec.mesh), 0.5 * std::max(spec.width, spec.depth)});
  }
  {
    auto table = std::make_shared<Mesh>(synth::makeTableMesh(1.5));
    synth::Rng rng(params.seed);
    table->texture = synth::makeTableTexture(rng, 512);
    stage->table = stage->renderer.addMesh(std::move(table));
  }

  const int perObject = params.viewsPerObject * params.occlusionsPerView;
  const std::size_t total = stage->subjects.size() * std::size_t(perObject);
  std::vector<OcclusionSample> samples(total);
  std::vector<char> made(total, 0);
  std::vector<Timing> timings(total);
  std::atomic<int> done{0};
  std::mutex reportMutex;
  progress.report(0.0, "simulating occlusions");
  parallelFor(
      0, total,
      [&](std::size_t k) {
        progress.throwIfCancelled();
        const Subject& s = stage->subjects[k / std::size_t(perObject)];
        const int inObject = int(k % std::size_t(perObject));
        synth::Rng rng(params.seed * 0x9E3779B97F4A7C15ull + k);
        OcclusionSample& out = samples[k];
        out.objectId = models.objects[s.trained].objectId;
        made[k] = simulate(*stage, detector, s, inObject / params.occlusionsPerView, params, rng,
                           out, timings[k], &progress);
        const int n = ++done;
        std::lock_guard<std::mutex> lock(reportMutex);
        progress.report(double(n) / double(total), "simulated occlusion " + std::to_string(n) +
                                                       " of " + std::to_string(total));
      },
      threads);
  for (std::size_t k = 0; k < total; ++k) {
    if (made[k]) run.samples.push_back(std::move(samples[k]));
    run.renderSeconds += timings[k].render;
    run.detectSeconds += timings[k].detect;
    run.stages.features += timings[k].stages.features;
    run.stages.pose += timings[k].stages.pose;
    run.stages.restingFits += timings[k].stages.restingFits;
    run.stages.verification += timings[k].stages.verification;
  }
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return run;
}

std::vector<BlendExample> blendExamples(BlendMethod m,
                                        const std::vector<OcclusionSample>& samples) {
  std::vector<BlendExample> out;
  out.reserve(samples.size());
  for (const OcclusionSample& s : samples) {
    BlendExample e;
    e.truth = s.truth();
    for (const CandidateResult& c : s.cluster.candidates)
      e.candidates.push_back(blendFeatures(m, c, s.cluster.features));
    out.push_back(std::move(e));
  }
  return out;
}

}  // namespace gts::detect
