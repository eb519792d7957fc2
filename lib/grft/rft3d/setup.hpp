// Building the body and the medium of a 3D RFT computation from what a user
// gives (a primitive's kind and sizes or a mesh file; a 3D RFT set, Li's
// generic shape scaled by ζ or the thesis's plate stresses), and the fit of
// an α map with the record a fitted set carries: the logic shared by `grft
// rft3d` and the Python module (grft.rft3d_force, grft.rft3d_fit), so both
// build the same bodies and laws with the same checks and messages (which
// name the command's flags, --length-m; the keywords are the same names
// with underscores).
#pragma once

#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "grft/core/record.hpp"
#include "grft/core/schema.hpp"
#include "grft/core/table.hpp"
#include "grft/lift/plate_law.hpp"
#include "grft/rft3d/alpha_fit.hpp"
#include "grft/rft3d/body.hpp"
#include "grft/rft3d/law.hpp"
#include "grft/rft3d/motion.hpp"
#include "grft/rft3d/rft3d.hpp"

namespace grft::rft3d {

/// The body: a primitive (`body`, a BodyKind name, with the sizes it takes)
/// or a closed mesh file. NaN: not given (each kind requires the sizes it
/// uses and refuses the others).
struct BodySpec {
  std::string body;
  std::string mesh;
  double mesh_scale = 1.0;
  double length_m = std::numeric_limits<double>::quiet_NaN();
  double width_m = std::numeric_limits<double>::quiet_NaN();
  double height_m = std::numeric_limits<double>::quiet_NaN();
  double thickness_m = std::numeric_limits<double>::quiet_NaN();
  double radius_m = std::numeric_limits<double>::quiet_NaN();
  double arc_deg = std::numeric_limits<double>::quiet_NaN();  ///< c-leg only (default 180)
  int grousers = 0;                                           ///< wheel only
  double grouser_height_m = std::numeric_limits<double>::quiet_NaN();
  double grouser_thickness_m = std::numeric_limits<double>::quiet_NaN();
  double element_size_m = std::numeric_limits<double>::quiet_NaN();

  template <class A>
  void Describe(A& a) {
    using schema::Doc;
    static const std::string kind_doc = "primitive: " + EnumAllowed<BodyKind>();
    constexpr double lo = 1e-6, hi = 100;
    a.Visit("body", body, Doc(kind_doc));
    a.Visit("mesh", mesh, Doc("closed triangle mesh (.stl or .obj) instead of --body"));
    a.Visit("mesh_scale", mesh_scale, Doc("factor from the mesh's unit to m (1e-3 for mm)").Range(1e-12, 1e12));
    a.Visit("length_m", length_m,
            Doc("plate/box: extent along x; cylinder: length along y [m]").Range(lo, hi).DefaultDoc("none"));
    a.Visit("width_m", width_m, Doc("plate/box: extent along y; c-leg, wheel: width along y [m]")
                                    .Range(lo, hi)
                                    .DefaultDoc("none"));
    a.Visit("height_m", height_m, Doc("box: extent along z [m]").Range(lo, hi).DefaultDoc("none"));
    a.Visit("thickness_m", thickness_m,
            Doc("plate: thickness along z; c-leg: radial thickness [m]").Range(lo, hi).DefaultDoc("none"));
    a.Visit("radius_m", radius_m,
            Doc("cylinder, sphere, wheel rim, c-leg centreline radius [m]").Range(lo, hi).DefaultDoc("none"));
    a.Visit("arc_deg", arc_deg, Doc("c-leg: arc spanned [deg]").Range(0, 360).DefaultDoc("180"));
    a.Visit("grousers", grousers, Doc("wheel: number of radial blades").Range(0, 1000));
    a.Visit("grouser_height_m", grouser_height_m,
            Doc("wheel: blade height above the rim [m]").Range(lo, hi).DefaultDoc("none"));
    a.Visit("grouser_thickness_m", grouser_thickness_m,
            Doc("wheel: blade thickness [m]").Range(lo, hi).DefaultDoc("none"));
    a.Visit("element_size_m", element_size_m,
            Doc("largest element edge h [m]").Range(lo, hi).DefaultDoc("1/20 of the body's largest size"));
  }
};

struct BodySetup {
  Body body;
  /// kind and the sizes used (mesh: file, scale_to_m), then name, elements
  /// and area_m2.
  Record info;
};

/// @throws grft::Error naming the flag (--length-m is required for a
/// plate, --height-m does not apply to --body plate, ...).
BodySetup MakeBody(const BodySpec& spec);

/// The medium: at most one of a 3D RFT set, Li's generic shape scaled by ζ
/// (the default, ζ = 1e6 N/m³) or the thesis's plate stresses.
struct MediumSpec {
  std::string medium;
  double zeta_N_m3 = std::numeric_limits<double>::quiet_NaN();
  std::string plate_stress;
  double table_depth_m = std::numeric_limits<double>::quiet_NaN();

