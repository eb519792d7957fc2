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
// primitive's minimum, e.g. 8 around a circle). Halving h multiplies the
// element count by about 4; the integrals of rft3d.hpp converge at second
// order in h (tests/rft3d).
#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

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
/// triangle of zero area (relative to the mesh's size).
Body BodyFromMesh(Mesh mesh, std::string name, const std::string& source = "mesh");

/// Throws grft::Error (naming `source`, the number of offending edges and
/// the first one's vertex positions) unless every edge is shared by exactly
/// two triangles that traverse it in opposite directions (closed, manifold,
/// consistently oriented), and the enclosed volume is positive (normals out).
void CheckClosedManifold(const Mesh& mesh, const std::string& source);

/// Signed enclosed volume (divergence theorem); > 0 for outward normals.
double EnclosedVolume(const Mesh& mesh);

/// Splits triangles (longest edge first, conformingly) until no edge is
/// longer than h. Keeps a closed manifold closed.
Mesh RefineMesh(const Mesh& mesh, double h);

// ---- Primitives (every size in m, h the largest element edge) ----------

/// Rectangular plate: length lx along x, width wy along y, thickness tz
/// along z (a thin closed box; its two large faces look along ±z).
Body MakePlate(double lx, double wy, double tz, double h);
/// Box lx × ly × lz centred on the origin.
Body MakeBox(double lx, double ly, double lz, double h);
/// Circular cylinder of radius r, axis along y, length ly, with flat caps,
/// centred on the origin. The circle has a vertex at angle 0 (on +x) and a
/// multiple of 4 vertices, so ±x and ±z are vertices.
Body MakeCylinder(double r, double ly, double h);
/// Sphere of radius r centred on the origin (latitude-longitude mesh whose
/// equator z = 0 is a ring of vertices).
Body MakeSphere(double r, double h);
/// C-shaped leg (the RHex / Li 2013 leg): an arc of a circle of centreline
/// radius r in the x-z plane, radial thickness t, width wy along y, spanning
/// arc_deg degrees. The hip (the rotation axis of LegRotation) is the
/// origin, at one end of the arc; the arc starts there going down (−z) and
/// bows toward +x: centreline points r (sin θ, 0, −1 + cos θ)... see the
/// implementation comment for the exact parametrisation.
Body MakeCLeg(double r, double t, double wy, double arc_deg, double h);
/// Wheel of radius r (rim, without grousers), width wy along y (the axle),
/// centred on the origin, with `grousers` equally spaced radial blades of
/// height gh above the rim and thickness gt (0 grousers: a plain cylinder).
/// One closed surface: the profile (circle with rectangular bumps) extruded
/// along y.
Body MakeWheel(double r, double wy, int grousers, double gh, double gt, double h);

/// Writes the mesh as ASCII STL (for tests and for looking at a body).
std::string ToStlAscii(const Mesh& mesh, const std::string& solid_name);

}  // namespace grft::rft3d
