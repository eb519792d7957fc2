// The unit-slip plausibility warning (issue 18): a stress scale orders of
// magnitude off rho g z names the likely slip; the shipped data stay quiet.
#include "grft/fit/plausibility.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>
#include <string>

#include "grft/core/error.hpp"
#include "grft/fit/checked_fit.hpp"
#include "grft/fit/drag_table.hpp"

namespace grft::fit {
namespace {

namespace fs = std::filesystem;
const std::string kSrc = std::string(GRFT_SOURCE_DIR) + "/";

// The table with every force (and std) times `scale` and `extra` metadata lines.
DragTable Scaled(const DragTable& t, double scale, const std::string& extra) {
  std::ostringstream csv;
  csv.precision(17);
  for (const auto& [k, v] : t.metadata)
    if (k != "depth_m" && k != "medium" && k != "density_kg_m3") csv << "# " << k << ": " << v << "\n";
  csv << extra;
  csv << "psi_deg,F_perp_N,F_par_N" << (t.has_std() ? ",F_perp_std_N,F_par_std_N" : "") << "\n";
  for (std::size_t i = 0; i < t.size(); ++i) {
    csv << t.psi_deg[i] << "," << t.F_perp_N[i] * scale << "," << t.F_par_N[i] * scale;
    if (t.has_std()) csv << "," << t.F_perp_std_N[i] * scale << "," << t.F_par_std_N[i] * scale;
    csv << "\n";
  }
  return ParseDragTable(csv.str(), "mN.csv");
}

std::string SlipWarning(const CheckedFit& c) {
  for (const auto& w : c.warnings)
    if (w.find("forces look") != std::string::npos) return w;
  return "";
}

TEST(UnitSlip, FiresOnATableInMilliNewtons) {
  const DragTable t = ReadDragTable(kSrc + "data/synthetic/glass-3mm-lp-sidewall-noise5pct-seed1.csv");
  Options o;
  // Stated depth and medium: glass beads at 5 cm.
  const CheckedFit mN = FitChecked(Scaled(t, 1000, "# depth_m: 0.05\n# medium: 3 mm glass beads\n"), o, "mN.csv");
  const std::string w = SlipWarning(mN);
  EXPECT_NE(w.find("mN.csv: forces look ~1000x too large: mN entered as N?"), std::string::npos) << w;
  EXPECT_EQ(w.find('\n'), std::string::npos);
  // Depth only: the typical density range, said so.
  const CheckedFit typical = FitChecked(Scaled(t, 1000, "# depth_m: 0.05\n"), o, "mN.csv");
  EXPECT_NE(SlipWarning(typical).find("typical granular 1.5e+03-2.6e+03 kg/m^3"), std::string::npos)
      << SlipWarning(typical);
  // The same forces in N: quiet.
  const CheckedFit N = FitChecked(Scaled(t, 1, "# depth_m: 0.05\n# medium: 3 mm glass beads\n"), o, "N.csv");
  EXPECT_EQ(SlipWarning(N), "");
  // No depth in the metadata: nothing to compare with, no warning.
  EXPECT_EQ(SlipWarning(FitChecked(Scaled(t, 1000, ""), o, "mN.csv")), "");
  // A malformed depth: the fit stands, the check is skipped and said so.
  const CheckedFit bad = FitChecked(Scaled(t, 1000, "# depth_m: 5 cm\n"), o, "mN.csv");
  ASSERT_FALSE(bad.warnings.empty());
  EXPECT_NE(bad.warnings.back().find("metadata 'depth_m': '5 cm' is not a number (unit-slip check skipped)"),
            std::string::npos)
      << bad.warnings.back();
  // kN entered as N (forces 1000x too small).
  const CheckedFit kN = FitChecked(Scaled(t, 1e-3, "# depth_m: 0.2\n# density_kg_m3: 1500\n"), o, "kN.csv");
  EXPECT_NE(SlipWarning(kN).find("too small: kN entered as N, or N as mN?"), std::string::npos) << SlipWarning(kN);
}

// Every shipped drag table that states a depth (the DEM tables), fitted as
// its metadata says, and every shipped parameter set at depths of 2-10 cm:
// no warning.
TEST(UnitSlip, QuietOnEveryShippedTableAndSet) {
  int tables = 0;
  for (const auto& e : fs::recursive_directory_iterator(kSrc + "data")) {
    if (e.path().extension() != ".csv") continue;
    DragTable t;
    try {
      t = ReadDragTable(e.path());
    } catch (const Error&) {
      continue;  // not a drag table (plate, impact, sweep tables)
    }
    Options o;
    o.part = t.Meta("part") == "endcap" ? RodPart::ENDCAP : RodPart::SIDEWALL;
    if (t.HasMeta("cylinder_radius_m")) o.model = FitModel::EQ11;
    if (t.Meta("model") == "eq10") continue;
    if (t.Meta("model") == "eq11") o.model = FitModel::EQ11;
    for (const char* depth_c : {"", "0.02", "0.1"}) {
      const std::string depth = depth_c;
      const DragTable u = depth.empty() ? t : Scaled(t, 1, "# depth_m: " + depth + "\n");
      if (!HydrostaticFromMetadata(u)) continue;
      CheckedFit c;
      try {
        c = FitChecked(u, o, e.path().string());
      } catch (const Error&) {
        continue;  // a table this model cannot fit (checked elsewhere)
      }
      ++tables;
      EXPECT_EQ(SlipWarning(c), "") << e.path() << " depth " << depth;
    }
  }
  EXPECT_GE(tables, 10);
  int sets = 0;
  for (const auto& e : fs::directory_iterator(kSrc + "fits")) {
    forcelaw::ParameterSet set;
    try {
      set = forcelaw::LoadParameterSet(e.path());
    } catch (const Error&) {
      continue;  // not a force-law set (the rft3d li2013 tables)
    }
    for (double z : {0.02, 0.05, 0.076, 0.1}) {
      Hydrostatic h;
      h.depth_m = z;
      h.density_from = "typical";
      const std::string w = UnitSlipWarning(set.law, h, e.path().string());
      EXPECT_EQ(w, "") << w;
      ++sets;
    }
  }
  EXPECT_GE(sets, 6 * 4);
}

TEST(UnitSlip, MediumAndDensityFromMetadata) {
  const DragTable t = ParseDragTable(
      "# depth_m: 0.035\n# medium: plastic-6mm\n# volume_fraction: 0.62\npsi_deg,F_perp_N,F_par_N\n0,0,1\n90,1,0\n", "t.csv");
  const auto h = HydrostaticFromMetadata(t);
  ASSERT_TRUE(h);
  EXPECT_DOUBLE_EQ(h->depth_m, 0.035);
  EXPECT_NEAR(*h->density_kg_m3, 1060 * 0.62, 1e-9);
  const DragTable d = ParseDragTable("# depth_m: 0.1\n# density_kg_m3: 1600\npsi_deg,F_perp_N,F_par_N\n0,0,1\n", "t.csv");
  EXPECT_DOUBLE_EQ(*HydrostaticFromMetadata(d)->density_kg_m3, 1600);
  EXPECT_THROW(HydrostaticFromMetadata(
                   ParseDragTable("# depth_m: deep\npsi_deg,F_perp_N,F_par_N\n0,0,1\n", "t.csv")),
               Error);
}

}  // namespace
}  // namespace grft::fit
