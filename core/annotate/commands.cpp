#include "gts/annotate/commands.h"

#include "gts/common/error.h"
#include "gts/common/numbers.h"

namespace gts {

namespace {

std::string number(double v, int significant = 9) {
  return formatGeneral(v, significant);
}

GtInstance existing(const AnnotationDocument& doc, const InstanceKey& key) {
  std::optional<GtInstance> g = doc.instance(key);
  if (!g) throw Error("no instance " + toString(key) + " (unknown or removed)");
  return *g;
}

void requireView(const AnnotationDocument& doc, int sceneId, int viewId) {
  if (!doc.indexOf(sceneId, viewId))
    throw Error(doc.dataset().root(),
                "no view " + std::to_string(viewId) + " in scene " + std::to_string(sceneId));
}

Change changeOf(const InstanceKey& k, std::string field, std::string from, std::string to) {
  return Change{k.sceneId,        k.viewId,        k.objectId,   k.instanceIndex,
                std::move(field), std::move(from), std::move(to)};
}

Change changeOf(const HypothesisKey& k, std::string from, std::string to) {
  return Change{k.sceneId,    k.viewId,        k.objectId,   k.index,
                "hypothesis", std::move(from), std::move(to)};
}

std::string shortName(const InstanceKey& k) {
  return "object " + std::to_string(k.objectId) + " #" + std::to_string(k.instanceIndex);
}

}  // namespace

std::string labelText(const GtInstance& g) {
  std::string s = std::string(toString(g.label)) + " (" + toString(g.provenance);
  if (g.visibleFraction) s += ", " + number(*g.visibleFraction, 3);
  return s + ")";
}

std::string poseText(const Eigen::Isometry3d& pose) {
  std::string s;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c)
      s += (s.empty() ? "" : " ") + number(pose.matrix()(r, c));
  return s;
}

// --- EditCommand ----------------------------------------------------------------------------

void EditCommand::begin() {
  savedEdits_.clear();
  savedRejections_.clear();
  changes_.clear();
}

void EditCommand::remember(const AnnotationDocument& doc, const InstanceKey& key) {
  savedEdits_.emplace_back(key, doc.edit(key));
}

void EditCommand::remember(const AnnotationDocument& doc, const HypothesisKey& key) {
  savedRejections_.emplace_back(key, doc.isRejected(key));
}

void EditCommand::revert(AnnotationDocument& doc) {
  // Reverse order, so that a key remembered twice ends up as it was first.
  for (auto it = savedEdits_.rbegin(); it != savedEdits_.rend(); ++it)
    doc.setEdit(it->first, it->second);
  for (auto it = savedRejections_.rbegin(); it != savedRejections_.rend(); ++it)
    doc.setRejected(it->first, it->second);
}

// --- SetLabelCommand ------------------------------------------------------------------------

SetLabelCommand::SetLabelCommand(InstanceKey key, VisibilityLabel label, Provenance provenance,
                                 std::optional<double> visibleFraction, std::string reason)
    : EditCommand(std::move(reason)),
      key_(key),
      label_(label),
      provenance_(provenance),
      visibleFraction_(visibleFraction) {}

void SetLabelCommand::apply(AnnotationDocument& doc) {
  const GtInstance before = existing(doc, key_);
  begin();
  remember(doc, key_);
  InstanceEdit e = doc.edit(key_).value_or(InstanceEdit{});
  e.label = InstanceEdit::Label{label_, provenance_};
  if (visibleFraction_) e.visibleFraction = visibleFraction_;
  doc.setEdit(key_, e);
  changes_.push_back(changeOf(key_, "label", labelText(before), labelText(*doc.instance(key_))));
}

std::string SetLabelCommand::description() const {
  return "Set " + shortName(key_) + " to " + toString(label_);
}

// --- SetPoseCommand -------------------------------------------------------------------------

SetPoseCommand::SetPoseCommand(InstanceKey key, const Eigen::Isometry3d& pose, std::string reason,
                               PoseScope scope)
    : EditCommand(std::move(reason)), key_(key), pose_(pose), scope_(scope) {}

