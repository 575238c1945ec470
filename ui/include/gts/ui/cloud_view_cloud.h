#pragma once
// Internal to CloudView: a view's organized cloud as one VTK vertex cloud plus its colourings.
// Only finite points with z > 0 are kept; the colour arrays of every mode live side by side in
// the point data so that switching modes only changes which array is active.
#include <vtkSmartPointer.h>
#include <Eigen/Core>
#include <optional>

#include "gts/ui/cloud_view_types.h"

class vtkPolyData;
class vtkFloatArray;

namespace gts {
struct View;
namespace ui {

class CloudGeometry {
 public:
  CloudGeometry();
  // Replaces the geometry with the finite points of view->cloud (nullptr or no cloud: empty)
  // and their colours from view->color (grey where there is no colour image). tablePlane is
  // the plane used by the Height mode.
  void build(const View* view, const std::optional<Eigen::Vector4d>& tablePlane);

  vtkPolyData* polyData() const;
  int pointCount() const { return count_; }
  // Camera-frame xyz of the kept points, 3 floats each.
  const float* xyz() const;
  // Median z of the kept points (1 m when empty): where the initial camera orbits around.
  double medianDepth() const { return medianDepth_; }

  // Makes `mode`'s colours the active scalars, computing them on first use.
  void applyColorMode(CloudColorMode mode);

  // The point a click along the ray origin + t dir (dir unit) means: among the points within
  // the angular tolerance (tangent of the half-angle) the nearest to the ray direction of
  // those close to the front-most one, so a click on a surface does not snap to a point just
  // in front of a neighbouring pixel. Nothing when no point is inside the cone.
  std::optional<Eigen::Vector3d> pickAlongRay(const Eigen::Vector3d& origin,
                                              const Eigen::Vector3d& dir,
                                              double tanTolerance) const;

 private:
  vtkSmartPointer<vtkPolyData> poly_;
  vtkSmartPointer<vtkFloatArray> points_;
  std::optional<Eigen::Vector4d> plane_;  // unit normal
  int count_ = 0;
  double medianDepth_ = 1.0;
};

// A colour map from t in [0, 1] to RGB8: dark blue, cyan, green, yellow, red.
void colorMap(double t, unsigned char rgb[3]);

}  // namespace ui
}  // namespace gts
