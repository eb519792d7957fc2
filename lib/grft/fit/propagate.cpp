#include "grft/fit/propagate.hpp"

#include <cmath>
#include <random>

#include <Eigen/Eigenvalues>

#include "grft/core/error.hpp"

namespace grft::fit {

bool PropagationOptions::IsValid(std::string* error) const {
  if (!(step_in_sigma > 0 && step_in_sigma <= 1)) {
    if (error) *error = "step_in_sigma = " + FormatNumber(step_in_sigma) + " is outside (0, 1]";
    return false;
  }
  return true;
}

namespace {
// Index in law.Parameters() of each covariance name.
std::vector<std::size_t> CovarianceIndices(const forcelaw::ParameterSet& set) {
  const auto all = set.law.Parameters();
  std::vector<std::size_t> idx;
  for (const auto& name : set.covariance_parameters) {
    std::size_t k = 0;
    while (k < all.size() && all[k].name != name) ++k;
    if (k == all.size()) throw Error("covariance names unknown parameter '" + name + "'");
    idx.push_back(k);
  }
  return idx;
}

std::vector<double> Values(const forcelaw::ForceLaw& law) {
  std::vector<double> v;
  for (const auto& nv : law.Parameters()) v.push_back(nv.value);
  return v;
}
}  // namespace

PropagationResult PropagateWaveEfficiency(const forcelaw::ParameterSet& set,
                                          const rft::Waveform& wave, const rft::Options& options,
                                          const PropagationOptions& prop) {
  std::string err;
  if (!prop.IsValid(&err)) throw Error("propagation options: " + err);
  PropagationResult r;
  r.parameters = set.covariance_parameters;
  const rft::Result nominal = rft::Solve(set.law, wave, options);
  ++r.solves;
  r.wave_efficiency = nominal.wave_efficiency;
  r.speed_per_cycle = nominal.speed_per_cycle;
  if (set.covariance_parameters.empty()) {
    r.status = PropagationStatus::NO_COVARIANCE;
    r.message = "parameter set " + (set.source_file.empty() ? set.name : set.source_file) +
                " has no [covariance] table (fit it with grft fit to get one)";
    return r;
  }
  if (!nominal.IsUsable()) {
    r.status = PropagationStatus::SOLVE_FAILED;
    r.message = "nominal solve failed: " + nominal.message;
    return r;
  }
  const auto idx = CovarianceIndices(set);
  const std::vector<double> p0 = Values(set.law);
  const auto n = static_cast<Eigen::Index>(idx.size());
  r.gradient = Eigen::VectorXd::Zero(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double sigma = std::sqrt(std::max(0.0, set.covariance(i, i)));
    if (sigma == 0) continue;
    const double h = prop.step_in_sigma * sigma;
    double eta[2];
    for (int s = 0; s < 2; ++s) {
      std::vector<double> p = p0;
      p[idx[static_cast<std::size_t>(i)]] += (s == 0 ? h : -h);
      const rft::Result q = rft::Solve(set.law.WithParameters(p), wave, options);
      ++r.solves;
      if (!q.IsUsable()) {
        r.status = PropagationStatus::SOLVE_FAILED;
        r.message = "solve failed with " + set.covariance_parameters[static_cast<std::size_t>(i)] +
                    " perturbed by " + FormatNumber(s == 0 ? h : -h) + ": " + q.message;
        return r;
      }
      eta[s] = q.wave_efficiency;
    }
    r.gradient(i) = (eta[0] - eta[1]) / (2 * h);
  }
  const double var = r.gradient.dot(set.covariance * r.gradient);
  r.wave_efficiency_stderr = std::sqrt(std::max(0.0, var));
  r.speed_per_cycle_stderr = nominal.wavelength_over_length * r.wave_efficiency_stderr;
  r.status = PropagationStatus::OK;
  r.message = "linearised over " + std::to_string(n) + " parameters, " +
              std::to_string(r.solves) + " solves";
  if (nominal.status == rft::Status::NO_THRUST)
    r.message += "; WARNING: eta = 0 (no thrust), the derivative is one-sided at best";
  return r;
}

MonteCarloResult SampleWaveEfficiency(const forcelaw::ParameterSet& set,
                                      const rft::Waveform& wave, const rft::Options& options,
                                      int samples, std::uint64_t seed) {
  if (set.covariance_parameters.empty())
    throw Error("parameter set has no [covariance] table to sample");
  if (samples < 2) throw Error("samples = " + std::to_string(samples) + " must be >= 2");
  const auto idx = CovarianceIndices(set);
  const std::vector<double> p0 = Values(set.law);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(set.covariance);
  const Eigen::VectorXd ev = es.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  const Eigen::MatrixXd L = es.eigenvectors() * ev.asDiagonal();
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  MonteCarloResult mc;
  mc.samples = samples;
  double sum = 0, sum2 = 0;
  int ok = 0;
  for (int s = 0; s < samples; ++s) {
    Eigen::VectorXd z(L.cols());
    for (Eigen::Index k = 0; k < z.size(); ++k) z(k) = gauss(rng);
    const Eigen::VectorXd dp = L * z;
    std::vector<double> p = p0;
    for (std::size_t k = 0; k < idx.size(); ++k) p[idx[k]] += dp(static_cast<Eigen::Index>(k));
    const rft::Result q = rft::Solve(set.law.WithParameters(p), wave, options);
    if (!q.IsUsable()) {
      ++mc.failed;
      continue;
    }
    sum += q.wave_efficiency;
    sum2 += q.wave_efficiency * q.wave_efficiency;
    ++ok;
  }
  if (ok >= 2) {
    mc.mean = sum / ok;
    mc.stddev = std::sqrt(std::max(0.0, (sum2 - ok * mc.mean * mc.mean) / (ok - 1)));
  }
  return mc;
}

}  // namespace grft::fit
