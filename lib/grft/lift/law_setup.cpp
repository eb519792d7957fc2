#include "grft/lift/law_setup.hpp"

#include <algorithm>
#include <cmath>

#include "grft/core/error.hpp"
#include "grft/core/units.hpp"

namespace grft::lift {

PlateLawSetup MakePlateLaw(const PlateLawSpec& spec) {
  if (spec.stress.has_value() == spec.model.has_value())
    throw Error("give exactly one plate law: --stress FILE.csv or --model " + EnumAllowed<PlateModel>());
  if (spec.fit_wedge && spec.model != PlateModel::WEDGE) throw Error("--fit-wedge needs --model wedge");
  PlateLawSetup s;
  if (spec.stress) {
    const PlateTable& t = *spec.stress;
    double d = t.depth_m;
    s.reference_depth_source = "table metadata depth_m";
    if (std::isfinite(spec.table_depth_m)) {
      RequireInRange(spec.table_depth_m, 1e-9, 1000, "--table-depth-m");
      d = spec.table_depth_m;
      s.reference_depth_source = "--table-depth-m";
    } else if (!(d > 0)) {
      if (!std::isfinite(spec.depth_m))
        throw Error("--stress " + t.source +
                    ": the table has no '# depth_m:' metadata; give --table-depth-m (the depth of "
                    "the plate centre where it was measured) or --depth-m");
      d = spec.depth_m;
      s.reference_depth_source =
          "--depth-m (the table has no depth_m; measured at the intruder's depth, as in Sec. 4.4)";
    }
    s.law = std::make_shared<TablePlateLaw>(t.alpha_rad, t.sigma_Pa, t.tau_Pa, d, t.source);
    s.kind = "table";
    s.reference_depth_m = d;
    s.info.Set("kind", "table")
        .Set("file", t.source)
        .Set("rows", t.alpha_rad.size())
        .Set("reference_depth_m", d)
        .Set("reference_depth_source", s.reference_depth_source);
    return s;
  }
  if (spec.model == PlateModel::LI2013) {
    const double zeta = spec.models.li.zeta_N_m3;
    s.law = std::make_shared<Li2013PlateLaw>(zeta);
    s.kind = "li2013";
    s.info.Set("kind", "li2013").Set("zeta_N_m3", zeta);
    return s;
  }
  // The wedge model.
  WedgeParameters p = spec.models.wedge.Parameters();
  std::string err;
  if (!p.IsValid(&err)) throw Error(err);
  FrictionProfile mu = FrictionProfile::Default(spec.models.wedge.mu_pi);
  if (spec.wedge_friction) mu = FrictionProfile::FromTable(*spec.wedge_friction);
  if (spec.fit_wedge) {
    const PlateTable& t = *spec.fit_wedge;
    if (!spec.wedge_friction) mu = FrictionProfile::FromTable(t);
    if (t.depth_m > 0) p.reference_depth_m = t.depth_m;
    WedgeFitOptions o;
    o.initial = p;
    o.fit_gamma = spec.fit_gamma;
    const WedgeFitResult r = FitWedgeModel(t.alpha_rad, t.sigma_Pa, mu, o);
    if (!r.IsUsable()) throw Error("--fit-wedge " + t.source + ": " + r.BriefReport());
    p = r.parameters;
    s.fit_report = r.BriefReport();
    Record fit;
    fit.Set("file", t.source)
        .Set("status", std::string(EnumName(r.status)))
        .Set("rms_residual_Pa", r.rms_residual_Pa)
        .Set("rows", r.rows)
        .Set("iterations", r.iterations)
        .Set("fit_gamma", spec.fit_gamma);
    s.fit_info = fit;
  }
  s.law = std::make_shared<WedgePlateLaw>(WedgeModel(p, mu));
  s.kind = "wedge";
  s.reference_depth_m = p.reference_depth_m;
  s.info.Set("kind", "wedge")
      .Set("c_N", p.c_N)
      .Set("psi_bar_deg", p.psi_bar_rad / kDeg)
      .Set("gamma_deg", p.gamma_rad / kDeg)
      .Set("alpha_vp_deg", p.alpha_vp_rad / kDeg)
      .Set("plate_length_m", p.plate_length_m)
      .Set("plate_width_m", p.plate_width_m)
      .Set("reference_depth_m", p.reference_depth_m)
      .Set("friction", mu.description());
  return s;
}

double TidyDegrees(double rad) {
  const double v = rad / kDeg;
  return std::fabs(v) < 1e-9 ? 0.0 : v;
}

double SweepWedgeLength(const std::vector<double>& alpha_deg, double height_m, double mean_length_m) {
  if (!std::isnan(mean_length_m)) return mean_length_m;
  double len = 1.1 * height_m;
  for (double a : alpha_deg)
    len = std::max(len, 0.55 * height_m * std::fabs(1 / std::tan(a * kDeg)) + 0.05 * height_m);
  return len;
}

WedgeSweep SweepWedge(const std::vector<double>& alpha_deg, double height_m, double mean_length_m,
                      const PlateLaw& law, const IntegrationOptions& options) {
  for (double a : alpha_deg)
    if (!(a > 0 && a < 180))
      throw Error("wedge angle " + FormatNumber(a) + " deg is outside (0, 180) deg");
  RequireInRange(height_m, 1e-9, 100, "--size-m");
  WedgeSweep w;
  w.alpha_deg = alpha_deg;
  w.height_m = height_m;
  w.mean_length_m = SweepWedgeLength(alpha_deg, height_m, mean_length_m);
  for (double a : alpha_deg) {
    const Shape sh = Shape::Wedge(a * kDeg, height_m, w.mean_length_m);
    ShapeForces r = IntegrateShape(sh, law, options);
    if (!r.IsUsable()) throw Error("wedge:" + FormatNumber(a) + ": " + r.message);
    w.forces.push_back(std::move(r));
  }
  return w;
}

}  // namespace grft::lift
