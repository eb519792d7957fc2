#include "grft/core/error.hpp"

#include <algorithm>
#include <cstdio>

#include <cmath>
#include <sstream>

namespace grft {

std::string Located(std::string_view file, int line, std::string_view message) {
  std::string out;
  if (!file.empty()) {
    out += file;
    if (line > 0) out += ":" + std::to_string(line);
    out += ": ";
  }
  out += message;
  return out;
}

std::string FormatNumber(double value) {
  std::ostringstream os;
  os.precision(10);
  os << value;
  return os.str();
}

void RequireFinite(double value, std::string_view field, std::string_view where) {
  if (!std::isfinite(value)) {
    std::string msg = std::string(field) + " = " + FormatNumber(value) + " is not a finite number";
    throw Error(where.empty() ? msg : std::string(where) + ": " + msg);
  }
}

void RequireInRange(double value, double lo, double hi, std::string_view field,
                    std::string_view where) {
  if (!(value >= lo && value <= hi)) {
    std::string msg = std::string(field) + " = " + FormatNumber(value) + " is outside [" +
                      FormatNumber(lo) + ", " + FormatNumber(hi) + "]";
    throw Error(where.empty() ? msg : std::string(where) + ": " + msg);
  }
}

bool ValidationFail(std::string* error, const std::string& message) {
  if (error) *error = message;
  return false;
}

std::string OutsideRange(std::string_view field, double value, std::string_view range) {
  std::string out(field);
  out += " = ";
  out += FormatNumber(value);
  out += " is outside ";
  out += range;
  return out;
}

std::string Error::EscapeNul(const std::string& m) {
  if (m.find('\0') == std::string::npos) return m;
  std::string out;
  for (const char c : m) out += c == '\0' ? std::string("\\x00") : std::string(1, c);
  return out;
}

std::string OneLineMessage(std::string_view m, std::size_t max_bytes) {
  std::string out;
  out.reserve(std::min(m.size(), max_bytes) + 16);
  std::size_t i = 0;
  for (; i < m.size() && out.size() < max_bytes; ++i) {
    const auto c = static_cast<unsigned char>(m[i]);
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c == '\t') {
      out += "\\t";
    } else if (c < 0x20 || c == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    } else if (c == 0xE2 && i + 2 < m.size() && static_cast<unsigned char>(m[i + 1]) == 0x80 &&
               (static_cast<unsigned char>(m[i + 2]) == 0xA8 || static_cast<unsigned char>(m[i + 2]) == 0xA9)) {
      out += static_cast<unsigned char>(m[i + 2]) == 0xA8 ? "\\u2028" : "\\u2029";
      i += 2;
    } else {
      out += static_cast<char>(c);
    }
  }
  if (i < m.size()) out += " ... (" + std::to_string(m.size() - i) + " more bytes)";
  return out;
}

}  // namespace grft
