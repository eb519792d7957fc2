#include "grft/lift/shape_integral.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "grft/core/error.hpp"
#include "grft/core/quadrature.hpp"
#include "grft/core/units.hpp"

namespace grft::lift {

namespace {
constexpr double kLeadTol = 1e-12;  // n_x above this leads

// A smooth piece of the leading surface, parametrised by u ∈ [u0, u1].
struct Piece {
  const Segment* seg;
  double u0, u1;
};

// Geometry at parameter u: position, tangent angle α, ds/du.
struct Local {
  Point p;
  double alpha;
  double ds_du;
};

Local At(const Segment& s, double u) {
  if (s.kind == Segment::Kind::LINE) {
    const double len = s.Length();
    const double tx = (s.p1.x - s.p0.x) / len, tz = (s.p1.z - s.p0.z) / len;
    const double nx = tz, nz = -tx;  // outward normal of a counter-clockwise curve
    return {{s.p0.x + tx * u, s.p0.z + tz * u}, std::atan2(nx, -nz), 1.0};
  }
  const double c = std::cos(u), sn = std::sin(u);
  return {{s.center.x + s.radius_m * c, s.center.z + s.radius_m * sn}, std::atan2(c, -sn),
          s.radius_m};
}

std::vector<Piece> LeadingPieces(const Shape& shape, const std::vector<double>& breaks_rad,
                                 bool split) {
  std::vector<Piece> out;
  for (const Segment& s : shape.segments()) {
    if (s.kind == Segment::Kind::LINE) {
      const double len = s.Length();
      if (!(len > 0)) continue;
      const double nx = (s.p1.z - s.p0.z) / len;
      if (nx > kLeadTol) out.push_back({&s, 0.0, len});
      continue;
    }
    // Arc: leading where cos θ > 0; cut at θ = ±π/2 + 2πk and at the law's
    // breakpoints, θ_b = α_b − π/2 + 2πk.
    std::vector<double> cuts{s.theta0_rad, s.theta1_rad};
    const int k0 = static_cast<int>(std::floor(s.theta0_rad / (2 * kPi))) - 1;
    const int k1 = static_cast<int>(std::ceil(s.theta1_rad / (2 * kPi))) + 1;
    for (int k = k0; k <= k1; ++k) {
      std::vector<double> cand{-kPi / 2 + 2 * kPi * k, kPi / 2 + 2 * kPi * k};
      if (split)
        for (double b : breaks_rad) cand.push_back(b - kPi / 2 + 2 * kPi * k);
      for (double t : cand)
        if (t > s.theta0_rad && t < s.theta1_rad) cuts.push_back(t);
    }
    std::sort(cuts.begin(), cuts.end());
    for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
      if (!(cuts[i + 1] - cuts[i] > 1e-14)) continue;
      if (std::cos(0.5 * (cuts[i] + cuts[i + 1])) > kLeadTol) out.push_back({&s, cuts[i], cuts[i + 1]});
    }
  }
  return out;
}
}  // namespace

bool IntegrationOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (!(depth_m > 0 && depth_m <= 1000))
    return fail("--depth-m = " + FormatNumber(depth_m) + " is outside (0, 1000] m");
  if (!(length_m > 0 && length_m <= 1000))
    return fail("--length-m = " + FormatNumber(length_m) + " is outside (0, 1000] m");
  if (!(rel_tol >= 1e-14 && rel_tol <= 0.1))
    return fail("rel_tol = " + FormatNumber(rel_tol) + " is outside [1e-14, 0.1]");
  if (!(abs_tol_N_m >= 0)) return fail("abs_tol_N_m must be >= 0");
  if (points_per_panel < 1 || points_per_panel > 100)
    return fail("points_per_panel = " + std::to_string(points_per_panel) + " is outside [1, 100]");
  if (panels_per_piece < 1 || panels_per_piece > 1000000)
    return fail("panels_per_piece = " + std::to_string(panels_per_piece) +
                " is outside [1, 1e6]");
  return true;
}

std::string ShapeForces::BriefReport() const {
  std::ostringstream os;
  os << EnumName(status) << ": drag " << drag_N << " N, lift " << lift_N
     << " N (leading surface " << leading_length_m << " m, alpha " << alpha_min_rad / kDeg
     << ".." << alpha_max_rad / kDeg << " deg, " << evaluations << " evaluations)";
  if (!message.empty()) os << " " << message;
  return os.str();
}

