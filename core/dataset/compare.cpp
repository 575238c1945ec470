#include "gts/dataset/compare.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <locale>
#include <map>
#include <sstream>

namespace gts {

namespace {
std::string where(const SceneInfo& s, const ViewInfo& v) {
  return "scene " + std::to_string(s.id) + " view " + std::to_string(v.id);
}

double rotationAngle(const Eigen::Matrix3d& ra, const Eigen::Matrix3d& rb) {
  const double c = std::clamp(((ra.transpose() * rb).trace() - 1.0) / 2.0, -1.0, 1.0);
  return std::acos(c);
}

void compareInstances(const std::string& at, const std::vector<GtInstance>& ia,
                      const std::vector<GtInstance>& ib, const CompareOptions& o,
                      CompareResult& r) {
  std::map<std::pair<int, int>, const GtInstance*> byKey;
  for (const auto& i : ib)
    byKey[{i.objectId, i.instanceIndex}] = &i;
  if (ia.size() != ib.size())
    r.differences.push_back(at + ": " + std::to_string(ia.size()) + " vs " +
                            std::to_string(ib.size()) + " instances");
  for (const auto& a : ia) {
    auto it = byKey.find({a.objectId, a.instanceIndex});
    const std::string name =
        at + " object " + std::to_string(a.objectId) + " #" + std::to_string(a.instanceIndex);
    if (it == byKey.end()) {
      r.differences.push_back(name + ": missing in the second dataset");
      continue;
    }
    const GtInstance& b = *it->second;
    ++r.instancesCompared;
    const double dt = (a.pose.translation() - b.pose.translation()).norm();
    const double dr = rotationAngle(a.pose.rotation(), b.pose.rotation());
    r.maxTranslationError = std::max(r.maxTranslationError, dt);
    r.maxRotationError = std::max(r.maxRotationError, dr);
    if (dt > o.translationTolerance || dr > o.rotationTolerance) {
      std::ostringstream ss;
      ss.imbue(std::locale::classic());
      ss << name << ": pose differs by " << dt << " m and " << dr << " rad";
      r.differences.push_back(ss.str());
    }
    if (o.compareLabels && (a.label != b.label || a.provenance != b.provenance))
      r.differences.push_back(name + ": label " + toString(a.label) + "/" + toString(a.provenance) +
                              " vs " + toString(b.label) + "/" + toString(b.provenance));
    if (a.visibleFraction.has_value() != b.visibleFraction.has_value()) {
      r.differences.push_back(name + ": visible fraction known in only one dataset");
    } else if (a.visibleFraction) {
      const double df = std::abs(*a.visibleFraction - *b.visibleFraction);
      r.maxFractionError = std::max(r.maxFractionError, df);
      if (df > o.fractionTolerance) {
        std::ostringstream ss;
        ss.imbue(std::locale::classic());
        ss << name << ": visible fraction " << *a.visibleFraction << " vs " << *b.visibleFraction;
        r.differences.push_back(ss.str());
      }
    }
  }
}
}  // namespace

CompareResult compareGroundTruth(const Dataset& a, const Dataset& b, const CompareOptions& o,
                                 ProgressSink& progress) {
  CompareResult r;
  std::map<int, std::size_t> scenesOfB;
  for (std::size_t i = 0; i < b.scenes().size(); ++i)
    scenesOfB[b.scenes()[i].id] = i;
  if (a.scenes().size() != b.scenes().size())
    r.differences.push_back(std::to_string(a.scenes().size()) + " vs " +
                            std::to_string(b.scenes().size()) + " scenes");
  const double total = std::max<std::size_t>(1, a.viewCount());
  for (std::size_t si = 0; si < a.scenes().size(); ++si) {
    const SceneInfo& sa = a.scenes()[si];
    auto sit = scenesOfB.find(sa.id);
    if (sit == scenesOfB.end()) {
      r.differences.push_back("scene " + std::to_string(sa.id) + " missing in the second dataset");
      continue;
    }
    const SceneInfo& sb = b.scenes()[sit->second];
    std::map<int, std::size_t> viewsOfB;
    for (std::size_t i = 0; i < sb.views.size(); ++i)
      viewsOfB[sb.views[i].id] = i;
    if (sa.views.size() != sb.views.size())
      r.differences.push_back("scene " + std::to_string(sa.id) + ": " +
                              std::to_string(sa.views.size()) + " vs " +
                              std::to_string(sb.views.size()) + " views");
    for (std::size_t vi = 0; vi < sa.views.size(); ++vi) {
      progress.throwIfCancelled();
      auto vit = viewsOfB.find(sa.views[vi].id);
      if (vit == viewsOfB.end()) {
        r.differences.push_back(where(sa, sa.views[vi]) + " missing in the second dataset");
        continue;
      }
      compareInstances(where(sa, sa.views[vi]), a.instances(si, vi),
                       b.instances(sit->second, vit->second), o, r);
      ++r.viewsCompared;
      progress.report(r.viewsCompared / total, "comparing " + sa.name);
    }
  }
  return r;
}

}  // namespace gts
