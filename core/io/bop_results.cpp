#include "gts/io/bop_results.h"

#include <Eigen/SVD>
#include <array>
#include <cmath>
#include <map>
#include <optional>
#include <string_view>

#include "gts/common/error.h"
#include "gts/common/numbers.h"
#include "gts/io/atomic_file.h"
#include "gts/io/bop_format.h"

namespace fs = std::filesystem;

namespace gts {

namespace {

constexpr std::string_view kHeader = "scene_id,im_id,obj_id,score,R,t,time";
constexpr std::array<std::string_view, 7> kColumns = {"scene_id", "im_id", "obj_id", "score",
                                                      "R",        "t",     "time"};
constexpr double kOrthonormalTolerance = 1e-3;

std::string_view trim(std::string_view s) {
  const auto isSpace = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
  while (!s.empty() && isSpace(s.front()))
    s.remove_prefix(1);
  while (!s.empty() && isSpace(s.back()))
    s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> split(std::string_view s, char sep) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= s.size(); ++i) {
    if (i == s.size() || s[i] == sep) {
      out.push_back(trim(s.substr(start, i - start)));
      start = i + 1;
    }
  }
  return out;
}

std::vector<std::string_view> splitSpaces(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t'))
      ++i;
    const std::size_t start = i;
    while (i < s.size() && s[i] != ' ' && s[i] != '\t')
      ++i;
    if (i > start) out.push_back(s.substr(start, i - start));
  }
  return out;
}

// Parses one line; every problem becomes a gts::Error naming file and line.
class LineParser {
 public:
  LineParser(const fs::path& file, int line) : file_(file), line_(line) {}

  [[noreturn]] void fail(const std::string& problem) const {
    throw Error(file_, "line " + std::to_string(line_) + ": " + problem);
  }

  double number(std::string_view field, const std::string& what) const {
    const std::optional<double> v = parseDouble(field);  // whatever the C locale
    if (!v) fail(what + " '" + std::string(field) + "' is not a number");
    if (std::isnan(*v)) fail(what + " is NaN");
    if (std::isinf(*v)) fail(what + " is infinite");
    return *v;
  }

  int id(std::string_view field, const std::string& what) const {
    const std::optional<int> v = parseInt(field);
    if (!v) fail(what + " '" + std::string(field) + "' is not an integer");
    if (*v < 0) fail(what + " is negative (" + std::to_string(*v) + ")");
    return *v;
  }

  template <std::size_t N>
  std::array<double, N> numbers(std::string_view field, const std::string& what) const {
    const auto parts = splitSpaces(field);
    if (parts.size() != N)
      fail(what + " has " + std::to_string(parts.size()) + " numbers, expected " +
           std::to_string(N) + " separated by spaces");
    std::array<double, N> out{};
    for (std::size_t i = 0; i < N; ++i)
      out[i] = number(parts[i], what + " number " + std::to_string(i + 1));
    return out;
  }

  Eigen::Matrix3d rotation(const std::array<double, 9>& r) const {
    Eigen::Matrix3d m;
    for (int i = 0; i < 9; ++i)
      m(i / 3, i % 3) = r[i];
    const double deviation =
        (m.transpose() * m - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
    if (deviation > kOrthonormalTolerance)
      fail("R is not a rotation: R^T R differs from I by " + formatGeneral(deviation, 3) +
           " (tolerance " + formatGeneral(kOrthonormalTolerance, 3) + ")");
    if (m.determinant() < 0) fail("R is a reflection (determinant < 0), not a rotation");
    // Leave exact rotations bit-for-bit alone; snap the rest to the nearest rotation.
    if (deviation <= 1e-12) return m;
    Eigen::JacobiSVD<Eigen::Matrix3d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
    return svd.matrixU() * svd.matrixV().transpose();
  }

 private:
  const fs::path& file_;
  int line_;
};

bool isHeader(std::string_view line) {
  // Any line whose first field is not a number is taken for a header, so a misspelt header is
  // reported as such rather than as "scene_id is not an integer".
  const auto fields = split(line, ',');
  const auto first = fields.front();
  return !first.empty() && !(first[0] >= '0' && first[0] <= '9') && first[0] != '-' &&
         first[0] != '+';
}

void checkHeader(const fs::path& file, int lineNo, std::string_view line) {
  const auto fields = split(line, ',');
  bool ok = fields.size() == kColumns.size();
  for (std::size_t i = 0; ok && i < fields.size(); ++i)
    ok = fields[i] == kColumns[i];
  if (!ok)
    throw Error(file, "line " + std::to_string(lineNo) + ": header '" + std::string(line) +
                          "' is not the BOP header '" + std::string(kHeader) + "'");
}

}  // namespace

