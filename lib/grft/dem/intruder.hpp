// Rigid intruders for the DEM (issue 8; thesis Sec. 2.3.1, 3.2.3, 4.2-4.4):
// rods, cylinders, spheres, thin plates and convex prisms described by an
// exact signed distance, so that one contact routine (Eq. 29 with the
// particle–intruder friction) serves them all, with per-face force
// accounting.
//
// Body frame. Every elongated shape is a 2-D cross-section in the body
// (x, z) plane extruded along the body y axis over [−half_length, +half_length]:
//
//   BOX       rectangle |x| ≤ hx, |z| ≤ hz  (a square-section rod: hx = hz)
//   CYLINDER  circle of radius r                (axis = body y)
//   PLATE     thin rectangle: thickness 2·hx along x, width 2·hz along z
//   PRISM     any convex polygon, counter-clockwise in (x, z), e.g. a
//             half-cylinder (many-sided half disc) or a wedge head (Fig. 48)
//   SPHERE    radius r about the origin (no extrusion)
//
// The signed distance of an extruded convex section C × [−L, L] from a point
// (q, y) is exact: with d₂ the 2-D signed distance of q from C and
// d_y = |y| − L, outside it is |(max(d₂,0), max(d_y,0))|, inside
// max(d₂, d_y) (< 0); the contact normal is the gradient. A sphere of radius
// a at that point overlaps the body by δ = a − distance (> 0 in contact; a
// centre inside the body gives δ > a, which the engine's overlap guard
// reports).
//
// Faces. Every contact is assigned to exactly one face, the one whose
// supporting plane (or surface) is nearest the sphere centre (at an edge or
// vertex: the face with the largest plane distance), so the per-face forces
// sum to the total force on the body:
//
//   BOX, PLATE  0 "x+", 1 "x-", 2 "z+", 3 "z-", 4 "cap-" (y = −L), 5 "cap+"
//               groups: BOX → "side" (0-3) and "cap" (4-5);
//                       PLATE → 0 "front", 1 "back", 2-5 "edge"
//   CYLINDER    0 "side", 1 "cap-", 2 "cap+"; groups "side", "cap"
//   PRISM       0..n−1 "side<i>" (edge i from vertex i to i+1), n "cap-",
//               n+1 "cap+"; groups "side", "cap"
//   SPHERE      0 "surface"; group "surface"
//
// Pose. The body frame's origin and its three orthonormal axes in the lab.
// FromYawPitch builds the poses the experiments need: a rod at angle ψ to its
// direction of motion (lab +x) is yawed about the lab z axis so that the body
// y axis makes angle ψ with +x; a plate at angle α is pitched about the lab y
// axis (docs/dem.md, "Intruders", states the α convention of Fig. 44).
//
// Motion (translation only; orientation stays fixed, as in all of the
// thesis's drag experiments):
//   FIXED       does not move;
//   PRESCRIBED  x(t) = x₀ + v·τ + A sin(2π f τ), τ = max(t − t_start, 0),
//               so constant velocity (A = 0), sinusoidal oscillation (v = 0),
//               or both; the surface velocity is the exact derivative;
//   FREE        translation under the granular force and gravity with the
//               body's mass, integrated by velocity Verlet in step with the
//               particles (half kick with the old force and drift in
//               AdvanceTo, closing half kick in ReceiveForces). Rotation is
//               not integrated (a documented restriction: the impact of
//               Fig. 21 is axisymmetric).
#pragma once

#include <string>
#include <vector>

#include "grft/core/enum_table.hpp"
#include "grft/core/units.hpp"
#include "grft/dem/contact.hpp"
#include "grft/dem/system.hpp"
#include "grft/dem/vec3.hpp"

namespace grft::dem {

enum class ShapeKind { BOX, CYLINDER, PLATE, PRISM, SPHERE };
inline constexpr EnumTable<ShapeKind, 5> kShapeKindNames{{{{ShapeKind::BOX, "box"},
                                                           {ShapeKind::CYLINDER, "cylinder"},
                                                           {ShapeKind::PLATE, "plate"},
                                                           {ShapeKind::PRISM, "prism"},
                                                           {ShapeKind::SPHERE, "sphere"}}}};
constexpr const auto& EnumNames(ShapeKind) { return kShapeKindNames; }
/// EnumName(k) as a std::string (kept for the LAMMPS deck writer's messages).
inline std::string ShapeKindToString(ShapeKind k) { return std::string(EnumName(k)); }

/// A 2-D point of a prism's cross-section in the body (x, z) plane.
struct Vec2 {
  double x = 0.0, z = 0.0;
};

struct Shape {
  ShapeKind kind = ShapeKind::BOX;
  double hx_m = 0.0;           ///< BOX, PLATE: half size along body x
  double hz_m = 0.0;           ///< BOX, PLATE: half size along body z
  double radius_m = 0.0;       ///< CYLINDER, SPHERE
  double half_length_m = 0.0;  ///< extrusion half length along body y (not SPHERE)
  std::vector<Vec2> polygon;   ///< PRISM: convex, counter-clockwise, >= 3 vertices
  bool IsValid(std::string* error) const;

  static Shape Box(double hx, double half_length, double hz);
  static Shape Cylinder(double radius, double half_length);
  static Shape Plate(double half_thickness, double half_length, double half_width);
  static Shape Prism(std::vector<Vec2> polygon, double half_length);
  static Shape Sphere(double radius);
  /// A half-cylinder of radius r, flat side at z = 0 facing −z (flat side
  /// down, Fig. 42), as a prism of `segments` edges on the arc plus the flat.
  static Shape HalfCylinder(double radius, double half_length, int segments = 48);

