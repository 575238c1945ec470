#include "pcd_header.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <optional>
#include <sstream>

#include "file_exists.h"
#include "gts/common/error.h"
#include "gts/common/numbers.h"

namespace fs = std::filesystem;

namespace gts::detail {
namespace {

// A PCD header is a few hundred bytes; anything without a DATA line this early is not PCD.
constexpr std::size_t kMaxHeaderBytes = 1 << 16;

std::vector<std::string> tokens(const std::string& line) {
  std::istringstream ss(line);
  std::vector<std::string> out;
  for (std::string t; ss >> t;)
    out.push_back(t);
  return out;
}

long long toInteger(const fs::path& file, const std::string& key, const std::string& s,
                    long long max) {
  const std::optional<long long> v = parseInteger(s);
  if (!v || *v < 0)
    throw Error(file, "PCD header: " + key + " value '" + s.substr(0, 30) +
                          "' is not a non-negative integer");
  if (*v > max)
    throw Error(file,
                "PCD header: " + key + " value " + s + " is larger than " + std::to_string(max));
  return *v;
}

}  // namespace

std::size_t PcdHeaderText::pointSize() const {
  std::size_t n = 0;
  for (std::size_t i = 0; i < sizes.size(); ++i)
    n += std::size_t(sizes[i]) * counts[i];
  return n;
}

PcdHeaderText parsePcdHeader(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in)
    throw Error(
        file, detail::fileExists(file) ? "cannot be opened (permission?)" : "file does not exist");
  PcdHeaderText h;
  bool sawWidth = false, sawPoints = false, sawCount = false;
  std::size_t offset = 0;
  for (std::string line; std::getline(in, line);) {
    offset += line.size() + 1;
    ++h.headerLines;
    if (offset > kMaxHeaderBytes) break;
    // PCL skips empty lines but stops reading the header at a line of blanks (a lone '\r' of
    // a CRLF file included) and then reads garbage (it crashed on one, found by fuzzing): such
    // a header is refused here, before PCL sees it.
    if (line.empty()) continue;
    if (line.back() == '\r') line.pop_back();
    const auto t = tokens(line);
    if (t.empty())
      throw Error(file, "PCD header line " + std::to_string(h.headerLines) +
                            " is blank (PCL stops reading the header there)");
    if (t[0][0] == '#') continue;
    const std::string& key = t[0];
    const std::vector<std::string> values(t.begin() + 1, t.end());
    if (key == "VERSION" || key == "VIEWPOINT") {
      continue;
    } else if (key == "FIELDS" || key == "COLUMNS") {
      h.fields = values;
    } else if (key == "SIZE") {
      for (const auto& v : values)
        h.sizes.push_back(int(toInteger(file, key, v, 8)));
    } else if (key == "TYPE") {
      for (const auto& v : values)
        h.types.push_back(v.empty() ? '?' : v[0]);
    } else if (key == "COUNT") {
      sawCount = true;
      for (const auto& v : values)
        h.counts.push_back(int(toInteger(file, key, v, kMaxPcdCount)));
    } else if (key == "WIDTH" && values.size() == 1) {
      h.width = toInteger(file, key, values[0], kMaxPcdPoints);
      sawWidth = true;
    } else if (key == "HEIGHT" && values.size() == 1) {
      h.height = toInteger(file, key, values[0], kMaxPcdPoints);
    } else if (key == "POINTS" && values.size() == 1) {
      h.points = toInteger(file, key, values[0], kMaxPcdPoints);
      sawPoints = true;
    } else if (key == "DATA" && values.size() == 1) {
      h.data = values[0];
      h.bodyOffset = offset;
      // PCL goes on reading header lines after DATA: a binary body whose first line (after
      // empty and comment lines, which PCL skips without moving the body's start) reads like a
      // header line would be parsed as one, and PCL then crashed on the sizes it read there
      // (found by fuzzing). Such a file cannot be read safely. A body that merely starts with
      // '#' (a compressed size's low byte, say) is read correctly by PCL and stays readable.
      if (h.data != "ascii")
        for (std::string next; std::getline(in, next);) {
          const auto nt = tokens(next);
          if (next.empty() || (!nt.empty() && nt[0][0] == '#')) continue;
          static const char* keys[] = {"VERSION", "FIELDS", "COLUMNS",   "SIZE",   "TYPE", "COUNT",
                                       "WIDTH",   "HEIGHT", "VIEWPOINT", "POINTS", "DATA"};
          const bool headerLike =
              !nt.empty() && std::any_of(std::begin(keys), std::end(keys),
                                         [&](const char* k) { return nt[0].rfind(k, 0) == 0; });
          if (headerLike)
            throw Error(file, "PCD body starts like a header line ('" + nt[0].substr(0, 20) +
                                  "'), which PCL would read as one");
          break;
        }
      break;
    } else {
      throw Error(file, "not a PCD file: unexpected header line '" + line.substr(0, 60) + "'");
    }
  }
  if (h.data.empty()) throw Error(file, "not a PCD file: no DATA line in the header");
  if (h.data != "ascii" && h.data != "binary" && h.data != "binary_compressed")
    throw Error(file, "PCD header: unknown DATA encoding '" + h.data + "'");
  if (h.fields.empty()) throw Error(file, "PCD header: no FIELDS");
  if (!sawWidth) throw Error(file, "PCD header: no WIDTH");
  if (!sawCount) h.counts.assign(h.fields.size(), 1);
  if (h.sizes.size() != h.fields.size() || h.types.size() != h.fields.size() ||
      h.counts.size() != h.fields.size())
    throw Error(file, "PCD header: FIELDS, SIZE, TYPE and COUNT list different numbers of entries");
  for (std::size_t i = 0; i < h.fields.size(); ++i) {
    const int s = h.sizes[i];
    const char ty = h.types[i];
    const bool ok = (ty == 'F' && (s == 4 || s == 8)) ||
                    ((ty == 'I' || ty == 'U') && (s == 1 || s == 2 || s == 4 || s == 8));
    if (!ok)
      throw Error(file, "PCD header: field '" + h.fields[i] + "' has unsupported type " +
                            std::string(1, ty) + std::to_string(s));
  }
  for (std::size_t i = 0; i < h.fields.size(); ++i)
    if (h.counts[i] < 1) throw Error(file, "PCD header: field '" + h.fields[i] + "' has COUNT 0");
  // Both at most 2^31, so the product cannot overflow.
  if (h.width * h.height > kMaxPcdPoints)
    throw Error(file, "PCD header: WIDTH x HEIGHT " + std::to_string(h.width) + " x " +
                          std::to_string(h.height) + " is more than " +
                          std::to_string(kMaxPcdPoints) + " points");
  if (!sawPoints) h.points = h.width * h.height;
  if (h.pointSize() > kMaxPcdPointBytes)
    throw Error(file, "PCD header: one point would take " + std::to_string(h.pointSize()) +
                          " bytes (more than " + std::to_string(kMaxPcdPointBytes) + ")");
  if (h.points != h.width * h.height)
    throw Error(file, "PCD header: POINTS " + std::to_string(h.points) + " is not WIDTH x HEIGHT " +
                          std::to_string(h.width * h.height));
  return h;
}

