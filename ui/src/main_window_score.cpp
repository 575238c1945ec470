// Main window: the Scores dock. After every change of labels, hypotheses or threshold the
// loaded hypotheses are scored again against the corrected ground truth under the three label
// sets, off the GUI thread; a result for an older state is dropped.
#include <QTimer>

#include "gts/annotate/document.h"
#include "gts/dataset/dataset.h"
#include "gts/dataset/hypothesis.h"
#include "gts/eval/evaluate.h"
#include "gts/ui/main_window.h"
#include "gts/ui/score_panel.h"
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

void MainWindow::scheduleRescore() {
  ++scoreRequest_;  // whatever is being scored now is out of date
  // Edits come in bursts (a batch, undo after undo): score once they pause.
  if (!scoreTimer_) {
    scoreTimer_ = new QTimer(this);
    scoreTimer_->setSingleShot(true);
    scoreTimer_->setInterval(250);
    connect(scoreTimer_, &QTimer::timeout, this, &MainWindow::rescore);
  }
  scoreTimer_->start();
}

void MainWindow::rescore() {
  const quint64 request = ++scoreRequest_;
  if (!hypotheses_ || !document_ || !dataset_) {
    scores_->clearScores(dataset_ ? "Import detection results (Detection → Import results) to "
                                    "score them against the corrected labels."
                                  : "Open a dataset and import detection results.");
    return;
  }
  // The document belongs to the GUI thread: the corrected ground truth of every view is taken
  // here (cheap: annotations are cached) and handed over by value.
  auto truth = std::make_shared<std::vector<std::vector<std::vector<GtInstance>>>>();
  for (std::size_t s = 0; s < dataset_->scenes().size(); ++s) {
    truth->emplace_back();
    for (std::size_t v = 0; v < dataset_->scenes()[s].views.size(); ++v)
      truth->back().push_back(document_->instances(s, v));
  }
  scores_->setPending();
  MatchOptions options;
  options.minScore = scoreThreshold_;
  auto dataset = dataset_;
  auto hypotheses = hypotheses_;
  const int edits = int(document_->changeLog().size());
  const int hypothesisCount = int(hypotheses_->size());
  const JobPtr job = jobs_->start(JobKind::Score, "Scoring the detections", false);
  runJob<Scores>(
      this, jobs_, job,
      [dataset, hypotheses, truth, options](Job&) {
        auto out = std::make_shared<Scores>();
        const InstancesOf instancesOf = [&](std::size_t s, std::size_t v) {
          return (*truth)[s][v];
        };
        NullProgress quiet;
        int row = 0;
        for (LabelSet set : {LabelSet::Original, LabelSet::Vis, LabelSet::Twenty}) {
          const Evaluation e = evaluate(*dataset, instancesOf, *hypotheses, options, set, quiet);
          out->totals[row++] = e.total;
          out->views = int(e.views.size());
          out->unknownViews = e.unknownViews.size();
        }
        return out;
      },
      [this, request, edits, hypothesisCount](const Outcome<Scores>& result) {
        if (request != scoreRequest_) return;  // the labels changed again meanwhile
        if (!result.value) {
          scores_->clearScores("Scoring failed: " + result.error);
          return;
        }
        QString summary = QString(
                              "%1 hypotheses over %2 views; corrected labels (%3 logged "
                              "changes)")
                              .arg(hypothesisCount)
                              .arg(result.value->views)
                              .arg(edits);
        if (scoreThreshold_ > -1e299)
          summary += QString("; score threshold %1").arg(generalText(scoreThreshold_, 6));
        if (result.value->unknownViews > 0)
          summary += QString("; %1 result views are not in the dataset and were not scored")
                         .arg(result.value->unknownViews);
        scores_->setScores(result.value->totals, summary);
        Q_EMIT rescored();
      });
}

}  // namespace gts::ui
