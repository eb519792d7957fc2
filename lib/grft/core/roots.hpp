// Bracketing root finding (Boost's TOMS 748: Alefeld, Potra & Shi 1995;
// and a bracket-safeguarded Newton iteration for functions that come with
// their derivative), used where the thesis used a simplex minimisation of
// |F| (fminsearch).
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>

#include <boost/math/tools/roots.hpp>

namespace grft {

struct RootResult {
  double root = std::nan("");
  double lower = std::nan("");  ///< final bracket
  double upper = std::nan("");
  int iterations = 0;
  bool converged = false;
};

/// Root of f in [lo, hi] where f(lo), f(hi) have opposite signs (or one is
/// zero), to |upper - lower| <= rel_tol * |root| (+ a 1e-300 floor).
/// flo, fhi are f(lo), f(hi), already evaluated by the caller.
template <class F>
RootResult FindRootBracketed(F&& f, double lo, double hi, double flo, double fhi,
                             double rel_tol, int max_iter = 200) {
  RootResult r;
  if (flo == 0.0) {
    r.root = r.lower = r.upper = lo;
    r.converged = true;
    return r;
  }
  if (fhi == 0.0) {
    r.root = r.lower = r.upper = hi;
    r.converged = true;
    return r;
  }
  auto tol = [rel_tol](double a, double b) {
    return std::fabs(b - a) <= rel_tol * std::fmin(std::fabs(a), std::fabs(b)) + 1e-300;
  };
  std::uintmax_t it = static_cast<std::uintmax_t>(max_iter);
  std::pair<double, double> br =
      boost::math::tools::toms748_solve(f, lo, hi, flo, fhi, tol, it);
  r.lower = br.first;
  r.upper = br.second;
  r.root = 0.5 * (br.first + br.second);
  r.iterations = static_cast<int>(it);
  r.converged = tol(br.first, br.second);
  return r;
}


/// Root of f in [lo, hi] by Newton's method safeguarded by the bracket
/// (Numerical Recipes' rtsafe): fdf(x) returns {f(x), f'(x)}; flo, fhi are
/// f(lo), f(hi), of opposite signs, and x0 the first iterate (the midpoint
/// if it is not inside the bracket). Every evaluation narrows the bracket;
/// a Newton step that would leave it, or that does not halve the step
/// before last, is replaced by bisection. Converged when the error left
/// after a Newton step, estimated a posteriori from the contraction of the
/// last two steps (θ = |Δ_k / Δ_{k−1}| < 1/2, error <= θ/(1−θ) |Δ_k|, as in
/// Hairer & Wanner's simplified Newton, Sec. IV.8), is <= rel_tol/16 *
/// |root| (+ a 1e-300 floor); or when a step or the bracket is <= rel_tol *
/// |root|. The root is the iterate after that last step, `last` the last
/// point fdf was evaluated at (|root − last| is the final step).
/// `iterations` counts the fdf calls.
struct NewtonRootResult : RootResult {
  double last = std::nan("");
};

template <class FdF>
NewtonRootResult FindRootNewtonBracketed(FdF&& fdf, double lo, double hi, double flo, double fhi,
                                         double x0, double rel_tol, int max_iter = 100) {
  NewtonRootResult r;
  r.lower = lo;
  r.upper = hi;
  if (flo == 0.0 || fhi == 0.0) {
    r.root = r.lower = r.upper = r.last = flo == 0.0 ? lo : hi;
    r.converged = true;
    return r;
  }
  const bool rising = flo < 0.0;  // f < 0 on the lower side
  double x = x0 > lo && x0 < hi ? x0 : 0.5 * (lo + hi);
  double dx_old = hi - lo, dx = dx_old;
  bool prev_newton = false;  // whether dx was a Newton step
  auto small = [rel_tol](double step, double at) {
    return std::fabs(step) <= rel_tol * std::fabs(at) + 1e-300;
  };
  for (r.iterations = 1; r.iterations <= max_iter; ++r.iterations) {
    const auto [f, df] = fdf(x);
    r.last = x;
    if (f == 0.0) {
      r.root = r.lower = r.upper = x;
      r.converged = true;
      return r;
    }
    ((f < 0.0) == rising ? r.lower : r.upper) = x;
    double next = df != 0.0 ? x - f / df : std::numeric_limits<double>::quiet_NaN();
    const bool newton = std::isfinite(next) && next > r.lower && next < r.upper &&
                        std::fabs(next - x) <= 0.5 * std::fabs(dx_old);
    if (!newton) next = 0.5 * (r.lower + r.upper);
    const double theta = std::fabs((next - x) / dx);
    const bool contracting = newton && prev_newton && theta < 0.5;
    prev_newton = newton;
    dx_old = dx;
    dx = next - x;
    if (small(dx, next) ||
        (contracting && small(16.0 * theta / (1.0 - theta) * dx, next)) ||
        small(r.upper - r.lower, std::fmin(std::fabs(r.lower), std::fabs(r.upper)))) {
      r.root = next;
      r.converged = true;
      return r;
    }
    x = next;
  }
  r.iterations = max_iter;
  r.root = x;
  return r;
}

}  // namespace grft
