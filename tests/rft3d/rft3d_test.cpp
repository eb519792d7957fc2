// The 3D RFT sum (rft3d.hpp) against closed forms, a second method (the 2D
// shape integrals of grft lift), symmetries and mesh convergence.
#include "grft/rft3d/rft3d.hpp"

#include <cmath>
#include <random>

#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <gtest/gtest.h>

#include "grft/core/error.hpp"
#include "grft/lift/li2013.hpp"
#include "grft/lift/shape.hpp"
#include "grft/lift/shape_integral.hpp"
#include "grft/rft3d/body.hpp"

namespace grft::rft3d {
namespace {

constexpr double kZeta = 4.0e5;  // N/m³

LiElementLaw Generic() { return LiElementLaw(LiSeries::Generic(kZeta)); }

Pose At(const Vec3& p, const Eigen::Matrix3d& R = Eigen::Matrix3d::Identity()) {
  Pose pose;
  pose.rotation = R;
  pose.position_m = p;
  return pose;
}

Twist Moving(const Vec3& v, const Vec3& w = Vec3::Zero()) {
  Twist t;
  t.velocity_m_s = v;
  t.angular_velocity_rad_s = w;
  return t;
}

double Rel(double a, double b) { return std::fabs(a - b) / std::max(std::fabs(b), 1e-300); }

// A body's mesh moved by `offset` in its own frame.
Body Shifted(const Body& b, const Vec3& offset) {
  Mesh m = b.mesh;
  for (auto& v : m.vertices) v += offset;
  return BodyFromMesh(m, b.name + " shifted");
}

// The body mirrored in x (vertices x → −x, triangles reversed to stay outward).
Body MirroredX(const Body& b) {
  Mesh m = b.mesh;
  for (auto& v : m.vertices) v.x() = -v.x();
  for (auto& t : m.triangles) std::swap(t[1], t[2]);
  return BodyFromMesh(m, b.name + " mirrored");
}

TEST(Rft3d, HorizontalPlatePushedStraightDownMatchesTheClosedForm) {
  // Only the bottom face leads (the sides move edge-on, the top trails), at
  // depth D + t/2: F_z = ζ α_z(0, π/2) A (D + t/2) = ζ A (D + t/2), F_x = 0.
  const double lx = 0.05, wy = 0.03, t = 0.002, D = 0.04;
  const Body plate = MakePlate(lx, wy, t, 0.004);
  const ForceResult r = EvaluateForces(plate, Generic(), At({0.01, -0.02, -D}),
                                       Moving({0, 0, -0.05}));
  EXPECT_NEAR(r.force_N.z(), kZeta * lx * wy * (D + t / 2), 1e-12 * kZeta * lx * wy * D);
  EXPECT_NEAR(r.force_N.x(), 0.0, 1e-12);
  EXPECT_NEAR(r.force_N.y(), 0.0, 1e-12);
  EXPECT_NEAR(r.active_area_m2, lx * wy, 1e-15);
  // Pulling it up: the top face leads at depth D − t/2 with α_z(0, −π/2) = −0.25.
  const ForceResult up = EvaluateForces(plate, Generic(), At({0, 0, -D}), Moving({0, 0, 0.05}));
  const double az_up = lift::Li2013Generic(0.0, -M_PI / 2).alpha_z;
  EXPECT_NEAR(az_up, -0.25, 1e-12);
  EXPECT_NEAR(up.force_N.z(), kZeta * az_up * lx * wy * (D - t / 2), 1e-9);
}

TEST(Rft3d, VerticalPlateDraggedHorizontallyMatchesTheClosedForm) {
  // Faces look along ±x: the +x face leads at β = π/2, γ = 0;
  // F_x = −ζ α_x(π/2, 0) A D, F_z = ζ α_z(π/2, 0) A D (centroid depth D).
  const double lx = 0.04, wy = 0.03, t = 0.001, D = 0.06;
  const Body plate = MakePlate(lx, wy, t, 0.005);
  const Pose p = At({0, 0, -D}, Pose::FromRollPitchYaw(0, M_PI / 2, 0));
  const ForceResult r = EvaluateForces(plate, Generic(), p, Moving({0.1, 0, 0}));
  const lift::Li2013Alpha a = lift::Li2013Generic(M_PI / 2, 0.0);
  EXPECT_NEAR(r.force_N.x(), -kZeta * a.alpha_x * lx * wy * D, 1e-9 * kZeta * lx * wy * D);
  EXPECT_NEAR(r.force_N.z(), kZeta * a.alpha_z * lx * wy * D, 1e-9 * kZeta * lx * wy * D);
  EXPECT_NEAR(r.force_N.y(), 0.0, 1e-12);
}

TEST(Rft3d, LongCylinderMatchesTheTwoDimensionalShapeIntegralOfLift) {
  // Long-body limit: a cylinder moving across its axis is a 2D section
  // times its length (the end caps move edge-on). grft lift integrates the
  // same Li law over the exact circle by adaptive quadrature.
  const double d = 0.02, L = 0.2, depth = 0.05;
  lift::IntegrationOptions io;
  io.depth_m = depth;
  io.length_m = L;
  const lift::ShapeForces ref =
      lift::IntegrateShape(lift::Shape::Cylinder(d), lift::Li2013PlateLaw(kZeta), io);
  ASSERT_TRUE(ref.IsUsable()) << ref.message;
  double prev_ex = 0;
  for (double h : {0.004, 0.002, 0.001}) {
    const Body cyl = MakeCylinder(d / 2, L, h);
    const ForceResult r = EvaluateForces(cyl, Generic(), At({0, 0, -depth}), Moving({0.1, 0, 0}));
    const double ex = Rel(r.force_N.x(), ref.force_x_N), ez = Rel(r.force_N.z(), ref.force_z_N);
    EXPECT_NEAR(r.force_N.y(), 0.0, 1e-9 * std::fabs(ref.force_x_N));
    if (h == 0.001) {
      EXPECT_LT(ex, 2e-3);
      EXPECT_LT(ez, 2e-2);
      // second order: halving h divides the error by about 4
      EXPECT_GT(prev_ex / ex, 3.0);
      EXPECT_LT(prev_ex / ex, 5.5);
    }
    prev_ex = ex;
  }
}

TEST(Rft3d, SphereSinkingConvergesAtSecondOrderToTheSurfaceIntegral) {
  // Pushed down, the lower hemisphere leads; an element at polar angle θ
  // from the bottom is a plate at β = θ moving at γ = π/2 in its meridian
  // plane, so F_z = 2π r² ∫_0^{π/2} ζ α_z(θ, π/2) (D + r cos θ) sin θ dθ.
  const double r = 0.02, D = 0.05;
  const LiSeries g = LiSeries::Generic(kZeta);
  auto f = [&](double th) {
    return g.EvaluateAngles(th, M_PI / 2).z_N_m3 * (D + r * std::cos(th)) * std::sin(th);
  };
  const double ref = 2 * M_PI * r * r *
                     boost::math::quadrature::gauss_kronrod<double, 61>::integrate(f, 0.0, M_PI / 2, 15, 1e-14);
  std::vector<double> err;
  for (double h : {0.008, 0.004, 0.002}) {
    const Body s = MakeSphere(r, h);
    const ForceResult fr = EvaluateForces(s, Generic(), At({0, 0, -D}), Moving({0, 0, -0.01}));
    err.push_back(Rel(fr.force_N.z(), ref));
    EXPECT_NEAR(fr.force_N.x(), 0.0, 1e-9 * ref);
    EXPECT_NEAR(fr.force_N.y(), 0.0, 1e-9 * ref);
  }
  EXPECT_LT(err.back(), 5e-3);
  for (std::size_t i = 1; i < err.size(); ++i) {
    EXPECT_GT(err[i - 1] / err[i], 3.0) << "h ratio 2 at step " << i;
    EXPECT_LT(err[i - 1] / err[i], 5.5) << "h ratio 2 at step " << i;
  }
}

TEST(Rft3d, RotatingBodyAndMotionTogetherAboutTheVerticalRotatesTheForce) {
  const Body box = MakeBox(0.05, 0.02, 0.03, 0.005);
  const Eigen::Matrix3d R0 = Pose::FromRollPitchYaw(0.3, -0.5, 0.2);
  const Vec3 p0(0.01, 0.02, -0.04), v(0.07, -0.02, -0.05), w(0.4, 1.1, -0.7);
  const ForceResult a = EvaluateForces(box, Generic(), At(p0, R0), Moving(v, w));
  ASSERT_GT(a.active_elements, 0);
  for (double phi : {0.7, 2.1, -1.3}) {
    const Eigen::Matrix3d Q = Eigen::AngleAxisd(phi, Vec3::UnitZ()).toRotationMatrix();
    const Vec3 shift(0.3, -0.8, 0.0);  // horizontal translation changes nothing either
    const ForceResult b = EvaluateForces(box, Generic(), At(Q * p0 + shift, Q * R0), Moving(Q * v, Q * w));
    EXPECT_LT((b.force_N - Q * a.force_N).norm(), 1e-10 * a.force_N.norm());
    EXPECT_LT((b.torque_N_m - Q * a.torque_N_m).norm(), 1e-10 * a.torque_N_m.norm());
    EXPECT_EQ(b.active_elements, a.active_elements);
  }
}

TEST(Rft3d, MirroringBodyAndMotionInXMirrorsTheForce) {
  // x → −x: velocities (−v_x, v_y, v_z), angular velocity (pseudovector)
  // (ω_x, −ω_y, −ω_z), force (−F_x, F_y, F_z).
  const Body wedge = MakeCLeg(0.03, 0.006, 0.02, 150, 0.004);
  const Body mirror = MirroredX(wedge);
  const Vec3 v(0.05, 0.01, -0.03), w(0.2, 1.5, 0.3);
  const ForceResult a = EvaluateForces(wedge, Generic(), At({0, 0, -0.01}), Moving(v, w));
  const ForceResult b = EvaluateForces(mirror, Generic(), At({0, 0, -0.01}),
                                       Moving({-v.x(), v.y(), v.z()}, {w.x(), -w.y(), -w.z()}));
  ASSERT_GT(a.active_elements, 0);
  EXPECT_LT((b.force_N - Vec3(-a.force_N.x(), a.force_N.y(), a.force_N.z())).norm(),
            1e-10 * a.force_N.norm());
}

TEST(Rft3d, TorqueFollowsTheReferencePoint) {
  // The same world geometry and motion described from another reference
  // point: F unchanged, T' = T + (p − p') × F.
  const Body box = MakeBox(0.04, 0.03, 0.02, 0.005);
  const Vec3 a(0.01, -0.02, 0.015);  // new reference point, body frame
  const Body moved = Shifted(box, -a);  // the point a becomes the origin
  const Eigen::Matrix3d R = Pose::FromRollPitchYaw(0.2, 0.4, -0.3);
  const Vec3 p(0, 0, -0.05), v(0.03, 0.01, -0.02), w(0.5, -0.3, 0.8);
  const Vec3 p2 = p + R * a;
  const ForceResult f1 = EvaluateForces(box, Generic(), At(p, R), Moving(v, w));
  const ForceResult f2 = EvaluateForces(moved, Generic(), At(p2, R), Moving(v + w.cross(p2 - p), w));
  EXPECT_LT((f2.force_N - f1.force_N).norm(), 1e-11 * f1.force_N.norm());
  EXPECT_LT((f2.torque_N_m - (f1.torque_N_m + (p - p2).cross(f1.force_N))).norm(),
            1e-10 * f1.torque_N_m.norm());
}

TEST(Rft3d, TheThesisPlateLawAgreesWithLiForHorizontalMotionAndRefusesOtherMotion) {
  // Second path to the same numbers: lift::Li2013PlateLaw maps Li's law to
  // the thesis's tangent angle α, PlateElementLaw maps it back.
  const Body cyl = MakeCylinder(0.01, 0.1, 0.003);
  const PlateElementLaw plate(std::make_shared<lift::Li2013PlateLaw>(kZeta));
  const ForceResult a = EvaluateForces(cyl, Generic(), At({0, 0, -0.04}), Moving({0.1, 0, 0}));
  const ForceResult b = EvaluateForces(cyl, plate, At({0, 0, -0.04}), Moving({0.1, 0, 0}));
  EXPECT_LT((a.force_N - b.force_N).norm(), 1e-12 * a.force_N.norm());
  EXPECT_THROW(EvaluateForces(cyl, plate, At({0, 0, -0.04}), Moving({0.1, 0, -0.01})), Error);
}

TEST(Rft3d, OutOfPlaneVelocityScalesTheForceByTheInPlaneFraction) {
  // A long cylinder (axis y) dragged at yaw φ from its normal: normals are
  // in the x-z plane, so with SCALE the force is the broadside force times
  // cos φ (a rod's normal force ∝ sin ψ, ψ = 90° − φ); with IGNORE it is
  // the broadside force for every φ < 90°.
  // (The end caps, normals ±y, lead too once v has a y part: sum the side.)
  const Body cyl = MakeCylinder(0.01, 0.3, 0.004);
  auto side = [&](const Vec3& v, OutOfPlane o) {
    EvaluateOptions opt;
    opt.out_of_plane = o;
    opt.keep_elements = true;
    const ForceResult r = EvaluateForces(cyl, Generic(), At({0, 0, -0.05}), Moving(v), opt);
    Vec3 f = Vec3::Zero();
    for (const auto& e : r.elements)
      if (std::fabs(e.normal.y()) < 0.5) f += e.force_N;
    return f;
  };
  const Vec3 f0 = side({0.1, 0, 0}, OutOfPlane::SCALE);
  ASSERT_GT(f0.norm(), 0.0);
  for (double phi : {0.3, 0.9, 1.3}) {
    const Vec3 v(0.1 * std::cos(phi), 0.1 * std::sin(phi), 0);
    EXPECT_LT((side(v, OutOfPlane::SCALE) - std::cos(phi) * f0).norm(), 1e-10 * f0.norm());
    EXPECT_LT((side(v, OutOfPlane::IGNORE) - f0).norm(), 1e-10 * f0.norm());
  }
}

TEST(Rft3d, ElementsAboveTheSurfaceFeelNothing) {
  const Body box = MakeBox(0.04, 0.04, 0.04, 0.01);
  EvaluateOptions o;
  o.surface_z_m = -0.1;
  const ForceResult r = EvaluateForces(box, Generic(), At({0, 0, 0}), Moving({0.1, 0, -0.1}), o);
  EXPECT_EQ(r.active_elements, 0);
  EXPECT_EQ(r.force_N, Vec3::Zero());
  EXPECT_EQ(r.submerged_area_m2, 0.0);
  // Half buried: only the lower half's area is submerged.
  const ForceResult h = EvaluateForces(box, Generic(), At({0, 0, 0}), Moving({0.1, 0, 0}));
  EXPECT_NEAR(h.submerged_area_m2, 0.5 * box.TotalArea(), 1e-12);
}

TEST(Rft3d, NonFiniteMotionOrPoseIsRefusedNamingTheField) {
  const Body box = MakeBox(0.04, 0.04, 0.04, 0.02);
  auto msg = [&](const Pose& p, const Twist& t) {
    try {
      EvaluateForces(box, Generic(), p, t);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(msg(At({0, 0, -0.1}), Moving({NAN, 0, 0})).find("velocity_m_s"), std::string::npos);
  EXPECT_NE(msg(At({0, 0, -0.1}), Moving({0, 0, 0}, {0, INFINITY, 0})).find("angular_velocity"),
            std::string::npos);
  EXPECT_NE(msg(At({0, NAN, -0.1}), Moving({1, 0, 0})).find("position_m"), std::string::npos);
  Pose bad = At({0, 0, -0.1});
  bad.rotation(0, 0) = 2.0;
  EXPECT_NE(msg(bad, Moving({1, 0, 0})).find("rotation"), std::string::npos);
}

TEST(Rft3d, PerElementDetailSumsToTheTotalAndWritesVtk) {
  const Body s = MakeSphere(0.02, 0.006);
  EvaluateOptions o;
  o.keep_elements = true;
  const ForceResult r = EvaluateForces(s, Generic(), At({0, 0, -0.01}), Moving({0.1, 0, -0.05}), o);
  Vec3 sum = Vec3::Zero();
  int active = 0;
  for (const auto& e : r.elements) {
    sum += e.force_N;
    active += e.active;
  }
  EXPECT_LT((sum - r.force_N).norm(), 1e-12 * r.force_N.norm());
  EXPECT_EQ(active, r.active_elements);
  const std::string vtk = ToVtk(s, At({0, 0, -0.01}), r, "test\nwith newline");
  EXPECT_EQ(vtk.rfind("# vtk DataFile Version 3.0\ntest with newline\nASCII\n", 0), 0u);
  EXPECT_NE(vtk.find("CELL_DATA " + std::to_string(s.elements.size())), std::string::npos);
}

}  // namespace
}  // namespace grft::rft3d
