// Bodies for the 3D granular RFT: closed, outward-oriented triangle surfaces
// in the body frame (m), discretised into area elements (one per triangle:
// centroid, outward unit normal, area). Primitives are built here; meshes
// are read from STL or OBJ files (mesh_io.hpp).
//
// Body frame of the primitives (docs/rft3d.md, "Bodies"): the body's
// reference point is the origin; z is up when the body sits at identity
// orientation; extruded primitives (plate, box, cylinder, C-leg, wheel) are
// a profile in the x-z plane extruded along y, centred on y = 0.
//
// Refinement: one parameter h > 0, the largest edge of any element [m]. A
// primitive's flat faces are split into a grid of cells whose edges are at
// most h; curved profiles get ceil(arc length / h) edges (at least the
// primitive's minimum, e.g. 8 around a circle). Each (convex) cell is split
// into four triangles about its centre, so no triangle edge is longer than
// the cell's longest side: every primitive's triangles have all edges <= h
// (the sphere's too). Halving h multiplies the element count by about 4; the
// integrals of rft3d.hpp converge at second order in h (tests/rft3d).
//
// Extruded primitives: the profile is a closed simple polygon in the x-z
// plane, counter-clockwise with x to the right and z up (as seen from −y),
// extruded from y = −wy/2 to +wy/2 in ceil(wy / h) strips; the two end caps
// are triangulated with edges <= h on the side walls' own boundary vertices,
// so the surface is closed. Every primitive is a closed, consistently
// oriented surface with outward normals (CheckClosedManifold passes).
#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>  // Vec3::cross (declared in Core, defined here)

#include "grft/core/enum_table.hpp"

