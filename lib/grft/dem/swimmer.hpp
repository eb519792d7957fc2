// An articulated, shape-changing swimmer in the DEM (issue 15; thesis Ch. III,
// Sec. 3.3): a chain of rigid cuboid segments joined at actuated joints whose
// angles are prescribed, while the chain's planar rigid motion (x, y, yaw) is
// free and follows from the grains' forces and torques with the segments'
// masses and inertias — the thesis's Working Model coupling (Sec. 3.3: "At
// every time step, the net force on each segment was calculated in the DEM
// and transferred to Working Model, then Working Model calculated the
// position and the velocity of each segment"). Roll and pitch are held, as in
// the thesis; vertical motion is held by default and can be freed.
//
// Body. Segments are numbered from the head (0) to the tail; segment m has
// length ℓ_m (along the body axis), width w_m (lateral), height h_m and mass
// m_m, and is an exact signed-distance box (intruder.hpp, Shape::Box) whose
// body y axis is the segment's unit tangent t̂_m (pointing toward the head),
// body z the lab vertical and body x = t̂_m × ẑ (the segment's right side).
// Its faces keep the box labels, numbered 6m + f: f = 0 "x+" (right), 1 "x-"
// (left), 2 "z+" (top), 3 "z-" (bottom), 4 "cap-" (tail-facing end), 5 "cap+"
// (head-facing end), so every segment's force is available and the faces sum
// to the total. A grain touches the segment nearest to it (the union of the
// boxes, whose signed distance outside is the minimum over the segments).
// Adjacent boxes share their joint on the axis; on the inside of a bend they
// overlap, on the outside they leave a wedge of depth ≈ w β/2 (0.8 mm for the
// sandfish at β = 0.1 rad, far below a 3 mm grain). The thesis: "Interaction
// between segments due to overlap was not considered."
//
// Kinematics. The link angles θ_m(t) of the chain in its shape frame S (and
// their rates) come from the same code as grft's time-resolved RFT
// (kinematics/body_shape.hpp, BodyShape::LinkAngles): Eq. 31 for the
// sandfish, Eq. 32 for the robot, so `grft swim` and the DEM compare like with
// like. τ = f (t − t_start); before t_start the shape is held at τ = 0.
//
// Motion (docs/dem-swimmer.md derives it). The state is the lab centre of
// mass X, its velocity V, the yaw φ of the shape frame S and the angular
// momentum L about the centre of mass. With ρ_m(t) the segment centres in S
// relative to the shape's own centre of mass,
//   I(t) = Σ m_m |ρ_m|² + Σ m_m (ℓ_m² + w_m²)/12,
//   S(t) = Σ m_m ρ_m × ρ̇_m + Σ I_m θ̇_m        (shape angular momentum),
//   M dV/dt = F (+ M g for the free components),  dL/dt = T_z about X,
//   dφ/dt = (L − S(t)) / I(t),
// integrated by velocity Verlet in step with the grains: AdvanceTo does the
// half kick with the last force and torque and the drift (X += dt V,
// φ += dt (L − S)/I at the step's midpoint), ReceiveForces the closing half
// kick (the pattern of the FREE RigidIntruder). Every segment surface point
// carries its true velocity, V + ω ẑ × (p − X) + R(φ) ρ̇_m + θ̇_m ẑ × (p − c_m),
// with ω = (L − S)/I: the rigid velocities at their half-step level (as the
// grains' velocities in the force pass), the shape and the lever arms at the
// new time.
#pragma once

#include <filesystem>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "grft/core/enum_table.hpp"
#include "grft/core/schema.hpp"
#include "grft/core/toml_util.hpp"
#include "grft/core/units.hpp"
#include "grft/dem/contact.hpp"
#include "grft/dem/intruder.hpp"
#include "grft/dem/system.hpp"
#include "grft/dem/vec3.hpp"
#include "grft/kinematics/body_shape.hpp"

namespace grft::dem {

/// One rigid cuboid of the chain.
struct SwimmerSegment {
  double length_m = 0.0;  ///< along the body axis
  double width_m = 0.0;   ///< lateral
  double height_m = 0.0;  ///< vertical
  double mass_kg = 0.0;
};

/// The body: segments from the head (0) to the tail. Plain data, so a body
/// read from a TOML table (lengths, widths, heights, masses) fills the same
/// struct as the presets.
struct SwimmerBody {
  std::string name = "swimmer";
  std::vector<SwimmerSegment> segments;

