#pragma once
// A small in-memory dataset for the annotation tests: no files, exactly known poses.
//
// Scene 1 ("multi"): views 10, 11 and 12. Views 10 and 11 have camera poses, view 12 has none.
//   In the scene frame: object 1 #0, object 2 #0 and object 2 #1. View 11 lacks object 2 #1
//   (out of its frame), so a pose edit of that instance has no match there.
// Scene 2 ("single"): views 0 and 1 without camera poses, object 1 #0 in each.
// Every source instance has provenance Source; object 1 is Visible (0.9), object 2 Partial (0.4),
// and object 2 #0 carries BOP-style stats.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "gts/dataset/dataset.h"

namespace gts::test {

inline Eigen::Isometry3d rigid(double rx, double ry, double rz, double tx, double ty, double tz) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = (Eigen::AngleAxisd(rz, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(ry, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(rx, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  t.translation() = Eigen::Vector3d(tx, ty, tz);
  return t;
}

// Camera -> scene of scene 1's views 10 and 11 (view 12 has none).
inline Eigen::Isometry3d cameraToScene(int viewId) {
  return viewId == 10 ? rigid(0.1, -0.2, 0.3, 0.0, -0.1, -0.9)
                      : rigid(-0.4, 0.5, -1.2, 0.6, 0.2, -0.7);
}

struct SceneInstance {
  int objectId, k;
  Eigen::Isometry3d sceneFromModel;
};

inline std::vector<SceneInstance> sceneOneInstances() {
  return {{1, 0, rigid(0.0, 0.0, 0.5, 0.05, 0.02, 0.0)},
          {2, 0, rigid(0.2, 0.1, -0.3, -0.1, 0.05, 0.03)},
          {2, 1, rigid(0.0, 0.3, 1.0, 0.12, -0.08, 0.01)}};
}

class MemoryBackend : public DatasetBackend {
 public:
  std::string formatName() const override { return "memory"; }
  View loadView(const SceneInfo& scene, const ViewInfo& info) const override {
    View v;
    v.sceneId = scene.id;
    v.viewId = info.id;
    v.cameraToScene = info.cameraToScene;
    v.instances = loadInstances(scene, info);
    return v;
  }
  std::vector<GtInstance> loadInstances(const SceneInfo& scene,
                                        const ViewInfo& info) const override {
    ++instanceLoads;
    std::vector<GtInstance> out;
    auto make = [](int obj, int k, const Eigen::Isometry3d& pose) {
      GtInstance g;
      g.objectId = obj;
      g.instanceIndex = k;
      g.pose = pose;
      g.label = obj == 1 ? VisibilityLabel::Visible : VisibilityLabel::Partial;
      g.visibleFraction = obj == 1 ? 0.9 : 0.4;
      if (obj == 2 && k == 0) g.stats = VisibilityStats{100, 90, 40, 0.4};
      return g;
    };
    if (scene.id == 1) {
      // View 12 has no camera pose in the index, but its instances sit where view 10's would.
      const Eigen::Isometry3d cam = cameraToScene(info.id == 11 ? 11 : 10);
      for (const SceneInstance& s : sceneOneInstances()) {
        if (info.id == 11 && s.objectId == 2 && s.k == 1) continue;
        out.push_back(make(s.objectId, s.k, cam.inverse() * s.sceneFromModel));
      }
    } else {
      out.push_back(make(1, 0, rigid(0.0, 0.0, 0.1 * info.id, 0.0, 0.0, 0.8)));
    }
    return out;
  }
  Mesh loadMesh(const ObjectModel&) const override { return Mesh{}; }
  mutable int instanceLoads = 0;
};

inline std::shared_ptr<const Dataset> makeMemoryDataset(MemoryBackend** backend = nullptr) {
  std::vector<SceneInfo> scenes(2);
  scenes[0].id = 1;
  scenes[0].name = "multi";
  for (int id : {10, 11, 12}) {
    ViewInfo v;
    v.id = id;
    if (id != 12) v.cameraToScene = cameraToScene(id);
    scenes[0].views.push_back(v);
  }
  scenes[1].id = 2;
  scenes[1].name = "single";
  for (int id : {0, 1}) {
    ViewInfo v;
    v.id = id;
    scenes[1].views.push_back(v);
  }
  std::vector<ObjectModel> models(2);
  models[0].id = 1;
  models[1].id = 2;
  auto b = std::make_unique<MemoryBackend>();
  if (backend) *backend = b.get();
  return std::make_shared<const Dataset>("/memory", std::move(b), models, scenes);
}

inline double poseDistance(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.matrix() - b.matrix()).cwiseAbs().maxCoeff();
}

// Two instance lists are the same ground truth: ids, labels, provenance, fractions, stats
// presence, and poses to 1e-12.
inline void expectSameInstances(const std::vector<GtInstance>& a, const std::vector<GtInstance>& b,
                                const std::string& what = {}) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].objectId, b[i].objectId) << what << " #" << i;
    EXPECT_EQ(a[i].instanceIndex, b[i].instanceIndex) << what << " #" << i;
    EXPECT_EQ(a[i].label, b[i].label) << what << " #" << i;
    EXPECT_EQ(a[i].provenance, b[i].provenance) << what << " #" << i;
    EXPECT_EQ(a[i].visibleFraction, b[i].visibleFraction) << what << " #" << i;
    EXPECT_EQ(a[i].stats.has_value(), b[i].stats.has_value()) << what << " #" << i;
    EXPECT_LE(poseDistance(a[i].pose, b[i].pose), 1e-12) << what << " #" << i;
  }
}

}  // namespace gts::test
