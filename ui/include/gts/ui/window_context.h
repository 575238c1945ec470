#pragma once
// What a controller of the main window may use of it: the dataset and the corrections open
// now, the job manager, and the status line. The window implements it; a controller sees no
// more of the window than this, so it can be read (and tested) on its own.
#include <QString>
#include <memory>
#include <optional>

#include <Eigen/Geometry>

#include "gts/annotate/keys.h"

class QAction;

namespace gts {
class AnnotationDocument;
class Dataset;
class History;
class HypothesisSet;
namespace ui {

class JobManager;
struct ViewBundle;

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
  // A passing message on the status line (0 ms: until the next one; an empty one clears it).
  virtual void showStatus(const QString& message, int milliseconds = 0) = 0;
  // Whether questions and errors may open dialogs (tests turn them off).
  virtual bool dialogsEnabled() const = 0;

  // The view shown (null while none is) and the instance selected in it (-1: none).
  virtual std::shared_ptr<const ViewBundle> currentBundle() const = 0;
  virtual int selectedInstance() const = 0;
  virtual int selectedHypothesis() const = 0;  // index into currentBundle()->hypotheses, or -1
  // Selects an instance of the view shown in every view and dock (-1: none).
  virtual void selectInstance(int index) = 0;
  // Selects `key` (and snaps it, with `snap`) once a view that holds it is shown.
  virtual void selectWhenShown(const InstanceKey& key, bool snap) = 0;
  // Selects hypothesis `setIndex` of view (sceneId, viewId) of the loaded results, with its
  // score breakdown in view, once that view is shown.
  virtual void selectHypothesisWhenShown(int sceneId, int viewId, int setIndex) = 0;
  virtual std::optional<InstanceKey> selectedKey() const = 0;
  virtual Eigen::Isometry3d selectedPose() const = 0;  // its pose in the document
  // Sets its pose as one undoable edit (every view of the scene); false when nothing changed.
  virtual bool setSelectedPose(const Eigen::Isometry3d& pose, const QString& why) = 0;
  // A pose key: active while the 3D or the 2D view has the focus.
  virtual void scopeToViews(QAction* action) = 0;
};

}  // namespace ui
}  // namespace gts
