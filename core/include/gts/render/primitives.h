#pragma once
// Small procedural meshes with analytic geometry, for renderer tests and benchmarks (the full
// procedural object generator lives in core/synth). All are centred at the origin of their own
// frame, carry outward per-vertex normals and OBJ-convention UVs (v = 0 at the texture's bottom),
// and have counter-clockwise triangles seen from outside.
#include "gts/dataset/mesh.h"

namespace gts {

// Axis-aligned box with full side lengths sx, sy, sz (metres). Each face is split into
// `subdivisions` x `subdivisions` quads (12 * subdivisions^2 triangles); vertices are duplicated
// along the edges so each face has its own normals. Every face maps the whole texture.
Mesh makeBox(float sx, float sy, float sz, int subdivisions = 1);

// Rectangle in the z = 0 plane, x in [-sx/2, sx/2], y in [-sy/2, sy/2], facing +z, split into
// `subdivisions` x `subdivisions` quads. UV (0,0) is at (-sx/2, -sy/2), (1,1) at (sx/2, sy/2).
Mesh makePlane(float sx, float sy, int subdivisions = 1);

// Latitude/longitude sphere: `segments` around the z axis (>= 3), `rings` from pole to pole
// (>= 2); 2 * segments * (rings - 1) triangles. The seam and the poles duplicate vertices so
// the UVs are continuous (u = longitude / 2 pi, v = 0 at the -z pole).
Mesh makeUvSphere(float radius, int segments, int rings);

}  // namespace gts
