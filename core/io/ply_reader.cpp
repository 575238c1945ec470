// A small PLY reader of our own: PCL's VTK-based loader drops BOP's texture_u/texture_v and
// per-face texcoord, and its native reader knows nothing of "comment TextureFile". Any element
// and property layout is accepted; what is not a known vertex or face property is skipped.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <tuple>
#include <vector>

#include "file_exists.h"
#include "gts/common/error.h"
#include "gts/common/numbers.h"
#include "mesh_formats.h"

namespace fs = std::filesystem;

namespace gts::detail {
namespace {

enum class Type { I8, U8, I16, U16, I32, U32, F32, F64 };
enum class Format { Ascii, BinaryLE, BinaryBE };

bool parseType(const std::string& s, Type& t) {
  static const std::map<std::string, Type> names = {
      {"char", Type::I8},   {"int8", Type::I8},     {"uchar", Type::U8},   {"uint8", Type::U8},
      {"short", Type::I16}, {"int16", Type::I16},   {"ushort", Type::U16}, {"uint16", Type::U16},
      {"int", Type::I32},   {"int32", Type::I32},   {"uint", Type::U32},   {"uint32", Type::U32},
      {"float", Type::F32}, {"float32", Type::F32}, {"double", Type::F64}, {"float64", Type::F64}};
  auto it = names.find(s);
  if (it == names.end()) return false;
  t = it->second;
  return true;
}

int sizeOf(Type t) {
  switch (t) {
    case Type::I8:
    case Type::U8:
      return 1;
    case Type::I16:
    case Type::U16:
      return 2;
    case Type::I32:
    case Type::U32:
    case Type::F32:
      return 4;
    case Type::F64:
      return 8;
  }
  return 1;
}

struct Property {
  std::string name;
  bool isList = false;
  Type countType = Type::U8, type = Type::F32;
};

struct Element {
  std::string name;
  std::size_t count = 0;
  std::vector<Property> props;
  int find(std::initializer_list<const char*> names) const {
    for (const char* n : names)
      for (std::size_t i = 0; i < props.size(); ++i)
        if (props[i].name == n) return int(i);
    return -1;
  }
};

struct Header {
  Format format = Format::Ascii;
  std::vector<Element> elements;
  std::string textureFile;
  std::size_t bodyOffset = 0;
};

Header parseHeader(const fs::path& file, const std::string& bytes) {
  Header h;
  std::istringstream in(bytes);
  std::string line;
  std::size_t offset = 0;
  bool first = true, sawFormat = false;
  while (std::getline(in, line)) {
    offset += line.size() + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (first) {
      if (line != "ply") throw Error(file, "not a PLY file (does not start with 'ply')");
      first = false;
      continue;
    }
    std::istringstream ls(line);
    std::string key;
    ls >> key;
    if (key == "end_header") {
      if (!sawFormat) throw Error(file, "PLY header has no format line");
      h.bodyOffset = offset;
      return h;
    } else if (key == "format") {
      std::string f;
      ls >> f;
      if (f == "ascii")
        h.format = Format::Ascii;
      else if (f == "binary_little_endian")
        h.format = Format::BinaryLE;
      else if (f == "binary_big_endian")
        h.format = Format::BinaryBE;
      else
        throw Error(file, "unknown PLY format '" + f + "'");
      sawFormat = true;
    } else if (key == "comment") {
      std::string tag;
      ls >> tag;
      if (tag == "TextureFile") {
        std::getline(ls >> std::ws, h.textureFile);
        while (!h.textureFile.empty() && std::isspace((unsigned char)h.textureFile.back()))
          h.textureFile.pop_back();
      }
    } else if (key == "element") {
      Element e;
      std::string countText;
      ls >> e.name >> countText;
      const std::optional<long long> count = parseInteger(countText);
      if (e.name.empty() || !count || *count < 0)
        throw Error(file, "bad PLY header line '" + line.substr(0, 80) + "'");
      e.count = std::size_t(*count);
      h.elements.push_back(e);
    } else if (key == "property") {
      if (h.elements.empty()) throw Error(file, "PLY property before any element: '" + line + "'");
      Property p;
      std::string t;
      ls >> t;
      if (t == "list") {
        std::string ct, vt;
        ls >> ct >> vt >> p.name;
        p.isList = true;
        if (!parseType(ct, p.countType) || !parseType(vt, p.type) || p.name.empty())
          throw Error(file, "bad PLY list property '" + line + "'");
      } else if (!parseType(t, p.type) || !(ls >> p.name)) {
        throw Error(file, "bad PLY property '" + line + "'");
      }
      h.elements.back().props.push_back(p);
    } else if (key != "obj_info" && !key.empty()) {
      throw Error(file, "unexpected PLY header line '" + line + "'");
    }
  }
  throw Error(file, first ? "empty file" : "PLY header has no end_header line");
}

// The values of the body one at a time, whatever its encoding.
class Body {
 public:
  Body(const fs::path& file, const std::string& bytes, const Header& h)
      : file_(file), bytes_(bytes), pos_(h.bodyOffset), format_(h.format) {
    const std::uint16_t one = 1;
    unsigned char low;
    std::memcpy(&low, &one, 1);
    swap_ = (format_ == Format::BinaryLE) != (low == 1);
  }

