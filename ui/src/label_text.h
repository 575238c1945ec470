#pragma once
// A visibility label as the window names it, the same in the Instances dock and the 2D view's
// tags ("partly visible", not the file format's "partial").
#include <QString>

#include "gts/dataset/types.h"

namespace gts::ui {

inline QString labelText(VisibilityLabel l) {
  switch (l) {
    case VisibilityLabel::Visible:
      return "visible";
    case VisibilityLabel::Partial:
      return "partly visible";
    case VisibilityLabel::FullyOccluded:
      return "fully occluded";
    case VisibilityLabel::Ignore:
      return "ignore";
    case VisibilityLabel::Unknown:
      break;
  }
  return "unknown";
}

}  // namespace gts::ui
