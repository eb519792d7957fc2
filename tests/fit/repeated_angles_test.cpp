// Repeated angles in drag tables (issue 18): averaged into mean and standard
// error, kept as independent points, or refused (fit::Options::repeated_angles).
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>

#include "grft/core/error.hpp"
#include "grft/fit/drag_table.hpp"
#include "grft/fit/fit.hpp"
#include "grft/fit/synthesize.hpp"
#include "grft/forcelaw/parameter_set.hpp"

namespace grft::fit {
namespace {

DragTable Law() {
  SynthesisOptions so;
  so.part = RodPart::SIDEWALL;
  so.angles_deg.clear();
  for (double a = 0; a <= 90 + 1e-9; a += 10) so.angles_deg.push_back(a);
  so.write_std = false;
  const std::string f = std::string(GRFT_SOURCE_DIR) + "/fits/glass-3mm-lp.toml";
  return Synthesize(forcelaw::LoadParameterSet(f), f, so);
}

// Every row of `t` twice, at (1 ± e_i) of its value (e_i varying with i).
DragTable Doubled(const DragTable& t, bool with_std) {
  std::ostringstream csv;
  csv.precision(17);
  csv << "psi_deg,F_perp_N,F_par_N" << (with_std ? ",F_perp_std_N,F_par_std_N" : "") << "\n";
  for (int sign : {+1, -1}) {
    for (std::size_t i = 0; i < t.size(); ++i) {
      const double e = 0.02 + 0.004 * static_cast<double>(i);
      csv << t.psi_deg[i] << "," << t.F_perp_N[i] * (1 + sign * e) + sign * 0.01 << ","
          << t.F_par_N[i] * (1 - sign * e) - sign * 0.01;
      if (with_std) csv << ",0.01,0.02";
      csv << "\n";
    }
  }
  return ParseDragTable(csv.str(), "rep.csv", /*allow_repeats=*/true);
}

TEST(RepeatedAngles, ReaderRefusesUnlessAllowed) {
  const std::string csv = "psi_deg,F_perp_N,F_par_N\n0,1,1\n30,1,1\n30,2,2\n90,1,0\n";
  EXPECT_THROW(ParseDragTable(csv, "t.csv"), Error);
  EXPECT_EQ(ParseDragTable(csv, "t.csv", true).size(), 4u);
}

TEST(RepeatedAngles, AverageIsTheMeanWithTheScattersStandardError) {
  const DragTable law = Law();
  const DragTable rep = Doubled(law, false);
  std::vector<MergedAngle> merged;
  const DragTable m = MergeRepeatedAngles(rep, &merged);
  ASSERT_EQ(m.size(), law.size());
  ASSERT_EQ(merged.size(), law.size());
  EXPECT_EQ(merged[1].rows, 2);
  EXPECT_EQ(merged[1].lines, (std::vector<int>{3, 13}));
  ASSERT_TRUE(m.has_std());
  // By hand: two rows x1, x2 → mean (x1+x2)/2, std of the mean s/√2 = |x1−x2|/2.
  DragTable hand = m;
  for (std::size_t i = 0; i < law.size(); ++i) {
    const double a = rep.F_perp_N[i], b = rep.F_perp_N[i + law.size()];
    const double c = rep.F_par_N[i], d = rep.F_par_N[i + law.size()];
    EXPECT_NEAR(m.F_perp_N[i], (a + b) / 2, 1e-12);
    EXPECT_NEAR(m.F_par_N[i], (c + d) / 2, 1e-12);
    EXPECT_NEAR(m.F_perp_std_N[i], std::fabs(a - b) / 2, 1e-12);
    EXPECT_NEAR(m.F_par_std_N[i], std::fabs(c - d) / 2, 1e-12);
    hand.F_perp_N[i] = (a + b) / 2;
    hand.F_par_N[i] = (c + d) / 2;
    hand.F_perp_std_N[i] = std::fabs(a - b) / 2;
    hand.F_par_std_N[i] = std::fabs(c - d) / 2;
  }
  // Fitting the table under AVERAGE = fitting the means with the derived std.
  Options o;
  o.repeated_angles = RepeatedAngles::AVERAGE;
  const Result ra = Fit(rep, o);
  Options plain;
  const Result rh = Fit(hand, plain);
  ASSERT_TRUE(ra.IsUsable()) << ra.message;
  ASSERT_TRUE(rh.IsUsable()) << rh.message;
  EXPECT_EQ(ra.points, static_cast<int>(law.size()));
  EXPECT_EQ(ra.merged_angles.size(), law.size());
  for (std::size_t k = 0; k < ra.parameters.size(); ++k) {
    EXPECT_NEAR(ra.parameters[k].value, rh.parameters[k].value, 1e-9 * std::max(1.0, std::fabs(rh.parameters[k].value)));
    EXPECT_NEAR(ra.parameters[k].standard_error, rh.parameters[k].standard_error,
                1e-6 * rh.parameters[k].standard_error);
  }
}

TEST(RepeatedAngles, AverageCombinesPerPointStdAndScatterByTheLarger) {
  // Two rows at 30°: F_perp 1.0 and 1.1 with σ 0.01 → scatter s/√2 = 0.05 >
  // √(2·0.01²)/2 = 0.00707; F_par 2.0 twice with σ 0.2 → s = 0, propagated
  // √(2·0.04)/2 = 0.1414.
  const DragTable t = ParseDragTable(
      "psi_deg,F_perp_N,F_par_N,F_perp_std_N,F_par_std_N\n0,0,1,0.1,0.1\n30,1.0,2.0,0.01,0.2\n"
      "30,1.1,2.0,0.01,0.2\n90,3,0,0.1,0.1\n",
      "t.csv", true);
  const DragTable m = MergeRepeatedAngles(t, nullptr);
  ASSERT_EQ(m.size(), 3u);
  EXPECT_NEAR(m.F_perp_N[1], 1.05, 1e-12);
  EXPECT_NEAR(m.F_perp_std_N[1], 0.05, 1e-12);
  EXPECT_NEAR(m.F_par_std_N[1], std::sqrt(0.08) / 2, 1e-12);
  EXPECT_DOUBLE_EQ(m.F_perp_std_N[0], 0.1);  // not merged: its own std
}

TEST(RepeatedAngles, AverageWithoutStdGivesSingleRowsThePooledScatter) {
  // Scatter at 30° (1, 1.2) and 60° (2, 2.4, 2.2): pooled s_p² =
  // (0.02 + 0.08)/(1 + 2) for F_perp; the rows at 0° and 90° get s_p.
  const DragTable t = ParseDragTable(
      "psi_deg,F_perp_N,F_par_N\n0,0,1\n30,1,2\n30,1.2,2.2\n60,2,1\n60,2.4,1.2\n60,2.2,1.4\n90,3,0\n",
      "t.csv", true);
  std::vector<MergedAngle> merged;
  const DragTable m = MergeRepeatedAngles(t, &merged);
  ASSERT_EQ(m.size(), 4u);
  ASSERT_EQ(merged.size(), 2u);
  EXPECT_EQ(merged[1].rows, 3);
  const double sp = std::sqrt(0.1 / 3);
  EXPECT_NEAR(m.F_perp_std_N[0], sp, 1e-12);
  EXPECT_NEAR(m.F_perp_std_N[3], sp, 1e-12);
  EXPECT_NEAR(m.F_perp_std_N[1], std::sqrt(0.02) / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(m.F_perp_N[2], 2.2, 1e-12);
  // Identical repeats carry no noise level: the merged table has no std.
  const DragTable same = MergeRepeatedAngles(
      ParseDragTable("psi_deg,F_perp_N,F_par_N\n0,0,1\n30,1,2\n30,1,2\n90,3,0\n", "t.csv", true), nullptr);
  EXPECT_EQ(same.size(), 3u);
  EXPECT_FALSE(same.has_std());
}

TEST(RepeatedAngles, KeepFitsRepeatsAsIndependentPointsOfANoiseFreeLaw) {
  const DragTable law = Law();
  std::ostringstream csv;
  csv.precision(17);
  csv << "psi_deg,F_perp_N,F_par_N\n";
  for (std::size_t i = 0; i < law.size(); ++i)
    for (int k = 0; k < (i % 3 == 0 ? 3 : 1); ++k)
      csv << law.psi_deg[i] << "," << law.F_perp_N[i] << "," << law.F_par_N[i] << "\n";
  const DragTable rep = ParseDragTable(csv.str(), "keep.csv", true);
  Options o;
  o.repeated_angles = RepeatedAngles::KEEP;
  const Result rk = Fit(rep, o);
  const Result rl = Fit(law, Options{});
  ASSERT_TRUE(rk.IsUsable()) << rk.message;
  ASSERT_TRUE(rl.IsUsable()) << rl.message;
  EXPECT_EQ(rk.points, static_cast<int>(rep.size()));
  EXPECT_GT(rep.size(), law.size());
  EXPECT_TRUE(rk.merged_angles.empty());
  for (std::size_t k = 0; k < rk.parameters.size(); ++k)
    EXPECT_NEAR(rk.parameters[k].value, rl.parameters[k].value,
                1e-6 * std::max(1.0, std::fabs(rl.parameters[k].value)));
}

TEST(RepeatedAngles, RefuseNamesBothLines) {
  const DragTable rep = Doubled(Law(), false);
  Options o;
  o.repeated_angles = RepeatedAngles::REFUSE;
  try {
    Fit(rep, o);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("rep.csv:12: column 'psi_deg': duplicate angle 0 (first at line 2)", 0), 0u)
        << e.what();
  }
}

TEST(RepeatedAngles, DefaultIsKeep) {
  EXPECT_EQ(Options{}.repeated_angles, RepeatedAngles::KEEP);
  EXPECT_EQ(EnumName(RepeatedAngles::AVERAGE), "average");
  EXPECT_EQ(ParseEnum<RepeatedAngles>("refuse", "repeated_angles"), RepeatedAngles::REFUSE);
}

}  // namespace
}  // namespace grft::fit
