// Binary little-endian PLY in the property names BOP and MeshLab read: x y z, nx ny nz,
// red green blue (bytes), texture_u texture_v, and the texture named in "comment TextureFile".
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>

#include "gts/common/error.h"
#include "gts/io/atomic_file.h"
#include "gts/io/mesh_io.h"
#include "mesh_formats.h"

namespace fs = std::filesystem;

namespace gts {
namespace {

// Little-endian bytes of a value whatever the host's byte order.
template <typename T>
void put(std::string& out, T value) {
  static_assert(sizeof(T) == 4 || sizeof(T) == 1, "PLY writer uses 1- and 4-byte values");
  std::uint32_t bits = 0;
  if constexpr (sizeof(T) == 4) {
    std::memcpy(&bits, &value, 4);
  } else {
    bits = std::uint8_t(value);
  }
  for (std::size_t i = 0; i < sizeof(T); ++i)
    out.push_back(char((bits >> (8 * i)) & 0xff));
}

std::uint8_t toByte(float c) {
  const float v = std::round(std::min(1.f, std::max(0.f, c)) * 255.f);
  return std::uint8_t(v);
}

}  // namespace

void writePly(const fs::path& file, const Mesh& mesh, double scale) {
  detail::checkMeshForWriting(file, mesh);
  const std::size_t n = mesh.vertices.size();
  const bool normals = !mesh.normals.empty(), colors = !mesh.colors.empty(),
             uvs = !mesh.uvs.empty(), texture = !mesh.texture.empty();
  const std::string textureName = file.stem().string() + ".png";

  std::string out = "ply\nformat binary_little_endian 1.0\ncomment Written by GT Studio\n";
  if (texture) out += "comment TextureFile " + textureName + "\n";
  out += "element vertex " + std::to_string(n) + "\n";
  out += "property float x\nproperty float y\nproperty float z\n";
  if (normals) out += "property float nx\nproperty float ny\nproperty float nz\n";
  if (colors) out += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  if (uvs) out += "property float texture_u\nproperty float texture_v\n";
  out += "element face " + std::to_string(mesh.triangles.size()) + "\n";
  out += "property list uchar int vertex_indices\nend_header\n";

  for (std::size_t i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k)
      put(out, float(mesh.vertices[i][k] * scale));
    if (normals)
      for (int k = 0; k < 3; ++k)
        put(out, mesh.normals[i][k]);
    if (colors)
      for (int k = 0; k < 3; ++k)
        put(out, toByte(mesh.colors[i][k]));
    if (uvs)
      for (int k = 0; k < 2; ++k)
        put(out, mesh.uvs[i][k]);
  }
  for (const auto& t : mesh.triangles) {
    put(out, std::uint8_t(3));
    for (int k = 0; k < 3; ++k)
      put(out, std::int32_t(t[k]));
  }

  // The texture first: a PLY that names a texture not yet there would be unreadable.
  if (texture) detail::writePng(file.parent_path() / textureName, mesh.texture);
  writeTextAtomically(file, out);
}

}  // namespace gts
