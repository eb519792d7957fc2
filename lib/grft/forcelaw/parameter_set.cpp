#include "grft/forcelaw/parameter_set.hpp"

#include <cmath>
#include <iomanip>
#include <numbers>
#include <sstream>

#include "grft/core/error.hpp"
#include "grft/core/files.hpp"
#include "grft/core/toml_util.hpp"

namespace grft::forcelaw {

namespace {
// Allowed ranges. Forces in N on a ~cm rod and stresses in Pa are bounded
// generously; the bounds exist to catch unit slips (cm for m, kPa for Pa).
constexpr double kMaxForceN = 1e5;
constexpr double kMaxStressPa = 1e9;
constexpr double kMinLengthM = 1e-5, kMaxLengthM = 100.0;

RodParams<double> ReadRod(const TomlDoc& d, const std::string& sec) {
  return {d.Number(sec + ".C_S_N", 0.0, kMaxForceN), d.Number(sec + ".C_F_N", 0.0, kMaxForceN),
          d.Number(sec + ".C_L_N", -kMaxForceN, kMaxForceN), d.Number(sec + ".gamma", 0.0, 1e4)};
}

}  // namespace

ParameterSet ParseParameterSet(const std::string& text, const std::string& source) {
  const TomlDoc d = TomlDoc::FromString(text, source);
  ParameterSet p;
  p.source_file = source;
  p.name = d.StringOr("name", "");
  p.description = d.StringOr("description", "");
  const std::string model = d.String("model");
  Model m;
  try {
    m = StringToModel(model);
  } catch (const Error& e) {
    throw Error(d.Where("model") + ": " + e.what());
  }
  switch (m) {
    case Model::ROD_EQ13: {
      ReferenceGeometry g;
      g.rod_width_m = d.NumberOr("geometry.rod_width_m", 0.016, kMinLengthM, kMaxLengthM);
      g.rod_height_m = d.NumberOr("geometry.rod_height_m", 0.016, kMinLengthM, kMaxLengthM);
      g.rod_length_m = d.Number("geometry.rod_length_m", kMinLengthM, kMaxLengthM);
      p.law = ForceLaw::Rod(ReadRod(d, "sidewall"), ReadRod(d, "endcap"), g);
      p.body.height_m = g.rod_height_m;
      break;
    }
    case Model::CYLINDER_EQ12: {
      const double r = d.Number("geometry.cylinder_radius_m", kMinLengthM, kMaxLengthM);
      CylinderParams<double> c{d.Number("parameters.C_S_Pa", 0.0, kMaxStressPa),
                               d.Number("parameters.C_F_Pa", 0.0, kMaxStressPa),
                               d.Number("parameters.gamma0_deg", 0.01, 89.99) *
                                   std::numbers::pi / 180.0};
      p.law = ForceLaw::Cylinder(c, r);
      p.body.height_m = 2 * r;
      break;
    }
    case Model::VISCOUS_EQ10: {
      ViscousParams<double> v{d.Number("parameters.C_N_Pa_s_per_m", 0.0, kMaxStressPa),
                              d.Number("parameters.C_L_Pa_s_per_m", 0.0, kMaxStressPa)};
      if (v.C_N == 0 && v.C_L == 0)
        throw Error(d.Where("parameters.C_N_Pa_s_per_m") + ": C_N and C_L are both zero");
      p.law = ForceLaw::Viscous(v);
      break;
    }
  }
  p.body.length_m = d.NumberOr("body.length_m", p.body.length_m, kMinLengthM, kMaxLengthM);
  p.body.height_m = d.NumberOr("body.height_m", p.body.height_m, kMinLengthM, kMaxLengthM);

  if (auto prov = d.root()["provenance"].as_table()) {
    for (const auto& [k, v] : *prov) {
      std::string key(k.str());
      if (auto s = v.value<std::string>()) {
        p.provenance.emplace_back(key, *s);
      } else {
        throw Error(d.Where("provenance." + key) + ": provenance values must be strings");
      }
    }
  }

  {
    std::vector<std::string> all;
    for (const auto& nv : p.law.Parameters()) all.push_back(nv.name);
    ReadCovarianceTable(d, all, &p.covariance_parameters, &p.covariance);
  }
  return p;
}

ParameterSet LoadParameterSet(const std::filesystem::path& path) {
  return ParseParameterSet(ReadFile(path, kMaxTextInputBytes), path.string());
}

std::string ToToml(const ParameterSet& p) {
  std::ostringstream os;
  if (!p.name.empty()) os << "name = " << TomlQuote(p.name) << "\n";
  if (!p.description.empty()) os << "description = " << TomlQuote(p.description) << "\n";
  os << "model = " << TomlQuote(ModelToString(p.law.model())) << "\n\n";
  const auto& g = p.law.geometry();
  switch (p.law.model()) {
    case Model::ROD_EQ13: {
      auto rod = [&](const char* sec, const RodParams<double>& r) {
        os << "[" << sec << "]\nC_S_N = " << TomlNumber(r.C_S) << "\nC_F_N = " << TomlNumber(r.C_F)
           << "\nC_L_N = " << TomlNumber(r.C_L) << "\ngamma = " << TomlNumber(r.gamma) << "\n\n";
      };
      rod("sidewall", p.law.rod_sidewall());
      rod("endcap", p.law.rod_endcap());
      os << "[geometry]\nrod_width_m = " << TomlNumber(g.rod_width_m)
         << "\nrod_height_m = " << TomlNumber(g.rod_height_m)
         << "\nrod_length_m = " << TomlNumber(g.rod_length_m) << "\n\n";
      break;
    }
    case Model::CYLINDER_EQ12: {
      const auto& c = p.law.cylinder();
      os << "[parameters]\nC_S_Pa = " << TomlNumber(c.C_S) << "\nC_F_Pa = " << TomlNumber(c.C_F)
         << "\ngamma0_deg = " << TomlNumber(c.gamma0 * 180.0 / std::numbers::pi) << "\n\n";
      os << "[geometry]\ncylinder_radius_m = " << TomlNumber(g.cylinder_radius_m) << "\n\n";
      break;
    }
    case Model::VISCOUS_EQ10: {
      const auto& v = p.law.viscous();
      os << "[parameters]\nC_N_Pa_s_per_m = " << TomlNumber(v.C_N)
         << "\nC_L_Pa_s_per_m = " << TomlNumber(v.C_L) << "\n\n";
      break;
    }
  }
  os << "[body]\nlength_m = " << TomlNumber(p.body.length_m) << "\nheight_m = " << TomlNumber(p.body.height_m)
     << "\n";
  if (!p.provenance.empty()) {
    os << "\n[provenance]\n";
    for (const auto& [k, v] : p.provenance) os << k << " = " << TomlQuote(v) << "\n";
  }
  os << CovarianceTableToToml(p.covariance_parameters, p.covariance);
  return os.str();
}

}  // namespace grft::forcelaw
