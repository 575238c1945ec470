#include "gts/dataset/types.h"

#include "gts/common/error.h"

namespace gts {

const char* toString(VisibilityLabel l) {
  switch (l) {
    case VisibilityLabel::Unknown:
      return "unknown";
    case VisibilityLabel::Visible:
      return "visible";
    case VisibilityLabel::Partial:
      return "partial";
    case VisibilityLabel::FullyOccluded:
      return "fully_occluded";
    case VisibilityLabel::Ignore:
      return "ignore";
  }
  return "unknown";
}

const char* toString(Provenance p) {
  switch (p) {
    case Provenance::Source:
      return "source";
    case Provenance::Auto:
      return "auto";
    case Provenance::Manual:
      return "manual";
  }
  return "source";
}

VisibilityLabel visibilityLabelFromString(const std::string& s) {
  for (auto l : {VisibilityLabel::Unknown, VisibilityLabel::Visible, VisibilityLabel::Partial,
                 VisibilityLabel::FullyOccluded, VisibilityLabel::Ignore})
    if (s == toString(l)) return l;
  throw Error("unknown visibility label '" + s +
              "' (expected unknown, visible, partial, fully_occluded or ignore)");
}

Provenance provenanceFromString(const std::string& s) {
  for (auto p : {Provenance::Source, Provenance::Auto, Provenance::Manual})
    if (s == toString(p)) return p;
  throw Error("unknown provenance '" + s + "' (expected source, auto or manual)");
}

}  // namespace gts
