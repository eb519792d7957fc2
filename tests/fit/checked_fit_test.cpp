// The fit as grft fit and grft.fit run it (fit/checked_fit.hpp).
#include "grft/fit/checked_fit.hpp"

#include <gtest/gtest.h>

#include <string>

#include "grft/core/error.hpp"
#include "grft/forcelaw/parameter_set.hpp"

namespace grft::fit {
namespace {

const std::string kSrc = std::string(GRFT_SOURCE_DIR) + "/";

DragTable Sidewall() { return ReadDragTable(kSrc + "data/synthetic/glass-3mm-lp-sidewall-noise5pct-seed1.csv"); }

TEST(CheckedFit, ExtremeCellNamesTheWorstCellWithItsLine) {
  DragTable t = Sidewall();
  EXPECT_EQ(ExtremeCell(t, "t.csv"), "");
  t.F_par_N[3] *= 1e5;
  const std::string e = ExtremeCell(t, "t.csv");
  EXPECT_NE(e.find("t.csv:" + std::to_string(t.lines[3]) + ": F_par_N = "), std::string::npos) << e;
  EXPECT_NE(e.find("a typing or unit error?"), std::string::npos) << e;
}

TEST(CheckedFit, FitsAsFitAndRefusesWithTheCommandsMessage) {
  const DragTable t = Sidewall();
  Options o;
  o.starts = 2;
  const CheckedFit c = FitChecked(t, o, "t.csv");
  const Result plain = Fit(t, o);
  ASSERT_TRUE(c.result.IsUsable());
  EXPECT_EQ(c.result.Values(), plain.Values());  // the same call, the same bits
  DragTable few = t;
  few.psi_deg.resize(2);
  few.F_perp_N.resize(2);
  few.F_par_N.resize(2);
  few.F_perp_std_N.resize(2);
  few.F_par_std_N.resize(2);
  few.lines.resize(2);
  try {
    FitChecked(few, o, "t.csv");
    FAIL() << "expected a refusal";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("fit refused (", 0), 0u) << e.what();
  }
  Options bad = o;
  bad.starts = 0;
  EXPECT_THROW(FitChecked(t, bad, "t.csv"), Error);
}

TEST(CheckedFit, BaseRulesAndTheParametersTheBaseSupplies) {
  Options o;
  const forcelaw::ParameterSet eq13 = forcelaw::LoadParameterSet(kSrc + "fits/glass-3mm-lp.toml");
  const forcelaw::ParameterSet viscous = forcelaw::LoadParameterSet(kSrc + "fits/viscous-ratio-2.toml");
  EXPECT_NO_THROW(CheckBase(o, &eq13, "b.toml"));
  EXPECT_THROW(CheckBase(o, &viscous, "b.toml"), Error);
  Options eq11 = o;
  eq11.model = FitModel::EQ11;
  EXPECT_THROW(CheckBase(eq11, nullptr, "b.toml"), Error);
  EXPECT_EQ(ParametersFromBase(o).size(), 4u);
  EXPECT_EQ(ParametersFromBase(o).front(), "endcap.C_S_N");
  Options cap = o;
  cap.part = RodPart::ENDCAP;
  EXPECT_EQ(ParametersFromBase(cap).size(), 7u);
  EXPECT_EQ(DefaultDescription(o, "d.csv"), "fit of eq13 sidewall to d.csv");
  EXPECT_EQ(DefaultDescription(eq11, "d.csv"), "fit of eq11 to d.csv");
}

TEST(CheckedFit, WrittenSetLoadsBack) {
  const DragTable t = Sidewall();
  const forcelaw::ParameterSet base = forcelaw::LoadParameterSet(kSrc + "fits/glass-3mm-lp.toml");
  Options o;
  o.starts = 2;
  const CheckedFit c = FitChecked(t, o, "t.csv");
  SetInfo info;
  info.name = "refit";
  info.base = &base;
  const std::string toml = WrittenSetToml(MakeParameterSet(c.result, t, info), "x.toml");
  EXPECT_EQ(toml.rfind("# Written by grft fit", 0), 0u);
  const forcelaw::ParameterSet back = forcelaw::ParseParameterSet(toml, "x.toml");
  EXPECT_EQ(back.name, "refit");
  EXPECT_DOUBLE_EQ(back.law.rod_sidewall().C_S, c.result.Values()[0]);
}

}  // namespace
}  // namespace grft::fit
