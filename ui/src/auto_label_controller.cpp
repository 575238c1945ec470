#include "gts/ui/auto_label_controller.h"

#include <QAction>

#include "gts/annotate/commands.h"
#include "gts/annotate/document.h"
#include "gts/annotate/history.h"
#include "gts/common/error.h"
#include "gts/dataset/dataset.h"
#include "gts/render/renderer.h"
#include "gts/ui/job_manager.h"
#include "gts/ui/window_context.h"
#include "gts/visibility/dataset_visibility.h"
#include "run_in_background.h"

namespace gts::ui {

namespace {
struct DatasetLabels {
  std::vector<AutoLabel> labels;
  int computed = 0, needsReview = 0;
  std::vector<std::string> notes;
};
}  // namespace

AutoLabelController::AutoLabelController(WindowContext& context, QObject* parent)
    : QObject(parent), context_(context) {
  datasetAction_ = new QAction("Apply automatic labels to the &whole dataset", this);
  datasetAction_->setObjectName("actionAutoLabelDataset");
  datasetAction_->setShortcut(Qt::CTRL | Qt::SHIFT | Qt::Key_L);
  datasetAction_->setShortcutContext(Qt::ApplicationShortcut);
  connect(datasetAction_, &QAction::triggered, this, &AutoLabelController::labelDataset);
}

void AutoLabelController::labelDataset() {
  const std::shared_ptr<Dataset> dataset = context_.openDatasetPtr();
  AnnotationDocument* document = context_.openDocument();
  if (!dataset || !document) {
    context_.reportError("Open a dataset first");
    return;
  }
  QString refusal;
  const JobPtr job = context_.jobManager().start(
      JobKind::AutoLabel, "Computing the visibility of every instance", true, &refusal);
  if (!job) {
    context_.reportError("Cannot label now: " + refusal);
    return;
  }
  // The labels are computed for the document as it is now; a result for another document or
  // a later state (an edit moved a pose meanwhile) is dropped rather than applied stale.
  const AnnotationDocument* forDocument = document;
  const long forRevision = context_.revision();
  struct ViewTruth {
    std::size_t scene, view;
    std::vector<GtInstance> instances;
    std::vector<InstanceKey> keys;
  };
  auto truth = std::make_shared<std::vector<ViewTruth>>();
  for (std::size_t s = 0; s < dataset->scenes().size(); ++s)
    for (std::size_t v = 0; v < dataset->scenes()[s].views.size(); ++v)
      truth->push_back({s, v, document->instances(s, v), document->keys(s, v)});

  runJob<DatasetLabels>(
      this, &context_.jobManager(), job,
      [dataset, truth](Job& progress) {
        auto out = std::make_shared<DatasetLabels>();
        const DatasetVisibilityOptions options;  // occluder-aware rule, default policy
        Renderer renderer;
        const auto handles = addDatasetMeshes(*dataset, renderer, out->notes);
        for (std::size_t i = 0; i < truth->size(); ++i) {
          progress.throwIfCancelled();
          const ViewTruth& t = (*truth)[i];
          progress.report(double(i) / double(truth->size()),
                          "Visibility of " + dataset->scenes()[t.scene].name);
          const auto view = dataset->view(t.scene, t.view);
          const ViewResult r =
              computeInstancesVisibility(*view, t.instances, renderer, handles, options);
          for (std::size_t k = 0; k < r.instances.size() && k < t.keys.size(); ++k) {
            const InstanceResult& ir = r.instances[k];
            if (!ir.computed) continue;
            ++out->computed;
            if (ir.needsReview) ++out->needsReview;
            out->labels.push_back({t.keys[k], ir.autoLabel, ir.fraction});
          }
        }
        progress.report(1.0, "Visibility done");
        return out;
      },
      [this, forDocument, forRevision](const Outcome<DatasetLabels>& result) {
        if (!result.value) {
          context_.reportError("Automatic labels failed: " + result.error);
          Q_EMIT datasetLabelled(-1);
          return;
        }
        if (context_.openDocument() != forDocument || context_.revision() != forRevision) {
          context_.reportError(
              "The corrections changed while the automatic labels were computed: run it "
              "again to label the current state");
          Q_EMIT datasetLabelled(-1);
          return;
        }
        std::size_t changed = 0, confirmed = 0;
        try {
          auto command = makeAutoLabelCommand(*context_.openDocument(), result.value->labels,
                                              "automatic visibility, whole dataset");
          // Counted apart: a source label the computation merely confirms is no change of label.
          changed = countLabelChanges(*context_.openDocument(), result.value->labels);
          confirmed = command->size() - changed;
          context_.history()->execute(std::move(command));
        } catch (const std::exception& e) {
          context_.reportError("Cannot apply the automatic labels: " + QString::fromUtf8(e.what()));
          Q_EMIT datasetLabelled(-1);
          return;
        }
        context_.showStatus(
            QString("Automatic labels: %1 instances computed, %2 labels changed, %3 confirmed "
                    "(manual ones kept), %4 need review")
                .arg(result.value->computed)
                .arg(changed)
                .arg(confirmed)
                .arg(result.value->needsReview),
            15000);
        Q_EMIT datasetLabelled(int(changed));
      });
}

}  // namespace gts::ui
