// The models folder: models.json plus one little-endian binary file per object.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "gts/common/error.h"
#include "gts/common/numbers.h"
#include "gts/dataset/dataset.h"
#include "gts/detect/models.h"
#include "gts/io/atomic_file.h"
#include "gts/io/staged_folder.h"

namespace fs = std::filesystem;

namespace gts::detect {

namespace {

constexpr char kMagic[8] = {'G', 'T', 'S', 'M', 'O', 'D', 'L', '1'};
constexpr const char* kFormat = "gtstudio-models";

// 64-bit FNV-1a: a content fingerprint, not a defence against tampering (nothing here is
// adversarial, and it needs no library).
struct Fnv {
  std::uint64_t h = 1469598103934665603ull;
  void add(const void* data, std::size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) {
      h ^= p[i];
      h *= 1099511628211ull;
    }
  }
  void add(const std::string& s) {
    add(s.data(), s.size());
    add("\0", 1);
  }
  void addFile(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    if (!in) throw Error(file, "cannot be read (needed to check the models against it)");
    std::vector<char> buf(1 << 16);
    while (in) {
      in.read(buf.data(), std::streamsize(buf.size()));
      add(buf.data(), std::size_t(in.gcount()));
    }
  }
  std::string hex() const {
    std::ostringstream o;
    o << std::hex << h;
    return o.str();
  }
};

nlohmann::json paramsJson(const TrainingParams& p) {
  const FeatureParams& f = p.features;
  nlohmann::json j = {{"leaf", p.leaf},
                      {"hold_out_every", p.holdOutEvery},
                      {"hold_out_eps3d", p.holdOutEps3d},
                      {"rendered_views", p.renderedViews},
                      {"stride", f.stride},
                      {"sift_patch_m", f.siftPatchMetres},
                      {"sift_patch_px", {f.minSiftPatchPx, f.maxSiftPatchPx}},
                      {"shape_radius_m", f.shapeRadiusMetres},
                      {"shape_bins", {f.shapeRadialBins, f.shapeAngularBins}},
                      {"edges", {f.edgeLow, f.edgeHigh, f.edgeStride}}};
  // Written only when it is not the paper's L*a*b*, the one colour space before the key: models
  // trained then keep their input hash, and so stay current.
  if (f.colorSpace != FeatureParams::ColorSpace::Lab) j["color_space"] = toString(f.colorSpace);
  return j;
}

TrainingParams paramsFrom(const nlohmann::json& j) {
  TrainingParams p;
  FeatureParams& f = p.features;
  p.leaf = j.at("leaf").get<double>();
  p.holdOutEvery = j.at("hold_out_every").get<int>();
  p.holdOutEps3d = j.at("hold_out_eps3d").get<double>();
  p.renderedViews = j.value("rendered_views", p.renderedViews);
  f.stride = j.at("stride").get<int>();
  f.siftPatchMetres = j.at("sift_patch_m").get<double>();
  f.minSiftPatchPx = j.at("sift_patch_px").at(0).get<double>();
  f.maxSiftPatchPx = j.at("sift_patch_px").at(1).get<double>();
  f.shapeRadiusMetres = j.at("shape_radius_m").get<double>();
  f.shapeRadialBins = j.at("shape_bins").at(0).get<int>();
  f.shapeAngularBins = j.at("shape_bins").at(1).get<int>();
  f.edgeLow = j.at("edges").at(0).get<double>();
  f.edgeHigh = j.at("edges").at(1).get<double>();
  f.edgeStride = j.at("edges").at(2).get<int>();
  // Models from before the key have the paper's L*a*b* colour.
  f.colorSpace = colorSpaceFromString(j.value("color_space", std::string("lab")));
  return p;
}

template <typename T>
void put(std::ofstream& o, const T& v) {
  o.write(reinterpret_cast<const char*>(&v), sizeof v);
}

class Reader {
 public:
  explicit Reader(const fs::path& file) : file_(file), in_(file, std::ios::binary) {
    if (!in_) throw Error(file, "cannot be opened");
    in_.seekg(0, std::ios::end);
    size_ = std::uint64_t(in_.tellg());
    in_.seekg(0);
  }
  template <typename T>
  T get() {
    T v;
    bytes(&v, sizeof v);
    return v;
  }
  void bytes(void* p, std::uint64_t n) {
    if (n > size_ - std::uint64_t(in_.tellg()) ||
        !in_.read(static_cast<char*>(p), std::streamsize(n)))
      throw Error(file_, "truncated or damaged model file");
  }
  // A count of items of `itemBytes` each that must still fit in the file.
  std::uint32_t count(std::uint64_t itemBytes) {
    const auto n = get<std::uint32_t>();
    if (itemBytes > 0 && n > (size_ - std::uint64_t(in_.tellg())) / itemBytes)
      throw Error(file_, "damaged model file: a count of " + std::to_string(n) +
                             " items does not fit in the file");
    return n;
  }
  bool atEnd() { return std::uint64_t(in_.tellg()) == size_; }

