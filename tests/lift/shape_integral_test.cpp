#include "grft/lift/shape_integral.hpp"

#include <cmath>
#include <fstream>
#include <numbers>

#include <gtest/gtest.h>

#include "grft/core/error.hpp"
#include "grft/lift/li2013.hpp"
#include "grft/lift/wedge_model.hpp"

namespace grft::lift {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

// A table law sampled from the default wedge model every 5° (the shipped
// data/plate/wedge-model-default.csv is the same law every 1°).
TablePlateLaw WedgeTable(double step_deg = 5) {
  const WedgeModel m;
  std::vector<double> a, s, t;
  for (double d = 0; d <= 180 + 1e-9; d += step_deg) {
    const WedgeEvaluation e = m.Evaluate(d * kDeg);
    a.push_back(d * kDeg);
    s.push_back(e.sigma_Pa);
    t.push_back(e.tau_Pa);
  }
  return TablePlateLaw(a, s, t, m.parameters().reference_depth_m, "wedge-model table");
}

TablePlateLaw ConstantLaw(double sigma, double tau, double d_ref) {
  return TablePlateLaw({0, kPi}, {sigma, sigma}, {tau, tau}, d_ref, "constant");
}

IntegrationOptions Opts(double depth, double length = 1.0) {
  IntegrationOptions o;
  o.depth_m = depth;
  o.length_m = length;
  return o;
}

TEST(ShapeIntegral, FlatPlateEqualsPlateStressTimesArea) {
  const TablePlateLaw law = WedgeTable();
  const double w = 0.0254, L = 0.1, D = law.reference_depth_m();
  for (double a : {10.0, 45.0, 90.0, 120.0, 170.0}) {
    const ShapeForces f = IntegrateShape(Shape::Plate(a * kDeg, w), law, Opts(D, L));
    ASSERT_TRUE(f.IsUsable()) << f.message;
    const PlateTraction p = law.Evaluate(a * kDeg, D);
    EXPECT_NEAR(f.force_x_N, p.f.fx_Pa * w * L, 1e-12 * std::fabs(p.f.fx_Pa * w * L) + 1e-15) << a;
    EXPECT_NEAR(f.force_z_N, p.f.fz_Pa * w * L, 1e-12 * std::fabs(p.f.fz_Pa * w * L) + 1e-15) << a;
    EXPECT_NEAR(f.leading_length_m, w, 1e-15);
  }
}

TEST(ShapeIntegral, SquareAndDiamondEqualTheHandSumOverTheirLeadingFaces) {
  const TablePlateLaw law = WedgeTable();
  const double s = 0.0254, D = 0.05, L = 0.1, d = law.reference_depth_m();
  // Square: only the front face (α = 90°) leads; its mean depth is D.
  const ShapeForces sq = IntegrateShape(Shape::Square(s), law, Opts(D, L));
  const PlateTraction f90 = law.Evaluate(90 * kDeg, d);
  EXPECT_NEAR(sq.lift_N, L * s * f90.f.fz_Pa * D / d, 1e-12);
  EXPECT_NEAR(sq.drag_N, -L * s * f90.f.fx_Pa * D / d, 1e-12);
  // Diamond (square turned 45°): faces at α = 45° (lower, centre at z = −s/(2√2))
  // and α = 135° (upper, z = +s/(2√2)).
  const double h = s / std::sqrt(2.0);
  const Shape diamond = Shape::Polygon({{0, -h}, {h, 0}, {0, h}, {-h, 0}}, "diamond");
  const ShapeForces di = IntegrateShape(diamond, law, Opts(D, L));
  const double zc = h / 2;
  const PlateTraction lo = law.Evaluate(45 * kDeg, D + zc), up = law.Evaluate(135 * kDeg, D - zc);
  EXPECT_NEAR(di.lift_N, L * s * (lo.f.fz_Pa + up.f.fz_Pa), 1e-12);
  EXPECT_NEAR(di.drag_N, -L * s * (lo.f.fx_Pa + up.f.fx_Pa), 1e-12);
}

TEST(ShapeIntegral, CylinderUnderAConstantStressMatchesTheClosedForm) {
  // σ, τ constant: F_x/L = (r/d)(−2σD + τ r π/2), F_z/L = (r/d)(σ r π/2 + 2τD).
  const double sigma = 1500, tau = 300, d = 0.04, D = 0.06, r = 0.02;
  const TablePlateLaw law = ConstantLaw(sigma, tau, d);
  const ShapeForces f = IntegrateShape(Shape::Cylinder(2 * r), law, Opts(D));
  ASSERT_TRUE(f.IsUsable()) << f.message;
  EXPECT_NEAR(f.force_x_N, r / d * (-2 * sigma * D + tau * r * kPi / 2), 1e-9);
  EXPECT_NEAR(f.force_z_N, r / d * (sigma * r * kPi / 2 + 2 * tau * D), 1e-9);
  EXPECT_NEAR(f.leading_length_m, kPi * r, 1e-14);
  EXPECT_NEAR(f.alpha_min_rad, 0.0, 1e-12);
  EXPECT_NEAR(f.alpha_max_rad, kPi, 1e-12);
  // Same with the fixed rule.
  IntegrationOptions o = Opts(D);
  o.quadrature = QuadratureMethod::GAUSS_LEGENDRE;
  o.points_per_panel = 12;
  const ShapeForces g = IntegrateShape(Shape::Cylinder(2 * r), law, o);
  EXPECT_NEAR(g.force_z_N, f.force_z_N, 1e-10);
  EXPECT_NEAR(g.force_x_N, f.force_x_N, 1e-10);
}

TEST(ShapeIntegral, InscribedPolygonsConvergeToTheCylinderAtSecondOrder) {
  // Second method for the curved integral: N-gons inscribed in the circle
  // (a vertex at the bottom), each edge exact. Error ∝ N^-2 once the edges
  // are finer than the table's 5° knots (measured: 1.2e-2, 2.8e-3, 7.0e-4 N/m
  // in lift at N = 256, 512, 1024).
  const TablePlateLaw law = WedgeTable();
  const double r = 0.0127, D = 0.04;
  const ShapeForces exact = IntegrateShape(Shape::Cylinder(2 * r), law, Opts(D));
  std::vector<double> err;
  for (int n : {256, 512, 1024, 2048}) {
    std::vector<Point> v;
    for (int k = 0; k < n; ++k) {
      const double t = -kPi / 2 + 2 * kPi * k / n;
      v.push_back({r * std::cos(t), r * std::sin(t)});
    }
    const ShapeForces f = IntegrateShape(Shape::Polygon(v, "ngon"), law, Opts(D));
    err.push_back(std::fabs(f.lift_N - exact.lift_N) + std::fabs(f.drag_N - exact.drag_N));
  }
  for (std::size_t i = 1; i < err.size(); ++i) {
    const double rate = std::log2(err[i - 1] / err[i]);
    EXPECT_GT(rate, 1.8) << "step " << i;
    EXPECT_LT(rate, 2.3) << "step " << i;
  }
}

TEST(ShapeIntegral, GaussLegendreConvergesFastWhenSplitAtTableKnots) {
  const TablePlateLaw law = WedgeTable(10);
  const Shape cyl = Shape::Cylinder(0.0254);
  IntegrationOptions ref = Opts(0.04);
  ref.rel_tol = 1e-12;
  const ShapeForces exact = IntegrateShape(cyl, law, ref);
  ASSERT_TRUE(exact.IsUsable());
  EXPECT_LT(exact.abs_error_N, 1e-11);
  // Split at the knots: each piece is smooth and the rule converges
  // exponentially (lift error 0.44, 3e-3, 2e-6, 5e-10, 1e-14 N/m for 1, 2,
  // 3, 4, 6 points per piece).
  IntegrationOptions o = Opts(0.04);
  o.quadrature = QuadratureMethod::GAUSS_LEGENDRE;
  std::vector<double> err;
  for (int p : {1, 2, 3, 4, 6}) {
    o.points_per_panel = p;
    err.push_back(std::fabs(IntegrateShape(cyl, law, o).lift_N - exact.lift_N));
  }
  for (std::size_t i = 1; i + 1 < err.size(); ++i) EXPECT_LT(err[i], 2e-2 * err[i - 1]) << i;
  EXPECT_LT(err.back(), 1e-12 * std::fabs(exact.lift_N));
  // Not split: panels straddle knots where the C1 interpolant's f'' jumps;
  // the error falls only algebraically and erratically (~h^2..h^3). 64
  // panels of 4 points (256 evaluations) are still far worse than 4 points
  // per split piece (~80 evaluations).
  o.split_at_breakpoints = false;
  o.points_per_panel = 4;
  o.panels_per_piece = 64;
  const double unsplit = std::fabs(IntegrateShape(cyl, law, o).lift_N - exact.lift_N);
  EXPECT_GT(unsplit, 1e4 * err[3]);
}

TEST(ShapeIntegral, MirroredShapeUnderASymmetricLawHasOppositeLift) {
  // σ(180° − α) = σ(α), τ(180° − α) = −τ(α): f_x is even, f_z odd about 90°.
  std::vector<double> a, s, t;
  for (double d = 0; d <= 180; d += 10) {
    a.push_back(d * kDeg);
    s.push_back(1000 + 2000 * std::sin(d * kDeg));
    t.push_back(250 * std::cos(d * kDeg));
  }
  const TablePlateLaw law(a, s, t, 0.04, "symmetric");
  IntegrationOptions o = Opts(0.04);
  o.depth_correction = false;  // depth grows downward, which is not symmetric
  const Shape poly = Shape::Polygon({{0, -0.01}, {0.02, -0.004}, {0.012, 0.011}, {-0.01, 0.006}}, "quad");
  for (const Shape& sh : {Shape::HalfCylinderFlatDown(0.03), poly, Shape::Wedge(130 * kDeg, 0.03, 0.04)}) {
    const ShapeForces f = IntegrateShape(sh, law, o);
    const ShapeForces m = IntegrateShape(sh.MirroredTopToBottom(), law, o);
    EXPECT_NEAR(m.lift_N, -f.lift_N, 1e-10 * std::fabs(f.lift_N)) << sh.name();
    EXPECT_NEAR(m.drag_N, f.drag_N, 1e-10 * f.drag_N) << sh.name();
    EXPECT_GT(std::fabs(f.lift_N), 1.0);
  }
  // The built-in flat-up half-cylinder is the mirror of the flat-down one.
  const ShapeForces up = IntegrateShape(Shape::HalfCylinderFlatUp(0.03), law, o);
  const ShapeForces down = IntegrateShape(Shape::HalfCylinderFlatDown(0.03), law, o);
  EXPECT_NEAR(up.lift_N, -down.lift_N, 1e-10 * std::fabs(down.lift_N));
}

TEST(ShapeIntegral, ThesisLiftSignsFromTheWedgeModelTable) {
  // Fig. 42, 46: cylinder up, square small and up, half-cylinder with flat
  // bottom down. Intruders of 2.54 cm at 12.5 PD = 4 cm, 10 cm long.
  const TablePlateLaw law = WedgeTable(1);
  const IntegrationOptions o = Opts(0.04, 0.1);
  const double cyl = IntegrateShape(Shape::Cylinder(0.0254), law, o).lift_N;
  const double sq = IntegrateShape(Shape::Square(0.0254), law, o).lift_N;
  const double half = IntegrateShape(Shape::HalfCylinderFlatDown(0.0254), law, o).lift_N;
  EXPECT_GT(cyl, 0);
  EXPECT_GT(sq, 0);
  EXPECT_LT(sq, cyl);
  EXPECT_LT(half, 0);
}

TEST(ShapeIntegral, WedgeLiftChangesSignBetweenSmallAndLargeAngles) {
  // Fig. 49, 51: positive lift for small α, negative past ~120°.
  const WedgePlateLaw law{WedgeModel{}};
  const IntegrationOptions o = Opts(0.065, 0.055);
  for (double a : {25.0, 45.0, 70.0})
    EXPECT_GT(IntegrateShape(Shape::Wedge(a * kDeg, 0.05, 0.06), law, o).lift_N, 0) << a;
  for (double a : {125.0, 140.0, 155.0})
    EXPECT_LT(IntegrateShape(Shape::Wedge(a * kDeg, 0.05, 0.06), law, o).lift_N, 0) << a;
}

TEST(ShapeIntegral, LiLawLiftsTheCylinder) {
  const Li2013PlateLaw law(1e6);
  const ShapeForces f = IntegrateShape(Shape::Cylinder(0.0254), law, Opts(0.04, 0.1));
  ASSERT_TRUE(f.IsUsable());
  EXPECT_GT(f.lift_N, 0);
  EXPECT_GT(f.drag_N, 0);
}

TEST(ShapeIntegral, RejectsBadDepthAndShapesAboveTheSurface) {
  const TablePlateLaw law = ConstantLaw(1, 0, 0.04);
  EXPECT_EQ(ErrorOf([&] { IntegrateShape(Shape::Cylinder(0.02), law, Opts(0.0)); }),
            "--depth-m = 0 is outside (0, 1000] m");
  EXPECT_EQ(ErrorOf([&] { IntegrateShape(Shape::Cylinder(0.02), law, Opts(-0.1)); }),
            "--depth-m = -0.1 is outside (0, 1000] m");
  EXPECT_EQ(ErrorOf([&] { IntegrateShape(Shape::Square(0.04), law, Opts(0.01)); }),
            "--depth-m = 0.01: the top of square would be 0.01 m above the free surface; give "
            "--depth-m >= 0.02");
}

TEST(Shape, AreasAndOrientation) {
  EXPECT_NEAR(Shape::Cylinder(0.2).Area(), kPi * 0.01, 1e-15);
  EXPECT_NEAR(Shape::Square(0.3).Area(), 0.09, 1e-15);
  EXPECT_NEAR(Shape::HalfCylinderFlatDown(0.2).Area(), kPi * 0.01 / 2, 1e-15);
  EXPECT_NEAR(Shape::HalfCylinderFlatUp(0.2).Area(), kPi * 0.01 / 2, 1e-15);
  EXPECT_NEAR(Shape::Wedge(140 * kDeg, 0.05, 0.07).Area(), 0.05 * 0.07, 1e-15);
  EXPECT_NEAR(Shape::Plate(30 * kDeg, 0.1).Area(), 0.0, 1e-15);
  // Clockwise input is turned counter-clockwise.
  const Shape cw = Shape::Polygon({{0, 0}, {0, 1}, {1, 1}, {1, 0}});
  EXPECT_NEAR(cw.Area(), 1.0, 1e-15);
  EXPECT_NEAR(Shape::HalfCylinderFlatDown(0.2).z_max(), 0.05, 1e-15);
  EXPECT_NEAR(Shape::HalfCylinderFlatDown(0.2).z_min(), -0.05, 1e-15);
}

TEST(Shape, RejectsBadShapesWithClearMessages) {
  EXPECT_EQ(ErrorOf([] { Shape::FromSpec("triangle", 0.1, NAN); }),
            "--shape triangle: unknown shape (allowed: cylinder | square | half-cylinder-flat-down | "
            "half-cylinder-flat-up | wedge:ANGLE | polygon:FILE)");
  EXPECT_EQ(ErrorOf([] { Shape::FromSpec("wedge:abc", 0.1, NAN); }),
            "--shape wedge:abc: 'abc' is not an angle in degrees (e.g. wedge:140)");
  EXPECT_EQ(ErrorOf([] { Shape::FromSpec("wedge:190", 0.1, NAN); }),
            "--shape wedge:190: wedge angle = 190 deg is outside (0, 180) deg");
  EXPECT_EQ(ErrorOf([] { Shape::FromSpec("cylinder", -1, NAN); }),
            "--size-m = -1 is outside (0, 100] m (cylinder diameter)");
  EXPECT_EQ(ErrorOf([] { Shape::FromSpec("cylinder", NAN, NAN); }), "--shape cylinder needs --size-m");
  EXPECT_NE(ErrorOf([] { Shape::Wedge(10 * kDeg, 0.05, 0.05); }).find("needs a mean length > (H/2)|cot alpha|"),
            std::string::npos);
  EXPECT_EQ(ErrorOf([] { Shape::Polygon({{0, 0}, {1, 1}, {1, 0}, {0, 1}}, "bow"); }),
            "bow: the polygon intersects itself (edge 1 crosses edge 3)");
  EXPECT_EQ(ErrorOf([] { Shape::Polygon({{0, 0}, {1, 1}}, "two"); }),
            "two: a polygon needs at least 3 vertices, got 2");
  const std::string path = std::string(GRFT_BINARY_DIR) + "/lift_poly_bad.csv";
  std::ofstream(path) << "x_m,z_m\n0,0\n1,0\n1,x\n";
  EXPECT_NE(ErrorOf([&] { Shape::PolygonFromCsv(path); }).find(path + ":4"), std::string::npos);
}

}  // namespace
}  // namespace grft::lift
