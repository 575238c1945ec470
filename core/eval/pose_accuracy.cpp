#include "gts/eval/pose_accuracy.h"

#include <algorithm>
#include <map>
#include <mutex>
#include <set>

#include "gts/common/error.h"
#include "gts/common/numbers.h"
#include "gts/common/parallel.h"
#include "gts/eval/pose_error.h"
#include "gts/render/renderer.h"

namespace gts {

namespace {

// ADD-S, MSSD and MSPD cost (points x symmetries): an evenly strided subset of the vertices
// measures a pose as well as all of a 100k-vertex scan (BOP evaluates on reduced models too).
constexpr std::size_t kMaxPoints = 1000;
constexpr double kVsdDelta = 0.015;
constexpr double kVsdTau2018 = 0.020;

std::vector<double> steps(double first, double step, int count) {
  std::vector<double> v;
  for (int i = 0; i < count; ++i)
    v.push_back(first + step * i);
  return v;
}

struct ObjectData {
  int mesh = -1;  // renderer handle, -1: no usable mesh
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Isometry3d> symmetries;
  double diameter = 0;
};

struct Job {
  std::size_t scene = 0, view = 0;
  int sceneId = 0, viewId = 0;
  std::vector<TruePositivePose> poses;  // errors to fill
  std::vector<Eigen::Isometry3d> est, gt;
};

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v)
    s += x;
  return v.empty() ? 0.0 : s / double(v.size());
}

}  // namespace

double median(std::vector<double> values) {
  if (values.empty()) return 0;
  const std::size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + std::ptrdiff_t(mid), values.end());
  double m = values[mid];
  if (values.size() % 2 == 0) {
    const double below = *std::max_element(values.begin(), values.begin() + std::ptrdiff_t(mid));
    m = 0.5 * (m + below);
  }
  return m;
}

PoseAccuracy poseAccuracy(const Dataset& dataset, const InstancesOf& instancesOf,
                          const HypothesisSet& hypotheses, const Evaluation& evaluation,
                          ProgressSink& progress) {
  PoseAccuracy acc;
  acc.mssdThresholds = steps(0.05, 0.05, 10);
  acc.vsdTaus = steps(0.05, 0.05, 10);
  acc.vsdThresholds = steps(0.05, 0.05, 10);
  acc.targets = evaluation.total.truePositives + evaluation.total.falseNegatives;

  Renderer renderer;
  std::map<int, ObjectData> objects;
  std::set<int> missing;
  auto objectData = [&](int id) -> const ObjectData& {
    auto it = objects.find(id);
    if (it != objects.end()) return it->second;
    ObjectData d;
    std::shared_ptr<const Mesh> mesh;
    try {
      mesh = dataset.mesh(id);
    } catch (const Error&) {
    }
    if (mesh && !mesh->vertices.empty() && !mesh->triangles.empty()) {
      d.mesh = renderer.addMesh(mesh);
      const std::size_t stride = std::max<std::size_t>(1, mesh->vertices.size() / kMaxPoints);
      for (std::size_t i = 0; i < mesh->vertices.size(); i += stride)
        d.points.push_back(mesh->vertices[i].cast<double>());
      const ObjectModel* model = dataset.model(id);
      d.diameter = model && model->diameter > 0 ? model->diameter : mesh->diameter();
      d.symmetries =
          model ? symmetryTransformations(model->discreteSymmetries, model->continuousSymmetries)
                : symmetryTransformations({}, {});
    }
    return objects.emplace(id, std::move(d)).first->second;
  };

  // What each view needs, gathered here: instancesOf is called from this thread only.
  std::vector<Job> jobs;
  for (const ViewEvaluation& v : evaluation.views) {
    Job job{v.sceneIndex, v.viewIndex, v.sceneId, v.viewId, {}, {}, {}};
    const std::vector<Hypothesis>& hyps = hypotheses.forView(v.sceneId, v.viewId);
    std::vector<GtInstance> instances;
    bool read = false;
    for (std::size_t h = 0; h < v.match.hypotheses.size(); ++h) {
      const HypothesisMatch& m = v.match.hypotheses[h];
      if (m.status != HypothesisStatus::TruePositive || m.matchedGt < 0) continue;
      if (!read) {
        instances = instancesOf(v.sceneIndex, v.viewIndex);
        read = true;
      }
      const Hypothesis& hyp = hyps[h];
      if (objectData(hyp.objectId).mesh < 0) {
        missing.insert(hyp.objectId);
        continue;
      }
      TruePositivePose p;
      p.sceneId = v.sceneId;
      p.viewId = v.viewId;
      p.objectId = hyp.objectId;
      p.instance = m.matchedGt;
      p.hypothesis = int(h);
      job.poses.push_back(p);
      job.est.push_back(hyp.pose);
      job.gt.push_back(instances[std::size_t(m.matchedGt)].pose);
    }
    if (!job.poses.empty()) jobs.push_back(std::move(job));
  }
  for (int id : missing)
    acc.notes.push_back("object " + std::to_string(id) +
                        " has no usable mesh: its true positives have no pose errors");

  std::mutex reportMutex;
  std::size_t done = 0;
  double width = 640;
  parallelFor(0, jobs.size(), [&](std::size_t j) {
    progress.throwIfCancelled();
    Job& job = jobs[j];
    const std::shared_ptr<const View> view = dataset.view(job.scene, job.view);
    const CameraIntrinsics& k = view->intrinsics;
    cv::Mat test = view->depth;
    if (test.empty() || test.type() != CV_32F)
      test = cv::Mat(k.height, k.width, CV_32F, cv::Scalar(0));
    RenderOptions options;
    options.instanceId = false;
    options.threads = 1;  // the views are in parallel
    std::vector<double> taus;
    for (std::size_t i = 0; i < job.poses.size(); ++i) {
      const ObjectData& o = objects.at(job.poses[i].objectId);
      const cv::Mat est = renderer.render(k, {RenderInstance{o.mesh, job.est[i]}}, options).depth;
      const cv::Mat gt = renderer.render(k, {RenderInstance{o.mesh, job.gt[i]}}, options).depth;
      taus = {kVsdTau2018};
      for (double t : acc.vsdTaus)
        taus.push_back(t * o.diameter);
      std::vector<double> vsd = vsdErrors(test, est, gt, k, kVsdDelta, taus);
      PoseErrors& e = job.poses[i].errors;
      e.diameter = o.diameter;
      e.translation = translationError(job.est[i], job.gt[i]);
      e.rotationDeg = rotationErrorDeg(job.est[i], job.gt[i]);
      e.add = addError(job.est[i], job.gt[i], o.points);
      e.adds = addsError(job.est[i], job.gt[i], o.points);
      e.mssd = mssdError(job.est[i], job.gt[i], o.points, o.symmetries);
      e.mspd = mspdError(job.est[i], job.gt[i], k, o.points, o.symmetries);
      e.vsd20 = vsd.front();
      e.vsd.assign(vsd.begin() + 1, vsd.end());
    }
    std::lock_guard<std::mutex> lock(reportMutex);
    width = k.width;
    ++done;
    progress.report(
        double(done) / double(jobs.size()),
        "pose errors of view " + std::to_string(done) + " of " + std::to_string(jobs.size()));
  });
  for (Job& job : jobs)
    for (TruePositivePose& p : job.poses)
      acc.truePositives.push_back(std::move(p));

  // Recall at each threshold: matched instances whose error is below it, of all counted ones.
  acc.mspdThresholds = steps(5, 5, 10);
  for (double& t : acc.mspdThresholds)
    t *= width / 640.0;
  const double targets = std::max(1, acc.targets);
  auto recall = [&](auto below) {
    int n = 0;
    for (const TruePositivePose& p : acc.truePositives)
      n += below(p.errors);
    return acc.targets > 0 ? n / targets : 0.0;
  };
  for (double t : acc.mssdThresholds)
    acc.mssdRecall.push_back(recall([t](const PoseErrors& e) { return e.mssd < t * e.diameter; }));
  for (double t : acc.mspdThresholds)
    acc.mspdRecall.push_back(recall([t](const PoseErrors& e) { return e.mspd < t; }));
  std::vector<double> vsdAll;
  for (std::size_t ti = 0; ti < acc.vsdTaus.size(); ++ti) {
    std::vector<double> row;
    for (double t : acc.vsdThresholds)
      row.push_back(recall([&](const PoseErrors& e) { return e.vsd[ti] < t; }));
    vsdAll.insert(vsdAll.end(), row.begin(), row.end());
    acc.vsdRecall.push_back(std::move(row));
  }
  acc.addRecall = recall([](const PoseErrors& e) { return e.add < 0.1 * e.diameter; });
  acc.addsRecall = recall([](const PoseErrors& e) { return e.adds < 0.1 * e.diameter; });
  acc.arMssd = mean(acc.mssdRecall);
  acc.arMspd = mean(acc.mspdRecall);
  acc.arVsd = mean(vsdAll);
  acc.ar = (acc.arMssd + acc.arMspd + acc.arVsd) / 3.0;
  return acc;
}

