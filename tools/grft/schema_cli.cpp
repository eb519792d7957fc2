#include "schema_cli.hpp"

#include "grft/core/error.hpp"

namespace grft::cli {

std::string FlagName(std::string_view prefix, std::string_view field) {
  std::string out = "--";
  for (char c : schema::Join(prefix, field)) out += (c == '_' || c == '.') ? '-' : c;
  return out;
}

std::string FlagHelp(const schema::Spec& s, const std::string& default_text) {
  std::string h(s.doc);
  if (!s.default_doc.empty()) return h + " (default: " + std::string(s.default_doc) + ")";
  if (!default_text.empty() && !s.required) h += " (default " + default_text + ")";
  return h;
}

CLI::Validator SpecCheck(const schema::Spec& s, bool integer) {
  const std::string range = schema::RangeText(s);
  return CLI::Validator(
      [s, range, integer](std::string& in) -> std::string {
        double v = std::nan("");
        std::size_t pos = 0;
        try {
          v = std::stod(in, &pos);
        } catch (const std::exception&) {
          pos = 0;
        }
        if (pos != in.size() || !std::isfinite(v)) return "'" + in.substr(0, 40) + "' is not a finite number";
        if (integer && v != std::floor(v)) return "'" + in.substr(0, 40) + "' is not an integer";
        if (!(v >= s.lo && v <= s.hi)) return FormatNumber(v) + " is outside " + range;
        return "";
      },
      std::isinf(s.lo) && std::isinf(s.hi) ? "" : "in " + range);
}

void FlagBinder::Visit(std::string_view n, std::vector<double>& v, const schema::Spec& s) {
  if (Skip(n)) return;
  std::string def;
  for (double x : v) def += (def.empty() ? "" : ",") + schema::FormatDefault(x);
  const std::string flag = FlagName(prefix_, n);
  Group(app_->add_option_function<std::string>(
                flag,
                [&v, s, flag](const std::string& text) {
                  std::vector<double> out;
                  std::size_t start = 0;
                  while (start <= text.size()) {
                    const std::size_t end = std::min(text.find(',', start), text.size());
                    const std::string item = text.substr(start, end - start);
                    std::size_t pos = 0;
                    double x = std::nan("");
                    try {
                      x = std::stod(item, &pos);
                    } catch (const std::exception&) {
                      pos = 0;
                    }
                    if (item.empty() || pos != item.size() || !std::isfinite(x))
                      throw Error(flag + ": '" + item.substr(0, 40) + "' is not a finite number");
                    if (!(x >= s.lo && x <= s.hi))
                      throw Error(flag + ": " + FormatNumber(x) + " is outside " + schema::RangeText(s));
                    out.push_back(x);
                    start = end + 1;
                  }
                  v = std::move(out);
                },
                FlagHelp(s, def)), s);
}

}  // namespace grft::cli
