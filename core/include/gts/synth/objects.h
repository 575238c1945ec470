#pragma once
// The generator's object catalogue: training objects (written to the dataset) and imposters
// (made the same way, placed in scenes as clutter, never written and never in the ground
// truth). Each object is drawn from its own seed, so object i is the same whatever the count.
#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "gts/dataset/mesh.h"
#include "gts/synth/synthesize.h"
#include "gts/synth/textures.h"

namespace gts::synth {

enum class ObjectKind { Box, Can, Bottle };
const char* toString(ObjectKind k);

struct ObjectSpec {
  int id = 0;  // 1-based; imposters continue after the training objects
  bool imposter = false;
  ObjectKind kind = ObjectKind::Box;
  std::string name;                         // e.g. "box_03", "can_07_lookalike"
  double width = 0, depth = 0, height = 0;  // box x, y, z extents; lathe: 2r, 2r, height
  int family = -1;  // index of the object this one is a look-alike of, or -1
  TextureDesign design;
  std::shared_ptr<const Mesh> mesh;

  double radius() const { return 0.5 * width; }  // cans and bottles
  bool isLathe() const { return kind != ObjectKind::Box; }
  // Model-frame bounds of the mesh.
  Eigen::AlignedBox3d bounds() const;
};

// options.objects training objects followed by options.imposters imposters.
std::vector<ObjectSpec> buildCatalogue(const SynthOptions& options, const PhotoLibrary& photos);

}  // namespace gts::synth
