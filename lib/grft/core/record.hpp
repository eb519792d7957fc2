// A small ordered record of named values: what a setup was built from (a
// body's kind and sizes, a medium's file and ζ, a plate law's parameters),
// made once by the library and shown by each client in its own idiom — the
// command as JSON (core/record_json.hpp), the Python module as a dict — so
// the two cannot disagree on which keys a kind has or on their values.
// Integers stay integers (a JSON "6", not "6.0").
#pragma once

#include <cstdint>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

namespace grft {

class Record {
 public:
  using Value = std::variant<bool, std::int64_t, double, std::string>;

  /// Sets `key` (replacing an earlier value; the order of first setting is
  /// kept): bools as bools, any integer as an integer, floating point as a
  /// double, anything else as a string.
  template <class T>
  Record& Set(const std::string& key, const T& v) {
    if constexpr (std::is_same_v<T, bool>)
      return Put(key, Value(v));
    else if constexpr (std::is_integral_v<T>)
      return Put(key, Value(static_cast<std::int64_t>(v)));
    else if constexpr (std::is_floating_point_v<T>)
      return Put(key, Value(static_cast<double>(v)));
    else
      return Put(key, Value(std::string(v)));
  }

  const std::vector<std::pair<std::string, Value>>& fields() const { return fields_; }
  bool Has(const std::string& key) const {
    for (const auto& kv : fields_)
      if (kv.first == key) return true;
    return false;
  }
  /// The value of `key`; a default-constructed (false) value when absent.
  const Value& Get(const std::string& key) const {
    static const Value kNone{};
    for (const auto& kv : fields_)
      if (kv.first == key) return kv.second;
    return kNone;
  }

 private:
  Record& Put(const std::string& key, Value v) {
    for (auto& kv : fields_)
      if (kv.first == key) {
        kv.second = std::move(v);
        return *this;
      }
    fields_.emplace_back(key, std::move(v));
    return *this;
  }
  std::vector<std::pair<std::string, Value>> fields_;
};

}  // namespace grft