 private:
  fs::path file_;
  std::ifstream in_;
  std::uint64_t size_ = 0;
};

void writeFeatures(std::ofstream& out, const Features& f) {
  put(out, std::uint32_t(f.size()));
  put(out, std::uint32_t(f.size() > 0 ? f.descriptors.cols : 0));
  for (int i = 0; i < f.size(); ++i)
    out.write(reinterpret_cast<const char*>(f.descriptors.ptr<float>(i)),
              std::streamsize(sizeof(float) * std::size_t(f.descriptors.cols)));
  for (const Eigen::Vector3f& p : f.points)
    out.write(reinterpret_cast<const char*>(p.data()), sizeof(float) * 3);
}

void readFeatures(Reader& r, Features& f, const fs::path& file) {
  const std::uint32_t n = r.count(1);
  const auto cols = r.get<std::uint32_t>();
  if (cols > 4096 || (n > 0 && cols == 0))
    throw Error(file, "damaged model file: descriptor length " + std::to_string(cols));
  if (std::uint64_t(n) * (cols + 3) * sizeof(float) > std::uint64_t(1) << 40)
    throw Error(file, "damaged model file: too many features");
  f.descriptors.create(int(n), int(cols), CV_32F);
  for (std::uint32_t i = 0; i < n; ++i)
    r.bytes(f.descriptors.ptr<float>(int(i)), sizeof(float) * cols);
  f.points.resize(n);
  for (Eigen::Vector3f& p : f.points) {
    r.bytes(p.data(), sizeof(float) * 3);
    if (!p.allFinite()) throw Error(file, "damaged model file: a feature point is not finite");
  }
  f.pixels.assign(n, cv::Point(-1, -1));
}

void writeObject(const TrainedObject& o, const fs::path& file) {
  writeAtomically(file, [&](const fs::path& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    out.write(kMagic, sizeof kMagic);
    put(out, std::uint32_t(kModalities));
    for (const Features& f : o.features)
      writeFeatures(out, f);
    put(out, std::uint32_t(o.cloud.size()));
    for (std::size_t i = 0; i < o.cloud.size(); ++i) {
      out.write(reinterpret_cast<const char*>(o.cloud[i].data()), sizeof(float) * 3);
      out.write(reinterpret_cast<const char*>(&o.cloudColor[i][0]), 3);
    }
    put(out, std::uint32_t(o.heldOut.size()));
    for (const TrainedObject::HeldOutView& h : o.heldOut) {
      writeFeatures(out, h.color);
      put(out, std::int32_t(h.begin));
      put(out, std::int32_t(h.end));
    }
    if (!out) throw Error(tmp, "cannot be written");
  });
}

void readObject(TrainedObject& o, const fs::path& file) {
  Reader r(file);
  char magic[sizeof kMagic];
  r.bytes(magic, sizeof magic);
  if (std::memcmp(magic, kMagic, sizeof kMagic) != 0)
    throw Error(file, "not a GT Studio model file (or one of another version)");
  if (r.get<std::uint32_t>() != std::uint32_t(kModalities))
    throw Error(file, "damaged model file: wrong number of feature models");
  for (Features& f : o.features)
    readFeatures(r, f, file);
  const std::uint32_t n = r.count(15);
  o.cloud.resize(n);
  o.cloudColor.resize(n);
  for (std::uint32_t i = 0; i < n; ++i) {
    r.bytes(o.cloud[i].data(), sizeof(float) * 3);
    r.bytes(&o.cloudColor[i][0], 3);
    if (!o.cloud[i].allFinite()) throw Error(file, "damaged model file: a point is not finite");
  }
  o.heldOut.resize(r.count(16));
  const int colorRows = o.of(Modality::Color).size();
  for (TrainedObject::HeldOutView& h : o.heldOut) {
    readFeatures(r, h.color, file);
    h.begin = r.get<std::int32_t>();
    h.end = r.get<std::int32_t>();
    if (h.begin < 0 || h.end < h.begin || h.end > colorRows)
      throw Error(file, "damaged model file: a held-out view's rows are out of range");
  }
  if (!r.atEnd()) throw Error(file, "damaged model file: data after the end");
}

std::string objectFile(int id) {
  return "object_" + std::to_string(id) + ".bin";
}

}  // namespace

std::string trainingInputHash(const Dataset& dataset, const TrainingParams& params) {
  Fnv h;
  h.add(std::to_string(kModelsVersion));
  h.add(paramsJson(params).dump());
  for (const ObjectModel& m : dataset.models()) {
    h.add(std::to_string(m.id));
    // Rendered training views come from the mesh file. The texture it names is not hashed (its
    // name is inside the mesh file): replacing only a texture image is not seen as stale.
    if (m.trainingViews.empty() && !m.meshFile.empty()) {
      h.add(m.meshFile.filename().string());
      h.addFile(m.meshFile);
    }
    for (const TrainingView& v : m.trainingViews) {
      for (const fs::path& f : {v.cloud, v.indices, v.pose, v.color, v.depth, v.mask})
        if (!f.empty()) {
          h.add(f.filename().string());
          h.addFile(f);
        }
      // BOP: the camera and the pose come from the scene's index, not from a file of their own.
      if (v.cameraToObject)
        for (int i = 0; i < 16; ++i)
          h.add(formatNumber(v.cameraToObject->matrix()(i / 4, i % 4)));
      if (v.intrinsics)
        for (double x :
             {v.intrinsics->fx, v.intrinsics->fy, v.intrinsics->cx, v.intrinsics->cy, v.depthScale})
          h.add(formatNumber(x));
    }
  }
  return h.hex();
}