void SetPoseCommand::apply(AnnotationDocument& doc) {
  existing(doc, key_);
  std::vector<std::pair<InstanceKey, Eigen::Isometry3d>> targets{{key_, pose_}};
  if (scope_ == PoseScope::Scene)
    for (auto& t : doc.sameInstanceInOtherViews(key_, pose_))
      targets.push_back(std::move(t));
  begin();
  affected_.clear();
  for (const auto& [k, pose] : targets) {
    const GtInstance before = *doc.instance(k);
    remember(doc, k);
    InstanceEdit e = doc.edit(k).value_or(InstanceEdit{});
    e.pose = pose;
    doc.setEdit(k, e);
    affected_.push_back(k);
    changes_.push_back(changeOf(k, "pose", poseText(before.pose), poseText(pose)));
  }
}

std::string SetPoseCommand::description() const {
  return "Move " + shortName(key_) +
         (scope_ == PoseScope::Scene ? "" : " in view " + std::to_string(key_.viewId));
}

// --- AddInstanceCommand ---------------------------------------------------------------------

AddInstanceCommand::AddInstanceCommand(int sceneId, int viewId, GtInstance instance,
                                       std::string reason, std::optional<int> instanceIndex)
    : EditCommand(std::move(reason)),
      instance_(std::move(instance)),
      key_{sceneId, viewId, instance_.objectId, instanceIndex.value_or(0)},
      keyChosen_(instanceIndex.has_value()) {
  if (instance_.provenance == Provenance::Source) instance_.provenance = Provenance::Manual;
  instance_.stats.reset();  // nothing has measured the new instance yet
}

void AddInstanceCommand::apply(AnnotationDocument& doc) {
  requireView(doc, key_.sceneId, key_.viewId);
  if (!keyChosen_) {
    key_.instanceIndex = doc.nextInstanceIndex(key_.sceneId, key_.viewId, key_.objectId);
    keyChosen_ = true;
  } else if (doc.edit(key_) || doc.sourceInstance(key_)) {
    throw Error("cannot add " + toString(key_) + ": the key is taken");
  }
  begin();
  remember(doc, key_);
  InstanceEdit e;
  e.added = instance_;
  e.added->instanceIndex = key_.instanceIndex;
  doc.setEdit(key_, e);
  changes_.push_back(changeOf(key_, "instance", "absent", "added, " + labelText(*e.added)));
}

std::string AddInstanceCommand::description() const {
  return "Add object " + std::to_string(key_.objectId);
}

// --- RemoveInstanceCommand ------------------------------------------------------------------

RemoveInstanceCommand::RemoveInstanceCommand(InstanceKey key, std::string reason)
    : EditCommand(std::move(reason)), key_(key) {}

void RemoveInstanceCommand::apply(AnnotationDocument& doc) {
  existing(doc, key_);
  begin();
  remember(doc, key_);
  InstanceEdit e = doc.edit(key_).value_or(InstanceEdit{});
  e.removed = true;
  doc.setEdit(key_, e);
  changes_.push_back(changeOf(key_, "instance", "present", "removed"));
}

std::string RemoveInstanceCommand::description() const {
  return "Remove " + shortName(key_);
}

// --- PromoteHypothesisCommand ---------------------------------------------------------------

PromoteHypothesisCommand::PromoteHypothesisCommand(const Hypothesis& h, int index,
                                                   std::string reason,
                                                   std::optional<int> instanceIndex)
    : EditCommand(std::move(reason)),
      hypothesis_(hypothesisKey(h, index)),
      pose_(h.pose),
      key_{h.sceneId, h.viewId, h.objectId, instanceIndex.value_or(0)},
      keyChosen_(instanceIndex.has_value()) {}