std::string poseAccuracyText(const PoseAccuracy& a) {
  auto medianOf = [&](auto get) {
    std::vector<double> v;
    for (const TruePositivePose& p : a.truePositives)
      v.push_back(get(p.errors));
    return median(std::move(v));
  };
  std::string s =
      "pose errors of " + std::to_string(a.truePositives.size()) +
      " true positives (medians): translation " +
      formatFixed(1e3 * medianOf([](const PoseErrors& e) { return e.translation; }), 1) +
      " mm, rotation " +
      formatFixed(medianOf([](const PoseErrors& e) { return e.rotationDeg; }), 1) + " deg, ADD " +
      formatFixed(1e3 * medianOf([](const PoseErrors& e) { return e.add; }), 1) + " mm, ADD-S " +
      formatFixed(1e3 * medianOf([](const PoseErrors& e) { return e.adds; }), 1) + " mm, MSSD " +
      formatFixed(1e3 * medianOf([](const PoseErrors& e) { return e.mssd; }), 1) + " mm, MSPD " +
      formatFixed(medianOf([](const PoseErrors& e) { return e.mspd; }), 1) + " px, VSD(20 mm) " +
      formatFixed(medianOf([](const PoseErrors& e) { return e.vsd20; }), 3) + "\n";
  s += "BOP 2019 average recall over " + std::to_string(a.targets) + " counted instances: AR " +
       formatFixed(a.ar, 3) + " (VSD " + formatFixed(a.arVsd, 3) + ", MSSD " +
       formatFixed(a.arMssd, 3) + ", MSPD " + formatFixed(a.arMspd, 3) + "); ADD < 0.1 d " +
       formatFixed(a.addRecall, 3) + ", ADD-S < 0.1 d " + formatFixed(a.addsRecall, 3) + "\n";
  for (const std::string& n : a.notes)
    s += "note: " + n + "\n";
  return s;
}

}  // namespace gts
