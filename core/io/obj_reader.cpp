// Wavefront OBJ: v (optionally with r g b), vt, vn, f with any of the v, v/vt, v//vn, v/vt/vn
// corner forms (negative indices count from the end), polygons fanned into triangles; mtllib's
// map_Kd gives the texture. A mesh has one UV and normal per vertex, so every distinct
// (position, uv, normal) triple of the faces becomes its own vertex.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "file_exists.h"
#include "gts/common/error.h"
#include "gts/common/numbers.h"
#include "mesh_formats.h"

namespace fs = std::filesystem;

namespace gts::detail {
namespace {

std::string restOfLine(std::istringstream& ls) {
  std::string s;
  std::getline(ls >> std::ws, s);
  while (!s.empty() && std::isspace((unsigned char)s.back()))
    s.pop_back();
  return s;
}

// The numbers at the start of the rest of the line, up to the first word that is not one; read
// with from_chars, so a comma-decimal locale cannot turn "0.5" into 0.
std::vector<double> leadingNumbers(std::istringstream& ls) {
  std::vector<double> out;
  for (std::string word; ls >> word;) {
    const std::optional<double> v = parseDouble(word);
    if (!v) break;
    out.push_back(*v);
  }
  return out;
}

bool finite(const std::vector<double>& v, std::size_t n) {
  return std::all_of(v.begin(), v.begin() + std::ptrdiff_t(n),
                     [](double x) { return std::isfinite(x); });
}

// map_Kd of every material of an MTL file. Options (-s 1 1 1, -bm 0.5, ...) precede the file
// name, which we take as the last word.
std::map<std::string, std::string> readMaterials(const fs::path& mtl) {
  std::ifstream in(mtl);
  if (!in) throw Error(mtl, "material library does not exist or cannot be read");
  std::map<std::string, std::string> maps;
  std::string current, line;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string key;
    ls >> key;
    if (key == "newmtl") {
      current = restOfLine(ls);
    } else if (key == "map_Kd") {
      std::string word, last;
      while (ls >> word)
        last = word;
      if (!last.empty()) maps[current] = last;
    }
  }
  return maps;
}

// 1-based or negative OBJ index -> 0-based; -1 when absent.
int resolve(const fs::path& file, int line, const std::string& s, std::size_t count) {
  if (s.empty()) return -1;
  const std::optional<int> parsed = parseInt(s);
  if (!parsed) throw Error(file, "line " + std::to_string(line) + ": bad face index '" + s + "'");
  const int i = *parsed;
  const long long r = i > 0 ? i - 1 : (long long)count + i;
  if (i == 0 || r < 0 || r >= (long long)count)
    throw Error(file, "line " + std::to_string(line) + ": face index " + s + " out of range (" +
                          std::to_string(count) + " defined)");
  return int(r);
}

using Corner = std::tuple<int, int, int>;  // position, texcoord, normal; -1 when absent

// The first (uv, normal) a position is used with keeps the position's own index, so a file we
// wrote reads back in its vertex order; further combinations are appended as seam copies.
Mesh buildMesh(const std::vector<Eigen::Vector3f>& positions,
               const std::vector<Eigen::Vector3f>& colors,
               const std::vector<Eigen::Vector2f>& texcoords,
               const std::vector<Eigen::Vector3f>& normals,
               const std::vector<std::vector<Corner>>& faces) {
  Mesh mesh;
  mesh.vertices = positions;
  const bool withColors = !colors.empty() && colors.size() == positions.size();
  if (withColors) mesh.colors = colors;
  mesh.uvs.assign(positions.size(), Eigen::Vector2f::Zero());
  mesh.normals.assign(positions.size(), Eigen::Vector3f::Zero());
  std::vector<char> claimed(positions.size(), 0);
  std::map<Corner, int> made;
  bool allUv = true, allNormals = true;
  for (const auto& face : faces) {
    std::vector<int> ids;
    for (const Corner& c : face) {
      const auto [v, t, n] = c;
      allUv = allUv && t >= 0;
      allNormals = allNormals && n >= 0;
      auto it = made.find(c);
      int id;
      if (it != made.end()) {
        id = it->second;
      } else {
        id = claimed[v] ? int(mesh.vertices.size()) : v;
        if (claimed[v]) {
          mesh.vertices.push_back(positions[v]);
          mesh.uvs.emplace_back();
          mesh.normals.emplace_back();
          if (withColors) mesh.colors.push_back(colors[v]);
        }
        claimed[v] = 1;
        mesh.uvs[id] = t >= 0 ? texcoords[t] : Eigen::Vector2f::Zero();
        mesh.normals[id] = n >= 0 ? normals[n] : Eigen::Vector3f::Zero();
        made.emplace(c, id);
      }
      ids.push_back(id);
    }
    for (std::size_t k = 1; k + 1 < ids.size(); ++k)
      mesh.triangles.emplace_back(ids[0], ids[k], ids[k + 1]);
  }
  if (texcoords.empty() || !allUv) mesh.uvs.clear();
  if (normals.empty())
    mesh.normals.clear();
  else if (!allNormals)
    mesh.computeNormals();  // some corners have none: derive them all
  return mesh;
}

}  // namespace

