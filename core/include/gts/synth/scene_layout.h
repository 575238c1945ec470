#pragma once
// One test scene: which objects stand where on the table (resting stably, not interpenetrating),
// deliberate occluder / hidden-object pairs, the light and the camera path.
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "gts/synth/objects.h"
#include "gts/synth/synthesize.h"

namespace gts::synth {

struct Placement {
  int object = 0;  // index into the catalogue
  Eigen::Isometry3d modelToScene = Eigen::Isometry3d::Identity();
  int instanceIndex = 0;      // k-th instance of this object in the scene
  bool hiddenBehind = false;  // placed on purpose right behind a tall object
};

struct SceneLayout {
  int sceneId = 1;  // 1-based
  std::string name;
  double tableSize = 1.6;
  std::uint64_t tableSeed = 0;
  std::vector<Placement> placements;
  std::vector<Eigen::Isometry3d> cameraToScene;  // one per view
  Eigen::Vector3d lightDirection{0, 0, 1};       // unit, towards the light, scene frame
  double exposure = 1.0;
};

// A 2D footprint on the table: a circle (halfY = 0) or an oriented rectangle.
struct Footprint {
  Eigen::Vector2d centre{0, 0};
  double yaw = 0, halfX = 0, halfY = 0, radius = 0;  // radius > 0: circle
};
bool footprintsOverlap(const Footprint& a, const Footprint& b, double margin);

// Resting pose of an object: stance 0 upright; boxes 1 (on the front face), 2 (on the right
// face); cans 1 (lying). Returns model -> table rotation+lift with the footprint centred at the
// origin and its footprint half extents (circle: radius).
Eigen::Isometry3d restingPose(const ObjectSpec& o, int stance, Footprint& footprint);

int viewCountFor(const SynthOptions& options, Rng& rng);

SceneLayout layoutScene(const SynthOptions& options, const std::vector<ObjectSpec>& catalogue,
                        int sceneIndex);

}  // namespace gts::synth
