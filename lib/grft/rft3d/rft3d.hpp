// The 3D granular RFT: net force and torque on a rigid body moving through
// a granular medium with a flat free surface, as the sum of independent
// plate elements (Li, Zhang & Goldman 2013; the 3D decomposition of Treers,
// Cao & Stuart, IEEE RA-L 6, 1394 (2021)).
//
// For every element (world-frame centroid c, outward normal n, area A):
//  1. velocity v = V + ω × (c − p) (V, ω the body's twist, p its reference
//     point);
//  2. depth d = z_s − c_z below the free surface z = z_s; d <= 0: no force;
//  3. leading faces only: n·v > 1e-9 |v| (the trailing side of a body is in
//     its wake and feels nothing);
//  4. the characteristic plane P = span(e_h, e_z) with e_h the horizontal
//     direction of n (for a horizontal element, the horizontal direction of
//     v; for both vertical, +x). n lies in P, so the element is a plate of
//     Li's 2D law in P. The velocity's part in P, v_P, sets the frame
//     e_r = ±e_h with v_P·e_r >= 0 (Li's velocity has a non-negative
//     horizontal component) and the angles
//        β = atan(−n_r / n_z) ∈ [−π/2, π/2],   γ = atan2(−v_z, v_r) ∈ [−π/2, π/2]
//     with n_r = n·e_r, v_r = v_P·e_r (docs/rft3d.md, figure);
//  5. force F = A s (σ_r e_r + σ_z e_z), with σ from the element law at
//     (β, γ, d), and s the out-of-plane factor: |v_P| / |v| (default: the
//     velocity along P drives the element, the part across P slices
//     through the grains edgewise; a rod dragged at angle ψ to its axis
//     then feels a normal force ∝ sin ψ) or 1 (Treers et al. without their
//     velocity fits).
// The net force is ΣF, the torque Σ (c − p) × F about the reference point.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "grft/core/enum_table.hpp"
#include "grft/core/schema.hpp"
#include "grft/rft3d/body.hpp"
#include "grft/rft3d/law.hpp"

namespace grft::rft3d {

/// World = R · body + p.
struct Pose {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Vec3 position_m = Vec3::Zero();
  /// Rotation from roll, pitch, yaw [rad] about the world x, y, z axes,
  /// applied in that order (R = Rz(yaw) Ry(pitch) Rx(roll)).
  static Eigen::Matrix3d FromRollPitchYaw(double roll, double pitch, double yaw);
};

/// The body's velocity (of its reference point) and angular velocity, world frame.
struct Twist {
  Vec3 velocity_m_s = Vec3::Zero();
  Vec3 angular_velocity_rad_s = Vec3::Zero();
};

enum class OutOfPlane { SCALE, IGNORE };
inline constexpr EnumTable<OutOfPlane, 2> kOutOfPlaneNames{
    {{{OutOfPlane::SCALE, "scale"}, {OutOfPlane::IGNORE, "ignore"}}}};
constexpr const auto& EnumNames(OutOfPlane) { return kOutOfPlaneNames; }

struct EvaluateOptions {
  double surface_z_m = 0.0;           ///< the flat free surface z = z_s
  OutOfPlane out_of_plane = OutOfPlane::SCALE;
  bool keep_elements = false;         ///< fill ForceResult::elements

  template <class A>
  void Describe(A& a) {
    using schema::Doc;
    a.Visit("surface_z_m", surface_z_m, Doc("height of the flat free surface [m]").Range(-1e6, 1e6));
    a.Visit("out_of_plane", out_of_plane,
            Doc("velocity across an element's characteristic plane: scale the force by |v_P|/|v| or ignore it"));
    a.Visit("keep_elements", keep_elements, Doc("keep per-element detail"));
  }
};

/// Per-element detail (world frame), for VTK output and tests.
struct ElementForce {
  Vec3 center_m = Vec3::Zero();
  Vec3 normal = Vec3::Zero();
  Vec3 velocity_m_s = Vec3::Zero();
  double depth_m = 0.0;
  bool active = false;                ///< submerged and leading
  double beta_rad = 0.0, gamma_rad = 0.0;  ///< when active
  Vec3 force_N = Vec3::Zero();
};

struct ForceResult {
  Vec3 force_N = Vec3::Zero();
  Vec3 torque_N_m = Vec3::Zero();     ///< about the pose's reference point
  int active_elements = 0;
  double active_area_m2 = 0.0;        ///< leading and submerged
  double submerged_area_m2 = 0.0;
  std::vector<ElementForce> elements; ///< with keep_elements
};

/// Throws grft::Error for a non-finite pose or twist, or an invalid law
/// (elements the law cannot handle name the law's reason).
ForceResult EvaluateForces(const Body& body, const ElementLaw& law, const Pose& pose,
                           const Twist& twist, const EvaluateOptions& options = {});

/// The same sum with a specialised inner loop for the Li law (no virtual
/// call per element); bit-identical to EvaluateForces with LiElementLaw.
ForceResult EvaluateForcesLi(const Body& body, const LiSeries& law, const Pose& pose,
                             const Twist& twist, const EvaluateOptions& options = {});

/// Legacy-VTK polydata (ASCII) of the body at its pose with cell data:
/// stress vector [Pa], depth [m], active flag, β and γ [deg].
std::string ToVtk(const Body& body, const Pose& pose, const ForceResult& with_elements,
                  const std::string& title);

}  // namespace grft::rft3d
