// The unit-slip check on a parameter set as a command reads it (issue 18):
// the law's stress scale against rho g z at the depth its provenance states.
#include "grft/forcelaw/plausibility.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "grft/core/units.hpp"
#include "grft/forcelaw/parameter_set.hpp"

namespace grft::forcelaw {
namespace {

std::string Path(const std::string& name) { return std::string(GRFT_SOURCE_DIR) + "/fits/" + name + ".toml"; }

std::string Text(const std::string& name) {
  std::ifstream in(Path(name));
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

TEST(SetPlausibility, EveryShippedSetIsQuiet) {
  for (const char* name : {"glass-0.3mm-cp", "glass-0.3mm-lp", "glass-3mm-lp", "glass-3mm-cp", "plastic-6mm",
                           "viscous-ratio-2"}) {
    const ParameterSet set = LoadParameterSet(Path(name));
    EXPECT_EQ(ParameterSetUnitSlipWarning(set, name), "") << name;
  }
  // The 0.3 mm sets state their depth (7.6 cm, Sec. 2.3.1), so the check
  // runs on them: sigma / (rho g z) by hand, inside the granular 1-100.
  const ParameterSet cp = LoadParameterSet(Path("glass-0.3mm-cp"));
  const auto h = HydrostaticFromProvenance(cp);
  ASSERT_TRUE(h.has_value());
  EXPECT_DOUBLE_EQ(h->depth_m, 0.076);
  ASSERT_TRUE(h->density_kg_m3.has_value());
  EXPECT_DOUBLE_EQ(*h->density_kg_m3, 2470 * 0.6);  // "glass" in the medium, volume fraction 0.6
  double sigma = 0;
  for (int k = 0; k <= 90; ++k) {
    const auto p = cp.law.BodyStress(k * kDeg, 0.0);
    sigma = std::max(sigma, std::hypot(p.perp, p.par));
  }
  EXPECT_DOUBLE_EQ(StressScalePa(cp.law), sigma);
  const double ratio = sigma / (2470 * 0.6 * 9.81 * 0.076);
  EXPECT_GT(ratio, 1.0);
  EXPECT_LT(ratio, 100.0);
}

TEST(SetPlausibility, ForcesInTheWrongUnitAreNamed) {
  const std::string base = Text("glass-0.3mm-cp");
  // Table 1 entered 1000 x too large (7.7e6 Pa for 0.77 x 10^4 Pa).
  const std::string big = Replace(Replace(base, "C_S_Pa = 7700.0", "C_S_Pa = 7.7e6"), "C_F_Pa = 5900.0",
                                  "C_F_Pa = 5.9e6");
  const ParameterSet b = ParseParameterSet(big, "big.toml");
  const std::string w = ParameterSetUnitSlipWarning(b, "big.toml");
  EXPECT_NE(w.find("big.toml: forces look ~1000x too large: mN entered as N?"), std::string::npos) << w;
  EXPECT_NE(w.find("at depth 0.076 m"), std::string::npos) << w;
  EXPECT_EQ(w.find('\n'), std::string::npos);  // one line
  const std::string small = Replace(Replace(base, "C_S_Pa = 7700.0", "C_S_Pa = 0.77"), "C_F_Pa = 5900.0",
                                    "C_F_Pa = 0.59");  // 10^4 x: the header unit dropped
  EXPECT_NE(ParameterSetUnitSlipWarning(ParseParameterSet(small, "small.toml"), "small.toml").find("too small"),
            std::string::npos);
  // No depth stated: nothing to compare with, quiet however large.
  const std::string nodepth = Replace(big, "depth_m = \"0.076\"", "");
  EXPECT_EQ(ParameterSetUnitSlipWarning(ParseParameterSet(nodepth, "x.toml"), "x.toml"), "");
  // A malformed depth is informational provenance: the check is skipped.
  const std::string bad = Replace(big, "depth_m = \"0.076\"", "depth_m = \"deep\"");
  EXPECT_FALSE(HydrostaticFromProvenance(ParseParameterSet(bad, "x.toml")).has_value());
}

TEST(SetPlausibility, ReadsTheKeysGrftFitWrites) {
  // grft fit copies the table's metadata as data_<key> (fit/make_set.cpp).
  const std::string base = Replace(Text("glass-3mm-lp"), "[provenance]\n",
                                   "[provenance]\ndata_depth_m = \"0.05\"\ndata_density_kg_m3 = \"1500\"\n");
  const ParameterSet s = ParseParameterSet(base, "fit.toml");
  const auto h = HydrostaticFromProvenance(s);
  ASSERT_TRUE(h.has_value());
  EXPECT_DOUBLE_EQ(h->depth_m, 0.05);
  EXPECT_DOUBLE_EQ(h->density_kg_m3.value_or(0), 1500.0);  // a stated density wins over the medium
  EXPECT_EQ(ParameterSetUnitSlipWarning(s, "fit.toml"), "");
}

}  // namespace
}  // namespace grft::forcelaw
