#pragma once
// Numbers in files, read and written the same in every locale. The GUI adopts the user's locale
// (QApplication calls setlocale), and with it strtod, atof, printf("%g") and
// std::to_string(double) would read and write "0,5" under a comma-decimal locale; std::from_chars
// and std::to_chars never look at a locale, so every number the core reads or writes goes through
// these.
#include <optional>
#include <string>
#include <string_view>

namespace gts {

// The whole of `text` as a number ("0.5", "-1e-3", "+2", "nan", "inf"); nullopt when it is empty,
// has anything else in it (a decimal comma, a trailing letter, spaces) or is out of the range of
// a double.
std::optional<double> parseDouble(std::string_view text);
// The whole of `text` as a decimal integer (optional sign); nullopt when it is not one or does
// not fit.
std::optional<long long> parseInteger(std::string_view text);
std::optional<int> parseInt(std::string_view text);

// The shortest text that reads back as exactly `v` ("0.1", "1e-05", "-2.5").
std::string formatNumber(double v);
// As printf("%.*g", significant, v) in the C locale.
std::string formatGeneral(double v, int significant);
// As printf("%.*f", decimals, v) in the C locale.
std::string formatFixed(double v, int decimals);

}  // namespace gts
