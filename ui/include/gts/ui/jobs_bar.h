#pragma once
// The status bar's list of active jobs: one row per job the user can see (its name, its
// progress, and Cancel when it can be cancelled), each row its own job's, so one job ending
// never hides another's progress. Rows follow the manager; a timer on the GUI thread shows each
// job's newest progress ten times a second (the workers never touch a widget). A view load's
// row comes only once it has run Job::kQuietMs.
#include <QWidget>
#include <map>

#include "gts/ui/job_manager.h"

class QHBoxLayout;
class QProgressBar;
class QTimer;

namespace gts::ui {

class JobsBar : public QWidget {
  Q_OBJECT
 public:
  JobsBar(JobManager* jobs, QWidget* parent = nullptr);
  // The rows shown now, in start order: for tests and the window's status text.
  int rowCount() const { return int(rows_.size()); }
  QWidget* row(int index) const;

 private:
  void rebuild();
  void refresh();  // each row's newest progress
  void tick();     // the timer: rows due, or progress

  JobManager* jobs_;
  QHBoxLayout* layout_;
  QTimer* timer_;
  struct Row {
    JobPtr job;
    QWidget* widget;
    QProgressBar* bar;
  };
  std::vector<Row> rows_;
  bool waiting_ = false;
};

}  // namespace gts::ui
