// MakeParameterSet (fit.hpp): a fit written as a complete parameter set.
#include <cmath>
#include <sstream>

#include "grft/core/error.hpp"
#include "grft/core/units.hpp"
#include "grft/fit/fit.hpp"

namespace grft::fit {

namespace {
std::string Str(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

bool Same(double a, double b) { return std::fabs(a - b) <= 1e-9 * std::max(std::fabs(a), std::fabs(b)); }
}  // namespace

forcelaw::ParameterSet MakeParameterSet(const Result& r, const DragTable& table,
                                        const SetInfo& info) {
  if (!r.IsUsable())
    throw Error("cannot write a parameter set from a fit with status " + std::string(EnumName(r.status)) +
                ": " + r.message);
  const Options& o = r.options;
  const std::vector<double> v = r.Values();
  forcelaw::ParameterSet set;
  set.name = info.name;
  set.description = info.description;
  const std::string section = ParameterSection(o.model, o.part);
  std::vector<std::string> cov_names;
  for (const auto& p : r.parameters) cov_names.push_back(section + "." + p.name);
  Eigen::MatrixXd cov = r.covariance;

  switch (o.model) {
    case FitModel::EQ13: {
      if (!info.base)
        throw Error("eq13: fitting one part (" + std::string(EnumName(o.part)) +
                    ") needs --base SET.toml to supply the other part of the parameter set");
      const auto& base = *info.base;
      if (base.law.model() != forcelaw::Model::ROD_EQ13)
        throw Error("--base " + info.base_file + ": model " +
                    forcelaw::ModelToString(base.law.model()) + ", an eq13 set is needed");
      forcelaw::ReferenceGeometry g = base.law.geometry();
      const forcelaw::RodParams<double> fitted{v[0], v[1], v[2], v[3]};
      forcelaw::RodParams<double> side = base.law.rod_sidewall(), cap = base.law.rod_endcap();
      const char* keys[] = {"rod_width_m", "rod_height_m", "rod_length_m"};
      double* fields[] = {&g.rod_width_m, &g.rod_height_m, &g.rod_length_m};
      for (int k = 0; k < 3; ++k) {
        if (!table.HasMeta(keys[k])) continue;
        const double t = table.MetaNumberOr(keys[k], 0, 1e-5, 100.0);
        if (o.part == RodPart::SIDEWALL) {
          *fields[k] = t;  // the sidewall forces refer to the table's rod
        } else if (!Same(t, *fields[k])) {
          throw Error(Located(table.source, 0,
                              std::string("metadata '") + keys[k] + "' = " + FormatNumber(t) +
                                  " differs from the base set's " + FormatNumber(*fields[k]) +
                                  " (" + info.base_file +
                                  "); the base's sidewall forces refer to its own rod"));
        }
      }
      (o.part == RodPart::SIDEWALL ? side : cap) = fitted;
      set.law = forcelaw::ForceLaw::Rod(side, cap, g);
      set.body = base.body;
      // The other part's covariance, if the base has one, as an independent block.
      const std::string other = o.part == RodPart::SIDEWALL ? "endcap." : "sidewall.";
      std::vector<int> idx;
      for (std::size_t i = 0; i < base.covariance_parameters.size(); ++i)
        if (base.covariance_parameters[i].rfind(other, 0) == 0) idx.push_back(static_cast<int>(i));
      if (!idx.empty()) {
        const auto n0 = cov.rows();
        const auto n1 = static_cast<Eigen::Index>(idx.size());
        Eigen::MatrixXd big = Eigen::MatrixXd::Zero(n0 + n1, n0 + n1);
        big.topLeftCorner(n0, n0) = cov;
        for (Eigen::Index a = 0; a < n1; ++a) {
          cov_names.push_back(base.covariance_parameters[static_cast<std::size_t>(idx[static_cast<std::size_t>(a)])]);
          for (Eigen::Index b = 0; b < n1; ++b)
            big(n0 + a, n0 + b) = base.covariance(idx[static_cast<std::size_t>(a)], idx[static_cast<std::size_t>(b)]);
        }
        cov = big;
      }
      break;
    }
    case FitModel::EQ11:
    case FitModel::EQ12: {
      const forcelaw::CylinderParams<double> c{v[0], v[1], v[2] * kPi / 180.0};
      const double r_m = o.cylinder_radius_m.value();  // resolved by Fit
      set.law = forcelaw::ForceLaw::Cylinder(c, r_m, o.cylinder_length_m.value());
      set.body = info.body_given ? info.body : forcelaw::BodyDefaults{0.12, 2 * r_m};
      break;
    }
    case FitModel::EQ10: {
      set.law = forcelaw::ForceLaw::Viscous({v[0], v[1]});
      if (info.body_given) set.body = info.body;
      break;
    }
  }
  set.covariance_parameters = cov_names;
  set.covariance = cov;

  auto& pv = set.provenance;
  pv.emplace_back("source", "grft fit (lib/grft/fit), Ceres least squares");
  pv.emplace_back("data_file", info.data_file);
  if (!info.data_hash.empty()) pv.emplace_back("data_hash", info.data_hash);
  // depth, density and volume fraction let a command that reads the set
  // repeat the unit-slip check against rho g z (forcelaw/plausibility.hpp).
  for (const char* key :
       {"source", "medium", "synthetic", "generator", "depth_m", "density_kg_m3", "volume_fraction"}) {
    if (table.HasMeta(key)) pv.emplace_back(std::string("data_") + key, table.Meta(key));
  }
  pv.emplace_back("model", std::string(EnumName(o.model)) +
                               (o.model == FitModel::EQ11 ? " (cylinder totals, Eq. 11)" : ""));
  if (o.model == FitModel::EQ13) {
    pv.emplace_back("part", std::string(EnumName(o.part)));
    pv.emplace_back("base", info.base_file);
    pv.emplace_back("base_part",
                    std::string(o.part == RodPart::SIDEWALL ? "endcap" : "sidewall") + " taken from base");
  }
  if (o.model == FitModel::EQ11 || o.model == FitModel::EQ12) {
    pv.emplace_back("cylinder_length_m", Str(o.cylinder_length_m.value()));
    pv.emplace_back("cylinder_radius_m", Str(o.cylinder_radius_m.value()));
  }
  if (o.model == FitModel::EQ10) {
    pv.emplace_back("speed_m_s", Str(o.speed_m_s.value()));
    pv.emplace_back("area_m2", Str(o.area_m2.value()));
  }
  pv.emplace_back("loss", std::string(EnumName(o.loss)) + (o.loss == Loss::NONE ? "" : " (scale " + Str(o.loss_scale) + ")"));
  pv.emplace_back("starts", std::to_string(o.starts) + " (seed " + std::to_string(o.seed) + "), " +
                                std::to_string(r.starts_agreeing) + " agree");
  pv.emplace_back("weights", table.has_std() ? "1/std^2 from F_perp_std_N, F_par_std_N" : "none (std = 1 N)");
  pv.emplace_back("covariance_scaling", std::string(EnumName(r.covariance_scaling_used)));
  if (!info.command.empty()) pv.emplace_back("command", info.command);
  pv.emplace_back("points", std::to_string(r.points));
  pv.emplace_back("rms_residual_N", Str(r.rms_residual_N));
  pv.emplace_back("reduced_chi2", std::isfinite(r.reduced_chi2) ? Str(r.reduced_chi2) : "n/a (no std)");
  pv.emplace_back("r_squared", Str(r.r_squared));
  for (const auto& p : r.parameters) pv.emplace_back("stderr_" + p.name, Str(p.standard_error));
  return set;
}

}  // namespace grft::fit
