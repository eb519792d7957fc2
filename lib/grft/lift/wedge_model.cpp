#include "grft/lift/wedge_model.hpp"

#include <sstream>

#include "grft/core/error.hpp"

namespace grft::lift {

WedgeParameters WedgeModelOptions::Parameters() const {
  WedgeParameters p;
  p.c_N = c_N;
  p.psi_bar_rad = psi_deg * kDeg;
  p.gamma_rad = gamma_deg * kDeg;
  p.alpha_vp_rad = alpha_vp_deg * kDeg;
  p.plate_length_m = plate_length_m;
  p.plate_width_m = plate_width_m;
  p.reference_depth_m = depth_m;
  return p;
}

FrictionProfile::FrictionProfile(std::vector<double> alpha_rad, std::vector<double> mu,
                                 std::string description)
    : spline_(std::move(alpha_rad), std::move(mu)), description_(std::move(description)) {}

FrictionProfile FrictionProfile::Default(double mu_pi) {
  if (!(mu_pi >= 0.0 && mu_pi <= 2.0))
    throw Error("mu_pi = " + FormatNumber(mu_pi) + " is outside [0, 2]");
  std::ostringstream os;
  os << "default mu_peff (Fig. 44B shape): -" << mu_pi << " at 0 deg, 0 at 60 deg, +" << mu_pi
     << " from 135 to 180 deg";
  return FrictionProfile({0.0, 60.0 * kDeg, 135.0 * kDeg, kPi}, {-mu_pi, 0.0, mu_pi, mu_pi},
                         os.str());
}

FrictionProfile FrictionProfile::FromTable(const PlateTable& t) {
  std::vector<double> a, m;
  for (std::size_t i = 0; i < t.alpha_rad.size(); ++i) {
    if (t.sigma_Pa[i] > 0) {
      a.push_back(t.alpha_rad[i]);
      m.push_back(t.tau_Pa[i] / t.sigma_Pa[i]);
    }
  }
  if (a.size() < 2)
    throw Error(t.source + ": mu_peff = tau/sigma needs at least 2 rows with sigma_Pa > 0, found " +
                std::to_string(a.size()));
  return FrictionProfile(std::move(a), std::move(m), "mu_peff = tau/sigma from " + t.source);
}

bool WedgeParameters::IsValid(std::string* error) const {
  auto fail = [error](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  auto deg = [](double r) { return FormatNumber(r / kDeg); };
  if (!(c_N > 0 && c_N <= 1e6)) return fail("wedge c_N = " + FormatNumber(c_N) + " is outside (0, 1e6] N");
  if (!(psi_bar_rad > 0 && psi_bar_rad < kPi / 2))
    return fail("wedge psi_bar = " + deg(psi_bar_rad) + " deg is outside (0, 90) deg");
  if (!(gamma_rad > 0 && gamma_rad < kPi / 2))
    return fail("wedge gamma = " + deg(gamma_rad) + " deg is outside (0, 90) deg");
  if (!(alpha_vp_rad > 0 && alpha_vp_rad < kPi))
    return fail("wedge alpha_vp = " + deg(alpha_vp_rad) + " deg is outside (0, 180) deg");
  if (!(plate_length_m > 0 && plate_length_m <= 100))
    return fail("wedge plate_length_m = " + FormatNumber(plate_length_m) + " is outside (0, 100]");
  if (!(plate_width_m > 0 && plate_width_m <= 100))
    return fail("wedge plate_width_m = " + FormatNumber(plate_width_m) + " is outside (0, 100]");
  if (!(reference_depth_m > 0 && reference_depth_m <= 100))
    return fail("wedge reference_depth_m = " + FormatNumber(reference_depth_m) +
                " is outside (0, 100]");
  if (!(effective_density_kg_m3 > 0 && effective_density_kg_m3 <= 1e5))
    return fail("wedge effective_density_kg_m3 = " + FormatNumber(effective_density_kg_m3) +
                " is outside (0, 1e5]");
  return true;
}

WedgeModel::WedgeModel(WedgeParameters p, FrictionProfile mu) : p_(p), mu_(std::move(mu)) {
  std::string err;
  if (!p_.IsValid(&err)) throw Error(err);
}

WedgeEvaluation WedgeModel::Evaluate(double alpha_rad) const {
  WedgeEvaluation e;
  double sigma = 0;
  e.status = WedgeSigma(alpha_rad, p_.c_N, p_.psi_bar_rad, p_.gamma_rad, p_.alpha_vp_rad, mu_,
                        p_.plate_area_m2(), &sigma, &e.regime);
  e.regime = alpha_rad >= p_.alpha_vp_rad ? WedgeRegime::PLATE : WedgeRegime::VIRTUAL_PLANE;
  e.weight_N = p_.c_N * std::sin(alpha_rad);
  e.flow_area_m2 = e.weight_N / (p_.effective_density_kg_m3 * kStandardGravity * p_.plate_length_m);
  if (e.status != WedgeStatus::OK) {
    const double a = alpha_rad / kDeg;
    std::ostringstream os;
    os.precision(6);
    os << "wedge model has no solution at alpha = " << a << " deg ("
       << EnumName(e.status) << ": ";
    const double b = alpha_rad >= 0 && alpha_rad <= kPi ? mu_.Beta(alpha_rad) / kDeg : std::nan("");
    const double bvp = mu_.Beta(p_.alpha_vp_rad) / kDeg;
    const double psi = p_.psi_bar_rad / kDeg, gam = p_.gamma_rad / kDeg, avp = p_.alpha_vp_rad / kDeg;
    switch (e.status) {
      case WedgeStatus::BAND_SINGULAR:
        os << "alpha - beta - psi_bar - gamma = " << a - b - psi - gam << " deg";
        break;
      case WedgeStatus::VIRTUAL_PLANE_SINGULAR:
        os << "alpha_vp - beta' - psi_bar - gamma = " << avp - bvp - psi - gam
           << " deg, alpha_vp - beta' - gamma = " << avp - bvp - gam << " deg";
        break;
      case WedgeStatus::WEDGE_SINGULAR:
        os << "alpha - beta - gamma = " << a - b - gam << " deg";
        break;
      default:
        os << "alpha must be in [0, 180] deg";
    }
    os << ", must be in (0, 180) deg)";
    e.message = os.str();
    return e;
  }
  e.sigma_Pa = sigma;
  e.beta_rad = mu_.Beta(alpha_rad);
  e.tau_Pa = mu_.Mu(alpha_rad) * sigma;
  return e;
}

std::vector<std::pair<double, double>> WedgeModel::ValidIntervals(int samples) const {
  std::vector<std::pair<double, double>> out;
  if (samples < 2) samples = 2;
  auto ok = [this](double a) { return Evaluate(a).ok(); };
  auto edge = [&ok](double lo, double hi) {  // ok(lo) != ok(hi)
    const bool flo = ok(lo);
    while (hi - lo > 1e-10) {
      const double m = 0.5 * (lo + hi);
      (ok(m) == flo ? lo : hi) = m;
    }
    return flo ? lo : hi;
  };
  double prev = 0.0;
  bool prev_ok = ok(0.0);
  double start = prev_ok ? 0.0 : -1.0;
  for (int i = 1; i < samples; ++i) {
    const double a = kPi * i / (samples - 1);
    const bool cur = ok(a);
    if (cur != prev_ok) {
      const double e = edge(prev, a);
      if (cur) start = e;
      else out.emplace_back(start, e);
    }
    prev = a;
    prev_ok = cur;
  }
  if (prev_ok) out.emplace_back(start, kPi);
  return out;
}

PlateTraction WedgePlateLaw::Evaluate(double alpha_rad, double depth_m) const {
  PlateTraction r;
  const WedgeEvaluation e = model_.Evaluate(alpha_rad);
  if (!e.ok()) {
    r.ok = false;
    r.message = e.message;
    return r;
  }
  const double scale = depth_m / model_.parameters().reference_depth_m;
  r.sigma_Pa = e.sigma_Pa * scale;
  r.tau_Pa = e.tau_Pa * scale;
  r.f = ResolveToLab(alpha_rad, r.sigma_Pa, r.tau_Pa);
  return r;
}

std::vector<double> WedgePlateLaw::BreakpointsRad() const {
  std::vector<double> b = model_.friction().knots();
  b.push_back(model_.parameters().alpha_vp_rad);
  return b;
}

std::string WedgePlateLaw::Describe() const {
  const WedgeParameters& p = model_.parameters();
  std::ostringstream os;
  os << "Coulomb wedge model (Sec. 4.5): c = " << p.c_N << " N, psi_bar = " << p.psi_bar_rad / kDeg
     << " deg, gamma = " << p.gamma_rad / kDeg << " deg, alpha_vp = " << p.alpha_vp_rad / kDeg
     << " deg, plate " << p.plate_length_m << " x " << p.plate_width_m << " m at depth "
     << p.reference_depth_m << " m; " << model_.friction().description();
  return os.str();
}

}  // namespace grft::lift
