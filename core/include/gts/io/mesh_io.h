#pragma once
// Reading and writing triangle meshes: PLY (ASCII or binary; BOP's texture_u/texture_v and
// "comment TextureFile") and OBJ (with mtl map_Kd textures). Units are whatever the file holds;
// `scale` multiplies coordinates on the way (BOP: 0.001 to read mm as metres).
#include <filesystem>

#include "gts/dataset/mesh.h"

namespace gts {

Mesh readMesh(const std::filesystem::path& file, double scale = 1.0);
// Writes binary PLY with normals, per-vertex UVs (texture_u/texture_v) and colours where present;
// a texture is written beside it as <stem>.png and named in a "comment TextureFile" line.
void writePly(const std::filesystem::path& file, const Mesh& mesh, double scale = 1.0);
// Writes OBJ + MTL (+ <stem>.png texture when the mesh has one).
void writeObj(const std::filesystem::path& file, const Mesh& mesh, double scale = 1.0);

}  // namespace gts