  int FaceCount() const;
  std::vector<std::string> FaceNames() const;
  /// Group of each face ("side", "cap", "front", "back", "edge", "surface").
  std::vector<std::string> FaceGroups() const;
  /// Area of each face [m²] (for stresses σ = F_n / A).
  std::vector<double> FaceAreas() const;
  /// Outward unit normal of face `face` in the body frame, where it is
  /// constant (planar faces); {0,0,0} for curved faces.
  Vec3 FaceNormal(int face) const;
  double Volume() const;
  /// Axis-aligned bounds in the body frame.
  void BodyBounds(Vec3* lo, Vec3* hi) const;
};

/// Signed distance of body-frame point p from the shape, with the outward
/// unit normal (gradient) and the face label of the nearest face.
double SignedDistance(const Shape& s, Vec3 p, Vec3* normal, int* face);

struct Pose {
  Vec3 origin;            ///< lab position of the body origin [m]
  Vec3 ex{1, 0, 0};       ///< body axes in the lab (orthonormal, right-handed)
  Vec3 ey{0, 1, 0};
  Vec3 ez{0, 0, 1};
  /// Yaw about lab z by yaw_rad, then pitch about the (yawed) body y by pitch_rad.
  static Pose FromYawPitch(Vec3 origin, double yaw_rad, double pitch_rad);
  Vec3 ToLab(Vec3 body_point) const;    ///< origin + R·p
  Vec3 ToBody(Vec3 lab_point) const;    ///< Rᵀ (p − origin)
  Vec3 DirToLab(Vec3 body_dir) const;
  Vec3 DirToBody(Vec3 lab_dir) const;
};

struct Motion {
  enum class Kind { FIXED, PRESCRIBED, FREE };
  Kind kind = Kind::FIXED;
  Vec3 velocity_m_s;         ///< PRESCRIBED: constant part
  Vec3 amplitude_m;          ///< PRESCRIBED: oscillation amplitude
  double frequency_Hz = 0.0; ///< PRESCRIBED: oscillation frequency
  double start_time_s = 0.0; ///< PRESCRIBED: motion begins here
  double mass_kg = 0.0;      ///< FREE
  Vec3 initial_velocity_m_s; ///< FREE
  Vec3 gravity_m_s2{0, 0, -kStandardGravity};  ///< FREE
  bool IsValid(std::string* error) const;
};
inline constexpr EnumTable<Motion::Kind, 3> kMotionKindNames{{{{Motion::Kind::FIXED, "fixed"},
                                                               {Motion::Kind::PRESCRIBED, "prescribed"},
                                                               {Motion::Kind::FREE, "free"}}}};
constexpr const auto& EnumNames(Motion::Kind) { return kMotionKindNames; }

/// A rigid intruder: shape + pose + motion + contact parameters. Records the
/// force on the body per face at every step (the reaction of the Eq. 29
/// contact forces on the particles, so Newton's third law holds exactly).
class RigidIntruder : public Intruder {
 public:
  /// Throws grft::Error for an invalid shape, motion or parameters.
  RigidIntruder(Shape shape, Pose pose, Motion motion, ContactParams params,
                std::string name = "intruder");

  // Intruder interface (system.hpp)
  void Bounds(Vec3* lo, Vec3* hi) const override;
  bool Query(Vec3 centre, double radius, SurfaceContact* out) const override;
  ContactParams Params() const override { return params_; }
  int FaceCount() const override { return shape_.FaceCount(); }
  void ReceiveForces(const std::vector<Vec3>& force_per_face_N, long contacts) override;
  void AdvanceTo(double time_s) override;

  const Shape& shape() const { return shape_; }
  const Pose& pose() const { return pose_; }
  const Motion& motion() const { return motion_; }
  const std::string& name() const { return name_; }
  /// Lab velocity of the body at the current time.
  Vec3 velocity() const { return velocity_; }
  double time() const { return time_; }
  /// Force on the body per face at the last force evaluation [N] (lab frame).
  const std::vector<Vec3>& face_forces() const { return face_forces_; }
  Vec3 total_force() const;
  /// Sum of face_forces() over the faces of one group ("side", "cap", ...).
  Vec3 GroupForce(const std::string& group) const;
  /// Number of particle contacts at the last force evaluation.
  long contacts() const { return contacts_; }

  /// Replaces the state (for restarts and for tests).
  void SetState(const Pose& pose, Vec3 velocity, double time_s);

 private:
  void UpdateBounds();
  Shape shape_;
  Pose pose0_, pose_;
  Motion motion_;
  ContactParams params_;
  std::string name_;
  Vec3 velocity_;
  double time_ = 0.0;
  std::vector<Vec3> face_forces_;
  long contacts_ = 0;
  bool pending_kick_ = false;  // FREE: closing half kick due in ReceiveForces
  double pending_dt_ = 0.0;
  Vec3 lo_, hi_;
  std::vector<std::string> groups_;
};

/// Removes the particles whose spheres overlap the body (signed distance <
/// radius + margin), returning how many were removed. Used to insert an
/// intruder into a settled bed: remove, then build a new Simulation from the
/// remaining particles, AddIntruder, and RecomputeForces() so the body holds
/// the force of its initial contacts (a FREE body kicks with it first).
long RemoveOverlappingParticles(const RigidIntruder& body, double margin_m, Particles* particles,
                                const std::vector<Species>& species);

}  // namespace grft::dem