  template <class A>
  void Describe(A& a) {
    using schema::Doc;
    a.Visit("medium", medium, Doc("3D RFT parameter set (TOML, model li2013), e.g. from grft rft3d fit"));
    a.Visit("zeta_N_m3", zeta_N_m3,
            Doc("Li's generic shape scaled by zeta [N/m^3]").Range(1e-9, 1e15).DefaultDoc("1e6 when no medium is given"));
    a.Visit("plate_stress", plate_stress,
            Doc("the thesis's plate stresses (table of grft lift/dem; horizontal motion only)"));
    a.Visit("table_depth_m", table_depth_m,
            Doc("depth at which --plate-stress was measured [m]").Range(1e-9, 1000).DefaultDoc("the table's depth_m"));
  }
};

struct MediumSetup {
  std::shared_ptr<const ElementLaw> law;
  EvaluateOptions options;
  /// kind (li2013, plate-stress, li2013-generic) with its file, name, ζ,
  /// terms or reference depth; then law, surface_z_m, out_of_plane.
  Record info;
};

/// @throws grft::Error for two media, --table-depth-m without
/// --plate-stress, a plate table without a depth, or a bad file.
MediumSetup MakeMedium(const MediumSpec& spec, const EvaluateOptions& evaluate);

/// EvaluateForces, refusing a body entirely above the free surface (no
/// submerged area: a pose given wrong, not a zero force).
ForceResult EvaluateSubmergedForces(const Body& body, const ElementLaw& law, const Pose& pose,
                                    const Twist& twist, const EvaluateOptions& options);

// ---- trajectories (grft rft3d wheel | leg | intrude) ----------------------

/// The motions with the command's numbers of steps (360 per wheel
/// revolution, 181 leg angles, 101 intrusion samples).
WheelRolling DefaultWheelRolling();
LegRotation DefaultLegRotation();
LinearIntrusion DefaultLinearIntrusion();

/// What a rolling wheel needs besides WheelRolling's slip, speed and steps:
/// exactly one of the rim's sinkage below the surface or the load it
/// carries (its sinkage then solved, averaged over `phases` rotation angles
/// per grouser pitch); duration NaN: one revolution.
struct WheelInputs {
  double sinkage_m = std::numeric_limits<double>::quiet_NaN();
  double load_N = std::numeric_limits<double>::quiet_NaN();
  double duration_s = std::numeric_limits<double>::quiet_NaN();
  int phases = 16;
};

/// The checks made before a body is built: a body, its rim radius, and
/// exactly one of sinkage and load. @throws grft::Error naming the flag.
void CheckWheelInputs(const BodySpec& body, const WheelInputs& in);

struct TrajectoryRun {
  Trajectory trajectory;
  /// wheel: load_N (with a load), sinkage_m, sinkage_converged, slip,
  /// angular_speed_rad_s, forward_speed_m_s, axle_z_m, drawbar_pull_N,
  /// driving_torque_N_m.
  Record info;
  WheelRolling wheel;  ///< the wheel as rolled (radius, duration, axle height resolved)
};

/// The wheel rolling (radius from the body spec), its axle at the given
/// sinkage or at the one carrying the load. @throws grft::Error for invalid
/// motion, and (RequireSubmerged) for a wheel never in the grains.
TrajectoryRun RollWheel(const BodySetup& body, const MediumSetup& medium, const BodySpec& spec, WheelRolling wheel,
                        const WheelInputs& in);

/// The direction of a linear intrusion: (cos γ, 0, −sin γ) from γ in
/// [−180°, 180°] (NaN: not given), or `direction` normalised (nullptr: not
/// given; `direction_text` names it in errors). @throws grft::Error unless
/// exactly one is given, or for a zero direction.
Vec3 IntrusionDirection(double gamma_deg, const Vec3* direction, const std::string& direction_text);

/// Refuses a trajectory during which the body is never below the surface.
void RequireSubmerged(const Trajectory& t, const EvaluateOptions& options);

/// The fit of `grft rft3d fit`: Li's form with `options`, the generic shape
/// scaled (same covariance scaling) for comparison, and the set to write
/// with its provenance (the fit, the table's medium/scene metadata, the
/// command, the generic fit's ζ and χ²).
struct AlphaMapFit {
  std::vector<AlphaSample> samples;
  std::vector<double> beta_deg, gamma_deg;  ///< the table's angle columns, per sample
  AlphaFitResult fit;
  AlphaFitResult generic;
  Rft3dSet set;
};

/// `table_name` names the table in the provenance ("grft rft3d fit (Ceres)
/// of Li 2013's Fourier form to NAME"); `command` is recorded as
/// fit_command. @throws grft::Error as AlphaSamplesFromTable and FitAlpha.
AlphaMapFit FitAlphaMap(const Table& table, const AlphaFitOptions& options, const std::string& table_name,
                        const std::string& set_name, const std::string& command);

}  // namespace grft::rft3d