void writeModelSet(const ModelSet& set, const fs::path& folder, bool force) {
  StagedFolder staged(folder, force, "models");
  nlohmann::json objects = nlohmann::json::array();
  for (const TrainedObject& o : set.objects) {
    writeObject(o, staged.path() / objectFile(o.objectId));
    objects.push_back({{"id", o.objectId},
                       {"name", o.name},
                       {"file", objectFile(o.objectId)},
                       {"training_views", o.trainingViews},
                       {"features",
                        {o.of(Modality::Sift).size(), o.of(Modality::Color).size(),
                         o.of(Modality::Shape).size()}},
                       {"cloud_points", o.cloud.size()},
                       {"view_up", {o.viewUp.x(), o.viewUp.y(), o.viewUp.z()}}});
  }
  const nlohmann::json j = {{"format", kFormat},
                            {"version", kModelsVersion},
                            {"dataset", set.dataset.string()},
                            {"input_hash", set.inputHash},
                            {"params", paramsJson(set.params)},
                            {"objects", objects}};
  writeTextAtomically(staged.path() / "models.json", j.dump(2) + "\n");
  staged.commit();
}

ModelSet readModelSet(const fs::path& folder) {
  const fs::path index = folder / "models.json";
  if (!fs::is_directory(folder)) throw Error(folder, "is not a folder (expected a models folder)");
  if (!fs::exists(index))
    throw Error(folder,
                "is not a models folder (no models.json; make one with gtstudio-cli train)");
  nlohmann::json j;
  try {
    std::ifstream in(index);
    j = nlohmann::json::parse(in);
  } catch (const std::exception& e) {
    throw Error(index, std::string("is not valid JSON: ") + e.what());
  }
  ModelSet set;
  try {
    if (j.value("format", "") != kFormat) throw Error(index, "is not a GT Studio models index");
    const int version = j.at("version").get<int>();
    if (version != kModelsVersion)
      throw Error(index, "was written by models version " + std::to_string(version) +
                             "; this GT Studio reads version " + std::to_string(kModelsVersion) +
                             " (train again)");
    set.dataset = j.at("dataset").get<std::string>();
    set.inputHash = j.at("input_hash").get<std::string>();
    set.params = paramsFrom(j.at("params"));
    for (const auto& o : j.at("objects")) {
      TrainedObject t;
      t.objectId = o.at("id").get<int>();
      t.name = o.at("name").get<std::string>();
      t.trainingViews = o.at("training_views").get<int>();
      const std::string file = o.at("file").get<std::string>();
      if (file != objectFile(t.objectId)) throw Error(index, "names an unexpected file " + file);
      const auto up = o.at("view_up").get<std::vector<float>>();
      if (up.size() != 3)
        throw Error(index, "object " + std::to_string(t.objectId) + ": view_up needs 3 numbers");
      t.viewUp = Eigen::Vector3f(up[0], up[1], up[2]);
      if (!t.viewUp.allFinite() || (std::fabs(t.viewUp.norm() - 1) > 1e-3 && !t.viewUp.isZero()))
        throw Error(index, "object " + std::to_string(t.objectId) +
                               ": view_up is neither a unit vector nor zero");
      readObject(t, folder / file);
      set.objects.push_back(std::move(t));
    }
  } catch (const nlohmann::json::exception& e) {
    throw Error(index, std::string("is missing a field or has a wrong one: ") + e.what());
  } catch (const std::invalid_argument& e) {
    throw Error(index, e.what());
  }
  return set;
}

void requireCurrent(const ModelSet& set, const Dataset& dataset, const fs::path& folder) {
  if (trainingInputHash(dataset, set.params) == set.inputHash) return;
  const bool sameRoot = fs::weakly_canonical(set.dataset) == fs::weakly_canonical(dataset.root());
  throw Error(folder, sameRoot ? "is stale: the training views of " + dataset.root().string() +
                                     " changed since these models were trained (train again)"
                               : "was trained from " + set.dataset.string() + ", not from " +
                                     dataset.root().string() +
                                     " (its training views differ; train on this dataset)");
}

void requireOutsideDataset(const std::filesystem::path& folder,
                           const std::filesystem::path& datasetRoot) {
  const auto out = std::filesystem::weakly_canonical(folder);
  const auto root = std::filesystem::weakly_canonical(datasetRoot);
  const auto rel = out.lexically_relative(root);
  if (!rel.empty() && *rel.begin() != "..")
    throw Error(folder, "is inside the dataset " + datasetRoot.string() +
                            "; models are never written into a dataset");
}

}  // namespace gts::detect
