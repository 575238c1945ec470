// The corrections of a project as JSON:
//   "corrections": {
//     "instances": [{"scene", "view", "obj", "k",             the instance's key
//                    "added": {"pose", "label", "provenance", "visible_fraction"},   optional
//                    "from_hypothesis": {"scene", "view", "index", "obj", "score"},  optional
//                    "label", "provenance", "visible_fraction", "pose", "removed"}], optional
//     "rejected_hypotheses": [{"scene", "view", "index", "obj", "score"}],
//     "change_log": [{"time", "action", "scene", "view", "obj", "index", "field", "old", "new",
//                     "reason", "command"}]}
// Poses are 16 numbers, row-major, model -> camera, metres. nlohmann writes doubles with
// round-trip precision, so poses and scores read back bit-identical.
#include "corrections_json.h"

#include <cmath>
#include <string>

#include "gts/common/error.h"

using nlohmann::json;

namespace gts::detail {

namespace {

json poseJson(const Eigen::Isometry3d& pose) {
  json a = json::array();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c)
      a.push_back(pose.matrix()(r, c));
  return a;
}

json hypothesisJson(const HypothesisKey& k) {
  return {{"scene", k.sceneId},
          {"view", k.viewId},
          {"index", k.index},
          {"obj", k.objectId},
          {"score", k.score}};
}

// What is wrong with one entry; turned into a gts::Error naming the file and the entry.
struct Bad {
  std::string what;
};

Eigen::Isometry3d poseFrom(const json& j) {
  if (!j.is_array() || j.size() != 16) throw Bad{"\"pose\" must hold 16 numbers"};
  Eigen::Matrix4d m;
  for (int i = 0; i < 16; ++i) {
    if (!j[i].is_number()) throw Bad{"\"pose\" must hold 16 numbers"};
    m(i / 4, i % 4) = j[i].get<double>();
    if (!std::isfinite(m(i / 4, i % 4))) throw Bad{"\"pose\" has a non-finite number"};
  }
  // A pose must be rigid: anything else would silently shear or scale a model.
  const Eigen::Matrix3d r = m.topLeftCorner<3, 3>();
  if ((m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).norm() > 1e-9 ||
      (r.transpose() * r - Eigen::Matrix3d::Identity()).norm() > 1e-6 || r.determinant() < 0)
    throw Bad{"\"pose\" is not a rigid transform (rotation and translation)"};
  Eigen::Isometry3d pose;
  pose.matrix() = m;
  return pose;
}

double fractionFrom(const json& j) {
  const double f = j.get<double>();
  if (!(f >= 0.0 && f <= 1.0)) throw Bad{"\"visible_fraction\" must be in [0, 1]"};
  return f;
}

HypothesisKey hypothesisFrom(const json& j) {
  HypothesisKey k{j.at("scene").get<int>(), j.at("view").get<int>(), j.at("index").get<int>(),
                  j.at("obj").get<int>(), j.at("score").get<double>()};
  if (!std::isfinite(k.score)) throw Bad{"\"score\" must be finite"};
  return k;
}

json instanceJson(const InstanceKey& k, const InstanceEdit& e) {
  json j{{"scene", k.sceneId}, {"view", k.viewId}, {"obj", k.objectId}, {"k", k.instanceIndex}};
  if (e.added) {
    json a{{"pose", poseJson(e.added->pose)},
           {"label", toString(e.added->label)},
           {"provenance", toString(e.added->provenance)}};
    if (e.added->visibleFraction) a["visible_fraction"] = *e.added->visibleFraction;
    j["added"] = a;
  }
  if (e.fromHypothesis) j["from_hypothesis"] = hypothesisJson(*e.fromHypothesis);
  if (e.label) {
    j["label"] = toString(e.label->label);
    j["provenance"] = toString(e.label->provenance);
  }
  if (e.visibleFraction) j["visible_fraction"] = *e.visibleFraction;
  if (e.pose) j["pose"] = poseJson(*e.pose);
  if (e.removed) j["removed"] = true;
  return j;
}

std::pair<InstanceKey, InstanceEdit> instanceFrom(const json& j) {
  const InstanceKey k{j.at("scene").get<int>(), j.at("view").get<int>(), j.at("obj").get<int>(),
                      j.at("k").get<int>()};
  InstanceEdit e;
  if (j.contains("added")) {
    const json& a = j.at("added");
    GtInstance g;
    g.objectId = k.objectId;
    g.instanceIndex = k.instanceIndex;
    g.pose = poseFrom(a.at("pose"));
    g.label = visibilityLabelFromString(a.at("label").get<std::string>());
    g.provenance = provenanceFromString(a.at("provenance").get<std::string>());
    if (a.contains("visible_fraction")) g.visibleFraction = fractionFrom(a.at("visible_fraction"));
    e.added = g;
  }
  if (j.contains("from_hypothesis")) e.fromHypothesis = hypothesisFrom(j.at("from_hypothesis"));
  if (j.contains("label"))
    e.label = InstanceEdit::Label{visibilityLabelFromString(j.at("label").get<std::string>()),
                                  provenanceFromString(j.at("provenance").get<std::string>())};
  if (j.contains("visible_fraction")) e.visibleFraction = fractionFrom(j.at("visible_fraction"));
  if (j.contains("pose")) e.pose = poseFrom(j.at("pose"));
  e.removed = j.value("removed", false);
  return {k, e};
}

json changeJson(const ChangeEntry& e) {
  const Change& c = e.change;
  return {{"time", e.time},    {"action", e.action}, {"scene", c.sceneId},   {"view", c.viewId},
          {"obj", c.objectId}, {"index", c.index},   {"field", c.field},     {"old", c.oldValue},
          {"new", c.newValue}, {"reason", e.reason}, {"command", e.command}, {"step", e.step}};
}

ChangeEntry changeFrom(const json& j) {
  ChangeEntry e;
  e.time = j.at("time").get<std::string>();
  e.action = j.at("action").get<std::string>();
  e.change = Change{j.at("scene").get<int>(),         j.at("view").get<int>(),
                    j.at("obj").get<int>(),           j.at("index").get<int>(),
                    j.at("field").get<std::string>(), j.at("old").get<std::string>(),
                    j.at("new").get<std::string>()};
  e.reason = j.value("reason", std::string());
  e.command = j.value("command", std::string());
  e.step = j.value("step", 0L);  // absent in projects written before steps were kept
  return e;
}

const json& arrayAt(const json& j, const char* name) {
  static const json empty = json::array();
  if (!j.contains(name)) return empty;
  if (!j.at(name).is_array()) throw Bad{std::string("\"") + name + "\" must be a list"};
  return j.at(name);
}

}  // namespace

