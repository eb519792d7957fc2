#include "grft/fit/synthesize.hpp"

#include <charconv>
#include <cmath>
#include <random>
#include <sstream>

#include "grft/core/error.hpp"
#include "grft/core/units.hpp"
#include "grft/fit/fit.hpp"

namespace grft::fit {

namespace {
// Shortest text that reads back as the same double.
std::string Str(double v) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}
}  // namespace

bool SynthesisOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (angles_deg.empty()) return fail("angles_deg is empty");
  for (std::size_t i = 0; i < angles_deg.size(); ++i) {
    if (!(angles_deg[i] >= 0 && angles_deg[i] <= 90))
      return fail("angle " + FormatNumber(angles_deg[i]) + " is outside [0, 90] deg");
    for (std::size_t j = 0; j < i; ++j)
      if (std::fabs(angles_deg[i] - angles_deg[j]) <= 1e-9)
        return fail("duplicate angle " + FormatNumber(angles_deg[i]));
  }
  if (!(noise_rel >= 0 && noise_rel <= 10))
    return fail("noise_rel = " + FormatNumber(noise_rel) + " is outside [0, 10]");
  if (!(cylinder_length_m > 0 && cylinder_length_m <= 100))
    return fail("cylinder_length_m = " + FormatNumber(cylinder_length_m) + " is outside (0, 100]");
  if (!(speed_m_s > 0 && speed_m_s <= 1e3)) return fail("speed_m_s must be in (0, 1000]");
  if (!(area_m2 > 0 && area_m2 <= 1e6)) return fail("area_m2 must be in (0, 1e6]");
  return true;
}

DragTable SynthesizeFromParameters(const std::vector<double>& p, const ModelSetup& setup,
                                   const SynthesisOptions& o) {
  std::string err;
  if (!o.IsValid(&err)) throw Error("synthesis options: " + err);
  if (p.size() != ModelParameters(setup.model).size())
    throw Error("synthesis: wrong number of parameters for " + std::string(EnumName(setup.model)));
  DragTable t;
  std::vector<double> fp, fa;
  for (double a : o.angles_deg) {
    const auto f = ModelForces(setup, p.data(), a * kPi / 180.0);
    fp.push_back(f.perp);
    fa.push_back(f.par);
  }
  double max_p = 0, max_a = 0;
  for (std::size_t i = 0; i < fp.size(); ++i) {
    max_p = std::max(max_p, std::fabs(fp[i]));
    max_a = std::max(max_a, std::fabs(fa[i]));
  }
  const double sp = o.noise_rel * max_p, sa = o.noise_rel * max_a;
  std::mt19937_64 rng(o.seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  for (std::size_t i = 0; i < fp.size(); ++i) {
    t.psi_deg.push_back(o.angles_deg[i]);
    // Draw both components each row so a row's noise depends only on the seed and its index.
    const double zp = gauss(rng), za = gauss(rng);
    t.F_perp_N.push_back(fp[i] + sp * zp);
    t.F_par_N.push_back(fa[i] + sa * za);
    if (o.noise_rel > 0 && o.write_std && sp > 0 && sa > 0) {
      t.F_perp_std_N.push_back(sp);
      t.F_par_std_N.push_back(sa);
    }
    t.lines.push_back(0);
  }
  if (setup.model == FitModel::EQ11 || setup.model == FitModel::EQ12) {
    t.SetMeta("cylinder_length_m", Str(setup.cylinder_length_m));
    t.SetMeta("cylinder_radius_m", Str(setup.cylinder_radius_m));
  }
  if (setup.model == FitModel::EQ10) {
    t.SetMeta("speed_m_s", Str(setup.speed_m_s));
    t.SetMeta("area_m2", Str(setup.area_m2));
  }
  return t;
}

DragTable Synthesize(const forcelaw::ParameterSet& set, const std::string& law_file,
                     const SynthesisOptions& o) {
  const std::vector<double> p = ParametersFromSet(set, o.model, o.part);
  ModelSetup s;
  s.model = o.model;
  s.part = o.part;
  s.cylinder_length_m = o.cylinder_length_m;
  s.cylinder_radius_m = set.law.geometry().cylinder_radius_m;
  s.speed_m_s = o.speed_m_s;
  s.area_m2 = o.area_m2;
  DragTable body = SynthesizeFromParameters(p, s, o);
  DragTable t;
  t.SetMeta("synthetic", "true");
  t.SetMeta("source", "SYNTHETIC: sampled from the law in " + law_file + " (not a measurement)");
  t.SetMeta("generator", "grft fit --synthesize (lib/grft/fit/synthesize.cpp)");
  t.SetMeta("law", law_file);
  t.SetMeta("model", std::string(EnumName(o.model)));
  if (o.model == FitModel::EQ13) t.SetMeta("part", std::string(EnumName(o.part)));
  t.SetMeta("noise", o.noise_rel > 0 ? "gaussian, std = " + Str(o.noise_rel) +
                                           " x max |F| per component"
                                     : "none");
  t.SetMeta("seed", std::to_string(o.seed));
  const auto params = ModelParameters(o.model);
  std::string truth;
  for (std::size_t i = 0; i < p.size(); ++i)
    truth += (i ? ", " : "") + params[i].name + " = " + Str(p[i]);
  t.SetMeta("true_parameters", truth);
  if (o.model == FitModel::EQ13) {
    const auto& g = set.law.geometry();
    t.SetMeta("rod_width_m", Str(g.rod_width_m));
    t.SetMeta("rod_height_m", Str(g.rod_height_m));
    t.SetMeta("rod_length_m", Str(g.rod_length_m));
  }
  for (const auto& kv : body.metadata) t.SetMeta(kv.first, kv.second);
  t.psi_deg = body.psi_deg;
  t.F_perp_N = body.F_perp_N;
  t.F_par_N = body.F_par_N;
  t.F_perp_std_N = body.F_perp_std_N;
  t.F_par_std_N = body.F_par_std_N;
  t.lines = body.lines;
  return t;
}

}  // namespace grft::fit