namespace grft::rft3d {

using Vec3 = Eigen::Vector3d;

/// A triangle surface: vertex positions and counter-clockwise triangles
/// (seen from outside, so (b − a) × (c − a) points out of the body).
struct Mesh {
  std::vector<Vec3> vertices;
  std::vector<std::array<int, 3>> triangles;
};

/// One area element of a body (body frame).
struct Element {
  Vec3 center = Vec3::Zero();  ///< centroid of the triangle [m]
  Vec3 normal = Vec3::UnitZ(); ///< outward unit normal
  double area_m2 = 0.0;
};

/// A rigid body's surface and its elements (elements[i] is triangle i).
struct Body {
  std::string name;               ///< one line, e.g. "box 0.05 x 0.03 x 0.01 m, h = 2 mm"
  Mesh mesh;
  std::vector<Element> elements;
  double TotalArea() const;
  /// Axis-aligned bounds of the vertices (body frame).
  Vec3 MinCorner() const;
  Vec3 MaxCorner() const;
};

/// Elements from a mesh; throws grft::Error naming `source` and the triangle
/// (1-based) for a vertex index out of range, a non-finite vertex, or a
/// triangle of zero area (relative to the mesh's size: area < 1e-12 × the
/// squared diagonal of the vertices' bounding box), and for a mesh without
/// triangles. Does not check closedness (CheckClosedManifold does).
Body BodyFromMesh(Mesh mesh, std::string name, const std::string& source = "mesh");

/// Throws grft::Error (naming `source`, the number of offending edges and
/// the first one's vertex positions) unless every edge is shared by exactly
/// two triangles that traverse it in opposite directions (closed, manifold,
/// consistently oriented), and the enclosed volume is positive (normals out).
void CheckClosedManifold(const Mesh& mesh, const std::string& source);

/// Signed enclosed volume (divergence theorem); > 0 for outward normals.
/// Meaningful for a closed surface (for an open one it depends on the
/// reference point, here the centre of the bounding box).
double EnclosedVolume(const Mesh& mesh);

/// Splits triangles (longest edge first, conformingly) until no edge is
/// longer than h. Keeps a closed manifold closed. Edges no longer than h are
/// never split, so a mesh already fine enough is returned unchanged. Throws
/// grft::Error for h not positive and finite, a bad vertex index, or a result
/// of more than 5e6 triangles.
Mesh RefineMesh(const Mesh& mesh, double h);

// ---- Primitives (every size in m, h the largest element edge) ----------

/// The primitives below by name (`grft rft3d --body`).
enum class BodyKind { PLATE, BOX, CYLINDER, SPHERE, C_LEG, WHEEL };
inline constexpr EnumTable<BodyKind, 6> kBodyKindNames{{{{BodyKind::PLATE, "plate"},
                                                         {BodyKind::BOX, "box"},
                                                         {BodyKind::CYLINDER, "cylinder"},
                                                         {BodyKind::SPHERE, "sphere"},
                                                         {BodyKind::C_LEG, "c-leg"},
                                                         {BodyKind::WHEEL, "wheel"}}}};
constexpr const auto& EnumNames(BodyKind) { return kBodyKindNames; }
// Each throws grft::Error naming the function and the argument for a size or
// h that is not positive and finite (or outside its stated range), and for a
// body of more than 5e6 triangles (h too small for the size).

/// Rectangular plate: length lx along x, width wy along y, thickness tz
/// along z (a thin closed box centred on the origin; its two large faces look
/// along ±z).
Body MakePlate(double lx, double wy, double tz, double h);
/// Box lx × ly × lz centred on the origin.
Body MakeBox(double lx, double ly, double lz, double h);
/// Circular cylinder of radius r, axis along y, length ly, with flat caps,
/// centred on the origin. The circle has a vertex at angle 0 (on +x) and a
/// multiple of 4 vertices, so ±x and ±z are vertices: N = 4 max(2,
/// ceil(2π r / (4 h))) vertices, all on the circle.
Body MakeCylinder(double r, double ly, double h);
/// Sphere of radius r centred on the origin (latitude-longitude mesh whose
/// equator z = 0 is a ring of vertices, with a vertex at each pole ±z):
/// n = max(2, ceil(π r / (2 h))), 2n latitude bands, 4n longitudes (so ±x,
/// ±y are vertices); each quad between two rings is split into four
/// triangles about its centre, the mean of its four corners (inside the
/// sphere by O(h²); projected centres would make the facets next to the
/// equator exactly vertical). The ring and pole vertices lie on the sphere.
Body MakeSphere(double r, double h);
/// C-shaped leg (the RHex / Li 2013 leg): an arc of a circle of centreline
/// radius r in the x-z plane, radial thickness t, width wy along y, spanning
/// arc_deg degrees. The hip (the rotation axis of LegRotation) is the
/// origin, at one end of the arc. Exact parametrisation: the circle's centre
/// is (0, 0, −r); the point at radius ρ (r − t/2 <= ρ <= r + t/2) and arc
/// angle s (0 <= s <= arc_deg) is (ρ sin s, y, −r + ρ cos s). So the
/// centreline leaves the hip (s = 0, the top of the circle) horizontally
/// toward +x and curves down: s = 90° is (r, 0, −r), s = 180° is (0, 0, −2r)
/// (the lowest point). The end face at the hip is the segment x = 0,
/// −t/2 <= z <= t/2. Requires 0 < t < 2r and 0 < arc_deg < 360; the arc
/// gets max(ceil((r + t/2) arc / h), ceil(arc / 45°)) cells, the thickness
/// ceil(t / h).
Body MakeCLeg(double r, double t, double wy, double arc_deg, double h);
/// Wheel of radius r (rim, without grousers), width wy along y (the axle),
/// centred on the origin, with `grousers` equally spaced radial blades of
/// height gh above the rim and thickness gt (0 grousers: a plain cylinder,
/// gh and gt ignored). One closed surface: the profile (circle with
/// rectangular bumps) extruded along y. Blade i (0-based) is centred on the
/// ray at angle φ_i = 360° i / grousers from +x toward +z; its sides are
/// parallel to that ray at ±gt/2, rising from the rim circle to the flat top
/// at distance r + gh from the axle along the ray. Requires 0 <= grousers <=
/// 1000 and, with grousers, gh > 0, 0 < gt < r and (for 2 or more) gt <
/// 2 r sin(180° / grousers), so neighbouring blades leave rim between them.
Body MakeWheel(double r, double wy, int grousers, double gh, double gt, double h);

/// Writes the mesh as ASCII STL (for tests and for looking at a body):
/// shortest round-trip decimal coordinates, facet normals from the vertex
/// order; newlines in solid_name become spaces.
std::string ToStlAscii(const Mesh& mesh, const std::string& solid_name);

}  // namespace grft::rft3d