  void setWhere(const std::string& element, std::size_t index) {
    element_ = element;
    index_ = index;
  }

  double read(Type t) {
    if (format_ == Format::Ascii) return readAscii();
    const int n = sizeOf(t);
    if (pos_ + n > bytes_.size()) throw truncated();
    unsigned char b[8];
    for (int i = 0; i < n; ++i)
      b[i] = bytes_[pos_ + (swap_ ? n - 1 - i : i)];
    pos_ += n;
    switch (t) {
      case Type::I8:
        return get<std::int8_t>(b);
      case Type::U8:
        return get<std::uint8_t>(b);
      case Type::I16:
        return get<std::int16_t>(b);
      case Type::U16:
        return get<std::uint16_t>(b);
      case Type::I32:
        return get<std::int32_t>(b);
      case Type::U32:
        return get<std::uint32_t>(b);
      case Type::F32:
        return get<float>(b);
      case Type::F64:
        return get<double>(b);
    }
    return 0;
  }

  // A list's length, checked so that a corrupt count cannot make us allocate gigabytes.
  std::size_t readCount(Type t) {
    const double n = read(t);
    if (!(n >= 0) || n != std::floor(n) || n > 1e6)
      throw Error(file_, "bad list length " + std::to_string(n) + " in " + where());
    return std::size_t(n);
  }

 private:
  template <typename T>
  static double get(const unsigned char* b) {
    T v;
    std::memcpy(&v, b, sizeof v);
    return double(v);
  }

  double readAscii() {
    while (pos_ < bytes_.size() && std::isspace((unsigned char)bytes_[pos_]))
      ++pos_;
    if (pos_ >= bytes_.size()) throw truncated();
    std::size_t end = pos_;
    while (end < bytes_.size() && !std::isspace((unsigned char)bytes_[end]))
      ++end;
    const std::string_view word(bytes_.data() + pos_, end - pos_);
    const std::optional<double> v = parseDouble(word);
    if (!v)
      throw Error(file_,
                  "unparsable value '" + std::string(word.substr(0, 20)) + "' in " + where());
    pos_ = end;
    return *v;
  }

  std::string where() const { return element_ + " " + std::to_string(index_); }
  Error truncated() const { return Error(file_, "truncated: the data ends in " + where()); }

