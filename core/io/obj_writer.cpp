// OBJ + MTL (+ PNG texture). Vertex colours go after the position ("v x y z r g b"), the
// extension MeshLab and Open3D read; every corner names its vertex's own uv and normal.
#include <string>

#include "gts/common/error.h"
#include "gts/common/numbers.h"
#include "gts/io/atomic_file.h"
#include "gts/io/mesh_io.h"
#include "mesh_formats.h"

namespace fs = std::filesystem;

namespace gts {
namespace {

// " a b c" with `digits` significant digits (9 keep a float exact), whatever the locale.
void append(std::string& out, double a, double b, double c, int digits) {
  for (double v : {a, b, c})
    out += " " + formatGeneral(v, digits);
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
    out += "v";
    append(out, v.x() * scale, v.y() * scale, v.z() * scale, 9);
    if (colors) append(out, mesh.colors[i].x(), mesh.colors[i].y(), mesh.colors[i].z(), 6);
    out += "\n";
  }
  for (const auto& t : mesh.uvs)
    out += "vt " + formatGeneral(t.x(), 9) + " " + formatGeneral(t.y(), 9) + "\n";
  for (const auto& n : mesh.normals) {
    out += "vn";
    append(out, n.x(), n.y(), n.z(), 9);
    out += "\n";
  }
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
