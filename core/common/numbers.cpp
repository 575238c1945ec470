#include "gts/common/numbers.h"

#include <charconv>
#include <limits>
#include <system_error>

namespace gts {
namespace {

// from_chars takes no leading '+'; files written by other tools sometimes have one.
std::string_view withoutPlus(std::string_view text) {
  if (text.size() > 1 && text[0] == '+' && text[1] != '-' && text[1] != '+') text.remove_prefix(1);
  return text;
}

std::string charsOf(double v, std::chars_format format, int precision) {
  char buf[400];  // %.*f of 1e308 with a few decimals needs about 320
  const auto r = precision < 0 ? std::to_chars(buf, buf + sizeof buf, v)
                               : std::to_chars(buf, buf + sizeof buf, v, format, precision);
  if (r.ec != std::errc()) return "nan";
  return std::string(buf, r.ptr);
}

}  // namespace

std::optional<double> parseDouble(std::string_view text) {
  text = withoutPlus(text);
  if (text.empty()) return std::nullopt;
  double v = 0;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
  if (r.ec != std::errc() || r.ptr != text.data() + text.size()) return std::nullopt;
  return v;
}

std::optional<long long> parseInteger(std::string_view text) {
  text = withoutPlus(text);
  if (text.empty()) return std::nullopt;
  long long v = 0;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
  if (r.ec != std::errc() || r.ptr != text.data() + text.size()) return std::nullopt;
  return v;
}

std::optional<int> parseInt(std::string_view text) {
  const auto v = parseInteger(text);
  if (!v || *v < std::numeric_limits<int>::min() || *v > std::numeric_limits<int>::max())
    return std::nullopt;
  return int(*v);
}

std::string formatNumber(double v) {
  return charsOf(v, std::chars_format::general, -1);
}

std::string formatGeneral(double v, int significant) {
  return charsOf(v, std::chars_format::general, significant < 1 ? 1 : significant);
}

std::string formatFixed(double v, int decimals) {
  return charsOf(v, std::chars_format::fixed, decimals < 0 ? 0 : decimals);
}

}  // namespace gts
