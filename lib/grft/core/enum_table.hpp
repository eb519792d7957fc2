// One table of value/name rows per enum, from which both conversions and the
// "allowed: a | b | c" message are derived (the model: ceres-solver's
// internal/ceres/types.cc, every pair in one place).
//
//   enum class HeadModel { NONE, FLAT, FLAT_CONSTANT };
//   inline constexpr EnumTable<HeadModel, 3> kHeadModelNames{{{
//       {HeadModel::NONE, "none"}, {HeadModel::FLAT, "flat"},
//       {HeadModel::FLAT_CONSTANT, "flat-constant"}}}};
//   constexpr const auto& EnumNames(HeadModel) { return kHeadModelNames; }
//
// The EnumNames overload (found by argument-dependent lookup) lets generic
// code — the option schema, the command's flags, the Python module — convert
// any declared enum: grft::EnumName(v), grft::ParseEnum<E>(text, field).
// A value may have several names (aliases); the first row of a value is its
// canonical name, the one printed and listed.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

#include "grft/core/error.hpp"

namespace grft {

template <class E>
struct EnumRow {
  E value;
  std::string_view name;
};

template <class E, std::size_t N>
struct EnumTable {
  std::array<EnumRow<E>, N> rows;

  /// The canonical name of v ("unknown" for a value without a row).
  constexpr std::string_view Name(E v) const {
    for (const auto& r : rows)
      if (r.value == v) return r.name;
    return "unknown";
  }
  /// The value named `name` (exact match), if any.
  constexpr std::optional<E> Find(std::string_view name) const {
    for (const auto& r : rows)
      if (r.name == name) return r.value;
    return std::nullopt;
  }
  /// "a | b | c": the canonical names, in table order.
  std::string Allowed() const {
    std::string out;
    for (std::size_t i = 0; i < N; ++i) {
      bool first_of_value = true;
      for (std::size_t j = 0; j < i; ++j) first_of_value &= !(rows[j].value == rows[i].value);
      if (!first_of_value) continue;
      if (!out.empty()) out += " | ";
      out += rows[i].name;
    }
    return out;
  }
  /// The value named `name`; throws grft::Error
  /// "<field> = 'x': allowed: a | b | c" (field: flag, TOML key, column).
  E Parse(std::string_view name, std::string_view field) const {
    if (auto v = Find(name)) return *v;
    std::string shown(name.substr(0, 60));
    throw Error(std::string(field) + " = '" + shown + "': allowed: " + Allowed());
  }
};

/// The canonical name of any enum that declares EnumNames.
template <class E>
constexpr std::string_view EnumName(E v) {
  return EnumNames(E{}).Name(v);
}

/// Parses any enum that declares EnumNames; throws as EnumTable::Parse.
template <class E>
E ParseEnum(std::string_view name, std::string_view field) {
  return EnumNames(E{}).Parse(name, field);
}

/// "a | b | c" for any enum that declares EnumNames.
template <class E>
std::string EnumAllowed() {
  return EnumNames(E{}).Allowed();
}

/// True for enums with an EnumNames table.
template <class E>
concept NamedEnum = std::is_enum_v<E> && requires(E e) { EnumNames(e).Name(e); };

}  // namespace grft