  /// At least 2 segments, every size and mass finite and > 0.
  bool IsValid(std::string* error) const;
  double Length() const;  ///< Σ ℓ_m
  double Mass() const;    ///< Σ m_m
};

/// The body presets by name, for files (SwimmerBodyTable).
enum class SwimmerPreset { CUSTOM, SANDFISH_TAPERED, SANDFISH_UNIFORM, ROBOT };
inline constexpr EnumTable<SwimmerPreset, 4> kSwimmerPresetNames{
    {{{SwimmerPreset::CUSTOM, "custom"},
      {SwimmerPreset::SANDFISH_TAPERED, "sandfish-tapered"},
      {SwimmerPreset::SANDFISH_UNIFORM, "sandfish-uniform"},
      {SwimmerPreset::ROBOT, "robot"}}}};
constexpr const auto& EnumNames(SwimmerPreset) { return kSwimmerPresetNames; }

/// A body as a TOML table: a preset by name, or (preset = "custom", the
/// default) one list per quantity, from the head to the tail, each with one
/// entry per segment or a single entry for all of them:
///   [body]
///   name = "my-body"
///   segments = 3            # optional when a list has one entry per segment
///   length_m = [0.01, 0.01, 0.012]
///   width_m = [0.016]
///   height_m = [0.016]
///   mass_kg = [0.001, 0.0012, 0.0009]
struct SwimmerBodyTable {
  SwimmerPreset preset = SwimmerPreset::CUSTOM;
  std::string name;
  int segments = 0;  ///< 0: the length of the longest list
  std::vector<double> length_m, width_m, height_m, mass_kg;
  template <class Archive>
  void Describe(Archive& a) {
    using schema::Doc;
    a.Visit("preset", preset, Doc("a preset body, or custom: the lists below"));
    a.Visit("name", name, Doc("the body's name (default: the preset's, or swimmer)"));
    a.Visit("segments", segments,
            Doc("custom: number of segments (0: the longest list's length)").Range(0, 100000));
    a.Visit("length_m", length_m, Doc("segment lengths, head to tail [m]").Range(1e-9, 100.0));
    a.Visit("width_m", width_m, Doc("segment widths [m]").Range(1e-9, 100.0));
    a.Visit("height_m", height_m, Doc("segment heights [m]").Range(1e-9, 100.0));
    a.Visit("mass_kg", mass_kg, Doc("segment masses [kg]").Range(1e-15, 1e6));
  }
};

/// The body of table `section` of `doc` (keys declared; the caller refuses
/// unknown keys once the whole file is read). Throws grft::Error naming the
/// file, line and key for lists of unequal lengths, a preset given lists,
/// fewer than 2 segments or a value out of range.
SwimmerBody SwimmerBodyFromToml(const TomlDoc& doc, std::string_view section);
/// A file holding one [body] table and nothing else.
SwimmerBody LoadSwimmerBody(const std::filesystem::path& path);

/// Table 5 / Sec. 3.3: the simulated sandfish's length (12 cm), mass (16 g)
/// and maximum width = height b (1.6 cm).
inline constexpr double kSandfishLength_m = 0.12;
inline constexpr double kSandfishMass_kg = 0.016;
inline constexpr double kSandfishWidth_m = 0.016;

/// Width of the tapered sandfish at arc position s from the snout tip (Sec.
/// 3.3: "The width varied uniformly from the snout tip to 1/6 bl, and from
/// 3/5 bl to the tail tip"): b s/(L/6) up to L/6, b up to 3L/5, then
/// b (L − s)/(2L/5) to zero at the tail tip.
double SandfishTaperWidth(double s_m, double length_m, double max_width_m);

/// The tapered sandfish (Sec. 3.3, Fig. 22C, Table 5): 50 equal-length
/// segments, each of the taper width at its midpoint and height b (no
/// taper in height, Sec. 3.3), mass in proportion to volume (uniform
/// density), total mass 16 g.
SwimmerBody SandfishTapered();
/// The flat-head sandfish (Sec. 3.3, Fig. 22D): 60 equal segments of
/// width = height = b, 16 g in all; the head is the flat end of segment 0.
SwimmerBody SandfishUniform();
/// The simulated robot (Sec. 3.3, Fig. 23): `elements` equal cuboids
/// (49), length L (0.48 m: 48 actuated 1 cm elements, as `grft swim`,
/// docs/validation.md §4), width = height = 1.6 cm (the thesis gives none;
/// grft's RFT keeps h = 1.6 cm), mass: the thesis gives none; the default
/// is the uniform sandfish's density (16 g / (12 cm × b²)), i.e. 64 g.
SwimmerBody RobotBody(int elements = 49, double length_m = 0.48, double width_m = 0.016,
                      double height_m = 0.016,
                      double mass_kg = std::numeric_limits<double>::quiet_NaN());

/// Eq. 31 kinematics (BodyKind::SEGMENTED_EQ31) for a body of equal
/// segments: one link per segment, L = body.Length().
kinematics::BodyShapeOptions SandfishKinematics(const SwimmerBody& body, double amplitude_ratio,
                                                double periods);
/// Eq. 32 kinematics (BodyKind::ROBOT_EQ32): one element per segment of the
/// body, N segments (N − 1 driven actuators, every 48/(N − 1)-th).
kinematics::BodyShapeOptions RobotKinematics(
    const SwimmerBody& body, int segments_N, double amplitude_ratio, double periods,
    double joint_amplitude_rad = std::numeric_limits<double>::quiet_NaN());

/// The prescribed link angles θ_m(t) [rad] of the chain in its shape frame
/// and their rates [rad/s], m = 0..links − 1.
class JointKinematics {
 public:
  using Function = std::function<void(double t_s, double* angle_rad, double* rate_rad_s)>;
  /// BodyShape::LinkAngles at τ = f (t − t_start) (held at τ = 0 before).
  /// @throws grft::Error for invalid options or frequency.
  static JointKinematics FromBodyShape(const kinematics::BodyShapeOptions& options,
                                       double frequency_Hz, double start_time_s = 0.0);
  /// Any prescription (tests, bodies of other shapes); all joints driven.
  static JointKinematics Custom(int links, Function f);
  /// All joints held at the given link angles (a rigid chain).
  static JointKinematics Frozen(std::vector<double> link_angles_rad);

