// readMesh picks the reader by extension; the texture helpers are shared by PLY and OBJ.
#include "gts/io/mesh_io.h"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <vector>

#include "file_exists.h"
#include "gts/common/error.h"
#include "gts/dataset/plausible.h"
#include "gts/io/atomic_file.h"
#include "image_file.h"
#include "mesh_formats.h"

namespace fs = std::filesystem;

namespace gts {

Mesh readMesh(const fs::path& file, double scale) {
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  if (!detail::fileExists(file)) throw Error(file, "file does not exist");
  Mesh mesh;
  if (ext == ".ply")
    mesh = detail::readPly(file, scale);
  else if (ext == ".obj")
    mesh = detail::readObj(file, scale);
  else
    throw Error(file, "unknown mesh format '" + ext + "' (expected .ply or .obj)");
  // A NaN or absurd vertex would be copied into every export and abort the renderer.
  const std::string problem = problemWithMesh(mesh);
  if (!problem.empty()) throw Error(file, problem);
  const auto finite = [](const auto& v) { return v.allFinite(); };
  if (!std::all_of(mesh.normals.begin(), mesh.normals.end(), finite)) mesh.computeNormals();
  if (!std::all_of(mesh.uvs.begin(), mesh.uvs.end(), finite))
    throw Error(file, "a texture coordinate is not finite");
  if (!std::all_of(mesh.colors.begin(), mesh.colors.end(), finite))
    throw Error(file, "a vertex colour is not finite");
  return mesh;
}

namespace detail {

cv::Mat readTexture(const fs::path& mesh, const std::string& name) {
  const fs::path texture = mesh.parent_path() / name;
  if (!detail::fileExists(texture))
    throw Error(mesh, "names texture '" + name + "' but " + texture.string() + " does not exist");
  try {
    return readImage(texture, cv::IMREAD_COLOR);
  } catch (const Error& e) {
    throw Error(mesh, "names texture '" + name + "', but " + e.what());
  }
}

void writePng(const fs::path& file, const cv::Mat& texture) {
  std::vector<unsigned char> bytes;
  if (texture.empty() || !cv::imencode(".png", texture, bytes))
    throw Error(file, "cannot encode the image as PNG");
  writeAtomically(file, [&](const fs::path& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
    if (!out) throw Error(file, "cannot write the file (disk full or no permission?)");
  });
}

void checkMeshForWriting(const fs::path& file, const Mesh& mesh) {
  const std::size_t n = mesh.vertices.size();
  if (!mesh.normals.empty() && mesh.normals.size() != n)
    throw Error(file, "mesh to write has " + std::to_string(mesh.normals.size()) + " normals for " +
                          std::to_string(n) + " vertices");
  if (!mesh.uvs.empty() && mesh.uvs.size() != n)
    throw Error(file, "mesh to write has " + std::to_string(mesh.uvs.size()) + " UVs for " +
                          std::to_string(n) + " vertices");
  if (!mesh.colors.empty() && mesh.colors.size() != n)
    throw Error(file, "mesh to write has " + std::to_string(mesh.colors.size()) + " colours for " +
                          std::to_string(n) + " vertices");
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k)
      if (t[k] < 0 || std::size_t(t[k]) >= n)
        throw Error(file, "mesh to write has a triangle index " + std::to_string(t[k]) +
                              " out of range (" + std::to_string(n) + " vertices)");
}

}  // namespace detail
}  // namespace gts
