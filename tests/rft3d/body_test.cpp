// Bodies of the 3D RFT (lib/grft/rft3d/body.hpp): every primitive is a
// closed, outward-oriented surface whose area and volume match the exact
// values of its polygonal profile (computed here from the documented
// construction, not from the mesh) and converge to the smooth shape's at
// second order in h; refinement keeps closedness, area and volume; the
// checks reject what they should, naming it.
#include "grft/rft3d/body.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "grft/core/error.hpp"

namespace grft::rft3d {
namespace {

constexpr double kPi = std::numbers::pi;

double MaxEdge(const Mesh& m) {
  double e = 0;
  for (const auto& t : m.triangles)
    for (int k = 0; k < 3; ++k)
      e = std::max(e, (m.vertices[t[k]] - m.vertices[t[(k + 1) % 3]]).norm());
  return e;
}

/// Smallest interior angle of any triangle [rad].
double MinAngle(const Mesh& m) {
  double a_min = kPi;
  for (const auto& t : m.triangles)
    for (int k = 0; k < 3; ++k) {
      const Vec3 u = m.vertices[t[(k + 1) % 3]] - m.vertices[t[k]];
      const Vec3 w = m.vertices[t[(k + 2) % 3]] - m.vertices[t[k]];
      a_min = std::min(a_min, std::acos(std::clamp(u.dot(w) / (u.norm() * w.norm()), -1.0, 1.0)));
    }
  return a_min;
}

std::string ErrorOf(const auto& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

bool Contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

/// The checks every body must pass: closed, consistently oriented and
/// outward (CheckClosedManifold), edges <= h, elements matching their
/// triangles, Σ n_i A_i = 0 (a closed surface) and Σ (c_i · n_i) A_i / 3 =
/// the enclosed volume (outward normals: the divergence theorem with the
/// elements alone), area and volume as expected to a relative `tol`.
void ExpectGoodBody(const Body& b, double h, double area, double volume, double tol) {
  SCOPED_TRACE(b.name);
  EXPECT_NO_THROW(CheckClosedManifold(b.mesh, b.name));
  ASSERT_EQ(b.elements.size(), b.mesh.triangles.size());
  EXPECT_LE(MaxEdge(b.mesh), h * (1 + 1e-9));
  Vec3 sum_na = Vec3::Zero();
  double flux = 0, a = 0;
  for (std::size_t i = 0; i < b.elements.size(); ++i) {
    const Element& e = b.elements[i];
    const auto& t = b.mesh.triangles[i];
    const Vec3 c = (b.mesh.vertices[t[0]] + b.mesh.vertices[t[1]] + b.mesh.vertices[t[2]]) / 3;
    EXPECT_LT((e.center - c).norm(), 1e-15);
    EXPECT_NEAR(e.normal.norm(), 1.0, 1e-12);
    sum_na += e.normal * e.area_m2;
    flux += e.center.dot(e.normal) * e.area_m2;
    a += e.area_m2;
  }
  EXPECT_LT(sum_na.norm(), 1e-12 * a);
  EXPECT_NEAR(flux / 3, volume, tol * volume);
  EXPECT_NEAR(EnclosedVolume(b.mesh), volume, tol * volume);
  EXPECT_NEAR(b.TotalArea(), area, tol * area);
  EXPECT_NEAR(a, area, tol * area);
}

// ---- Exact polygonal profiles (from the documented construction) ------------

struct Profile {
  double area = 0, perimeter = 0;
};
double ExtrudedArea(const Profile& p, double w) { return 2 * p.area + p.perimeter * w; }

/// Regular N-gon inscribed in a circle of radius r.
Profile NGon(int n, double r) {
  return {0.5 * n * r * r * std::sin(2 * kPi / n), 2 * n * r * std::sin(kPi / n)};
}
int CylinderN(double r, double h) {
  return 4 * std::max(2, static_cast<int>(std::ceil(2 * kPi * r / (4 * h))));
}

/// C-leg annular sector with ns chords on each arc (the end faces radial).
Profile CLegPolygon(double r, double t, double arc, int ns) {
  const double ro = r + t / 2, ri = r - t / 2, d = arc / ns;
  return {0.5 * ns * std::sin(d) * (ro * ro - ri * ri),
          2 * ns * std::sin(d / 2) * (ro + ri) + 2 * t};
}
Profile CLegSmooth(double r, double t, double arc) { return {arc * r * t, 2 * arc * r + 2 * t}; }

/// Wheel: per blade, the triangle centre–roots, the rim fan of nrim chords,
/// and the blade rectangle from the root chord to the top.
Profile WheelPolygon(double r, int g, double gh, double gt, int nrim) {
  const double alpha = std::asin(gt / (2 * r)), a0 = std::sqrt(r * r - gt * gt / 4);
  const double gap = 2 * kPi / g - 2 * alpha;
  Profile p;
  p.area = g * (0.5 * r * r * std::sin(2 * alpha) + 0.5 * r * r * nrim * std::sin(gap / nrim) +
                gt * (r + gh - a0));
  p.perimeter = g * (2 * nrim * r * std::sin(gap / (2 * nrim)) + 2 * (r + gh - a0) + gt);
  return p;
}
Profile WheelSmooth(double r, int g, double gh, double gt) {
  const double alpha = std::asin(gt / (2 * r)), a0 = std::sqrt(r * r - gt * gt / 4);
  const double gap = 2 * kPi / g - 2 * alpha;
  return {g * (0.5 * r * r * std::sin(2 * alpha) + 0.5 * r * r * gap + gt * (r + gh - a0)),
          g * (r * gap + 2 * (r + gh - a0) + gt)};
}
double WheelGap(double r, int g, double gt) { return 2 * kPi / g - 2 * std::asin(gt / (2 * r)); }

/// error(h) / error(h/2) for a second-order quantity: about 4.
void ExpectSecondOrder(double e_h, double e_h2, const std::string& what, double hi = 4.3) {
  SCOPED_TRACE(what);
  ASSERT_NE(e_h2, 0.0);
  const double ratio = e_h / e_h2;
  EXPECT_GT(ratio, 3.7);
  EXPECT_LT(ratio, hi);
}

// ---- Box and plate ---------------------------------------------------------

TEST(Rft3dBody, BoxHasExactAreaVolumeBoundsAndFaceNormals) {
  const double lx = 0.05, ly = 0.03, lz = 0.01, h = 0.004;
  const Body b = MakeBox(lx, ly, lz, h);
  ExpectGoodBody(b, h, 2 * (lx * ly + ly * lz + lx * lz), lx * ly * lz, 1e-12);
  EXPECT_TRUE(b.MinCorner().isApprox(Vec3(-lx / 2, -ly / 2, -lz / 2), 1e-15));
  EXPECT_TRUE(b.MaxCorner().isApprox(Vec3(lx / 2, ly / 2, lz / 2), 1e-15));
  // Every element lies on a face and looks out of it along an axis.
  const Vec3 half(lx / 2, ly / 2, lz / 2);
  for (const Element& e : b.elements) {
    int axis = -1;
    for (int k = 0; k < 3; ++k)
      if (std::fabs(std::fabs(e.normal[k]) - 1) < 1e-12) axis = k;
    ASSERT_GE(axis, 0) << e.normal.transpose();
    EXPECT_NEAR(e.center[axis], std::copysign(half[axis], e.normal[axis]), 1e-15);
  }
  // 4 triangles per cell: ceil(l / h) cells along each edge.
  const int nx = 13, ny = 8, nz = 3;
  EXPECT_EQ(b.mesh.triangles.size(), static_cast<std::size_t>(8 * (nx * ny + ny * nz + nx * nz)));
  EXPECT_TRUE(Contains(b.name, "box")) << b.name;
}

TEST(Rft3dBody, PlateIsAThinBoxWhoseLargeFacesLookAlongZ) {
  const double lx = 0.1, wy = 0.04, tz = 0.002, h = 0.01;
  const Body b = MakePlate(lx, wy, tz, h);
  ExpectGoodBody(b, h, 2 * (lx * wy + wy * tz + lx * tz), lx * wy * tz, 1e-12);
  double up = 0, down = 0;
  for (const Element& e : b.elements) {
    if (e.normal.z() > 0.5) up += e.area_m2;
    if (e.normal.z() < -0.5) down += e.area_m2;
  }
  EXPECT_NEAR(up, lx * wy, 1e-15);
  EXPECT_NEAR(down, lx * wy, 1e-15);
  EXPECT_NEAR(b.MaxCorner().z(), tz / 2, 1e-18);
}

// ---- Cylinder ----------------------------------------------------------------

TEST(Rft3dBody, CylinderIsTheExtrudedNGonWithAxisVertices) {
  const double r = 0.02, ly = 0.03;
  const double h = 2 * kPi * r / (4 * 3.9);  // N = 16
  const Body b = MakeCylinder(r, ly, h);
  const int n = CylinderN(r, h);
  ASSERT_EQ(n, 16);
  const Profile p = NGon(n, r);
  ExpectGoodBody(b, h, ExtrudedArea(p, ly), p.area * ly, 1e-12);
  // The rim at y = −ly/2: N vertices on the circle, including ±x and ±z
  // exactly; every vertex within the circle.
  int rim = 0;
  bool px = false, mx = false, pz = false, mz = false;
  for (const Vec3& v : b.mesh.vertices) {
    const double rho = std::hypot(v.x(), v.z());
    EXPECT_LE(rho, r * (1 + 1e-15));
    if (v.y() == -ly / 2 && std::fabs(rho - r) < 1e-15) {
      ++rim;
      px |= v.x() == r && v.z() == 0;
      mx |= v.x() == -r && v.z() == 0;
      pz |= v.z() == r && v.x() == 0;
      mz |= v.z() == -r && v.x() == 0;
    }
  }
  EXPECT_EQ(rim, n);
  EXPECT_TRUE(px && mx && pz && mz);
  // Outward: the caps look along ±y, the side away from the axis.
  for (const Element& e : b.elements) {
    if (std::fabs(e.normal.y()) > 0.5) {
      EXPECT_NEAR(e.center.y() * e.normal.y(), ly / 2, 1e-15);
    } else {
      EXPECT_GT(e.center.x() * e.normal.x() + e.center.z() * e.normal.z(), 0.9 * r);
    }
  }
}

TEST(Rft3dBody, CylinderConvergesAtSecondOrder) {
  const double r = 0.02, ly = 0.03, h = 2 * kPi * r / (4 * 3.9);
  const Body b1 = MakeCylinder(r, ly, h), b2 = MakeCylinder(r, ly, h / 2);
  const double v = kPi * r * r * ly, a = 2 * kPi * r * r + 2 * kPi * r * ly;
  ExpectSecondOrder(v - EnclosedVolume(b1.mesh), v - EnclosedVolume(b2.mesh), "volume");
  ExpectSecondOrder(a - b1.TotalArea(), a - b2.TotalArea(), "area");
  // Halving h: about 4 times the elements.
  const double growth = static_cast<double>(b2.elements.size()) / b1.elements.size();
  EXPECT_GT(growth, 3.0);
  EXPECT_LT(growth, 5.0);
}

// ---- Sphere ------------------------------------------------------------------

TEST(Rft3dBody, SphereIsInscribedWithEquatorPolesAndAxisVertices) {
  const double r = 0.03, h = kPi * r / (2 * 3.9);  // n = 4: 8 bands, 16 longitudes
  const Body b = MakeSphere(r, h);
  const double v_sphere = 4.0 / 3 * kPi * r * r * r;
  ExpectGoodBody(b, h, b.TotalArea(), EnclosedVolume(b.mesh), 1e-12);
  EXPECT_EQ(b.mesh.triangles.size(), static_cast<std::size_t>(4 * 16 * 6 + 2 * 16));
  int equator = 0, axis = 0, on_sphere = 0;
  for (const Vec3& p : b.mesh.vertices) {
    // Ring vertices lie on the sphere; cell centres (the corners' mean) inside.
    EXPECT_LE(p.norm(), r * (1 + 1e-15));
    EXPECT_GT(p.norm(), 0.95 * r);
    on_sphere += std::fabs(p.norm() - r) < 1e-15;
    if (p.z() == 0) ++equator;
    if ((std::fabs(p.x()) == r && p.y() == 0 && p.z() == 0) ||
        (std::fabs(p.y()) == r && p.x() == 0 && p.z() == 0) ||
        (std::fabs(p.z()) == r && p.x() == 0 && p.y() == 0))
      ++axis;
  }
  EXPECT_EQ(equator, 16);
  EXPECT_EQ(axis, 6);
  EXPECT_EQ(on_sphere, 2 + 7 * 16);  // poles and the 7 rings
  // Inscribed: less area and volume than the sphere; convex and outward.
  EXPECT_LT(EnclosedVolume(b.mesh), v_sphere);
  EXPECT_GT(EnclosedVolume(b.mesh), 0.9 * v_sphere);
  EXPECT_LT(b.TotalArea(), 4 * kPi * r * r);
  for (const Element& e : b.elements) EXPECT_GT(e.center.dot(e.normal), 0.9 * r);
}

TEST(Rft3dBody, SphereConvergesAtSecondOrder) {
  const double r = 0.03, h = kPi * r / (2 * 3.9);
  const Body b1 = MakeSphere(r, h), b2 = MakeSphere(r, h / 2);
  const double v = 4.0 / 3 * kPi * r * r * r, a = 4 * kPi * r * r;
  ExpectSecondOrder(v - EnclosedVolume(b1.mesh), v - EnclosedVolume(b2.mesh), "volume");
  // The area error of the latitude-longitude mesh is h² times a factor that
  // still drifts down slowly at these resolutions (the distorted cells near
  // the poles: error / h² falls by about 13 % per halving from n = 4 to
  // n = 128, while the volume's ratio is 4.1, 4.03, 4.01, ...): ratio 4.6.
  ExpectSecondOrder(a - b1.TotalArea(), a - b2.TotalArea(), "area", 4.8);
  ExpectGoodBody(b2, h / 2, b2.TotalArea(), EnclosedVolume(b2.mesh), 1e-12);
}

// ---- C-leg ---------------------------------------------------------------

TEST(Rft3dBody, CLegIsTheExtrudedAnnularSectorHangingFromTheHip) {
  const double r = 0.035, t = 0.008, wy = 0.02, arc = kPi;
  const double h = (r + t / 2) * arc / 7.9;  // 8 chords on each arc
  const Body b = MakeCLeg(r, t, wy, 180, h);
  const Profile p = CLegPolygon(r, t, arc, 8);
  ExpectGoodBody(b, h, ExtrudedArea(p, wy), p.area * wy, 1e-12);
  // Hip at the origin on the end face x = 0, |z| <= t/2; lowest point at
  // s = 180°: z = −2r − t/2; farthest toward +x at s = 90°: x = r + t/2.
  const Vec3 lo = b.MinCorner(), hi = b.MaxCorner();
  EXPECT_NEAR(lo.z(), -2 * r - t / 2, 1e-15);
  EXPECT_NEAR(hi.z(), t / 2, 1e-15);
  EXPECT_NEAR(lo.x(), 0, 1e-15);
  EXPECT_NEAR(hi.x(), r + t / 2, 1e-15);
  EXPECT_NEAR(lo.y(), -wy / 2, 1e-15);
  EXPECT_NEAR(hi.y(), wy / 2, 1e-15);
  // The end face at the hip (s = 0) is in the plane x = 0 with the body at
  // x >= 0, so its outward normal is −x; its area is t × wy. (The far end,
  // s = 180°, is in that plane too, around z = −2r.)
  double hip_face = 0;
  for (const Element& e : b.elements)
    if (e.normal.x() < -1 + 1e-12 && std::fabs(e.center.x()) < 1e-12 && e.center.z() > -r) {
      EXPECT_LE(std::fabs(e.center.z()), t / 2);
      hip_face += e.area_m2;
    }
  EXPECT_NEAR(hip_face, t * wy, 1e-15);
}

TEST(Rft3dBody, CLegConvergesAtSecondOrder) {
  const double r = 0.035, t = 0.008, wy = 0.02, arc = 200 * kPi / 180;
  const double h = (r + t / 2) * arc / 7.9;
  const Body b1 = MakeCLeg(r, t, wy, 200, h), b2 = MakeCLeg(r, t, wy, 200, h / 2);
  const Profile p1 = CLegPolygon(r, t, arc, 8), p2 = CLegPolygon(r, t, arc, 16);
  ExpectGoodBody(b2, h / 2, ExtrudedArea(p2, wy), p2.area * wy, 1e-12);
  EXPECT_NEAR(EnclosedVolume(b1.mesh), p1.area * wy, 1e-12 * p1.area * wy);
  const Profile s = CLegSmooth(r, t, arc);
  ExpectSecondOrder(s.area * wy - EnclosedVolume(b1.mesh), s.area * wy - EnclosedVolume(b2.mesh),
                    "volume");
  ExpectSecondOrder(ExtrudedArea(s, wy) - b1.TotalArea(), ExtrudedArea(s, wy) - b2.TotalArea(),
                    "area");
}

// ---- Wheel ---------------------------------------------------------------

TEST(Rft3dBody, WheelIsTheExtrudedRimWithRectangularGrousers) {
  const double r = 0.05, wy = 0.04, gh = 0.008, gt = 0.006;
  const int g = 6;
  const double h = r * WheelGap(r, g, gt) / 3.9;  // 4 chords between blades
  const Body b = MakeWheel(r, wy, g, gh, gt, h);
  const Profile p = WheelPolygon(r, g, gh, gt, 4);
  ExpectGoodBody(b, h, ExtrudedArea(p, wy), p.area * wy, 1e-12);
  // Blade 0 on +x: its top at x = r + gh, |z| <= gt/2.
  EXPECT_NEAR(b.MaxCorner().x(), r + gh, 1e-15);
  double top = 0;
  for (const Element& e : b.elements)
    if (e.normal.x() > 1 - 1e-12 && std::fabs(e.center.x() - (r + gh)) < 1e-15) {
      EXPECT_LE(std::fabs(e.center.z()), gt / 2);
      top += e.area_m2;
    }
  EXPECT_NEAR(top, gt * wy, 1e-15);
}

TEST(Rft3dBody, WheelConvergesAtSecondOrder) {
  const double r = 0.05, wy = 0.04, gh = 0.008, gt = 0.006;
  const int g = 6;
  const double h = r * WheelGap(r, g, gt) / 3.9;
  const Body b1 = MakeWheel(r, wy, g, gh, gt, h), b2 = MakeWheel(r, wy, g, gh, gt, h / 2);
  const Profile p2 = WheelPolygon(r, g, gh, gt, 8);
  ExpectGoodBody(b2, h / 2, ExtrudedArea(p2, wy), p2.area * wy, 1e-12);
  const Profile s = WheelSmooth(r, g, gh, gt);
  ExpectSecondOrder(s.area * wy - EnclosedVolume(b1.mesh), s.area * wy - EnclosedVolume(b2.mesh),
                    "volume");
  ExpectSecondOrder(ExtrudedArea(s, wy) - b1.TotalArea(), ExtrudedArea(s, wy) - b2.TotalArea(),
                    "area");
}

TEST(Rft3dBody, WheelWithoutGrousersIsTheCylinder) {
  const Body w = MakeWheel(0.05, 0.04, 0, 0, 0, 0.01);
  const Body c = MakeCylinder(0.05, 0.04, 0.01);
  EXPECT_EQ(w.mesh.triangles.size(), c.mesh.triangles.size());
  EXPECT_DOUBLE_EQ(EnclosedVolume(w.mesh), EnclosedVolume(c.mesh));
  EXPECT_TRUE(Contains(w.name, "wheel")) << w.name;
}

// ---- Many parameters: closed, edges <= h, exact polygon area and volume -------

TEST(Rft3dBody, PrimitivesAreClosedAndExactOverManyParameters) {
  for (const double h : {0.3, 0.02, 0.0071, 0.0033}) {
    SCOPED_TRACE("h = " + std::to_string(h));
    {
      const double r = 0.021, ly = 0.013;
      const Profile p = NGon(CylinderN(r, h), r);
      ExpectGoodBody(MakeCylinder(r, ly, h), h, ExtrudedArea(p, ly), p.area * ly, 1e-11);
    }
    for (const double arc_deg : {10.0, 90.0, 180.0, 270.0, 355.0}) {
      const double r = 0.03, t = 0.007, wy = 0.011, arc = arc_deg * kPi / 180;
      const int ns =
          static_cast<int>(std::max(std::ceil((r + t / 2) * arc / h), std::ceil(arc / (kPi / 4))));
      const Profile p = CLegPolygon(r, t, arc, ns);
      ExpectGoodBody(MakeCLeg(r, t, wy, arc_deg, h), h, ExtrudedArea(p, wy), p.area * wy, 1e-11);
    }
    struct W {
      int g;
      double gh, gt;
    };
    for (const W w : {W{1, 0.01, 0.03}, W{2, 0.004, 0.02}, W{3, 0.02, 0.001}, W{8, 0.006, 0.01},
                      W{24, 0.003, 0.005}}) {
      const double r = 0.04, wy = 0.02, gap = WheelGap(r, w.g, w.gt);
      const int nrim =
          static_cast<int>(std::max(std::ceil(r * gap / h), std::ceil(gap / (kPi / 4))));
      const Profile p = WheelPolygon(r, w.g, w.gh, w.gt, nrim);
      ExpectGoodBody(MakeWheel(r, wy, w.g, w.gh, w.gt, h), h, ExtrudedArea(p, wy), p.area * wy,
                     1e-11);
    }
    const Body s = MakeSphere(0.02, h);
    ExpectGoodBody(s, h, s.TotalArea(), EnclosedVolume(s.mesh), 1e-12);
    const Body box = MakeBox(0.03, 0.011, 0.007, h);
    ExpectGoodBody(box, h, 2 * (0.03 * 0.011 + 0.011 * 0.007 + 0.03 * 0.007), 0.03 * 0.011 * 0.007,
                   1e-12);
  }
}

// ---- Refinement ------------------------------------------------------------

TEST(Rft3dBody, RefineMeshKeepsClosednessAreaAndVolumeAndBoundsEdges) {
  for (const Body& coarse : {MakeBox(0.05, 0.03, 0.01, 1.0), MakeSphere(0.02, 0.03),
                             MakeCLeg(0.03, 0.008, 0.02, 180, 0.05)}) {
    SCOPED_TRACE(coarse.name);
    const double h = 0.0037;
    ASSERT_GT(MaxEdge(coarse.mesh), h);
    const Mesh fine = RefineMesh(coarse.mesh, h);
    EXPECT_GT(fine.triangles.size(), 4 * coarse.mesh.triangles.size());
    const Body b = BodyFromMesh(fine, "refined");
    // Splitting flat triangles changes neither the area nor the volume.
    ExpectGoodBody(b, h, coarse.TotalArea(), EnclosedVolume(coarse.mesh), 1e-12);
    // The old vertices are kept (first), in place.
    for (std::size_t v = 0; v < coarse.mesh.vertices.size(); ++v)
      EXPECT_EQ(fine.vertices[v], coarse.mesh.vertices[v]);
    // Longest-edge bisection: the smallest angle at least halves at worst.
    EXPECT_GE(MinAngle(fine), 0.5 * MinAngle(coarse.mesh) - 1e-12);
  }
}

TEST(Rft3dBody, RefineMeshLeavesAFineMeshAloneAndHandlesAnOpenOne) {
  const Body b = MakeBox(0.02, 0.02, 0.02, 0.005);
  const Mesh same = RefineMesh(b.mesh, 0.005);
  EXPECT_EQ(same.triangles, b.mesh.triangles);
  EXPECT_EQ(same.vertices.size(), b.mesh.vertices.size());

  Mesh tri;  // one open triangle, 1 m legs
  tri.vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
  tri.triangles = {{0, 1, 2}};
  const Mesh fine = RefineMesh(tri, 0.1);
  EXPECT_LE(MaxEdge(fine), 0.1 * (1 + 1e-9));
  const Body fb = BodyFromMesh(fine, "tri");
  EXPECT_NEAR(fb.TotalArea(), 0.5, 1e-14);
  for (const Element& e : fb.elements) EXPECT_NEAR(e.normal.z(), 1.0, 1e-15);

  EXPECT_TRUE(Contains(ErrorOf([&] { RefineMesh(tri, 0); }), "h = 0"));
  EXPECT_TRUE(Contains(ErrorOf([&] { RefineMesh(tri, std::nan("")); }), "h = nan"));
  EXPECT_TRUE(Contains(ErrorOf([&] { RefineMesh(tri, 1e-5); }), "5e6"));
}

// ---- Element construction and checks --------------------------------------

/// Unit cube, 12 outward triangles.
Mesh Cube() {
  Mesh m;
  for (int i = 0; i < 8; ++i) m.vertices.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  m.triangles = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
                 {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
  return m;
}

TEST(Rft3dBody, CubeFromMeshIsClosedWithUnitVolume) {
  const Body b = BodyFromMesh(Cube(), "cube");
  ExpectGoodBody(b, 1.5, 6.0, 1.0, 1e-15);
  EXPECT_EQ(b.name, "cube");
}

TEST(Rft3dBody, BodyFromMeshNamesTheSourceAndTheTriangle) {
  Mesh m = Cube();
  m.triangles[1][2] = 8;
  std::string e = ErrorOf([&] { BodyFromMesh(m, "x", "part.stl"); });
  EXPECT_TRUE(Contains(e, "part.stl") && Contains(e, "triangle 2") && Contains(e, "index 8")) << e;

  m = Cube();
  m.vertices[7].x() = std::numeric_limits<double>::infinity();
  e = ErrorOf([&] { BodyFromMesh(m, "x", "part.stl"); });
  EXPECT_TRUE(Contains(e, "part.stl") && Contains(e, "triangle 3") && Contains(e, "non-finite"))
      << e;

  m = Cube();
  m.vertices.emplace_back(std::nan(""), 0, 0);  // unused, still refused
  e = ErrorOf([&] { BodyFromMesh(m, "x", "part.stl"); });
  EXPECT_TRUE(Contains(e, "vertex 9") && Contains(e, "not finite")) << e;

  m = Cube();
  m.vertices.emplace_back(0.5, 0, 0);  // on the edge 0–1: collinear
  m.triangles.push_back({0, 1, 8});
  e = ErrorOf([&] { BodyFromMesh(m, "x", "part.stl"); });
  EXPECT_TRUE(Contains(e, "part.stl") && Contains(e, "triangle 13") && Contains(e, "zero area"))
      << e;

  // Tiny relative to the mesh: 1e-13 of the squared diagonal (3 m^2).
  m = Cube();
  m.vertices.emplace_back(0.5, 1e-13, 0);
  m.triangles.push_back({0, 1, 8});
  EXPECT_TRUE(Contains(ErrorOf([&] { BodyFromMesh(m, "x", "p"); }), "triangle 13 has zero area"));
  m.vertices.back().y() = 1e-11;  // 5e-12 m^2 > 3e-12 m^2: accepted
  EXPECT_NO_THROW(BodyFromMesh(m, "x", "p"));

  EXPECT_TRUE(Contains(ErrorOf([&] { BodyFromMesh(Mesh{}, "x", "empty.obj"); }), "no triangles"));
}

TEST(Rft3dBody, CheckClosedManifoldRejectsOpenNonManifoldAndInwardSurfaces) {
  Mesh open = Cube();
  open.triangles.pop_back();
  std::string e = ErrorOf([&] { CheckClosedManifold(open, "open.stl"); });
  EXPECT_TRUE(Contains(e, "open.stl") && Contains(e, "not closed") && Contains(e, "3 open") &&
              Contains(e, "3 bad edges"))
      << e;

  // Two tetrahedra sharing the edge 0–1: closed, but that edge has 4 triangles.
  Mesh two;
  two.vertices = {Vec3(0, 0, 0),     Vec3(1, 0, 0),    Vec3(0.5, 1, 0),
                  Vec3(0.5, 0.5, 1), Vec3(0.5, -1, 0), Vec3(0.5, -0.5, -1)};
  auto tetra = [&](int a, int b, int c, int d) {  // (a, b, c) counter-clockwise seen from d's side
    two.triangles.push_back({a, c, b});
    two.triangles.push_back({a, b, d});
    two.triangles.push_back({b, c, d});
    two.triangles.push_back({c, a, d});
  };
  tetra(0, 1, 2, 3);
  tetra(0, 1, 4, 5);
  ASSERT_GT(EnclosedVolume(two), 0);
  e = ErrorOf([&] { CheckClosedManifold(two, "two.obj"); });
  EXPECT_TRUE(Contains(e, "two.obj") && Contains(e, "1 non-manifold") &&
              Contains(e, "shared by 4 triangles"))
      << e;

  Mesh flipped_one = Cube();
  std::swap(flipped_one.triangles[4][1], flipped_one.triangles[4][2]);
  e = ErrorOf([&] { CheckClosedManifold(flipped_one, "f.stl"); });
  EXPECT_TRUE(Contains(e, "3 misoriented") && Contains(e, "same direction")) << e;

  Mesh inward = Cube();
  for (auto& t : inward.triangles) std::swap(t[1], t[2]);
  EXPECT_NEAR(EnclosedVolume(inward), -1.0, 1e-15);
  e = ErrorOf([&] { CheckClosedManifold(inward, "in.stl"); });
  EXPECT_TRUE(Contains(e, "in.stl") && Contains(e, "inward")) << e;

  EXPECT_NO_THROW(CheckClosedManifold(Cube(), "cube"));
}

// ---- Argument checks -------------------------------------------------------

TEST(Rft3dBody, PrimitivesRefuseBadSizesNamingTheArgument) {
  const double nan = std::nan("");
  auto expect = [](const std::string& e, const std::string& a, const std::string& b) {
    EXPECT_TRUE(Contains(e, a) && Contains(e, b)) << e;
  };
  expect(ErrorOf([&] { MakeBox(-1, 1, 1, 0.5); }), "MakeBox", "lx = -1");
  expect(ErrorOf([&] { MakeBox(1, 1, 1, 0); }), "MakeBox", "h = 0");
  expect(ErrorOf([&] { MakePlate(1, nan, 1, 0.5); }), "MakePlate", "wy = nan");
  expect(ErrorOf([&] { MakeCylinder(1, 1, std::numeric_limits<double>::infinity()); }),
         "MakeCylinder", "h = inf");
  expect(ErrorOf([&] { MakeSphere(0, 0.1); }), "MakeSphere", "r = 0");
  expect(ErrorOf([&] { MakeCLeg(0.03, 0.06, 0.01, 180, 0.01); }), "MakeCLeg", "t = 0.06");
  expect(ErrorOf([&] { MakeCLeg(0.03, 0.01, 0.01, 0, 0.01); }), "MakeCLeg", "arc_deg = 0");
  expect(ErrorOf([&] { MakeCLeg(0.03, 0.01, 0.01, 360, 0.01); }), "MakeCLeg", "(0, 360)");
  expect(ErrorOf([&] { MakeWheel(0.05, 0.04, -1, 0.01, 0.01, 0.01); }), "MakeWheel",
         "grousers = -1");
  expect(ErrorOf([&] { MakeWheel(0.05, 0.04, 4, 0, 0.01, 0.01); }), "MakeWheel", "gh = 0");
  expect(ErrorOf([&] { MakeWheel(0.05, 0.04, 4, 0.01, 0.06, 0.01); }), "MakeWheel", "gt = 0.06");
  // 40 blades of 8 mm on a 50 mm rim: 2 r sin(4.5°) = 7.8 mm between them.
  expect(ErrorOf([&] { MakeWheel(0.05, 0.04, 40, 0.01, 0.008, 0.01); }), "MakeWheel", "spacing");
  EXPECT_NO_THROW(MakeWheel(0.05, 0.04, 40, 0.01, 0.0075, 0.01));
  // Too fine for the size: refused before building.
  expect(ErrorOf([&] { MakeBox(1, 1, 1, 1e-4); }), "MakeBox", "5e6");
  expect(ErrorOf([&] { MakeSphere(1, 1e-300); }), "MakeSphere", "5e6");
  expect(ErrorOf([&] { MakeCylinder(1, 1, 1e-4); }), "MakeCylinder", "5e6");
  expect(ErrorOf([&] { MakeCLeg(1, 0.1, 1, 180, 1e-4); }), "MakeCLeg", "5e6");
  expect(ErrorOf([&] { MakeWheel(1, 1, 6, 0.1, 0.1, 1e-4); }), "MakeWheel", "5e6");
}

TEST(Rft3dBody, StlAsciiListsEveryFacetWithItsNormal) {
  const std::string stl = ToStlAscii(Cube(), "unit\ncube");
  EXPECT_EQ(stl.rfind("solid unit cube\n", 0), 0u);
  EXPECT_TRUE(stl.ends_with("endsolid unit cube\n"));
  std::size_t facets = 0, vertices = 0;
  for (std::size_t p = 0; (p = stl.find("facet normal", p)) != std::string::npos; ++p) ++facets;
  for (std::size_t p = 0; (p = stl.find("vertex ", p)) != std::string::npos; ++p) ++vertices;
  EXPECT_EQ(facets, 12u);
  EXPECT_EQ(vertices, 36u);
  // Triangle 1 is (0, 2, 3) on z = 0, outward −z.
  EXPECT_TRUE(Contains(stl,
                       "facet normal 0 0 -1\n    outer loop\n      vertex 0 0 0\n"
                       "      vertex 0 1 0\n      vertex 1 1 0\n"))
      << stl.substr(0, 200);
}

}  // namespace
}  // namespace grft::rft3d