Mesh readObj(const fs::path& file, double scale) {
  std::ifstream in(file);
  if (!in)
    throw Error(
        file, detail::fileExists(file) ? "cannot be opened (permission?)" : "file does not exist");
  std::vector<Eigen::Vector3f> positions, normals, colors;
  std::vector<Eigen::Vector2f> texcoords;
  std::vector<std::vector<Corner>> faces;
  std::vector<std::string> libraries, usedMaterials;
  std::string line;
  for (int lineNo = 1; std::getline(in, line); ++lineNo) {
    std::istringstream ls(line);
    std::string key;
    ls >> key;
    const auto bad = [&](const std::string& what) {
      return Error(file, "line " + std::to_string(lineNo) + ": " + what);
    };
    if (key == "v") {
      const std::vector<double> n = leadingNumbers(ls);
      if (n.size() < 3) throw bad("vertex needs three numbers");
      if (!finite(n, 3)) throw bad("vertex has a non-finite coordinate");
      positions.emplace_back(float(n[0] * scale), float(n[1] * scale), float(n[2] * scale));
      if (n.size() >= 6) colors.emplace_back(float(n[3]), float(n[4]), float(n[5]));
    } else if (key == "vt") {
      const std::vector<double> n = leadingNumbers(ls);
      if (n.empty()) throw bad("texture coordinate needs a number");
      if (!finite(n, std::min<std::size_t>(2, n.size())))
        throw bad("texture coordinate is not finite");
      texcoords.emplace_back(float(n[0]), float(n.size() > 1 ? n[1] : 0.0));
    } else if (key == "vn") {
      const std::vector<double> n = leadingNumbers(ls);
      if (n.size() < 3) throw bad("normal needs three numbers");
      normals.emplace_back(float(n[0]), float(n[1]), float(n[2]));
    } else if (key == "f") {
      std::vector<Corner> face;
      for (std::string corner; ls >> corner;) {
        std::string parts[3];
        std::size_t p = 0;
        for (char c : corner) {
          if (c == '/') {
            if (++p > 2) throw bad("bad face corner '" + corner + "'");
          } else {
            parts[p] += c;
          }
        }
        const int v = resolve(file, lineNo, parts[0], positions.size());
        if (v < 0) throw bad("face corner '" + corner + "' has no vertex index");
        face.emplace_back(v, resolve(file, lineNo, parts[1], texcoords.size()),
                          resolve(file, lineNo, parts[2], normals.size()));
      }
      if (face.size() < 3) throw bad("face with fewer than three corners");
      faces.push_back(std::move(face));
    } else if (key == "mtllib") {
      libraries.push_back(restOfLine(ls));
    } else if (key == "usemtl") {
      usedMaterials.push_back(restOfLine(ls));
    }
  }
  Mesh mesh = buildMesh(positions, colors, texcoords, normals, faces);

  // One texture per mesh: the first used material that has a map_Kd (or, without usemtl, the
  // first material that has one).
  for (const auto& lib : libraries) {
    const fs::path mtl = file.parent_path() / lib;
    const auto maps = readMaterials(mtl);
    std::string chosen;
    for (const auto& m : usedMaterials)
      if (maps.count(m)) {
        chosen = maps.at(m);
        break;
      }
    if (chosen.empty() && usedMaterials.empty() && !maps.empty()) chosen = maps.begin()->second;
    if (!chosen.empty()) {
      mesh.texture = readTexture(mtl, chosen);
      break;
    }
  }
  return mesh;
}

}  // namespace gts::detail
