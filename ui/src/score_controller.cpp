#include "gts/ui/score_controller.h"

#include <QTimer>

#include "gts/annotate/document.h"
#include "gts/dataset/dataset.h"
#include "gts/dataset/hypothesis.h"
#include "gts/eval/evaluate.h"
#include "gts/ui/job_manager.h"
#include "gts/ui/score_panel.h"
#include "gts/ui/window_context.h"
#include "number_text.h"
#include "run_in_background.h"

namespace gts::ui {

namespace {
struct Scores {
  std::array<Counts, ScorePanel::kRows> totals;
  int views = 0;
  std::size_t unknownViews = 0;
};
}  // namespace

ScoreController::ScoreController(WindowContext& context, ScorePanel* panel, QObject* parent)
    : QObject(parent), context_(context), panel_(panel), timer_(new QTimer(this)) {
  timer_->setSingleShot(true);
  timer_->setInterval(250);
  connect(timer_, &QTimer::timeout, this, &ScoreController::rescore);
  connect(panel_, &ScorePanel::rescoreRequested, this, &ScoreController::rescore);
}

void ScoreController::schedule() {
  ++request_;  // whatever is being scored now is out of date
  timer_->start();
}

void ScoreController::rescore() {
  const quint64 request = ++request_;
  const std::shared_ptr<Dataset> dataset = context_.openDatasetPtr();
  const AnnotationDocument* document = context_.openDocument();
  auto hypotheses = context_.loadedHypotheses();
  if (!hypotheses || !document || !dataset) {
    panel_->clearScores(dataset ? "Run the detector or import results (Detection menu) to "
                                  "score them against the corrected labels."
                                : "Open a dataset, then run the detector or import results.");
    return;
  }
  // The document belongs to the GUI thread: the corrected ground truth of every view is taken
  // here (cheap: annotations are cached) and handed over by value.
  auto truth = std::make_shared<std::vector<std::vector<std::vector<GtInstance>>>>();
  for (std::size_t s = 0; s < dataset->scenes().size(); ++s) {
    truth->emplace_back();
    for (std::size_t v = 0; v < dataset->scenes()[s].views.size(); ++v)
      truth->back().push_back(document->instances(s, v));
  }
  panel_->setPending();
  MatchOptions options;
  options.minScore = context_.scoreThreshold();
  // Actions, not entries: one pose edit over a scene's views is one edit (of several entries).
  const int edits = int(document->changeLog().actionCount());
  const int hypothesisCount = int(hypotheses->size());
  // Only the views the results cover count (the built-in detector's: where it ran, found
  // something or not; an imported file's: the images it has rows for), as `gtstudio-cli score`
  // does: results on one scene must not miss every object of the others.
  const ViewScope scope = ViewScope::ViewsWithHypotheses;
  const int datasetViews = int(dataset->viewCount());
  const JobPtr job = context_.jobManager().start(JobKind::Score, "Scoring the detections", false);
  runJob<Scores>(
      this, &context_.jobManager(), job,
      [dataset, hypotheses, truth, options, scope](Job&) {
        auto out = std::make_shared<Scores>();
        const InstancesOf instancesOf = [&](std::size_t s, std::size_t v) {
          return (*truth)[s][v];
        };
        NullProgress quiet;
        int row = 0;
        for (LabelSet set : {LabelSet::Original, LabelSet::Vis, LabelSet::Twenty}) {
          const Evaluation e =
              evaluate(*dataset, instancesOf, *hypotheses, options, set, quiet, scope);
          out->totals[row++] = e.total;
          out->views = int(e.views.size());
          out->unknownViews = e.unknownViews.size();
        }
        return out;
      },
      [this, request, edits, hypothesisCount, options,
       datasetViews](const Outcome<Scores>& result) {
        if (request != request_) return;  // the labels changed again meanwhile
        if (!result.value) {
          panel_->clearScores("Scoring failed: " + result.error);
          return;
        }
        auto plural = [](int n) { return n == 1 ? QString() : QString("s"); };
        const int views = result.value->views;
        QString summary = QString(
                              "%1 hypothes%2 over %3 of %4 view%5 (the views the results cover); "
                              "corrected labels (%6 logged edit%7)")
                              .arg(hypothesisCount)
                              .arg(hypothesisCount == 1 ? "is" : "es")
                              .arg(views)
                              .arg(datasetViews)
                              .arg(plural(datasetViews))
                              .arg(edits)
                              .arg(plural(edits));
        if (options.minScore > -1e299)
          summary += QString("; score threshold %1").arg(generalText(options.minScore, 6));
        if (result.value->unknownViews > 0)
          summary += QString("; %1 result views are not in the dataset and were not scored")
                         .arg(result.value->unknownViews);
        panel_->setScores(result.value->totals, summary);
        Q_EMIT rescored();
      });
}

}  // namespace gts::ui