  int links() const { return links_; }
  /// Joint j lies between link j and link j + 1 (j = 0..links − 2).
  bool joint_driven(int j) const { return driven_.at(static_cast<std::size_t>(j)) != 0; }
  void Evaluate(double t_s, double* angle_rad, double* rate_rad_s) const { f_(t_s, angle_rad, rate_rad_s); }
  /// The BodyShape behind FromBodyShape (null otherwise).
  const kinematics::BodyShape* shape() const { return shape_.get(); }
  double frequency_Hz() const { return frequency_; }
  /// When the prescribed motion starts (the rates jump there); 0 for Custom.
  double start_time_s() const { return start_time_; }

 private:
  int links_ = 0;
  Function f_;
  std::vector<char> driven_;
  std::shared_ptr<const kinematics::BodyShape> shape_;
  double frequency_ = 0.0;
  double start_time_ = 0.0;
};

/// Where the chain's axis crosses itself (two non-adjacent segments' axes
/// intersect) over one period of `kinematics` sampled at `samples`
/// instants (FromBodyShape kinematics only: the period is 1/f); false when
/// it never does. A sinusoid by Eq. 31 never does (its tangent angle stays
/// within ±π/2); the robot's serpenoid does at large amplitudes. Overlap of
/// the segments' boxes on the inside of a tight bend is not a crossing: the
/// thesis allowed it ("Interaction between segments due to overlap was not
/// considered", Sec. 3.3).
bool AxisCrossesItself(const SwimmerBody& body, const JointKinematics& kinematics, int samples,
                       double* tau_out, int* segment_a, int* segment_b);

struct SwimmerMotion {
  Vec3 initial_cm_m;          ///< lab position of the centre of mass at t = 0 (z: the axis height)
  double initial_yaw_rad = 0; ///< yaw φ of the shape frame (its x axis: the wave's axis, head forward)
  Vec3 initial_velocity_m_s;  ///< of the centre of mass (z ignored unless free_vertical)
  double initial_angular_momentum = 0;  ///< L about the centre of mass [kg m²/s]
  /// The body's clock at construction: the time of the Simulation it joins
  /// (Simulation::time(); a restored bed is not at t = 0, and the first
  /// AdvanceTo would otherwise integrate over the whole gap in one step).
  double initial_time_s = 0;
  bool free_vertical = false;  ///< false: z held (the vertical force is taken by the constraint)
  Vec3 gravity_m_s2{0, 0, -kStandardGravity};  ///< acts on the free translations
  bool IsValid(std::string* error) const;
};

/// The swimmer's dynamic state, for checkpoints: with it (and the grains'
/// checkpoint, io.hpp) a run continues bit for bit.
struct SwimmerState {
  double time_s = 0;
  Vec3 cm_m, velocity_m_s;
  double yaw_rad = 0, angular_momentum = 0;
  Vec3 force_N;          ///< total force at the last evaluation (the next half kick uses it)
  double torque_Nm = 0;  ///< its torque about the centre of mass
};

/// Loads at the joints by inverse dynamics (see ArticulatedSwimmer::JointLoads).
struct SwimmerJointLoads {
  std::vector<Vec3> force;     ///< J_j: in-plane force of segment j on segment j + 1 [N]
  std::vector<double> torque;  ///< τ_j: torque of segment j on segment j + 1 about z (the actuator's) [N m]
  std::vector<double> power;   ///< τ_j β̇_j, β_j = θ_{j+1} − θ_j: the actuator's power [W]
  /// What the recursion leaves past the tail (zero for a body whose motion
  /// obeys Newton–Euler): a check, to the finite-difference error.
  Vec3 tail_force_residual;
  double tail_torque_residual = 0;
};

/// The swimmer as one DEM intruder (system.hpp): Query finds the nearest
/// segment, the per-face forces come back 6 per segment, the torque about
/// the centre of mass from the contact points (Intruder::ReceiveContact).
class ArticulatedSwimmer : public Intruder {
 public:
  /// @throws grft::Error for an invalid body, motion or contact parameters,
  /// kinematics with another number of links than the body has segments, or
  /// joint angles that make the body's axis cross itself (AxisCrossesItself,
  /// 256 instants per period).
  ArticulatedSwimmer(SwimmerBody body, JointKinematics kinematics, SwimmerMotion motion,
                     ContactParams params);

