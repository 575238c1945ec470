#pragma once
// Edit commands on an AnnotationDocument. Each one applies and reverts exactly (revert puts back
// the very corrections apply replaced, so a reverted instance is bit-for-bit what it was) and
// says what it changed, old -> new, for the change log. Run them through a History.
#include <Eigen/Geometry>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "gts/annotate/change_log.h"
#include "gts/annotate/document.h"
#include "gts/annotate/keys.h"
#include "gts/dataset/hypothesis.h"
#include "gts/dataset/types.h"

namespace gts {

class Command {
 public:
  virtual ~Command() = default;
  // Applies the edit. Throws gts::Error, leaving the document unchanged, when the edit does not
  // fit the document (no such instance, hypothesis already rejected, ...). Redo calls it again
  // in the state the revert left.
  virtual void apply(AnnotationDocument& doc) = 0;
  // Restores exactly the state before the last apply.
  virtual void revert(AnnotationDocument& doc) = 0;
  // For the undo menu and the log: "Set object 3 #0 to visible".
  virtual std::string description() const = 0;
  // What the last apply changed, old -> new.
  virtual std::vector<Change> changes() const = 0;
  // True for a command that changes nothing (an empty batch); a History does not record it.
  virtual bool empty() const { return false; }
  // The user's free-text reason given with the command; often empty.
  const std::string& reason() const { return reason_; }

 protected:
  explicit Command(std::string reason) : reason_(std::move(reason)) {}

 private:
  std::string reason_;
};

// The commands below share this: apply() remembers the corrections it replaces, revert() puts
// them back in reverse order.
class EditCommand : public Command {
 public:
  void revert(AnnotationDocument& doc) override;
  std::vector<Change> changes() const override { return changes_; }

 protected:
  using Command::Command;
  void begin();  // forget the previous apply
  void remember(const AnnotationDocument& doc, const InstanceKey& key);
  void remember(const AnnotationDocument& doc, const HypothesisKey& key);
  std::vector<Change> changes_;

 private:
  std::vector<std::pair<InstanceKey, std::optional<InstanceEdit>>> savedEdits_;
  std::vector<std::pair<HypothesisKey, bool>> savedRejections_;
};

// Sets label and provenance (and the visible fraction, when given) of one instance.
class SetLabelCommand : public EditCommand {
 public:
  SetLabelCommand(InstanceKey key, VisibilityLabel label,
                  Provenance provenance = Provenance::Manual,
                  std::optional<double> visibleFraction = std::nullopt, std::string reason = {});
  void apply(AnnotationDocument& doc) override;
  std::string description() const override;
  const InstanceKey& key() const { return key_; }

 private:
  InstanceKey key_;
  VisibilityLabel label_;
  Provenance provenance_;
  std::optional<double> visibleFraction_;
};

enum class PoseScope {
  Scene,  // the instance in every view of the scene whose camera pose is known
  View,   // this view only
};

// Sets the pose (model -> camera of key's view) of one instance and, with PoseScope::Scene, of
// the same scene instance in the scene's other views (AnnotationDocument::
// sameInstanceInOtherViews); revert restores every view.
class SetPoseCommand : public EditCommand {
 public:
  SetPoseCommand(InstanceKey key, const Eigen::Isometry3d& pose, std::string reason = {},
                 PoseScope scope = PoseScope::Scene);
  void apply(AnnotationDocument& doc) override;
  std::string description() const override;
  const InstanceKey& key() const { return key_; }
  // After apply: the instances it moved, key() first.
  const std::vector<InstanceKey>& affected() const { return affected_; }

 private:
  InstanceKey key_;
  Eigen::Isometry3d pose_;
  PoseScope scope_;
  std::vector<InstanceKey> affected_;
};

// Adds an instance the source lacks to one view. Its instanceIndex is `instanceIndex` when given
// (the same scene instance in several views), else chosen by the document (nextInstanceIndex) on
// the first apply and kept for redo; a Source provenance becomes Manual, since the user, not the
// dataset, says it is there.
class AddInstanceCommand : public EditCommand {
 public:
  AddInstanceCommand(int sceneId, int viewId, GtInstance instance, std::string reason = {},
                     std::optional<int> instanceIndex = std::nullopt);
  void apply(AnnotationDocument& doc) override;
  std::string description() const override;
  // The new instance's key; valid after the first apply.
  const InstanceKey& key() const { return key_; }

