// Synthetic drag tables: a law of a parameter set sampled at given angles,
// with optional Gaussian noise from a seeded std::mt19937_64. Used for the
// tests, the examples in data/synthetic/, and `grft fit --synthesize`.
//
// Noise model: σ_c = noise_rel · max_i |F_c(ψ_i)| for each component c
// (constant across angles, so forces near zero keep a finite weight); each
// value gets F + σ_c·N(0, 1); the std columns hold σ_c.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "grft/core/schema.hpp"
#include "grft/fit/drag_table.hpp"
#include "grft/fit/models.hpp"
#include "grft/forcelaw/parameter_set.hpp"

namespace grft::fit {

struct SynthesisOptions {
  FitModel model = FitModel::EQ13;
  RodPart part = RodPart::SIDEWALL;
  /// Angles in degrees, each in [0, 90], distinct.
  std::vector<double> angles_deg{0, 10, 20, 30, 40, 50, 60, 70, 80, 90};
  /// Relative noise level (0: noiseless), see above.
  double noise_rel = 0.0;
  std::uint64_t seed = 1;
  /// Write F_perp_std_N / F_par_std_N (only when noise_rel > 0).
  bool write_std = true;
  /// eq11/eq12: cylinder length l [m] (r is the set's cylinder_radius_m).
  double cylinder_length_m = 0.04;
  /// eq10: drag speed [m/s] and area [m²].
  double speed_m_s = 0.1;
  double area_m2 = 1.0;

  /// The declared schema: the record of what a synthetic table was made with.
  template <class A>
  void Describe(A& a) {
    using schema::Doc;
    a.Visit("model", model, Doc("the law sampled"));
    a.Visit("part", part, Doc("eq13: the surface of the rod"));
    a.Visit("angles_deg", angles_deg, Doc("angles psi [deg], distinct").Range(0, 90));
    a.Visit("noise_rel", noise_rel, Doc("Gaussian noise, std = noise_rel x max|F| per component").Range(0, 10));
    a.Visit("seed", seed, Doc("seed of the noise"));
    a.Visit("write_std", write_std, Doc("write the std columns (with noise)"));
    a.Visit("cylinder_length_m", cylinder_length_m, Doc("eq11/eq12: cylinder length l [m]").Range(0, 100));
    a.Visit("speed_m_s", speed_m_s, Doc("eq10: drag speed [m/s]").Range(0, 1e3));
    a.Visit("area_m2", area_m2, Doc("eq10: area [m^2]").Range(0, 1e6));
  }

  bool IsValid(std::string* error) const;
};

/// Samples the set's law; metadata say `synthetic: true`, the law, model,
/// part, noise, seed and the geometry the fit needs. `law_file` names the
/// set in the metadata. @throws grft::Error for invalid options or a set
/// whose model does not match (see ParametersFromSet).
DragTable Synthesize(const forcelaw::ParameterSet& set, const std::string& law_file,
                     const SynthesisOptions& options);

/// The same for an explicit parameter vector and setup (no metadata but the
/// geometry).
DragTable SynthesizeFromParameters(const std::vector<double>& params, const ModelSetup& setup,
                                   const SynthesisOptions& options);

}  // namespace grft::fit
