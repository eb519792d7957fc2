// Building a lift computation's plate law and the wedge sweep
// (lift/law_setup.hpp), as grft lift and grft.lift do.
#include "grft/lift/law_setup.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "grft/core/error.hpp"
#include "grft/core/units.hpp"

namespace grft::lift {
namespace {

const std::string kTable = std::string(GRFT_SOURCE_DIR) + "/data/plate/wedge-model-default.csv";

TEST(LawSetup, ExactlyOneLaw) {
  PlateLawSpec none;
  EXPECT_THROW(MakePlateLaw(none), Error);
  PlateLawSpec both;
  both.stress = ReadPlateTable(kTable);
  both.model = PlateModel::WEDGE;
  EXPECT_THROW(MakePlateLaw(both), Error);
  PlateLawSpec fit_li;
  fit_li.model = PlateModel::LI2013;
  fit_li.fit_wedge = ReadPlateTable(kTable);
  EXPECT_THROW(MakePlateLaw(fit_li), Error);
}

TEST(LawSetup, TableDepthFromMetadataFlagOrIntruder) {
  PlateLawSpec s;
  s.stress = ReadPlateTable(kTable);
  const PlateLawSetup a = MakePlateLaw(s);
  EXPECT_EQ(a.kind, "table");
  EXPECT_EQ(a.reference_depth_m, s.stress->depth_m);
  EXPECT_EQ(std::get<std::string>(a.info.Get("reference_depth_source")), "table metadata depth_m");
  EXPECT_EQ(std::get<std::int64_t>(a.info.Get("rows")), static_cast<std::int64_t>(s.stress->alpha_rad.size()));
  s.table_depth_m = 0.07;
  EXPECT_EQ(MakePlateLaw(s).reference_depth_m, 0.07);
  s.table_depth_m = std::nan("");
  s.stress->depth_m = -1;  // a table without depth_m
  try {
    MakePlateLaw(s);
    FAIL() << "expected the missing depth to be named";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("--table-depth-m"), std::string::npos) << e.what();
  }
  s.depth_m = 0.05;
  const PlateLawSetup c = MakePlateLaw(s);
  EXPECT_EQ(c.reference_depth_m, 0.05);
}

TEST(LawSetup, ModelsRecordTheirParameters) {
  PlateLawSpec w;
  w.model = PlateModel::WEDGE;
  w.models.wedge.psi_deg = 40;
  const PlateLawSetup a = MakePlateLaw(w);
  EXPECT_EQ(a.kind, "wedge");
  EXPECT_DOUBLE_EQ(std::get<double>(a.info.Get("psi_bar_deg")), 40.0);
  EXPECT_FALSE(a.fit_info.has_value());
  PlateLawSpec li;
  li.model = PlateModel::LI2013;
  li.models.li.zeta_N_m3 = 3e5;
  const PlateLawSetup b = MakePlateLaw(li);
  EXPECT_EQ(std::get<double>(b.info.Get("zeta_N_m3")), 3e5);
  EXPECT_TRUE(std::isnan(b.reference_depth_m));
}

TEST(LawSetup, WedgeFitRecordsItsResult) {
  PlateLawSpec w;
  w.model = PlateModel::WEDGE;
  w.fit_wedge = ReadPlateTable(kTable);
  const PlateLawSetup a = MakePlateLaw(w);
  ASSERT_TRUE(a.fit_info.has_value());
  EXPECT_EQ(std::get<std::string>(a.fit_info->Get("status")), "converged");
  EXPECT_FALSE(a.fit_report.empty());
}

TEST(LawSetup, SweepMatchesSingleShapesAndRefusesBadAngles) {
  PlateLawSpec w;
  w.model = PlateModel::WEDGE;
  const PlateLawSetup law = MakePlateLaw(w);
  IntegrationOptions o;
  o.depth_m = 0.05;
  const std::vector<double> angles{30, 90, 150};
  const WedgeSweep s = SweepWedge(angles, 0.0254, std::nan(""), *law.law, o);
  ASSERT_EQ(s.forces.size(), 3u);
  EXPECT_EQ(s.mean_length_m, SweepWedgeLength(angles, 0.0254, std::nan("")));
  EXPECT_GE(s.mean_length_m, 1.1 * 0.0254);
  const ShapeForces one = IntegrateShape(Shape::Wedge(90 * kDeg, 0.0254, s.mean_length_m), *law.law, o);
  EXPECT_EQ(s.forces[1].drag_N, one.drag_N);
  EXPECT_EQ(SweepWedgeLength(angles, 0.0254, 0.2), 0.2);
  EXPECT_THROW(SweepWedge({0.0}, 0.0254, std::nan(""), *law.law, o), Error);
  EXPECT_THROW(SweepWedge({90.0}, -1, std::nan(""), *law.law, o), Error);
}

TEST(LawSetup, TidyDegrees) {
  EXPECT_EQ(TidyDegrees(-1e-15), 0.0);
  EXPECT_DOUBLE_EQ(TidyDegrees(kPi / 2), 90.0);
}

}  // namespace
}  // namespace grft::lift
