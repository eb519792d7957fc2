// A DEM medium: the simulation columns of the thesis's Tables 3 and 4, read
// from TOML (data/media/*.toml). SI units throughout; key names carry units.
#pragma once

#include <filesystem>
#include <string>

#include "grft/core/schema.hpp"
#include "grft/dem/contact.hpp"

namespace grft {
class TomlDoc;
}

namespace grft::dem {

struct Medium {
  std::string name = "medium";             ///< e.g. "plastic-6mm"
  std::string description;                 ///< free text
  std::string source;                      ///< file it came from (for messages; not a key)
  double hardness_k = 0.0;                 ///< k of Eq. 29 [kg s^-2 m^-1/2]
  double damping_gn = 0.0;                 ///< G_n of Eq. 29 [kg m^-1/2 s^-1]
  double mu_pp = 0.0;                      ///< particle–particle friction μ_pp
  double mu_body = 0.0;                    ///< particle–intruder friction μ_bp (issue 8)
  double mu_wall = 0.0;                    ///< container walls (thesis: frictionless)
  double tangential_damping_ratio = 20.0;  ///< x_t of the friction regularisation
  double density_kg_m3 = 0.0;
  double diameter_small_m = 0.0;  ///< bi-disperse: two diameters (Tables 3, 4)
  double diameter_large_m = 0.0;
  double fraction_large = 0.5;    ///< number fraction of the large species
  double restitution_thesis = -1.0;  ///< the thesis's simulated e (reference only)

  bool IsValid(std::string* error) const;

  /// The keys of a medium file (data/media/*.toml), one line each; besides
  /// them a file may hold a free-form `provenance` (string or table).
  template <class Archive>
  void Describe(Archive& a) {
    using schema::Doc;
    a.Visit("name", name, Doc("the medium's name"));
    a.Visit("description", description, Doc("free text"));
    a.Visit("hardness_k", hardness_k, Doc("k of Eq. 29 [kg s^-2 m^-1/2]").Range(1e-12, 1e15).Required());
    a.Visit("damping_gn", damping_gn, Doc("G_n of Eq. 29 [kg m^-1/2 s^-1]").Range(0.0, 1e12).Required());
    a.Visit("mu_pp", mu_pp, Doc("particle-particle friction").Range(0.0, 10.0).Required());
    a.Visit("mu_body", mu_body, Doc("particle-intruder friction").Range(0.0, 10.0));
    a.Visit("mu_wall", mu_wall, Doc("particle-wall friction (thesis: frictionless walls)").Range(0.0, 10.0));
    a.Visit("tangential_damping_ratio", tangential_damping_ratio,
            Doc("x_t of the friction regularisation (docs/dem.md)").Range(0.0, 1e6));
    a.Visit("density_kg_m3", density_kg_m3, Doc("grain density [kg/m^3]").Range(1.0, 1e5).Required());
    a.Visit("diameter_small_m", diameter_small_m,
            Doc("small grain diameter [m]").Range(1e-7, 1.0).Required());
    a.Visit("diameter_large_m", diameter_large_m,
            Doc("large grain diameter [m], diameter_small_m to 4x it").Range(1e-7, 4.0).Required());
    a.Visit("fraction_large", fraction_large, Doc("number fraction of the large grains").Range(0.0, 1.0));
    a.Visit("restitution_thesis", restitution_thesis,
            Doc("the thesis's simulated restitution e (reference only; -1: none)").Range(-1.0, 1.0));
  }

  double MassOf(double diameter_m) const;
  double MeanParticleVolume() const;
  ContactParams ParticleParticle() const {
    return {hardness_k, damping_gn, mu_pp, tangential_damping_ratio};
  }
  ContactParams ParticleWall() const {
    return {hardness_k, damping_gn, mu_wall, tangential_damping_ratio};
  }
  ContactParams ParticleBody() const {
    return {hardness_k, damping_gn, mu_body, tangential_damping_ratio};
  }
};

/// Reads a medium through its declared schema (Medium::Describe); every key
/// is checked (an unknown key is an error with file:line and the closest
/// known key, so a typo cannot silently fall back to a default). Throws
/// grft::Error with file:line, key, value and allowed range.
Medium LoadMedium(const std::filesystem::path& path);
Medium MediumFromToml(const TomlDoc& doc);

}  // namespace grft::dem
