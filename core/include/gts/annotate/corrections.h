#pragma once
// The corrections a user made to a dataset's ground truth, as stored in the project file: they
// live beside the dataset reference and are applied on top of the read-only source dataset.
#include <Eigen/Geometry>
#include <map>
#include <optional>
#include <set>

#include "gts/annotate/change_log.h"
#include "gts/annotate/keys.h"
#include "gts/dataset/types.h"

namespace gts {

// What differs from the source for one instance. A field that is not set keeps the source's
// value, so a later fix of the source dataset still shows through where the user changed nothing.
struct InstanceEdit {
  // Set for an instance the source does not have (added by a user or promoted from a
  // hypothesis): the instance as it was added. The fields below apply on top of it.
  std::optional<GtInstance> added;
  std::optional<HypothesisKey> fromHypothesis;  // the promoted hypothesis, for added instances

  // Label and provenance are one choice: they are always set together.
  struct Label {
    VisibilityLabel label = VisibilityLabel::Unknown;
    Provenance provenance = Provenance::Manual;
  };
  std::optional<Label> label;
  std::optional<double> visibleFraction;
  std::optional<Eigen::Isometry3d> pose;  // model -> camera of the instance's view, metres
  bool removed = false;
};

struct Corrections {
  std::map<InstanceKey, InstanceEdit> instances;
  std::set<HypothesisKey> rejected;
  ChangeLog log;

  bool empty() const { return instances.empty() && rejected.empty() && log.empty(); }
};

}  // namespace gts
