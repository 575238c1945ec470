#pragma once
// The Detection menu's results: detection results imported from a BOP CSV (as a background
// job), the score threshold below which hypotheses are dimmed and not counted, and clearing
// them. What it holds travels with the project (its files and threshold).
#include <QObject>
#include <QStringList>
#include <memory>

class QMenu;
class QWidget;

namespace gts {
class HypothesisSet;
namespace ui {

class WindowContext;

class DetectionController : public QObject {
  Q_OBJECT
 public:
  // `dialogParent`: the window the file and threshold dialogs belong to.
  DetectionController(WindowContext& context, QWidget* dialogParent);
  // Import results… (Ctrl+I), Score threshold…, Clear hypotheses.
  void addActions(QMenu* menu);

  void importResults(const QString& file);
  void setScoreThreshold(double minScore);
  void clear();  // no results, threshold kept (a new dataset)

  std::shared_ptr<const HypothesisSet> hypotheses() const { return hypotheses_; }
  const QStringList& resultFiles() const { return resultFiles_; }
  double scoreThreshold() const { return scoreThreshold_; }  // -1e300: none

 Q_SIGNALS:
  void hypothesesImported(int count);
  void importFailed(const QString& message);
  // The results or the threshold changed: the view and the scores are stale.
  void resultsChanged();

 private:
  WindowContext& context_;
  QWidget* dialogParent_;
  std::shared_ptr<const HypothesisSet> hypotheses_;
  QStringList resultFiles_;  // the results files loaded, for the project
  double scoreThreshold_ = -1e300;
};

}  // namespace ui
}  // namespace gts