  // Intruder interface (system.hpp)
  void Bounds(Vec3* lo, Vec3* hi) const override;
  bool Query(Vec3 centre, double radius, SurfaceContact* out) const override;
  ContactParams Params() const override { return params_; }
  int FaceCount() const override { return 6 * segment_count(); }
  void ReceiveForces(const std::vector<Vec3>& force_per_face_N, long contacts) override;
  void ReceiveContact(const SurfaceContact& contact, Vec3 force_on_body_N) override;
  void AdvanceTo(double time_s) override;

  const SwimmerBody& body() const { return body_; }
  const JointKinematics& kinematics() const { return kin_; }
  int segment_count() const { return static_cast<int>(body_.segments.size()); }
  double time() const { return time_; }
  double mass() const { return mass_; }

  // --- state ---
  Vec3 cm() const { return cm_; }              ///< X [m]
  Vec3 velocity() const { return velocity_; }  ///< V [m/s] (half-step level between AdvanceTo and ReceiveForces)
  double yaw() const { return yaw_; }          ///< φ of the shape frame [rad]
  double angular_momentum() const { return ang_mom_; }  ///< L about X [kg m²/s]
  double angular_velocity() const { return omega_; }    ///< ω = (L − S)/I [rad/s]
  /// I(t) about the centre of mass [kg m²] and the shape angular momentum S(t).
  double inertia() const { return inertia_; }
  double shape_angular_momentum() const { return shape_mom_; }

  /// Lab pose of segment m (origin: its centre; ey: its tangent; ez: up).
  const Pose& segment_pose(int m) const { return poses_.at(static_cast<std::size_t>(m)); }
  const Shape& segment_shape(int m) const { return shapes_.at(static_cast<std::size_t>(m)); }
  /// Lab yaw of segment m, φ + θ_m [rad], and its rate [rad/s].
  double segment_yaw(int m) const { return yaw_ + now_.angle.at(static_cast<std::size_t>(m)); }
  double segment_yaw_rate(int m) const { return omega_ + now_.rate.at(static_cast<std::size_t>(m)); }
  /// Velocity of the material point of segment m now at lab point p.
  Vec3 PointVelocity(int m, Vec3 p) const;
  /// Signed distance of a lab point from the body (minimum over the
  /// segments), the nearest segment and its face.
  double Distance(Vec3 p, int* segment, Vec3* normal, int* face) const;

