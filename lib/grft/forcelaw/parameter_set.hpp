// Parameter sets: a force law, its reference geometry, the default body it
// is meant for, and its provenance, stored as TOML (fits/*.toml).
//
// Format (docs/models.md has the full reference):
//   name = "glass-3mm-lp"
//   model = "eq13"                    # eq13 | eq12 | eq10
//   [sidewall]  C_S_N, C_F_N, C_L_N, gamma        (eq13)
//   [endcap]    C_S_N, C_F_N, C_L_N, gamma        (eq13)
//   [parameters] C_S_Pa, C_F_Pa, gamma0_deg       (eq12)
//   [parameters] C_N_Pa_s_per_m, C_L_Pa_s_per_m   (eq10)
//   [geometry]  rod_width_m, rod_height_m, rod_length_m | cylinder_radius_m
//   [body]      length_m, height_m                (defaults for RFT)
//   [provenance] free-form string keys (source, medium, ...)
//   [covariance] parameters = [...], matrix = [[...], ...]   (optional)
// Every key is declared (the section structs in parameter_set.cpp,
// BodyDefaults below); any other key is refused with the file, its line
// and the closest known key ("did you mean 'length_m'?").
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "grft/core/schema.hpp"
#include "grft/forcelaw/force_law.hpp"

namespace grft::forcelaw {

/// The swimmer a parameter set is meant for (Table 5), overridable.
struct BodyDefaults {
  double length_m = 0.12;   ///< L, arc length of the body
  double height_m = 0.016;  ///< h, height of the body's longitudinal section

  /// The [body] table (absent keys: 0.12 m, and the law's reference height).
  template <class A>
  void Describe(A& a) {
    a.Visit("length_m", length_m, schema::Doc("L, arc length of the body [m]").Range(1e-5, 100));
    a.Visit("height_m", height_m,
            schema::Doc("h, height of the body's longitudinal section [m]").Range(1e-5, 100));
  }
};

struct ParameterSet {
  std::string name;
  std::string description;
  std::string source_file;  ///< where it was loaded from ("" when built)
  ForceLaw law;
  BodyDefaults body;
  std::vector<std::pair<std::string, std::string>> provenance;
  /// Optional covariance of a subset of law.Parameters(), by name.
  std::vector<std::string> covariance_parameters;
  Eigen::MatrixXd covariance;
};

/// Parses and validates; every error names the source, the key and its line,
/// and the allowed range. @throws grft::Error
ParameterSet ParseParameterSet(const std::string& toml_text, const std::string& source);
ParameterSet LoadParameterSet(const std::filesystem::path& path);

/// Serialises in the format above (round-trips through ParseParameterSet).
std::string ToToml(const ParameterSet& set);

}  // namespace grft::forcelaw