BopResults readBopResults(const fs::path& file, const BopResultsReadOptions& options) {
  const std::string text = readTextFile(file);
  std::string_view rest(text);
  if (rest.substr(0, 3) == "\xEF\xBB\xBF") rest.remove_prefix(3);

  BopResults result;
  bool sawContent = false;
  bool inconsistentTimes = false;
  std::map<HypothesisSet::ViewKey, double> timeOfView;
  int lineNo = 0;
  while (!rest.empty()) {
    const std::size_t nl = rest.find('\n');
    const std::string_view raw = rest.substr(0, nl);
    rest.remove_prefix(nl == std::string_view::npos ? rest.size() : nl + 1);
    ++lineNo;
    const std::string_view line = trim(raw);
    if (line.empty()) continue;

    if (!sawContent) {
      sawContent = true;
      if (isHeader(line)) {
        checkHeader(file, lineNo, line);
        continue;
      }
      result.notes.push_back(file.string() + ": no header line (BOP requires '" +
                             std::string(kHeader) + "'); assumed its column order");
    }

    const LineParser p(file, lineNo);
    const auto fields = split(line, ',');
    if (fields.size() != kColumns.size())
      p.fail(std::to_string(fields.size()) + " columns, expected " +
             std::to_string(kColumns.size()) + " (" + std::string(kHeader) + ")");

    Hypothesis h;
    h.sceneId = p.id(fields[0], "scene_id");
    h.viewId = p.id(fields[1], "im_id");
    h.objectId = p.id(fields[2], "obj_id");
    h.score = p.number(fields[3], "score");
    const auto r = p.numbers<9>(fields[4], "R");
    const auto t = p.numbers<3>(fields[5], "t");
    const double time = p.number(fields[6], "time");

    const Eigen::Matrix3d rot = p.rotation(r);
    double rowMajor[9];
    for (int i = 0; i < 9; ++i)
      rowMajor[i] = rot(i / 3, i % 3);
    h.pose = bop::poseFromBop(rowMajor, t.data());
    if (time >= 0) {
      h.time = time;
      const auto [it, inserted] =
          timeOfView.emplace(HypothesisSet::ViewKey{h.sceneId, h.viewId}, time);
      if (!inserted && it->second != time) inconsistentTimes = true;
    }
    h.declared = !options.scoreThreshold || h.score >= *options.scoreThreshold;
    h.source = HypothesisSource::Imported;
    h.origin = file.string();
    result.hypotheses.add(std::move(h));
  }
  if (inconsistentTimes)
    result.notes.push_back(file.string() +
                           ": estimates of one image have different times (BOP expects the "
                           "image's total time on each); kept them per estimate");
  return result;
}

void writeBopResults(const fs::path& file, const HypothesisSet& hypotheses,
                     const BopResultsWriteOptions& options) {
  std::string out(kHeader);
  out += '\n';
  for (const auto& [key, hyps] : hypotheses.byView()) {
    for (const auto& h : hyps) {
      if (options.declaredOnly && !h.declared) continue;
      if (!h.pose.matrix().allFinite() || !std::isfinite(h.score))
        throw Error(file, "hypothesis of object " + std::to_string(h.objectId) + " in scene " +
                              std::to_string(key.first) + ", image " + std::to_string(key.second) +
                              " has a non-finite pose or score");
      double r[9], t[3];
      bop::poseToBop(h.pose, r, t);
      out += std::to_string(key.first) + ',' + std::to_string(key.second) + ',' +
             std::to_string(h.objectId) + ',';
      out += formatNumber(h.score);
      out += ',';
      for (int i = 0; i < 9; ++i) {
        if (i) out += ' ';
        out += formatNumber(r[i]);
      }
      out += ',';
      for (int i = 0; i < 3; ++i) {
        if (i) out += ' ';
        out += formatFixed(t[i], 6);
      }
      out += ',';
      if (h.time && std::isfinite(*h.time) && *h.time >= 0)
        out += formatNumber(*h.time);
      else
        out += "-1";
      out += '\n';
    }
  }
  writeTextAtomically(file, out);
}

}  // namespace gts
