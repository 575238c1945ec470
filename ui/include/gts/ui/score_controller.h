#pragma once
// The Scores dock's figures: after every change of labels, hypotheses or threshold the loaded
// hypotheses are scored again against the corrected ground truth under the three label sets,
// as a background job; a result for an older state is dropped.
#include <QObject>

class QTimer;

namespace gts::ui {

class ScorePanel;
class WindowContext;

class ScoreController : public QObject {
  Q_OBJECT
 public:
  ScoreController(WindowContext& context, ScorePanel* panel, QObject* parent);
  // Scores again once edits pause (they come in bursts: a batch, undo after undo).
  void schedule();
  // Scores again now.
  void rescore();

 Q_SIGNALS:
  void rescored();

 private:
  WindowContext& context_;
  ScorePanel* panel_;
  QTimer* timer_;
  quint64 request_ = 0;  // the newest scoring asked for; older results are dropped
};

}  // namespace gts::ui
