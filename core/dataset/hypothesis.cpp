#include "gts/dataset/hypothesis.h"

#include "gts/common/error.h"

namespace gts {

const char* toString(HypothesisSource s) {
  switch (s) {
    case HypothesisSource::Imported:
      return "imported";
    case HypothesisSource::BuiltIn:
      return "built_in";
  }
  return "imported";
}

HypothesisSource hypothesisSourceFromString(const std::string& s) {
  for (auto v : {HypothesisSource::Imported, HypothesisSource::BuiltIn})
    if (s == toString(v)) return v;
  throw Error("unknown hypothesis source '" + s + "' (expected imported or built_in)");
}

void HypothesisSet::add(Hypothesis h) {
  views_[{h.sceneId, h.viewId}].push_back(std::move(h));
  ++count_;
}

void HypothesisSet::setView(int sceneId, int viewId, std::vector<Hypothesis> hypotheses) {
  for (auto& h : hypotheses) {
    h.sceneId = sceneId;
    h.viewId = viewId;
  }
  auto& slot = views_[{sceneId, viewId}];
  count_ = count_ - slot.size() + hypotheses.size();
  slot = std::move(hypotheses);
}

void HypothesisSet::eraseView(int sceneId, int viewId) {
  auto it = views_.find({sceneId, viewId});
  if (it == views_.end()) return;
  count_ -= it->second.size();
  views_.erase(it);
}

void HypothesisSet::clear() {
  views_.clear();
  count_ = 0;
}

const std::vector<Hypothesis>& HypothesisSet::forView(int sceneId, int viewId) const {
  static const std::vector<Hypothesis> kNone;
  auto it = views_.find({sceneId, viewId});
  return it == views_.end() ? kNone : it->second;
}

bool HypothesisSet::hasView(int sceneId, int viewId) const {
  return views_.count({sceneId, viewId}) > 0;
}

std::vector<HypothesisSet::ViewKey> HypothesisSet::viewKeys() const {
  std::vector<ViewKey> keys;
  keys.reserve(views_.size());
  for (const auto& [key, hyps] : views_)
    keys.push_back(key);
  return keys;
}

void HypothesisSet::declareByThreshold(double minScore) {
  for (auto& [key, hyps] : views_)
    for (auto& h : hyps)
      h.declared = h.score >= minScore;
}

}  // namespace gts
