#include "gts/ui/evaluation_controller.h"

#include <QAction>
#include <QMenu>
#include <algorithm>
#include <filesystem>
#include <opencv2/imgproc.hpp>
#include <set>

#include "gts/annotate/document.h"
#include "gts/dataset/dataset.h"
#include "gts/dataset/hypothesis.h"
#include "gts/detect/blend.h"
#include "gts/detect/breakdown.h"
#include "gts/detect/params.h"
#include "gts/eval/method_evaluation.h"
#include "gts/ui/detection_controller.h"
#include "gts/ui/evaluation_dashboard.h"
#include "gts/ui/evaluation_report.h"
#include "gts/ui/failure_browser.h"
#include "gts/ui/job_manager.h"
#include "gts/ui/navigation_controller.h"
#include "gts/ui/view_bundle.h"
#include "gts/ui/window_context.h"
#include "menu_action.h"
#include "run_in_background.h"

namespace gts::ui {

namespace {

using Truth = std::vector<std::vector<std::vector<GtInstance>>>;

constexpr int kThumbWidth = 96, kThumbHeight = 72;
// Thumbnails read views: beyond this many failures the rest are listed without one.
constexpr std::size_t kMaxThumbnails = 3000;

// The crop of `view` around a model with `bounds` at `pose`, scaled into a thumbnail.
QImage thumbnailOf(const View& view, const Eigen::AlignedBox3d& bounds,
                   const Eigen::Isometry3d& pose) {
  if (view.color.empty()) return {};
  double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d p = pose * bounds.corner(Eigen::AlignedBox3d::CornerType(c));
    if (p.z() <= 1e-3) return {};
    const Eigen::Vector2d uv = view.intrinsics.project(p);
    x0 = std::min(x0, uv.x());
    y0 = std::min(y0, uv.y());
    x1 = std::max(x1, uv.x());
    y1 = std::max(y1, uv.y());
  }
  const cv::Rect image(0, 0, view.color.cols, view.color.rows);
  const int pad = 8;
  cv::Rect box(int(x0) - pad, int(y0) - pad, int(x1 - x0) + 2 * pad, int(y1 - y0) + 2 * pad);
  box &= image;
  if (box.width < 4 || box.height < 4) return {};
  cv::Mat rgb;
  cv::cvtColor(view.color(box), rgb, cv::COLOR_BGR2RGB);
  const QImage crop(rgb.data, rgb.cols, rgb.rows, int(rgb.step), QImage::Format_RGB888);
  return crop.scaled(kThumbWidth, kThumbHeight, Qt::KeepAspectRatio, Qt::SmoothTransformation);
}

// The thumbnails of every failure (of any label set), one view read at a time.
void addThumbnails(const Dataset& dataset, const HypothesisSet& hypotheses, const Truth& truth,
                   EvaluationReport& report, Job& job) {
  std::map<std::pair<std::size_t, std::size_t>, std::vector<const Failure*>> byView;
  std::set<EvaluationReport::ThumbKey> seen;
  for (const auto& list : report.failures)
    for (const Failure& f : list)
      if (seen.size() < kMaxThumbnails && seen.insert(EvaluationReport::keyOf(f)).second)
        byView[{f.sceneIndex, f.viewIndex}].push_back(&f);
  std::map<int, std::optional<Eigen::AlignedBox3d>> bounds;
  auto boundsOf = [&](int id) -> const std::optional<Eigen::AlignedBox3d>& {
    auto it = bounds.find(id);
    if (it == bounds.end()) {
      std::optional<Eigen::AlignedBox3d> b;
      try {
        if (const auto mesh = dataset.mesh(id); mesh && !mesh->vertices.empty())
          b = Eigen::AlignedBox3d(mesh->minCorner().cast<double>(),
                                  mesh->maxCorner().cast<double>());
      } catch (const Error&) {
      }
      it = bounds.emplace(id, b).first;
    }
    return it->second;
  };
  std::size_t done = 0;
  for (const auto& [where, failures] : byView) {
    job.throwIfCancelled();
    job.report(0.8 + 0.2 * double(done++) / double(byView.size()), "thumbnails of the failures");
    std::shared_ptr<const View> view;
    try {
      view = dataset.view(where.first, where.second, Dataset::CacheUse::Peek);
    } catch (const Error&) {
      continue;  // a view that cannot be read is listed without thumbnails
    }
    for (const Failure* f : failures) {
      const auto& box = boundsOf(f->objectId);
      if (!box) continue;
      Eigen::Isometry3d pose;
      if (f->kind == Failure::Kind::FalsePositive) {
        const auto& hyps = hypotheses.forView(f->sceneId, f->viewId);
        if (f->index < 0 || f->index >= int(hyps.size())) continue;
        pose = hyps[std::size_t(f->index)].pose;
      } else {
        const auto& instances = truth[f->sceneIndex][f->viewIndex];
        if (f->index < 0 || f->index >= int(instances.size())) continue;
        pose = instances[std::size_t(f->index)].pose;
      }
      const QImage thumb = thumbnailOf(*view, *box, pose);
      if (!thumb.isNull()) report.thumbnails[EvaluationReport::keyOf(*f)] = thumb;
    }
  }
}

}  // namespace

