#include "corrected_view.h"

#include <utility>

#include "gts/visibility/label_policy.h"

namespace gts::detail {

ViewCorrector::ViewCorrector(const AnnotationDocument& doc, const ExportOptions& options,
                             std::vector<std::string>& notes)
    : doc_(doc), options_(options) {
  if (options_.recomputeVisibility) meshes_ = addDatasetMeshes(doc.dataset(), renderer_, notes);
}

bool ViewCorrector::userFraction(const InstanceKey& key) const {
  const std::optional<InstanceEdit> e = doc_.edit(key);
  return e && (e->visibleFraction || (e->added && e->added->visibleFraction));
}

CorrectedView ViewCorrector::correct(std::size_t sceneIndex, std::size_t viewIndex) const {
  const std::shared_ptr<const View> source = doc_.dataset().view(sceneIndex, viewIndex);
  CorrectedView out;
  View& v = out.view;
  v.sceneId = source->sceneId;
  v.viewId = source->viewId;
  v.intrinsics = source->intrinsics;
  v.color = source->color;  // cv::Mat shares the pixels: the view is written, never changed
  v.depth = source->depth;
  v.cloud = source->cloud;
  v.cameraToScene = source->cameraToScene;
  v.instances = doc_.instances(sceneIndex, viewIndex);
  out.keys = doc_.keys(sceneIndex, viewIndex);
  if (options_.recomputeVisibility)
    recompute(*source, out);
  else
    keepSourceMasks(*source, out);
  return out;
}

void ViewCorrector::recompute(const View& source, CorrectedView& out) const {
  View& v = out.view;
  std::vector<InstanceVisibility> visibility;
  const ViewResult r = computeInstancesVisibility(source, v.instances, renderer_, meshes_,
                                                  options_.visibility, 0, &visibility);
  v.masks.assign(v.instances.size(), cv::Mat());
  v.masksVisib.assign(v.instances.size(), cv::Mat());
  out.contradictions.assign(v.instances.size(), std::string());
  for (std::size_t i = 0; i < v.instances.size(); ++i) {
    const InstanceResult& ir = r.instances[i];
    if (!ir.computed) continue;  // no mesh: kept as the document has it
    ++out.computed;
    GtInstance& g = v.instances[i];
    g.stats = ir.bop;
    v.masks[i] = std::move(visibility[i].mask);
    v.masksVisib[i] = std::move(visibility[i].maskVisib);
    if (g.provenance != Provenance::Manual)
      applyPolicy(g, ir.fraction, options_.visibility.policy);
    else if (!userFraction(out.keys[i]))
      g.visibleFraction = ir.fraction;  // the label is the user's, the measurement is current
    out.contradictions[i] = manualLabelContradiction(g, ir.fraction, options_.visibility.policy);
  }
  if (out.computed == 0) {
    v.masks.clear();
    v.masksVisib.clear();
  }
}

void ViewCorrector::keepSourceMasks(const View& source, CorrectedView& out) const {
  View& v = out.view;
  if (source.masks.empty() && source.masksVisib.empty()) return;
  v.masks.assign(v.instances.size(), cv::Mat());
  v.masksVisib.assign(v.instances.size(), cv::Mat());
  for (std::size_t i = 0; i < v.instances.size(); ++i) {
    const GtInstance& g = v.instances[i];
    for (std::size_t j = 0; j < source.instances.size(); ++j) {
      const GtInstance& s = source.instances[j];
      if (s.objectId != g.objectId || s.instanceIndex != g.instanceIndex) continue;
      // A mask shows the object where the source put it; a moved or added instance has none.
      if (doc_.isAdded(out.keys[i]) || s.pose.matrix() != g.pose.matrix()) break;
      if (j < source.masks.size()) v.masks[i] = source.masks[j];
      if (j < source.masksVisib.size()) v.masksVisib[i] = source.masksVisib[j];
      break;
    }
  }
}

}  // namespace gts::detail