ShapeForces IntegrateShape(const Shape& shape, const PlateLaw& law, const IntegrationOptions& o) {
  std::string err;
  if (!o.IsValid(&err)) throw Error(err);
  const double top = shape.z_max();
  if (o.depth_m - top < -1e-12)
    throw Error("--depth-m = " + FormatNumber(o.depth_m) + ": the top of " + shape.name() +
                " would be " + FormatNumber(top - o.depth_m) +
                " m above the free surface; give --depth-m >= " + FormatNumber(top));
  ShapeForces r;
  r.message.clear();
  r.alpha_min_rad = kPi;
  r.alpha_max_rad = 0.0;
  const std::vector<Piece> pieces = LeadingPieces(shape, law.BreakpointsRad(), o.split_at_breakpoints);
  double fx = 0, fz = 0, abs_err = 0;
  bool bad = false;
  std::string bad_msg;
  auto eval = [&](const Segment& s, double u, double* out_fx, double* out_fz) {
    const Local l = At(s, u);
    const double depth = o.depth_correction ? o.depth_m - l.p.z : o.depth_m;
    const PlateTraction t = law.Evaluate(std::clamp(l.alpha, 0.0, kPi), depth);
    ++r.evaluations;
    if (!t.ok) {
      if (!bad) bad_msg = t.message;
      bad = true;
      *out_fx = *out_fz = 0;
      return;
    }
    *out_fx = t.f.fx_Pa * l.ds_du;
    *out_fz = t.f.fz_Pa * l.ds_du;
  };
  const GaussLegendre gl(o.points_per_panel);
  for (const Piece& pc : pieces) {
    const Segment& s = *pc.seg;
    r.leading_length_m += (pc.u1 - pc.u0) * At(s, pc.u0).ds_du;
    for (double u : {pc.u0, pc.u1}) {
      const double a = std::clamp(At(s, u).alpha, 0.0, kPi);
      r.alpha_min_rad = std::min(r.alpha_min_rad, a);
      r.alpha_max_rad = std::max(r.alpha_max_rad, a);
    }
    const bool fixed = o.quadrature == QuadratureMethod::GAUSS_LEGENDRE || s.kind == Segment::Kind::LINE;
    if (fixed) {
      const int m = s.kind == Segment::Kind::LINE ? 1 : o.panels_per_piece;
      const double h = (pc.u1 - pc.u0) / m;
      for (int k = 0; k < m; ++k) {
        const double a = pc.u0 + k * h, b = a + h;
        // One law evaluation per node for both components.
        const double half = 0.5 * (b - a), mid = 0.5 * (a + b);
        for (int q = 0; q < gl.size(); ++q) {
          double x, z;
          eval(s, mid + half * gl.nodes()[q], &x, &z);
          fx += half * gl.weights()[q] * x;
          fz += half * gl.weights()[q] * z;
        }
      }
    } else {
      const AdaptiveResult ax = IntegrateAdaptive(
          [&](double u) { double x, z; eval(s, u, &x, &z); return x; }, pc.u0, pc.u1,
          o.abs_tol_N_m, o.rel_tol);
      const AdaptiveResult az = IntegrateAdaptive(
          [&](double u) { double x, z; eval(s, u, &x, &z); return z; }, pc.u0, pc.u1,
          o.abs_tol_N_m, o.rel_tol);
      fx += ax.value;
      fz += az.value;
      abs_err += ax.abs_error + az.abs_error;
      if ((ax.status != 0 || az.status != 0) && r.status != IntegralStatus::NOT_CONVERGED) {
        r.status = IntegralStatus::NOT_CONVERGED;
        r.message = "GSL QAGS did not reach rel_tol = " + FormatNumber(o.rel_tol) + " on " +
                    shape.name() + " (status " + std::to_string(ax.status ? ax.status : az.status) + ")";
      }
    }
    if (bad) break;
  }
  if (pieces.empty()) r.alpha_min_rad = r.alpha_max_rad = std::nan("");
  if (bad) {
    r.status = IntegralStatus::LAW_INVALID;
    r.message = bad_msg;
    return r;
  }
  r.force_x_N = fx * o.length_m;
  r.force_z_N = fz * o.length_m;
  r.drag_N = -r.force_x_N;
  r.lift_N = r.force_z_N;
  r.abs_error_N = abs_err * o.length_m;
  if (r.status == IntegralStatus::NOT_COMPUTED) r.status = IntegralStatus::OK;
  return r;
}

std::vector<SurfaceSample> SampleLeadingSurface(const Shape& shape, const PlateLaw& law,
                                                double depth_m, double spacing_m) {
  std::vector<SurfaceSample> out;
  if (!(spacing_m > 0)) return out;
  for (const Piece& pc : LeadingPieces(shape, {}, false)) {
    const Segment& s = *pc.seg;
    const double len = (pc.u1 - pc.u0) * At(s, pc.u0).ds_du;
    const int n = std::max(1, static_cast<int>(std::round(len / spacing_m)));
    for (int i = 0; i < n; ++i) {
      const double u = pc.u0 + (pc.u1 - pc.u0) * (i + 0.5) / n;
      const Local l = At(s, u);
      SurfaceSample smp;
      smp.p = l.p;
      smp.alpha_rad = std::clamp(l.alpha, 0.0, kPi);
      smp.depth_m = depth_m - l.p.z;
      smp.traction = law.Evaluate(smp.alpha_rad, smp.depth_m);
      out.push_back(smp);
    }
  }
  return out;
}

}  // namespace grft::lift