EvaluationController::EvaluationController(WindowContext& context, DetectionController& detection,
                                           NavigationController& navigation,
                                           EvaluationDashboard* dashboard, FailureBrowser* failures,
                                           QObject* parent)
    : QObject(parent),
      context_(context),
      detection_(detection),
      navigation_(navigation),
      dashboard_(dashboard),
      failures_(failures) {
  connect(failures_, &FailureBrowser::failureSelected, this, [this](const Failure& f) {
    const AnnotationDocument* document = context_.openDocument();
    if (!document) return;
    const auto shown = context_.currentBundle();
    const bool isShown =
        shown && shown->view->sceneId == f.sceneId && shown->view->viewId == f.viewId;
    if (f.kind == Failure::Kind::FalseNegative) {
      if (isShown) {
        context_.selectInstance(f.index);
        return;
      }
      const auto keys = document->keys(f.sceneIndex, f.viewIndex);
      if (f.index >= 0 && f.index < int(keys.size()))
        context_.selectWhenShown(keys[std::size_t(f.index)], false);
    } else {
      context_.selectHypothesisWhenShown(f.sceneId, f.viewId, f.index);
      if (isShown) return;  // selected at once
    }
    navigation_.showView(int(f.sceneIndex), int(f.viewIndex));
  });
}

void EvaluationController::addActions(QMenu* menu) {
  evaluateAction_ = addMenuAction(menu, "actionEvaluateMethods", "&Evaluate methods and failures",
                                  QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_E));
  evaluateAction_->setStatusTip(
      "The three methods on the loaded run with leave-one-out thresholds, pose errors, and every "
      "failure of the loaded results (Evaluation and Failures docks)");
  connect(evaluateAction_, &QAction::triggered, this, &EvaluationController::evaluate);
}

