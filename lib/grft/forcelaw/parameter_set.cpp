#include "grft/forcelaw/parameter_set.hpp"

#include <cmath>
#include <iomanip>
#include <sstream>

#include "grft/core/error.hpp"
#include "grft/core/files.hpp"
#include "grft/core/schema.hpp"
#include "grft/core/toml_util.hpp"
#include "grft/core/units.hpp"

namespace grft::forcelaw {

namespace {
// Allowed ranges. Forces in N on a ~cm rod and stresses in Pa are bounded
// generously; the bounds exist to catch unit slips (cm for m, kPa for Pa).
constexpr double kMaxForceN = 1e5;
constexpr double kMaxStressPa = 1e9;
constexpr double kMinLengthM = 1e-5, kMaxLengthM = 100.0;

// The declared tables of a parameter set, one struct per table and model;
// every key of the file must be one of these (or under [provenance] /
// [covariance]).
struct Header {
  std::string name, description;
  Model model = Model::ROD_EQ13;
  template <class A>
  void Describe(A& a) {
    a.Visit("name", name, schema::Doc("short name of the set"));
    a.Visit("description", description, schema::Doc("one line: what the set is"));
    a.Visit("model", model, schema::Doc("the force law").Required());
  }
};

// [sidewall] / [endcap] of eq13 (Table 2): forces in N on the reference rod.
struct RodTable {
  double C_S_N = 0, C_F_N = 0, C_L_N = 0, gamma = 0;
  template <class A>
  void Describe(A& a) {
    a.Visit("C_S_N", C_S_N, schema::Doc("C_S, Eq. 13 [N]").Range(0, kMaxForceN).Required());
    a.Visit("C_F_N", C_F_N, schema::Doc("C_F, Eq. 13 [N]").Range(0, kMaxForceN).Required());
    a.Visit("C_L_N", C_L_N, schema::Doc("C_L, Eq. 13 [N]").Range(-kMaxForceN, kMaxForceN).Required());
    a.Visit("gamma", gamma, schema::Doc("gamma, Eq. 13").Range(0, 1e4).Required());
  }
  RodParams<double> Params() const { return {C_S_N, C_F_N, C_L_N, gamma}; }
};

// [geometry] of eq13: the reference rod.
struct RodGeometry {
  double rod_width_m = 0.016, rod_height_m = 0.016, rod_length_m = 0.04;
  template <class A>
  void Describe(A& a) {
    a.Visit("rod_width_m", rod_width_m, schema::Doc("rod width").Range(kMinLengthM, kMaxLengthM));
    a.Visit("rod_height_m", rod_height_m, schema::Doc("rod height b").Range(kMinLengthM, kMaxLengthM));
    a.Visit("rod_length_m", rod_length_m,
            schema::Doc("rod length d").Range(kMinLengthM, kMaxLengthM).Required());
  }
};

// [parameters] of eq12 (Table 1) and [geometry] of its cylinder.
struct CylinderTable {
  double C_S_Pa = 0, C_F_Pa = 0, gamma0_deg = 0;
  template <class A>
  void Describe(A& a) {
    a.Visit("C_S_Pa", C_S_Pa, schema::Doc("C_S, Eq. 12 [Pa]").Range(0, kMaxStressPa).Required());
    a.Visit("C_F_Pa", C_F_Pa, schema::Doc("C_F, Eq. 12 [Pa]").Range(0, kMaxStressPa).Required());
    a.Visit("gamma0_deg", gamma0_deg, schema::Doc("gamma_0, Eq. 12 [deg]").Range(0.01, 89.99).Required());
  }
};
struct CylinderGeometry {
  double cylinder_radius_m = 0;
  double cylinder_length_m = 0.04;
  template <class A>
  void Describe(A& a) {
    a.Visit("cylinder_radius_m", cylinder_radius_m,
            schema::Doc("cylinder radius r").Range(kMinLengthM, kMaxLengthM).Required());
    a.Visit("cylinder_length_m", cylinder_length_m,
            schema::Doc("length l of the measured cylinder of Eq. 11 (4 cm: Fig. 8, 20); used by "
                        "the cylinder head readings")
                .Range(kMinLengthM, kMaxLengthM));
  }
};

// [parameters] of eq10.
struct ViscousTable {
  double C_N_Pa_s_per_m = 0, C_L_Pa_s_per_m = 0;
  template <class A>
  void Describe(A& a) {
    a.Visit("C_N_Pa_s_per_m", C_N_Pa_s_per_m, schema::Doc("C_N, Eq. 10").Range(0, kMaxStressPa).Required());
    a.Visit("C_L_Pa_s_per_m", C_L_Pa_s_per_m, schema::Doc("C_L, Eq. 10").Range(0, kMaxStressPa).Required());
  }
};

// Declares every key of the table first, so a missing required key's
// misspelling hint looks only at keys no reader knows, then reads it.
template <class S>
S Read(const TomlDoc& d, std::string_view table, S s = S{}) {
  for (const auto& f : schema::ListFields(s)) d.Declare(schema::Join(table, f.key));
  schema::ReadToml(d, table, s);
  return s;
}

}  // namespace

ParameterSet ParseParameterSet(const std::string& text, const std::string& source) {
  const TomlDoc d = TomlDoc::FromString(text, source);
  ParameterSet p;
  p.source_file = source;
  const Header h = Read<Header>(d, "");
  p.name = h.name;
  p.description = h.description;
  switch (h.model) {
    case Model::ROD_EQ13: {
      const RodGeometry rg = Read<RodGeometry>(d, "geometry");
      ReferenceGeometry g;
      g.rod_width_m = rg.rod_width_m;
      g.rod_height_m = rg.rod_height_m;
      g.rod_length_m = rg.rod_length_m;
      const RodTable side = Read<RodTable>(d, "sidewall");
      const RodTable cap = Read<RodTable>(d, "endcap");
      p.law = ForceLaw::Rod(side.Params(), cap.Params(), g);
      p.body.height_m = g.rod_height_m;
      break;
    }
    case Model::CYLINDER_EQ12: {
      const CylinderGeometry cg = Read<CylinderGeometry>(d, "geometry");
      const double r = cg.cylinder_radius_m;
      const CylinderTable t = Read<CylinderTable>(d, "parameters");
      // γ₀ in rad as (deg · π) / 180, the form the shipped results were made with.
      const CylinderParams<double> c{t.C_S_Pa, t.C_F_Pa, t.gamma0_deg * kPi / 180.0};
      p.law = ForceLaw::Cylinder(c, r, cg.cylinder_length_m);
      p.body.height_m = 2 * r;
      break;
    }
    case Model::VISCOUS_EQ10: {
      const ViscousTable t = Read<ViscousTable>(d, "parameters");
      const ViscousParams<double> v{t.C_N_Pa_s_per_m, t.C_L_Pa_s_per_m};
      if (v.C_N == 0 && v.C_L == 0)
        throw Error(d.Where("parameters.C_N_Pa_s_per_m") + ": C_N and C_L are both zero");
      p.law = ForceLaw::Viscous(v);
      break;
    }
  }
  // A law whose force pushes along the motion (e.g. eq13 with C_F + C_L < 0)
  // gives negative power in every model: refused (issue 18, docs/swim.md).
  if (const std::string nd = NonDissipativeReason(p.law); !nd.empty()) {
    const char* key = h.model != Model::ROD_EQ13        ? "model"
                      : nd.find("[endcap]") != std::string::npos ? "endcap.C_L_N"
                                                                 : "sidewall.C_L_N";
    throw Error(d.Where(key) + ": the law is not dissipative: " + nd);
  }
  p.body = Read(d, "body", p.body);

  d.Declare("provenance");  // free-form: any key, string values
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
  d.RefuseUnknownKeys();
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
         << "\ngamma0_deg = " << TomlNumber(RadToDeg(c.gamma0)) << "\n\n";
      os << "[geometry]\ncylinder_radius_m = " << TomlNumber(g.cylinder_radius_m)
         << "\ncylinder_length_m = " << TomlNumber(g.cylinder_length_m) << "\n\n";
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
    for (const auto& [k, v] : p.provenance) os << TomlKey(k) << " = " << TomlQuote(v) << "\n";
  }
  os << CovarianceTableToToml(p.covariance_parameters, p.covariance);
  return os.str();
}

}  // namespace grft::forcelaw
