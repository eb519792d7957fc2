#include "grft/core/schema.hpp"

#include <iomanip>
#include <sstream>

namespace grft::schema {

std::string RangeText(const Spec& s) {
  auto bound = [](double v) {
    if (v == std::numeric_limits<double>::infinity()) return std::string("inf");
    if (v == -std::numeric_limits<double>::infinity()) return std::string("-inf");
    return FormatNumber(v);
  };
  return "[" + bound(s.lo) + ", " + bound(s.hi) + "]";
}

std::string FormatDefault(double v) {
  if (std::isnan(v)) return "nan";
  std::ostringstream os;
  os << std::setprecision(15) << v;
  return os.str();
}

void TomlReader::Visit(std::string_view name, bool& v, const Spec& s) {
  const std::string key = Join(prefix_, name);
  if (!(s.required || doc_.Has(key))) return;
  auto node = doc_.root().at_path(key);
  if (!node || !node.is_boolean()) throw Error(doc_.Where(key) + ": must be true or false");
  v = *node.value<bool>();
}

void TomlReader::Visit(std::string_view name, std::vector<double>& v, const Spec& s) {
  const std::string key = Join(prefix_, name);
  if (!(s.required || doc_.Has(key))) return;
  const auto* arr = doc_.root().at_path(key).as_array();
  if (!arr) throw Error(doc_.Where(key) + ": must be an array of numbers");
  std::vector<double> out;
  for (const auto& n : *arr) {
    auto x = n.value<double>();
    if (!x || !n.is_number()) throw Error(doc_.Where(key) + ": must be an array of numbers");
    if (!(*x >= s.lo && *x <= s.hi))
      throw Error(doc_.Where(key) + ": " + FormatNumber(*x) + " is outside " + RangeText(s));
    out.push_back(*x);
  }
  v = std::move(out);
}

}  // namespace grft::schema
