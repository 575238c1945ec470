#pragma once
// File → Export: the corrected ground truth (Willow / Willow-Vis / Willow-20 and BOP with a
// change summary) or the dataset as it is in one other layout, as a background job with its own
// progress and Cancel. The source dataset is never written.
#include <QObject>
#include <QString>
#include <memory>

class QAction;
class QWidget;

namespace gts::ui {

class Job;
class WindowContext;

class ExportController : public QObject {
  Q_OBJECT
 public:
  // `dialogParent`: the window the export dialog belongs to.
  ExportController(WindowContext& context, QWidget* dialogParent);
  QAction* exportAction() const { return exportAction_; }  // File → Export… (Ctrl+E)

  // The dataset as it is, in `format` ("bop" or "willow"), into `folder`.
  void exportDataset(const QString& format, const QString& folder, bool force);
  // The corrected label sets (willow/, willow-vis/, willow-20/ and/or bop/) into `folder`.
  void exportCorrected(const QString& folder, bool willow, bool bop, bool force);
  void showDialog();

 Q_SIGNALS:
  void exported(const QString& folder);
  void exportFailed(const QString& message);

 private:
  // Starts the export job; nullptr, with the reason reported, when `refusal` is set or a
  // running job refuses it (JobManager's rules).
  std::shared_ptr<Job> begin(const QString& refusal, const QString& what);

  WindowContext& context_;
  QWidget* dialogParent_;
  QAction* exportAction_;
};

}  // namespace gts::ui
