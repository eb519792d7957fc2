// grft::Error: the one exception type for bad user input.
//
// Messages name what is wrong and where: the field (TOML key, CSV column or
// CLI flag), the file and line when there is one, the offending value and the
// allowed range. Broken internal invariants use assert(), not Error.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>

namespace grft {

class Error : public std::runtime_error {
 public:
  /// A NUL byte echoed from the input is written as \x00: what() is a C
  /// string and would otherwise end the message there.
  explicit Error(const std::string& message) : std::runtime_error(EscapeNul(message)) {}

 private:
  static std::string EscapeNul(const std::string& m);
};

/// A message made safe for one line on a terminal: newlines, carriage
/// returns, tabs, other control characters and the Unicode line and
/// paragraph separators (which may come from the input being reported) are
/// written as escapes (\n, \r, \t, \xNN, \u2028), and the whole is capped
/// at max_bytes (longer: cut, with how much was left out).
std::string OneLineMessage(std::string_view message, std::size_t max_bytes = 2000);

/// "file:line: message" (line omitted when <= 0, file omitted when empty).
std::string Located(std::string_view file, int line, std::string_view message);

/// Formats a double for messages with enough digits to be unambiguous.
std::string FormatNumber(double value);

/// Throws Error("<where>: <field> = <value> is outside <range>") unless
/// lo <= value <= hi (NaN always fails).
void RequireInRange(double value, double lo, double hi, std::string_view field,
                    std::string_view where = {});

/// Throws unless value is finite (not NaN, not infinite).
void RequireFinite(double value, std::string_view field, std::string_view where = {});

/// For Ceres-style `bool IsValid(std::string* error) const`: stores `message`
/// in *error (when error is not null) and returns false.
bool ValidationFail(std::string* error, const std::string& message);

/// lo <= value <= hi; false for NaN.
inline bool InRange(double value, double lo, double hi) { return value >= lo && value <= hi; }

/// "<field> = <value> is outside <range>", e.g. range "[0, 1000]".
std::string OutsideRange(std::string_view field, double value, std::string_view range);

}  // namespace grft
