#include "gts/ui/jobs_bar.h"

#include <QHBoxLayout>
#include <QLabel>
#include <QProgressBar>
#include <QPushButton>
#include <QTimer>
#include <algorithm>

namespace gts::ui {

JobsBar::JobsBar(JobManager* jobs, QWidget* parent)
    : QWidget(parent), jobs_(jobs), layout_(new QHBoxLayout(this)), timer_(new QTimer(this)) {
  setObjectName("JobsBar");
  layout_->setContentsMargins(0, 0, 0, 0);
  layout_->setSpacing(12);
  connect(jobs_, &JobManager::changed, this, &JobsBar::rebuild);
  connect(timer_, &QTimer::timeout, this, &JobsBar::tick);
  timer_->setInterval(100);
  setVisible(false);
}

QWidget* JobsBar::row(int index) const {
  return index >= 0 && index < int(rows_.size()) ? rows_[std::size_t(index)].widget : nullptr;
}

void JobsBar::rebuild() {
  // Rows of jobs that ended go; rows of running jobs stay as they are (no flicker); new jobs
  // get a row at the end.
  std::vector<Row> kept;
  for (Row& r : rows_) {
    if (jobs_->isCurrent(r.job))
      kept.push_back(r);
    else {
      r.widget->hide();  // at once: deleteLater only takes it away on the next event loop turn
      r.widget->deleteLater();
    }
  }
  rows_ = std::move(kept);
  bool waiting = false;  // a job whose row comes once it has run Job::kQuietMs
  for (const JobPtr& job : jobs_->active()) {
    if (!job->shown()) continue;
    if (job->rowDelayed() && job->ageMs() < Job::kQuietMs) {
      waiting = true;
      continue;
    }
    if (std::any_of(rows_.begin(), rows_.end(), [&](const Row& r) { return r.job == job; }))
      continue;
    auto* w = new QWidget(this);
    w->setObjectName("JobRow");
    auto* h = new QHBoxLayout(w);
    h->setContentsMargins(0, 0, 0, 0);
    // Long names (a folder path) are elided in the middle; the whole name is the tooltip.
    auto* label = new QLabel(w);
    label->setObjectName("JobName");
    label->setText(label->fontMetrics().elidedText(job->name(), Qt::ElideMiddle, 300));
    label->setToolTip(job->name());
    label->setAccessibleName(job->name());
    h->addWidget(label);
    auto* bar = new QProgressBar(w);
    bar->setObjectName("JobProgress");
    bar->setRange(0, 0);  // busy until the job reports
    bar->setMaximumWidth(140);
    h->addWidget(bar);
    if (job->cancellable()) {
      auto* cancel = new QPushButton("Cancel", w);
      cancel->setObjectName("JobCancel");
      cancel->setToolTip("Cancel " + job->name());
      std::weak_ptr<Job> weak = job;
      connect(cancel, &QPushButton::clicked, this, [this, weak, cancel] {
        if (auto j = weak.lock()) {
          jobs_->cancel(j);
          cancel->setEnabled(false);
          cancel->setText("Cancelling…");
        }
      });
      h->addWidget(cancel);
    }
    layout_->addWidget(w);
    w->show();  // now, not when the layout gets to it on the next event loop turn
    rows_.push_back({job, w, bar});
  }
  waiting_ = waiting;
  setVisible(!rows_.empty());
  if (rows_.empty() && !waiting)
    timer_->stop();
  else if (!timer_->isActive())
    timer_->start();
  refresh();
}

void JobsBar::tick() {
  if (waiting_)
    rebuild();  // gives a row to a job that has now run long enough
  else
    refresh();
}

void JobsBar::refresh() {
  for (const Row& r : rows_) {
    const Job::Progress p = r.job->progress();
    if (p.fraction < 0) continue;
    r.bar->setRange(0, 1000);
    r.bar->setValue(int(p.fraction * 1000));
    r.widget->setToolTip(QString::fromStdString(p.stage));
  }
}

}  // namespace gts::ui
