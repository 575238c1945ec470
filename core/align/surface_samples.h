#pragma once
// Area-weighted samples of a mesh surface with outward normals, for ICP and its residual.
// Private to the align module.
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "gts/dataset/mesh.h"

namespace gts::align {

struct SurfaceSamples {
  std::vector<Eigen::Vector3f> points;   // model frame, metres
  std::vector<Eigen::Vector3f> normals;  // unit, outward
  Eigen::AlignedBox3f bounds;            // of the mesh's referenced vertices
};

// `count` points spread over the surface in proportion to triangle area (stratified along the
// area CDF, so even a small count covers every large face). Normals are the interpolated vertex
// normals where the mesh has usable ones, else the face normal from the counter-clockwise
// winding. The same mesh, count and seed give the same samples on every platform. Throws
// gts::Error for an empty mesh, out-of-range indices, non-finite vertices or zero area.
SurfaceSamples sampleSurface(const Mesh& mesh, int count, std::uint64_t seed);

}  // namespace gts::align
