#pragma once
// Analytic scenes for the visibility tests: box meshes in one real renderer, a 640 x 480 view,
// and observed depth made from renders (noise-free) so every expected count is exact.
#include <Eigen/Geometry>
#include <memory>
#include <vector>

#include <opencv2/core.hpp>

#include "gts/render/primitives.h"
#include "gts/render/renderer.h"
#include "gts/visibility/visibility.h"

namespace gts::test {

inline Eigen::Isometry3d at(double x, double y, double z) {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.translation() = Eigen::Vector3d(x, y, z);
  return p;
}

struct BoxScene {
  Renderer renderer;
  int box = renderer.addMesh(std::make_shared<Mesh>(makeBox(0.1f, 0.1f, 0.1f)));
  View view;
  std::vector<int> handles;

  BoxScene() { view.intrinsics = CameraIntrinsics{}; }
  void addInstance(int objectId, const Eigen::Isometry3d& pose, int mesh = -1) {
    GtInstance g;
    g.objectId = objectId;
    g.pose = pose;
    view.instances.push_back(g);
    handles.push_back(mesh < 0 ? box : mesh);
  }
  std::vector<RenderInstance> instances() const {
    std::vector<RenderInstance> out;
    for (std::size_t i = 0; i < handles.size(); ++i)
      out.push_back({handles[i], view.instances[i].pose});
    return out;
  }
  // What all labelled instances together render (depth, id, normals).
  RenderOutput renderAll() const {
    RenderOptions o;
    o.normals = true;
    return renderer.render(view.intrinsics, instances(), o);
  }
  ViewVisibility compute(const VisibilityOptions& o = {}) const {
    return computeVisibility(renderer, view, handles, o);
  }
};

}  // namespace gts::test