 private:
  GtInstance instance_;
  InstanceKey key_;
  bool keyChosen_ = false;
};

// Removes an instance from its view (a source instance is marked removed; an added one too, so
// that its key is never given to another instance).
class RemoveInstanceCommand : public EditCommand {
 public:
  explicit RemoveInstanceCommand(InstanceKey key, std::string reason = {});
  void apply(AnnotationDocument& doc) override;
  std::string description() const override;

 private:
  InstanceKey key_;
};

// Makes a detection hypothesis ground truth: an added instance of its object at its pose,
// labelled Visible with provenance Manual. Visible, because a user accepting a detection says the
// object is seen; Manual, because it is the user's statement (a recompute of visibility leaves
// it alone; the user may still relabel it). A rejection of the hypothesis is lifted.
class PromoteHypothesisCommand : public EditCommand {
 public:
  // `index` is the hypothesis's position in HypothesisSet::forView(h.sceneId, h.viewId); the new
  // instance's index is `instanceIndex` when given, as for AddInstanceCommand.
  PromoteHypothesisCommand(const Hypothesis& h, int index, std::string reason = {},
                           std::optional<int> instanceIndex = std::nullopt);
  void apply(AnnotationDocument& doc) override;
  std::string description() const override;
  const HypothesisKey& hypothesis() const { return hypothesis_; }
  // The new instance's key; valid after the first apply.
  const InstanceKey& key() const { return key_; }

 private:
  HypothesisKey hypothesis_;
  Eigen::Isometry3d pose_;
  InstanceKey key_;
  bool keyChosen_ = false;
};

// Marks a hypothesis as a false detection, so the GUI can hide it and reviews can count it.
class RejectHypothesisCommand : public EditCommand {
 public:
  explicit RejectHypothesisCommand(HypothesisKey key, std::string reason = {});
  void apply(AnnotationDocument& doc) override;
  std::string description() const override;

 private:
  HypothesisKey key_;
};

// Several commands as one undo step (multi-select edits, "apply auto labels"). When one of them
// fails, those already applied are reverted before the error propagates.
class BatchCommand : public Command {
 public:
  explicit BatchCommand(std::string description, std::string reason = {});
  void add(std::unique_ptr<Command> command);
  void apply(AnnotationDocument& doc) override;
  void revert(AnnotationDocument& doc) override;
  std::string description() const override { return description_; }
  std::vector<Change> changes() const override;
  bool empty() const override { return commands_.empty(); }
  std::size_t size() const { return commands_.size(); }

 private:
  std::string description_;
  std::vector<std::unique_ptr<Command>> commands_;
};

// A label computed by the visibility labeller for one instance.
struct AutoLabel {
  InstanceKey key;
  VisibilityLabel label = VisibilityLabel::Unknown;
  std::optional<double> visibleFraction;
};

// One undo step setting these labels with provenance Auto. Instances whose effective provenance
// is Manual are skipped entirely (a user's choice is never overwritten by a recompute), as are
// unknown or removed instances and labels that would change nothing. The batch may be empty.
std::unique_ptr<BatchCommand> makeAutoLabelCommand(const AnnotationDocument& doc,
                                                   const std::vector<AutoLabel>& labels,
                                                   std::string reason = {});

// How many of `labels` makeAutoLabelCommand would really change: a different label, not merely
// the provenance (a source label the computation confirms becomes Auto) or the fraction.
std::size_t countLabelChanges(const AnnotationDocument& doc, const std::vector<AutoLabel>& labels);

// Values as the change log writes them.
std::string labelText(const GtInstance& g);           // "partial (auto, 0.42)"
std::string poseText(const Eigen::Isometry3d& pose);  // 16 numbers, row-major, metres

}  // namespace gts
