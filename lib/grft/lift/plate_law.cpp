#include "grft/lift/plate_law.hpp"

#include <cmath>
#include <sstream>

#include "grft/core/error.hpp"
#include "grft/core/units.hpp"

namespace grft::lift {

LabStress ResolveToLab(double alpha_rad, double sigma_Pa, double tau_Pa) {
  // f = −σ n + τ t with n = (sin α, −cos α), t = (cos α, sin α) (Fig. 45).
  const double s = std::sin(alpha_rad), c = std::cos(alpha_rad);
  return {-sigma_Pa * s + tau_Pa * c, sigma_Pa * c + tau_Pa * s};
}

void ResolveToPlate(double alpha_rad, const LabStress& f, double* sigma_Pa, double* tau_Pa) {
  const double s = std::sin(alpha_rad), c = std::cos(alpha_rad);
  *sigma_Pa = -f.fx_Pa * s + f.fz_Pa * c;
  *tau_Pa = f.fx_Pa * c + f.fz_Pa * s;
}

TablePlateLaw::TablePlateLaw(std::vector<double> alpha_rad, std::vector<double> sigma_Pa,
                             std::vector<double> tau_Pa, double reference_depth_m,
                             std::string source)
    : reference_depth_m_(reference_depth_m), source_(std::move(source)) {
  if (!(reference_depth_m > 0) || !std::isfinite(reference_depth_m))
    throw Error(source_ + ": reference depth_m = " + FormatNumber(reference_depth_m) +
                " must be > 0 (the depth of the plate centre where the table was measured)");
  for (std::size_t i = 0; i < alpha_rad.size(); ++i)
    if (!(alpha_rad[i] >= 0.0 && alpha_rad[i] <= kPi + 1e-12))
      throw Error(source_ + ": alpha = " + FormatNumber(alpha_rad[i] / kDeg) +
                  " deg is outside [0, 180] deg");
  sigma_ = MonotoneCubic(alpha_rad, std::move(sigma_Pa));
  tau_ = MonotoneCubic(std::move(alpha_rad), std::move(tau_Pa));
}

PlateTraction TablePlateLaw::Evaluate(double alpha_rad, double depth_m) const {
  PlateTraction r;
  const double tol = 1e-9;
  if (alpha_rad < sigma_.x_min() - tol || alpha_rad > sigma_.x_max() + tol) {
    r.ok = false;
    r.message = "alpha = " + FormatNumber(alpha_rad / kDeg) + " deg is outside the table " +
                source_ + " (alpha from " + FormatNumber(sigma_.x_min() / kDeg) + " to " +
                FormatNumber(sigma_.x_max() / kDeg) +
                " deg); give a table that covers the leading surface (no extrapolation)";
    return r;
  }
  const double a = std::clamp(alpha_rad, sigma_.x_min(), sigma_.x_max());
  // Linear depth correction of Sec. 4.4: F_z = ∫ f_z(α) (z/d) dA.
  const double scale = depth_m / reference_depth_m_;
  r.sigma_Pa = sigma_(a) * scale;
  r.tau_Pa = tau_(a) * scale;
  r.f = ResolveToLab(a, r.sigma_Pa, r.tau_Pa);
  return r;
}

std::string TablePlateLaw::Describe() const {
  std::ostringstream os;
  os << "table " << source_ << " (" << sigma_.knots().size() << " rows, alpha "
     << sigma_.x_min() / kDeg << ".." << sigma_.x_max() / kDeg
     << " deg, reference depth " << reference_depth_m_ << " m, Steffen monotone cubic)";
  return os.str();
}

PlateTable PlateTableFrom(const Table& t) {
  PlateTable out;
  out.source = t.source().empty() ? std::string("(table)") : t.source();
  const auto& a = t.Column("alpha_deg");
  const auto& s = t.Column("sigma_Pa");
  const auto& u = t.Column("tau_Pa");
  if (t.rows() < 2)
    throw Error(out.source + ": a plate table needs at least 2 rows, found " +
                std::to_string(t.rows()));
  for (std::size_t i = 0; i < t.rows(); ++i) {
    const std::string where = Located(out.source, t.LineOfRow(i), "");
    if (!(a[i] >= 0.0 && a[i] <= 180.0))
      throw Error(where + "alpha_deg = " + FormatNumber(a[i]) + " is outside [0, 180]");
    if (i > 0 && !(a[i] > a[i - 1]))
      throw Error(where + "alpha_deg = " + FormatNumber(a[i]) +
                  " must be greater than the previous row's " + FormatNumber(a[i - 1]) +
                  " (rows sorted by strictly increasing alpha)");
    out.alpha_rad.push_back(a[i] * kDeg);
    out.sigma_Pa.push_back(s[i]);
    out.tau_Pa.push_back(u[i]);
  }
  if (t.HasMeta("depth_m")) {
    const std::string v = t.Meta("depth_m");
    char* end = nullptr;
    const double d = std::strtod(v.c_str(), &end);
    if (v.empty() || end != v.c_str() + v.size() || !(d > 0) || !std::isfinite(d))
      throw Error(out.source + ": metadata depth_m = '" + v + "' must be a number > 0");
    out.depth_m = d;
  }
  return out;
}

PlateTable ReadPlateTable(const std::filesystem::path& path) {
  return PlateTableFrom(ReadCsv(path));
}

Table MakePlateTable(const PlateLaw& law, const std::vector<double>& alpha_deg, double depth_m,
                     const std::vector<std::pair<std::string, std::string>>& metadata) {
  Table t({"alpha_deg", "sigma_Pa", "tau_Pa", "fx_Pa", "fz_Pa", "mu_peff"});
  for (const auto& [k, v] : metadata) t.SetMeta(k, v);
  t.SetMeta("depth_m", FormatNumber(depth_m));
  for (double a : alpha_deg) {
    const PlateTraction p = law.Evaluate(a * kDeg, depth_m);
    if (!p.ok) throw Error("cannot tabulate " + law.Describe() + ": " + p.message);
    const double mu = p.sigma_Pa != 0.0 ? p.tau_Pa / p.sigma_Pa : 0.0;
    // + 0.0 turns −0 (τ = μ·0 at α = 0) into 0 in the file.
    t.AddRow({a, p.sigma_Pa + 0.0, p.tau_Pa + 0.0, p.f.fx_Pa + 0.0, p.f.fz_Pa + 0.0, mu + 0.0});
  }
  return t;
}

}  // namespace grft::lift
