#pragma once
// The status bar's readout of what the cursor is over: a pixel of the image (its depth, the 3D
// point and the object there) or a point picked in the cloud.
#include <Eigen/Core>
#include <QString>

namespace gts::ui {

struct ViewBundle;

// `depth` in metres (0: none there), `instance` the index of the instance at the pixel or -1;
// `bundle` may be null (no view shown).
QString pixelReadout(const ViewBundle* bundle, int u, int v, double depth, int instance);
QString pointReadout(const Eigen::Vector3d& p);

}  // namespace gts::ui