  const fs::path& file_;
  const std::string& bytes_;
  std::size_t pos_;
  Format format_;
  bool swap_ = false;
  std::string element_;
  std::size_t index_ = 0;
};

// Colour components are bytes in most files and [0, 1] floats in a few.
float colorValue(double v, Type t) {
  switch (t) {
    case Type::U8:
      return float(v / 255.0);
    case Type::U16:
      return float(v / 65535.0);
    default:
      return float(v);
  }
}

}  // namespace

Mesh readPly(const fs::path& file, double scale) {
  std::string bytes;
  {
    std::ifstream in(file, std::ios::binary);
    if (!in)
      throw Error(file, detail::fileExists(file) ? "cannot be opened (permission?)"
                                                 : "file does not exist");
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  const Header h = parseHeader(file, bytes);
  Body body(file, bytes, h);

  Mesh raw;
  std::vector<std::vector<int>> faces;
  std::vector<std::vector<float>> faceUv;  // per corner u, v when the file has "texcoord"
  bool anyFaceUv = false;
  for (const Element& e : h.elements) {
    const bool isVertex = e.name == "vertex", isFace = e.name == "face";
    const int ix = e.find({"x"}), iy = e.find({"y"}), iz = e.find({"z"});
    const int inx = e.find({"nx", "normal_x"}), iny = e.find({"ny", "normal_y"}),
              inz = e.find({"nz", "normal_z"});
    const int ir = e.find({"red", "diffuse_red", "r"}),
              ig = e.find({"green", "diffuse_green", "g"}),
              ib = e.find({"blue", "diffuse_blue", "b"});
    const int iu = e.find({"texture_u", "u", "s", "texture_s"}),
              iv = e.find({"texture_v", "v", "t", "texture_t"});
    const int iIdx = e.find({"vertex_indices", "vertex_index"}), iTc = e.find({"texcoord"});
    if (isVertex && (ix < 0 || iy < 0 || iz < 0))
      throw Error(file, "PLY vertex element has no x, y and z properties");
    if (isFace && (iIdx < 0 || !e.props[iIdx].isList))
      throw Error(file, "PLY face element has no vertex_indices list");
    const bool normals = isVertex && inx >= 0 && iny >= 0 && inz >= 0;
    const bool colors = isVertex && ir >= 0 && ig >= 0 && ib >= 0;
    const bool uvs = isVertex && iu >= 0 && iv >= 0;

    // An element without properties has no data however many it claims (a count of 10^18
    // would otherwise loop for ever); every other one reads at least a byte per element, so a
    // false count ends at the end of the file.
    if (e.props.empty()) continue;
    std::vector<double> scalar(e.props.size());
    std::vector<double> list;
    for (std::size_t i = 0; i < e.count; ++i) {
      body.setWhere(e.name, i);
      std::vector<int> corners;
      std::vector<float> tc;
      for (std::size_t p = 0; p < e.props.size(); ++p) {
        const Property& prop = e.props[p];
        if (!prop.isList) {
          scalar[p] = body.read(prop.type);
          continue;
        }
        list.resize(body.readCount(prop.countType));
        for (double& v : list)
          v = body.read(prop.type);
        if (isFace && int(p) == iIdx) {
          // A float-typed index list may hold anything; only whole numbers in int's range name
          // a vertex (converting others is undefined behaviour, found by fuzzing).
          for (double v : list) {
            if (!(v >= 0 && v <= double(std::numeric_limits<int>::max()) && v == std::floor(v)))
              throw Error(file, "face " + std::to_string(i) + " has vertex index " +
                                    formatGeneral(v, 10) + ", which is not a vertex number");
            corners.push_back(int(v));
          }
        }
        if (isFace && int(p) == iTc) tc.assign(list.begin(), list.end());
      }
      if (isVertex) {
        raw.vertices.emplace_back(float(scalar[ix] * scale), float(scalar[iy] * scale),
                                  float(scalar[iz] * scale));
        if (normals)
          raw.normals.emplace_back(float(scalar[inx]), float(scalar[iny]), float(scalar[inz]));
        if (colors)
          raw.colors.emplace_back(colorValue(scalar[ir], e.props[ir].type),
                                  colorValue(scalar[ig], e.props[ig].type),
                                  colorValue(scalar[ib], e.props[ib].type));
        if (uvs) raw.uvs.emplace_back(float(scalar[iu]), float(scalar[iv]));
      } else if (isFace) {
        if (!tc.empty() && tc.size() != 2 * corners.size())
          throw Error(file, "face " + std::to_string(i) + " has " + std::to_string(tc.size()) +
                                " texcoord values for " + std::to_string(corners.size()) +
                                " corners");
        anyFaceUv = anyFaceUv || !tc.empty();
        faces.push_back(std::move(corners));
        faceUv.push_back(std::move(tc));
      }
    }
  }

  // Checked once all elements are read: a file may list its faces before its vertices.
  for (std::size_t fi = 0; fi < faces.size(); ++fi)
    for (int c : faces[fi])
      if (c < 0 || std::size_t(c) >= raw.vertices.size())
        throw Error(file, "face " + std::to_string(fi) + " uses vertex " + std::to_string(c) +
                              " but there are " + std::to_string(raw.vertices.size()));
  Mesh mesh;
  if (!anyFaceUv) {
    mesh = std::move(raw);
    for (const auto& f : faces)
      for (std::size_t k = 1; k + 1 < f.size(); ++k)
        mesh.triangles.emplace_back(f[0], f[k], f[k + 1]);
  } else {
    // Per-corner UVs: a position gets one vertex per distinct UV it is used with (seams).
    std::map<std::tuple<int, float, float>, int> made;
    std::vector<int> ids;
    for (std::size_t fi = 0; fi < faces.size(); ++fi) {
      ids.clear();
      for (std::size_t k = 0; k < faces[fi].size(); ++k) {
        const int v = faces[fi][k];
        const float u = faceUv[fi].empty() ? 0.f : faceUv[fi][2 * k];
        const float w = faceUv[fi].empty() ? 0.f : faceUv[fi][2 * k + 1];
        auto [it, fresh] = made.emplace(std::make_tuple(v, u, w), int(mesh.vertices.size()));
        if (fresh) {
          mesh.vertices.push_back(raw.vertices[v]);
          if (!raw.normals.empty()) mesh.normals.push_back(raw.normals[v]);
          if (!raw.colors.empty()) mesh.colors.push_back(raw.colors[v]);
          mesh.uvs.emplace_back(u, w);
        }
        ids.push_back(it->second);
      }
      for (std::size_t k = 1; k + 1 < ids.size(); ++k)
        mesh.triangles.emplace_back(ids[0], ids[k], ids[k + 1]);
    }
  }
  if (!h.textureFile.empty()) mesh.texture = readTexture(file, h.textureFile);
  return mesh;
}

}  // namespace gts::detail