  // --- forces at the last evaluation (lab frame) ---
  const std::vector<Vec3>& face_forces() const { return face_forces_; }
  /// Σ of the 6 faces of each segment.
  const std::vector<Vec3>& segment_forces() const { return segment_forces_; }
  Vec3 total_force() const { return total_force_; }
  double torque_z() const { return torque_z_; }  ///< about X [N m]
  /// Torque of the grains on each segment about its own centre, z [N m].
  const std::vector<double>& segment_torques() const { return segment_torques_; }

  /// Kinetic energy of the segments, Σ ½ m_m |ẋ_m|² + ½ I_m ψ̇_m² [J], at
  /// the current velocity level.
  double KineticEnergy() const;
  /// Joint forces and actuator torques at the current time (after
  /// ReceiveForces: full-step velocities and the forces at this time), by
  /// Newton–Euler from the head to the tail (thesis Fig. 34: the actuator
  /// torques of Working Model). The segment accelerations use the rigid
  /// ones (F/M; φ̈ = (T − Ṡ − ω İ)/I) and the shape's second derivatives,
  /// taken by differences of the prescribed rates (step 1e-6 s; central,
  /// or one-sided second order just after the motion's start, where the
  /// rates jump).
  void JointLoads(SwimmerJointLoads* out) const;
  long contacts() const { return contacts_; }

  /// Replaces the state (restarts, tests); the shape follows the time.
  void SetState(Vec3 cm, Vec3 velocity, double yaw_rad, double angular_momentum, double time_s);
  /// The state after the last step, and its restoration (the per-face and
  /// per-segment forces are those of the next evaluation; the dynamics
  /// continue bit for bit).
  SwimmerState State() const;
  void Restore(const SwimmerState& state);

 private:
  /// The segment nearest p with a signed distance below cutoff (-1 and
  /// cutoff when none): its distance, face and normal in the segment frame.
  /// Segments whose bounding ball starts beyond the best so far are skipped.
  double Nearest(Vec3 p, double cutoff, int* segment, Vec3* normal_body, int* face) const;

  /// Shape at time t: link angles and rates, segment centres ρ_m and ρ̇_m in
  /// S relative to the shape's centre of mass, I and S.
  struct ShapeFrame {
    std::vector<double> angle, rate;
    std::vector<double> rx, ry, rvx, rvy;
    double inertia = 0, shape_mom = 0;
  };
  void EvaluateShape(double t, ShapeFrame* f) const;
  /// Lab poses, segment velocities and bounds from the state and `now_`.
  void UpdateLab();

  SwimmerBody body_;
  JointKinematics kin_;
  SwimmerMotion motion_;
  ContactParams params_;
  std::vector<Shape> shapes_;
  std::vector<double> own_inertia_;   // m (ℓ² + w²)/12
  std::vector<double> bound_radius_;  // half diagonal of each box
  double mass_ = 0;

  double time_ = 0;
  Vec3 cm_, velocity_;
  double yaw_ = 0, ang_mom_ = 0, omega_ = 0, inertia_ = 0, shape_mom_ = 0;
  ShapeFrame now_, mid_;
  std::vector<Pose> poses_;
  std::vector<Vec3> seg_velocity_;  // lab velocity of each segment's centre
  Vec3 lo_, hi_;

  std::vector<Vec3> face_forces_, segment_forces_;
  std::vector<double> segment_torques_, pending_segment_torques_;
  Vec3 total_force_;
  double torque_z_ = 0;
  double pending_torque_ = 0;  // accumulated by ReceiveContact
  long contacts_ = 0;
  bool pending_kick_ = false;
  double pending_dt_ = 0;
};

/// Removes the particles whose spheres overlap the swimmer at its current
/// pose (distance < radius + margin), returning how many were removed: the
/// swimmer's counterpart of RemoveOverlappingParticles (intruder.hpp), for
/// inserting it into a settled bed.
long RemoveOverlappingParticles(const ArticulatedSwimmer& body, double margin_m,
                                Particles* particles, const std::vector<Species>& species);

}  // namespace grft::dem
