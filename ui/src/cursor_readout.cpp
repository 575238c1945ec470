#include "cursor_readout.h"

#include "gts/ui/view_bundle.h"
#include "number_text.h"

namespace gts::ui {

QString pixelReadout(const ViewBundle* bundle, int u, int v, double depth, int instance) {
  QString text = QString("pixel (%1, %2)").arg(u).arg(v);
  if (depth > 0 && bundle) {
    const Eigen::Vector3d p = bundle->view->intrinsics.backproject(u, v, depth);
    text += QString("  depth %1 m  point (%2, %3, %4)")
                .arg(decimalText(depth, 3))
                .arg(decimalText(p.x(), 3))
                .arg(decimalText(p.y(), 3))
                .arg(decimalText(p.z(), 3));
  } else {
    text += "  no depth";
  }
  if (instance >= 0 && bundle)
    text += QString("  object %1").arg(bundle->view->instances[std::size_t(instance)].objectId);
  return text;
}

QString pointReadout(const Eigen::Vector3d& p) {
  return QString("point (%1, %2, %3) m")
      .arg(decimalText(p.x(), 3))
      .arg(decimalText(p.y(), 3))
      .arg(decimalText(p.z(), 3));
}

}  // namespace gts::ui
