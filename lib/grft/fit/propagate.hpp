// Propagating a parameter set's covariance (its [covariance] table, e.g.
// written by grft fit) into standard errors on the RFT predictions of
// rft::Solve (Eq. 9): the wave efficiency η and the speed per cycle ηλ/L
// (Eq. 14).
//
// Linearised ("delta method"):  var η ≈ gᵀ Σ g,  g_i = ∂η/∂p_i by central
// finite differences of rft::Solve with step h_i = step_in_sigma · σ_i
// (σ_i = √Σ_ii), over the parameters the covariance names. Parameters
// outside the covariance are held fixed. λ/L does not depend on the law, so
// stderr(speed per cycle) = (λ/L) · stderr(η).
//
// The Monte Carlo check samples p ~ N(p̂, Σ) with a seeded mt19937_64 and
// returns the sample standard deviation of η; the linearisation is good when
// the σ_i are small on the scale over which η(p) curves.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "grft/core/enum_table.hpp"
#include "grft/forcelaw/parameter_set.hpp"
#include "grft/rft/cycle_averaged.hpp"

namespace grft::fit {

struct PropagationOptions {
  /// Finite-difference step in units of each parameter's σ (central
  /// differences; truncation error ∝ step², round-off ∝ rel_tol/step).
  double step_in_sigma = 0.05;
  bool IsValid(std::string* error) const;
};

enum class PropagationStatus {
  NOT_RUN,
  OK,
  NO_COVARIANCE,  ///< the set has no [covariance] table
  SOLVE_FAILED,   ///< rft::Solve failed at the nominal or a perturbed point
};
inline constexpr EnumTable<PropagationStatus, 4> kPropagationStatusNames{
    {{{PropagationStatus::NOT_RUN, "NOT_RUN"},
      {PropagationStatus::OK, "OK"},
      {PropagationStatus::NO_COVARIANCE, "NO_COVARIANCE"},
      {PropagationStatus::SOLVE_FAILED, "SOLVE_FAILED"}}}};
constexpr const auto& EnumNames(PropagationStatus) { return kPropagationStatusNames; }
/// EnumName(s) as a std::string (for tools/grft/uncertainty.cpp).
inline std::string PropagationStatusToString(PropagationStatus s) { return std::string(EnumName(s)); }

struct PropagationResult {
  PropagationStatus status = PropagationStatus::NOT_RUN;
  std::string message = "not run";
  double wave_efficiency = std::numeric_limits<double>::quiet_NaN();
  double wave_efficiency_stderr = std::numeric_limits<double>::quiet_NaN();
  double speed_per_cycle = std::numeric_limits<double>::quiet_NaN();
  double speed_per_cycle_stderr = std::numeric_limits<double>::quiet_NaN();
  std::vector<std::string> parameters;  ///< the covariance's parameter names
  Eigen::VectorXd gradient;             ///< ∂η/∂p_i in the parameters' units
  int solves = 0;
  bool IsUsable() const { return status == PropagationStatus::OK; }
};

/// Linearised standard error of η (and speed per cycle) for `set` with its
/// covariance. @throws grft::Error for invalid wave/options (as rft::Solve).
PropagationResult PropagateWaveEfficiency(const forcelaw::ParameterSet& set,
                                          const rft::Waveform& wave, const rft::Options& options,
                                          const PropagationOptions& propagation = {});

struct MonteCarloResult {
  int samples = 0;        ///< requested
  int failed = 0;         ///< samples whose solve was not usable (left out)
  double mean = std::numeric_limits<double>::quiet_NaN();    ///< of η
  double stddev = std::numeric_limits<double>::quiet_NaN();  ///< of η (n − 1)
};

/// Monte Carlo: η for `samples` parameter vectors drawn from N(p̂, Σ)
/// (Σ's negative eigenvalues, from round-off, clipped to 0).
/// @throws grft::Error when the set has no covariance.
MonteCarloResult SampleWaveEfficiency(const forcelaw::ParameterSet& set,
                                      const rft::Waveform& wave, const rft::Options& options,
                                      int samples, std::uint64_t seed);

}  // namespace grft::fit
