#include "gts/io/bop_format.h"

#include <cstdio>

namespace gts::bop {

std::string id6(int id) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%06d", id);
  return buf;
}

std::string defaultObjectName(int objectId) {
  return "obj_" + id6(objectId);
}

Eigen::Isometry3d poseFromBop(const double* rowMajorR, const double* tMm) {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c)
      p.linear()(r, c) = rowMajorR[3 * r + c];
    p.translation()[r] = tMm[r] * 1e-3;
  }
  return p;
}

void poseToBop(const Eigen::Isometry3d& pose, double* rowMajorR, double* tMm) {
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c)
      rowMajorR[3 * r + c] = pose.linear()(r, c);
    tMm[r] = pose.translation()[r] * 1e3;
  }
}

}  // namespace gts::bop