void checkPcdBody(const fs::path& file, const PcdHeaderText& h) {
  if (h.data == "ascii") return;
  std::error_code ec;
  const std::uintmax_t fileSize = fs::file_size(file, ec);
  if (ec) throw Error(file, "cannot get the file size: " + ec.message());
  // At most 2^31 points of at most 2^24 bytes: fits in 64 bits.
  const std::uintmax_t expected = std::uintmax_t(h.points) * h.pointSize();
  const auto truncated = [&](std::uintmax_t have) {
    return Error(file, "truncated: the header promises " + std::to_string(h.points) + " points (" +
                           std::to_string(expected) + " bytes) but the file holds " +
                           std::to_string(have) + " bytes of data");
  };
  if (h.data == "binary") {
    // PCL pads the header to a page boundary only when asked; the body starts right after DATA.
    const std::uintmax_t have = fileSize > h.bodyOffset ? fileSize - h.bodyOffset : 0;
    if (have < expected) throw truncated(have);
    return;
  }
  // binary_compressed: two little-endian uint32 sizes, then the LZF-compressed body.
  std::ifstream in(file, std::ios::binary);
  in.seekg(std::streamoff(h.bodyOffset));
  std::uint32_t sizes[2] = {0, 0};
  in.read(reinterpret_cast<char*>(sizes), sizeof sizes);
  if (!in) throw truncated(0);
  if (sizes[1] != expected)
    throw Error(file, "compressed body unpacks to " + std::to_string(sizes[1]) +
                          " bytes but the header promises " + std::to_string(expected));
  const std::uintmax_t have = fileSize - h.bodyOffset - sizeof sizes;
  // LZF encodes at most 264 bytes in 3, so a body cannot unpack to much more than 88 times its
  // size; a header that says otherwise would only make PCL allocate what the data cannot fill.
  if (std::uintmax_t(sizes[1]) > 100 * std::uintmax_t(sizes[0]) + 1024)
    throw Error(file, "compressed body of " + std::to_string(sizes[0]) +
                          " bytes cannot unpack to the " + std::to_string(sizes[1]) +
                          " bytes the header promises (corrupt)");
  if (have < sizes[0])
    throw Error(file, "truncated: the compressed body should hold " + std::to_string(sizes[0]) +
                          " bytes but the file holds " + std::to_string(have));
}

}  // namespace gts::detail
