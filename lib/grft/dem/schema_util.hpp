// Small additions to the declared-schema machinery (core/schema.hpp) for
// the DEM's file structs (scenes, media), kept here rather than in core:
//  - InlineSection: a TOML table whose keys are members of the enclosing
//    struct (a scene's [experiment] keys are ExperimentScene's own kind,
//    name and description);
//  - VisitLong: a `long` member (the schema has int, unsigned and uint64)
//    visited as an unsigned integer;
//  - DeclareKeys: declares every key of a struct to a TomlDoc before any is
//    read, so that RefuseUnknownKeys can run first (a misspelled key is
//    reported as such, with the suggestion, before the reader reports the
//    key it was meant to be as missing).
//
// VisitLong, and the other views in the scene's Describe (a name visited as
// its enum, three numbers as one array), visit a temporary and store it
// back. They serve the TOML reader, the range check, the field listing and
// the JSON record; not cli::BindFlags, whose flags would keep a reference
// to the temporary (the scene and medium structs are not flag-bound).
#pragma once

#include <algorithm>
#include <cstdint>
#include <string_view>

#include "grft/core/schema.hpp"
#include "grft/core/toml_util.hpp"

namespace grft::dem::schema_util {

template <class F>
struct InlineSection {
  F describe;
  template <class Archive>
  void Describe(Archive& a) {
    describe(a);
  }
};
template <class F>
InlineSection(F) -> InlineSection<F>;

template <class Archive>
void VisitLong(Archive& a, std::string_view name, long& v, const schema::Spec& spec) {
  std::uint64_t u = v < 0 ? 0 : static_cast<std::uint64_t>(v);
  a.Visit(name, u, spec);
  if (static_cast<long>(u) != std::max(v, 0L)) v = static_cast<long>(u);
}

/// Declares every key of S (under `section`, "" for the top level) in doc.
template <class S>
void DeclareKeys(const TomlDoc& doc, std::string_view section, const S& s) {
  for (const schema::FieldInfo& f : schema::ListFields(s)) doc.Declare(schema::Join(section, f.key));
}

}  // namespace grft::dem::schema_util