json correctionsToJson(const Corrections& c) {
  json instances = json::array();
  for (const auto& [k, e] : c.instances)
    instances.push_back(instanceJson(k, e));
  json rejected = json::array();
  for (const HypothesisKey& k : c.rejected)
    rejected.push_back(hypothesisJson(k));
  json log = json::array();
  for (const ChangeEntry& e : c.log.entries())
    log.push_back(changeJson(e));
  return {{"instances", instances}, {"rejected_hypotheses", rejected}, {"change_log", log}};
}

Corrections correctionsFromJson(const json& j, const std::filesystem::path& file) {
  Corrections c;
  std::string where = "\"corrections\"";
  // Every failure below, whether nlohmann's (missing key, wrong type), a label name's or a
  // check's, is reported with the file and the entry it is in.
  auto fail = [&](const std::string& what) {
    throw Error(file, "invalid corrections: " + where + ": " + what);
  };
  try {
    if (!j.is_object()) throw Bad{"must be an object"};
    const json& instances = arrayAt(j, "instances");
    for (std::size_t i = 0; i < instances.size(); ++i) {
      where = "instances[" + std::to_string(i) + "]";
      auto [k, e] = instanceFrom(instances[i]);
      if (!c.instances.emplace(k, e).second) throw Bad{"the same instance is listed twice"};
    }
    const json& rejected = arrayAt(j, "rejected_hypotheses");
    for (std::size_t i = 0; i < rejected.size(); ++i) {
      where = "rejected_hypotheses[" + std::to_string(i) + "]";
      c.rejected.insert(hypothesisFrom(rejected[i]));
    }
    const json& log = arrayAt(j, "change_log");
    for (std::size_t i = 0; i < log.size(); ++i) {
      where = "change_log[" + std::to_string(i) + "]";
      c.log.append(changeFrom(log[i]));
    }
  } catch (const Bad& b) {
    fail(b.what);
  } catch (const json::exception& e) {
    fail(e.what());
  } catch (const Error& e) {
    fail(e.what());
  }
  return c;
}

}  // namespace gts::detail
