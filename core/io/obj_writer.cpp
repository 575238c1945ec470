// OBJ + MTL (+ PNG texture). Vertex colours go after the position ("v x y z r g b"), the
// extension MeshLab and Open3D read; every corner names its vertex's own uv and normal.
#include <cstdio>
#include <string>

#include "gts/common/error.h"
#include "gts/io/atomic_file.h"
#include "gts/io/mesh_io.h"
#include "mesh_formats.h"

namespace fs = std::filesystem;

namespace gts {
namespace {

void append(std::string& out, const char* fmt, double a, double b, double c) {
  char buf[128];
  std::snprintf(buf, sizeof buf, fmt, a, b, c);
  out += buf;
}

}  // namespace

void writeObj(const fs::path& file, const Mesh& mesh, double scale) {
  detail::checkMeshForWriting(file, mesh);
  const std::string stem = file.stem().string();
  const bool normals = !mesh.normals.empty(), colors = !mesh.colors.empty(),
             uvs = !mesh.uvs.empty(), texture = !mesh.texture.empty();

  std::string mtl =
      "# Written by GT Studio\nnewmtl material_0\nKa 1 1 1\nKd 1 1 1\nKs 0 0 0\n"
      "d 1\nillum 1\n";
  if (texture) mtl += "map_Kd " + stem + ".png\n";

  std::string out = "# Written by GT Studio\nmtllib " + stem + ".mtl\nusemtl material_0\n";
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const auto& v = mesh.vertices[i];
    append(out, "v %.9g %.9g %.9g", v.x() * scale, v.y() * scale, v.z() * scale);
    if (colors)
      append(out, " %.6g %.6g %.6g", mesh.colors[i].x(), mesh.colors[i].y(), mesh.colors[i].z());
    out += "\n";
  }
  for (const auto& t : mesh.uvs) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "vt %.9g %.9g\n", t.x(), t.y());
    out += buf;
  }
  for (const auto& n : mesh.normals)
    append(out, "vn %.9g %.9g %.9g\n", n.x(), n.y(), n.z());
  for (const auto& t : mesh.triangles) {
    out += "f";
    for (int k = 0; k < 3; ++k) {
      const std::string i = std::to_string(t[k] + 1);
      out += " " + i;
      if (uvs || normals) out += "/" + (uvs ? i : std::string());
      if (normals) out += "/" + i;
    }
    out += "\n";
  }

  if (texture) detail::writePng(file.parent_path() / (stem + ".png"), mesh.texture);
  writeTextAtomically(file.parent_path() / (stem + ".mtl"), mtl);
  writeTextAtomically(file, out);
}

}  // namespace gts
