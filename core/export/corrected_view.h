#pragma once
// One view as the export writes it: the source view's images and camera with the document's
// effective instances, their visibility recomputed at the corrected poses (stats, masks,
// fraction, auto label) as described in gts/export/export.h.
#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "gts/annotate/document.h"
#include "gts/export/export.h"
#include "gts/render/renderer.h"

namespace gts::detail {

struct CorrectedView {
  View view;                      // images of the source, corrected instances, stats and masks
  std::vector<InstanceKey> keys;  // parallel to view.instances
  // Parallel to view.instances: why the (manual) label contradicts the recomputed fraction, or
  // empty (see manualLabelContradiction).
  std::vector<std::string> contradictions;
  int computed = 0;  // instances whose visibility was recomputed
};

class ViewCorrector {
 public:
  // Adds every mesh to one renderer once (when recomputing); objects without a usable mesh get
  // a note in `notes`.
  ViewCorrector(const AnnotationDocument& doc, const ExportOptions& options,
                std::vector<std::string>& notes);
  // Loads the view once. Throws gts::Error naming the file when it cannot be read.
  CorrectedView correct(std::size_t sceneIndex, std::size_t viewIndex) const;

 private:
  void recompute(const View& source, CorrectedView& out) const;
  // Without a recompute: masks of the source for the instances still at the source's pose.
  void keepSourceMasks(const View& source, CorrectedView& out) const;
  // Whether the user's correction of `key` states a visible fraction.
  bool userFraction(const InstanceKey& key) const;

  const AnnotationDocument& doc_;
  ExportOptions options_;
  Renderer renderer_;
  std::map<int, int> meshes_;  // object id -> renderer handle
};

}  // namespace gts::detail
