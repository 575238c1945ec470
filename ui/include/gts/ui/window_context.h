#pragma once
// What a controller of the main window may use of it: the dataset and the corrections open
// now, the job manager, and the status line. The window implements it; a controller sees no
// more of the window than this, so it can be read (and tested) on its own.
#include <QString>
#include <memory>

namespace gts {
class AnnotationDocument;
class Dataset;
class History;
class HypothesisSet;
namespace ui {

class JobManager;

class WindowContext {
 public:
  virtual ~WindowContext() = default;
  virtual std::shared_ptr<Dataset> openDatasetPtr() const = 0;  // null: none open
  // The corrections of the open dataset (GUI thread only); null when none is open.
  virtual AnnotationDocument* openDocument() const = 0;
  virtual History* history() const = 0;
  // Bumped on every edit, undo and redo: a result computed for an older revision is stale.
  virtual long revision() const = 0;
  // The detection results loaded (null: none) and the score below which they do not count.
  virtual std::shared_ptr<const HypothesisSet> loadedHypotheses() const = 0;
  virtual double scoreThreshold() const = 0;
  virtual JobManager& jobManager() const = 0;
  // An error for the user: the status line, and a dialog unless dialogs are off (tests).
  virtual void reportError(const QString& message) = 0;
  virtual void showStatus(const QString& message, int milliseconds) = 0;
};

}  // namespace ui
}  // namespace gts