void EvaluationController::evaluate() {
  const quint64 request = ++request_;
  const std::shared_ptr<Dataset> dataset = context_.openDatasetPtr();
  const AnnotationDocument* document = context_.openDocument();
  const auto hypotheses = context_.loadedHypotheses();
  if (!dataset || !document || !hypotheses) {
    const QString why = dataset ? "Run the detector or import results first (Detection menu)."
                                : "Open a dataset and run the detector first.";
    dashboard_->clear(why);
    failures_->clear(why);
    Q_EMIT evaluationFailed(why);
    return;
  }
  // The corrected ground truth, taken on the GUI thread (the document's) and handed over.
  auto truth = std::make_shared<Truth>();
  for (std::size_t s = 0; s < dataset->scenes().size(); ++s) {
    truth->emplace_back();
    for (std::size_t v = 0; v < dataset->scenes()[s].views.size(); ++v)
      truth->back().push_back(document->instances(s, v));
  }
  const auto run = detection_.currentRun();
  const double threshold = context_.scoreThreshold();
  const JobPtr job = context_.jobManager().start(JobKind::Evaluate, "Evaluating", true);
  if (!job) return;
  dashboard_->clear("Evaluating…");
  failures_->clear("Evaluating…");
  runJob<EvaluationReport>(
      this, &context_.jobManager(), job,
      [dataset, truth, run, hypotheses, threshold](Job& job) {
        auto report = std::make_shared<EvaluationReport>();
        for (const ObjectModel& m : dataset->models())
          report->objectNames[m.id] = QString::fromStdString(m.name);
        const InstancesOf instancesOf = [&](std::size_t s, std::size_t v) {
          return (*truth)[s][v];
        };
        MatchOptions match;
        match.modelCentres = modelCentresOf(*dataset);
        if (run) {
          MethodEvaluationOptions options;
          options.match = match;
          if (!run->paramsJson.empty())
            options.rules = detect::storedRunParams(run->paramsJson, "the run").rules;
          std::optional<detect::BlenderSet> blenders;
          const auto file = detect::blenderFileOf(run->models);
          std::error_code ec;
          if (!run->models.empty() && std::filesystem::exists(file, ec))
            blenders = detect::readBlenderSet(file);
          else
            report->methodsNote =
                "No blender beside the run's models (train one with "
                "gtstudio-cli train --blender): only the rules are evaluated.";
          SubProgress methodsPart(job, 0.0, 0.4);
          report->methods = evaluateMethods(*dataset, instancesOf, *run,
                                            blenders ? &*blenders : nullptr, options, methodsPart);
          // A run the global verification decided: its own decisions too, beside the methods
          // the stored scores decide again.
          if (std::any_of(run->views.begin(), run->views.end(),
                          [](const auto& v) { return v.second->verification.ran; })) {
            NullProgress quiet;
            for (MethodLabelResult& r :
                 evaluateAsDetected(*dataset, instancesOf, *run, options, quiet))
              report->methods.push_back(std::move(r));
          }
          const double rows = double(std::max<std::ptrdiff_t>(
              1, std::count_if(report->methods.begin(), report->methods.end(),
                               [](const auto& r) { return r.labels == LabelSet::Original; })));
          int k = 0;
          for (const MethodLabelResult& r : report->methods) {
            if (r.labels != LabelSet::Original) continue;
            SubProgress part(job, 0.4 + 0.5 * k / rows, 0.4 + 0.5 * (k + 1) / rows);
            ++k;
            NullProgress quiet;
            const Evaluation e =
                gts::evaluate(*dataset, instancesOf, r.hypotheses, options.match,
                              LabelSet::Original, quiet, ViewScope::ViewsWithHypotheses);
            report->poses.push_back(
                {r.method, r.variant, poseAccuracy(*dataset, instancesOf, r.hypotheses, e, part)});
          }
        } else {
          report->methodsNote =
              "The loaded results are imported, without the detector's breakdown: the methods "
              "cannot be compared on them (run the detector). Their failures are listed.";
        }
        // The loaded results as the window scores them: their threshold, every label set.
        match.minScore = threshold;
        NullProgress quiet;
        for (int l = 0; l < kLabelSets; ++l) {
          job.throwIfCancelled();
          const Evaluation e = gts::evaluate(*dataset, instancesOf, *hypotheses, match, LabelSet(l),
                                             quiet, ViewScope::ViewsWithHypotheses);
          report->failures[std::size_t(l)] = listFailures(*dataset, instancesOf, *hypotheses, e);
          report->confusion[std::size_t(l)] =
              confusionMatrix(*dataset, instancesOf, *hypotheses, e);
          report->visibility[std::size_t(l)] = visibilityHistogram(instancesOf, e);
        }
        addThumbnails(*dataset, *hypotheses, *truth, *report, job);
        return report;
      },
      [this, request](const Outcome<EvaluationReport>& outcome) {
        if (request != request_) return;
        if (!outcome.value) {
          const QString why = outcome.error.startsWith("cancelled")
                                  ? QString("The evaluation was cancelled.")
                                  : "The evaluation failed: " + outcome.error;
          dashboard_->clear(why);
          failures_->clear(why);
          if (!outcome.error.startsWith("cancelled")) context_.reportError(why);
          Q_EMIT evaluationFailed(why);
          return;
        }
        report_ = outcome.value;
        dashboard_->setReport(report_);
        failures_->setReport(report_);
        Q_EMIT evaluated();
      });
}

}  // namespace gts::ui