void PromoteHypothesisCommand::apply(AnnotationDocument& doc) {
  requireView(doc, key_.sceneId, key_.viewId);
  if (doc.isPromoted(hypothesis_))
    throw Error("cannot promote " + toString(hypothesis_) + ": it is ground truth already");
  if (!keyChosen_) {
    key_.instanceIndex = doc.nextInstanceIndex(key_.sceneId, key_.viewId, key_.objectId);
    keyChosen_ = true;
  } else if (doc.edit(key_) || doc.sourceInstance(key_)) {
    throw Error("cannot promote " + toString(hypothesis_) + ": " + toString(key_) + " is taken");
  }
  begin();
  remember(doc, key_);
  remember(doc, hypothesis_);
  GtInstance g;
  g.objectId = key_.objectId;
  g.instanceIndex = key_.instanceIndex;
  g.pose = pose_;
  g.label = VisibilityLabel::Visible;
  g.provenance = Provenance::Manual;
  InstanceEdit e;
  e.added = g;
  e.fromHypothesis = hypothesis_;
  const bool wasRejected = doc.isRejected(hypothesis_);
  doc.setEdit(key_, e);
  doc.setRejected(hypothesis_, false);
  changes_.push_back(changeOf(hypothesis_, wasRejected ? "rejected" : "pending", "promoted"));
  changes_.push_back(changeOf(key_, "instance", "absent",
                              "promoted from hypothesis " + std::to_string(hypothesis_.index) +
                                  " (score " + number(hypothesis_.score, 6) + ")"));
}

std::string PromoteHypothesisCommand::description() const {
  return "Accept detection of object " + std::to_string(hypothesis_.objectId);
}

// --- RejectHypothesisCommand ----------------------------------------------------------------

RejectHypothesisCommand::RejectHypothesisCommand(HypothesisKey key, std::string reason)
    : EditCommand(std::move(reason)), key_(key) {}

void RejectHypothesisCommand::apply(AnnotationDocument& doc) {
  requireView(doc, key_.sceneId, key_.viewId);
  if (doc.isRejected(key_)) throw Error("cannot reject " + toString(key_) + ": rejected already");
  begin();
  remember(doc, key_);
  doc.setRejected(key_, true);
  changes_.push_back(changeOf(key_, "pending", "rejected"));
}

std::string RejectHypothesisCommand::description() const {
  return "Reject detection of object " + std::to_string(key_.objectId);
}

// --- BatchCommand ---------------------------------------------------------------------------

BatchCommand::BatchCommand(std::string description, std::string reason)
    : Command(std::move(reason)), description_(std::move(description)) {}

void BatchCommand::add(std::unique_ptr<Command> command) {
  if (command) commands_.push_back(std::move(command));
}

void BatchCommand::apply(AnnotationDocument& doc) {
  std::size_t done = 0;
  try {
    for (; done < commands_.size(); ++done)
      commands_[done]->apply(doc);
  } catch (...) {
    while (done > 0)
      commands_[--done]->revert(doc);
    throw;
  }
}

void BatchCommand::revert(AnnotationDocument& doc) {
  for (auto it = commands_.rbegin(); it != commands_.rend(); ++it)
    (*it)->revert(doc);
}

std::vector<Change> BatchCommand::changes() const {
  std::vector<Change> out;
  for (const auto& c : commands_)
    for (Change& ch : c->changes())
      out.push_back(std::move(ch));
  return out;
}

// --- Auto labels ----------------------------------------------------------------------------

std::unique_ptr<BatchCommand> makeAutoLabelCommand(const AnnotationDocument& doc,
                                                   const std::vector<AutoLabel>& labels,
                                                   std::string reason) {
  auto batch =
      std::make_unique<BatchCommand>("Apply computed visibility labels", std::move(reason));
  for (const AutoLabel& a : labels) {
    const std::optional<GtInstance> g = doc.instance(a.key);
    if (!g || g->provenance == Provenance::Manual) continue;
    const bool sameFraction = !a.visibleFraction || g->visibleFraction == a.visibleFraction;
    if (g->label == a.label && g->provenance == Provenance::Auto && sameFraction) continue;
    batch->add(
        std::make_unique<SetLabelCommand>(a.key, a.label, Provenance::Auto, a.visibleFraction));
  }
  return batch;
}

std::size_t countLabelChanges(const AnnotationDocument& doc, const std::vector<AutoLabel>& labels) {
  std::size_t n = 0;
  for (const AutoLabel& a : labels) {
    const std::optional<GtInstance> g = doc.instance(a.key);
    n += g && g->provenance != Provenance::Manual && g->label != a.label;
  }
  return n;
}

}  // namespace gts
