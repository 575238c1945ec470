#include "pcd_ascii.h"

#include <cctype>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <string>
#include <string_view>

#include "gts/common/error.h"
#include "gts/common/numbers.h"
#include "gts/io/atomic_file.h"

namespace fs = std::filesystem;

namespace gts::detail {
namespace {

template <typename T>
void store(std::uint8_t* out, T v) {
  std::memcpy(out, &v, sizeof v);
}

template <typename T>
bool storeInteger(std::uint8_t* out, long long v) {
  if (v < (long long)std::numeric_limits<T>::min() ||
      (v > 0 && (unsigned long long)v > (unsigned long long)std::numeric_limits<T>::max()))
    return false;
  store(out, T(v));
  return true;
}

bool allDigits(std::string_view s) {
  if (s.empty()) return false;
  for (char c : s)
    if (!std::isdigit((unsigned char)c)) return false;
  return true;
}

// One value of a field into `out`; false when `token` is not a value of that type.
bool storeValue(std::uint8_t* out, std::string_view token, char type, int size,
                const std::string& name, bool& dense) {
  if (type == 'F') {
    // PCL writes a float "rgb" field as the integer of its bits (several opaque colours are
    // NaN as floats); a decimal number there is a float like any other.
    if ((name == "rgb" || name == "rgba") && size == 4 && allDigits(token)) {
      const std::optional<long long> bits = parseInteger(token);
      if (!bits || *bits > 0xffffffffLL) return false;
      store(out, std::uint32_t(*bits));
      return true;
    }
    const std::optional<double> v = parseDouble(token);
    if (!v) return false;
    if (std::isnan(*v)) dense = false;
    if (size == 4)
      store(out, float(*v));
    else
      store(out, *v);
    return true;
  }
  const std::optional<long long> v = parseInteger(token);
  if (!v) return false;
  if (type == 'I') {
    switch (size) {
      case 1:
        return storeInteger<std::int8_t>(out, *v);
      case 2:
        return storeInteger<std::int16_t>(out, *v);
      case 4:
        return storeInteger<std::int32_t>(out, *v);
      default:
        return storeInteger<std::int64_t>(out, *v);
    }
  }
  if (*v < 0) return false;
  switch (size) {
    case 1:
      return storeInteger<std::uint8_t>(out, *v);
    case 2:
      return storeInteger<std::uint16_t>(out, *v);
    case 4:
      return storeInteger<std::uint32_t>(out, *v);
    default:
      return storeInteger<std::uint64_t>(out, *v);
  }
}

}  // namespace

PcdAsciiBody readPcdAsciiBody(const fs::path& file, const PcdHeaderText& h) {
  const std::string text = readTextFile(file);
  const std::size_t pointSize = h.pointSize();
  std::size_t valuesPerPoint = 0;
  for (std::size_t f = 0; f < h.fields.size(); ++f)
    if (h.fields[f] != "_") valuesPerPoint += std::size_t(h.counts[f]);
  const std::size_t points = std::size_t(h.points);
  // Each value takes at least two bytes ("0 "), so a short file cannot make us allocate the
  // gigabytes a large POINTS would need.
  const std::size_t body = text.size() > h.bodyOffset ? text.size() - h.bodyOffset : 0;
  if (valuesPerPoint > 0 && points > (body + 1) / (2 * valuesPerPoint))
    throw Error(file, "truncated: the header promises " + std::to_string(points) +
                          " points but the ASCII body has only " + std::to_string(body) + " bytes");
  PcdAsciiBody out;
  out.data.assign(points * pointSize, 0);

  std::size_t pos = h.bodyOffset, line = h.headerLines;
  const auto lineEnd = [&](std::size_t from) {
    const std::size_t e = text.find('\n', from);
    return e == std::string::npos ? text.size() : e;
  };
  for (std::size_t p = 0; p < points; ++p) {
    // The next non-blank line holds point p.
    std::size_t end = 0;
    for (;;) {
      if (pos >= text.size())
        throw Error(file, "truncated: the header promises " + std::to_string(points) +
                              " points but the ASCII body ends after " + std::to_string(p));
      end = lineEnd(pos);
      ++line;
      if (text.find_first_not_of(" \t\r", pos) < end) break;
      pos = end + 1;
    }
    std::size_t at = pos;
    const auto nextToken = [&]() -> std::string_view {
      while (at < end && std::isspace((unsigned char)text[at]))
        ++at;
      const std::size_t from = at;
      while (at < end && !std::isspace((unsigned char)text[at]))
        ++at;
      return std::string_view(text).substr(from, at - from);
    };
    std::uint8_t* point = out.data.data() + p * pointSize;
    std::size_t offset = 0, read = 0;
    for (std::size_t f = 0; f < h.fields.size(); ++f) {
      const std::size_t size = std::size_t(h.sizes[f]);
      if (h.fields[f] == "_") {  // padding: PCL writes no value for it
        offset += size * std::size_t(h.counts[f]);
        continue;
      }
      for (int c = 0; c < h.counts[f]; ++c, offset += size, ++read) {
        const std::string_view token = nextToken();
        if (token.empty())
          throw Error(file, "line " + std::to_string(line) + ": " + std::to_string(read) +
                                " values where point " + std::to_string(p) + " needs " +
                                std::to_string(valuesPerPoint));
        if (!storeValue(point + offset, token, h.types[f], h.sizes[f], h.fields[f], out.dense))
          throw Error(file, "line " + std::to_string(line) + ": '" +
                                std::string(token.substr(0, 30)) + "' is not a value of field '" +
                                h.fields[f] + "' (" + std::string(1, h.types[f]) +
                                std::to_string(h.sizes[f]) + ")");
      }
    }
    if (!nextToken().empty())
      throw Error(file, "line " + std::to_string(line) + ": more than the " +
                            std::to_string(valuesPerPoint) + " values of a point");
    pos = end + 1;
  }
  if (pos < text.size() && text.find_first_not_of(" \t\r\n", pos) != std::string::npos)
    throw Error(file, "the ASCII body holds more than the " + std::to_string(points) +
                          " points the header promises");
  return out;
}

}  // namespace gts::detail
