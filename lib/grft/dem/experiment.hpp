// DEM drag experiments (issue 8; thesis Sec. 2.3.1, 3.2.3, 4.2-4.4): a scene
// file (TOML) names a bed, an intruder and its motion; SetUpExperiment
// builds the state right before the motion starts, RunExperiment drags the
// intruder and reduces the force time series to steady-state means with
// block-averaging standard errors (averaging.hpp).
//
// Scene TOML: sections [experiment] (kind, name, description), [bed] (a
// saved `file`, or the medium, box_m, packing, seed and settling keys of a
// bed prepared on first use and cached), [intruder] (shape, its sizes, the
// kind's angle, depth_m, clearance_m), [motion] (speed, travel, steady
// window, relaxation) and [run] (time step, sampling, averaging). Each key
// is declared once, with its default (the struct member's initialiser), doc
// and range, in the Describe members below; the reader, the listing
// (schema::ListFields<ExperimentScene>) and the JSON record derive from
// them. An unknown key is an error with file:line and the closest known key;
// the keys a shape or kind needs or refuses are checked by
// ExperimentSceneFromToml (docs/dem-experiments.md, "Scenes").
//
// Conventions (lab frame: z up, motion along +x; docs/dem-experiments.md):
//  * rod_drag: the rod axis t = (cos ψ, sin ψ, 0) is the body y axis, the
//    body x axis n = (sin ψ, −cos ψ, 0) is the in-plane normal with n·x ≥ 0.
//    With F the force of the grains on the rod, F∥ = −F·t and F⊥ = −F·n
//    (both > 0 when they resist the motion, as in Eq. 11-13 and Fig. 12-13).
//    "side" = the four sidewalls (Table 2's "length"), "cap" = the leading
//    end cap (face "cap+", at +L along t; Table 2's "end cap"), reported in
//    the rod frame as grft fit --part endcap reads it.
//  * plate_drag: the plate's tangent t = (cos α, 0, sin α) is the body z
//    axis, its leading normal n = (sin α, 0, −cos α) the body x axis (face
//    group "front"; only contacts whose normal is n count on it, edge
//    contacts go to the edges: docs/dem-experiments.md, "Plate faces");
//    σ = −F_front·n / A, τ = F_front·t / A, μ_peff = τ/σ, and the
//    traction of the leading face f = F_front / A, so f_x = −σ sin α + τ cos α,
//    f_z = σ cos α + τ sin α, exactly the convention of docs/lift.md.
//  * broadside: the body axis along lab y (ψ = 90°); F_x, F_z of the total
//    force (drag = −F_x, lift = F_z; Fig. 42).
//  * plate_intrusion (Li, Zhang & Goldman 2013, Science 339:1408; the
//    conventions of lift/li2013.hpp): a thin plate, length l = length_m
//    along its tangent t = (cos β, 0, sin β) in the x-z plane (β =
//    beta_deg ∈ [−90°, 90°]; β = 0 horizontal, β > 0 its +x end higher),
//    width w = width_m along lab y, thickness thickness_m along its normal
//    n = (−sin β, 0, cos β) (body x: face "front" looks up for β = 0), moves
//    at v = speed · (cos γ, 0, −sin γ) (γ = gamma_deg ∈ [−90°, 90°]; 90°
//    straight down, −90° straight up, 0 along +x). Its centre is at depth_m
//    below the surface at the middle of the averaging window, centred in y
//    and with its horizontal path centred in x (PlateIntrusionGeometry).
//    With F the TOTAL force of the grains on the plate (all faces) and
//    z_c(t) the instantaneous depth of the centre, per sample
//    α_z = F_z / (A z_c) (up) and α_x = −F_x / (A z_c) (> 0 when the
//    horizontal force opposes +x, also for vertical motion), A = l w (one
//    face). Note: plate_drag puts width_m along its tangent and length_m
//    across the bed; plate_intrusion follows Li's plate (l in the plane of
//    motion, w across it).
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "grft/core/enum_table.hpp"
#include "grft/core/schema.hpp"
#include "grft/dem/averaging.hpp"
#include "grft/dem/bed.hpp"
#include "grft/dem/intruder.hpp"
#include "grft/dem/medium.hpp"
#include "grft/dem/schema_util.hpp"
#include "grft/dem/system.hpp"

namespace grft {
class TomlDoc;
}

namespace grft::dem {

enum class ExperimentKind { ROD_DRAG, PLATE_DRAG, BROADSIDE, PLATE_INTRUSION };
inline constexpr EnumTable<ExperimentKind, 4> kExperimentKindNames{
    {{{ExperimentKind::ROD_DRAG, "rod_drag"},
      {ExperimentKind::PLATE_DRAG, "plate_drag"},
      {ExperimentKind::BROADSIDE, "broadside"},
      {ExperimentKind::PLATE_INTRUSION, "plate_intrusion"}}}};
constexpr const auto& EnumNames(ExperimentKind) { return kExperimentKindNames; }
/// EnumName / ParseEnum as std::string (kept for the table and LAMMPS code).
inline std::string ExperimentKindToString(ExperimentKind k) { return std::string(EnumName(k)); }
inline ExperimentKind ExperimentKindFromString(const std::string& s, const std::string& field) {
  return ParseEnum<ExperimentKind>(s, field);
}

/// The scene's intruder.shape (IntruderSpec::shape holds its name).
enum class IntruderShape { BOX, CYLINDER, HALF_CYLINDER, PLATE };
inline constexpr EnumTable<IntruderShape, 4> kIntruderShapeNames{
    {{{IntruderShape::BOX, "box"},
      {IntruderShape::CYLINDER, "cylinder"},
      {IntruderShape::HALF_CYLINDER, "half_cylinder"},
      {IntruderShape::PLATE, "plate"}}}};
constexpr const auto& EnumNames(IntruderShape) { return kIntruderShapeNames; }

/// The parameters SetSweptParameter sets (grft dem table --sweep, --set).
enum class SweepParameter { PSI_DEG, ALPHA_DEG, DEPTH_M, SPEED_M_S, BETA_DEG, GAMMA_DEG };
inline constexpr EnumTable<SweepParameter, 6> kSweepParameterNames{
    {{{SweepParameter::PSI_DEG, "psi_deg"},
      {SweepParameter::ALPHA_DEG, "alpha_deg"},
      {SweepParameter::DEPTH_M, "depth_m"},
      {SweepParameter::SPEED_M_S, "speed_m_s"},
      {SweepParameter::BETA_DEG, "beta_deg"},
      {SweepParameter::GAMMA_DEG, "gamma_deg"}}}};
constexpr const auto& EnumNames(SweepParameter) { return kSweepParameterNames; }

struct BedSpec {
  std::string file;            ///< saved bed (absolute or resolved); empty: prepared
  std::string medium_file;     ///< prepared: the medium TOML (resolved path)
  Medium medium;               ///< prepared: loaded from medium_file (not a key)
  double lx_m = 0, ly_m = 0, height_m = 0;  ///< key box_m = [lx, ly, height]
  Packing packing = Packing::LOOSE;
  std::uint64_t seed = 1;
  double ke_threshold = BedOptions{}.ke_threshold;  ///< settling defaults: BedOptions's
  double max_settle_time_s = BedOptions{}.max_settle_time_s;
  double steps_per_contact = BedOptions{}.steps_per_contact;
  bool prepared() const { return file.empty(); }
  /// The BedOptions a prepared bed is made with (threads from the caller).
  BedOptions ToBedOptions(int threads, bool progress) const;
  /// Fingerprint of everything that determines a prepared bed (cache key).
  std::string CacheKey() const;

  /// The [bed] keys. Either `file` or the keys of a prepared bed (medium
  /// and box_m required then); ExperimentSceneFromToml enforces that.
  template <class Archive>
  void Describe(Archive& a) {
    using schema::Doc;
    a.Visit("file", file,
            Doc("a saved bed (.grftbed, relative to the scene file); or the keys of a prepared bed"));
    a.Visit("medium", medium_file,
            Doc("prepared bed (required): the medium TOML, relative to the scene file"));
    std::vector<double> box{lx_m, ly_m, height_m};  // view: the file's one array
    a.Visit("box_m", box, Doc("prepared bed (required): [lx, ly, fill height] in m").Range(1e-3, 10.0));
    if (box.size() == 3) {
      lx_m = box[0];
      ly_m = box[1];
      height_m = box[2];
    }
    a.Visit("packing", packing, Doc("prepared bed: settling friction, loose or close"));
    a.Visit("seed", seed, Doc("prepared bed: random seed").Range(0.0, 9007199254740992.0));
    DescribeSettling(a, ke_threshold, max_settle_time_s, steps_per_contact);
  }
};

struct IntruderSpec {
  std::string shape = "box";   ///< an IntruderShape name: box | cylinder | half_cylinder | plate
  double width_m = 0.016, height_m = -1.0, length_m = 0.04;
  double radius_m = 0.008, thickness_m = 6e-4;
  int segments = 48;
  double mu_body = -1.0;       ///< negative: the medium's mu_body
  double psi_deg = 90.0;
  double alpha_deg = 90.0;
  double beta_deg = 0.0;       ///< plate_intrusion: attack angle β [deg]
  double depth_m = 0.03;
  double clearance_m = 0.02;   ///< plate_intrusion: negative = 2 grain diameters
  /// The shape as its enum; throws grft::Error ("intruder.shape = 'x':
  /// allowed: ...") for a name not in kIntruderShapeNames.
  IntruderShape Kind() const { return ParseEnum<IntruderShape>(shape, "intruder.shape"); }
  /// The body shape (body frame, docs in intruder.hpp). For a plate the
  /// body y extent is length_m and the body z extent width_m (plate_drag:
  /// width along the tangent; plate_intrusion's pose puts body y along the
  /// tangent, so there length_m lies along t and width_m along lab y).
  Shape MakeShape() const;

  /// The [intruder] keys. Which shape or kind needs or refuses a key is
  /// ExperimentSceneFromToml's (experiment.cpp, "Keys by shape and kind").
  template <class Archive>
  void Describe(Archive& a) {
    using schema::Doc;
    const auto known = kIntruderShapeNames.Find(shape);
    IntruderShape kind = known.value_or(IntruderShape::BOX);  // view: the name as its enum
    a.Visit("shape", kind, Doc("the body's cross-section").Required());
    shape = std::string(EnumName(kind));
    a.Visit("width_m", width_m,
            Doc("box: side along body x; plate: width w [m] (box, plate: required)").Range(1e-4, 10.0));
    a.Visit("height_m", height_m, Doc("box: side along body z [m] (default width_m)").Range(1e-4, 10.0));
    a.Visit("length_m", length_m, Doc("extent along the body axis, body y [m]").Range(1e-4, 10.0).Required());
    a.Visit("radius_m", radius_m, Doc("cylinder, half_cylinder: radius [m] (required)").Range(1e-4, 10.0));
    a.Visit("thickness_m", thickness_m, Doc("plate: thickness [m] (required)").Range(1e-5, 1.0));
    a.Visit("segments", segments, Doc("half_cylinder: edges on the arc").Range(3, 4096));
    a.Visit("mu_body", mu_body, Doc("grain-body friction (default: the medium's mu_body)").Range(0.0, 10.0));
    a.Visit("psi_deg", psi_deg,
            Doc("rod_drag (required): angle between the rod axis and the velocity [deg]").Range(0.0, 90.0));
    a.Visit("alpha_deg", alpha_deg,
            Doc("plate_drag (required): the plate's tangent angle [deg] (docs/lift.md)").Range(0.0, 180.0));
    a.Visit("beta_deg", beta_deg,
            Doc("plate_intrusion (required): attack angle beta [deg]").Range(-90.0, 90.0));
    a.Visit("depth_m", depth_m,
            Doc("depth of the body's vertical mid-point below the surface [m] (plate_intrusion: of "
                "the plate's centre at the middle of the averaging window)")
                .Range(0.0, 10.0)
                .Required());
    a.Visit("clearance_m", clearance_m,
            Doc("gap between the x- wall and the body's trailing extent at the start [m] "
                "(plate_intrusion: the least gap to any wall or the floor, default 2 grain diameters)")
                .Range(0.0, 10.0));
  }
};

struct MotionSpec {
  double speed_m_s = 0.1;
  double travel_m = 0.05;
  double average_from_m = -1.0;  ///< negative: 0.4 x travel_m
  double relax_s = 0.05;
  double gamma_deg = 0.0;        ///< plate_intrusion: direction of motion γ [deg]
  double AverageFrom() const { return average_from_m < 0 ? 0.4 * travel_m : average_from_m; }

  template <class Archive>
  void Describe(Archive& a) {
    using schema::Doc;
    a.Visit("speed_m_s", speed_m_s,
            Doc("speed along lab +x [m/s] (plate_intrusion: along the direction gamma)")
                .Range(1e-4, 10.0)
                .Required());
    a.Visit("travel_m", travel_m, Doc("distance dragged [m]").Range(1e-4, 100.0).Required());
    a.Visit("average_from_m", average_from_m,
            Doc("the steady window starts at this travel [m] and ends at travel_m (default 0.4 x "
                "travel_m; at most 0.95 x travel_m)")
                .Range(0.0, 100.0));
    a.Visit("relax_s", relax_s, Doc("settling after the insertion, body held [s]").Range(0.0, 100.0));
    a.Visit("gamma_deg", gamma_deg,
            Doc("plate_intrusion (required): direction of motion gamma [deg]").Range(-90.0, 90.0));
  }
};

struct ExperimentRunSpec {
  int threads = 1;
  double steps_per_contact = 12.0;
  double max_impact_speed_m_s = 0.5;
  long sample_every = 20;
  int blocks = 10;
  double insert_margin_m = 0.0;

  template <class Archive>
  void Describe(Archive& a) {
    using schema::Doc;
    a.Visit("threads", threads, Doc("OpenMP threads (results do not depend on it)").Range(1, 256));
    a.Visit("steps_per_contact", steps_per_contact,
            Doc("dt = Hertz contact time at v_max / this, v_max = max(max_impact_speed_m_s, 2 x speed)")
                .Range(10.0, 1e4));
    a.Visit("max_impact_speed_m_s", max_impact_speed_m_s,
            Doc("the largest grain impact speed the time step is chosen for [m/s]").Range(1e-3, 100.0));
    schema_util::VisitLong(a, "sample_every", sample_every,
                            Doc("steps per force sample (the sample is the mean over them)").Range(1, 1e6));
    a.Visit("blocks", blocks, Doc("blocks of the block-averaging standard error").Range(2, 1000));
    a.Visit("insert_margin_m", insert_margin_m,
            Doc("grains closer than this to the body are removed at the insertion [m]").Range(0.0, 1.0));
  }
};

struct ExperimentScene {
  std::string source;      ///< the scene file ("" when built in memory)
  std::string name;
  std::string description;
  std::string text_hash;   ///< FNV-1a 64 of the scene file's bytes (provenance)
  ExperimentKind kind = ExperimentKind::ROD_DRAG;
  BedSpec bed;
  IntruderSpec intruder;
  MotionSpec motion;
  ExperimentRunSpec run;
  bool IsValid(std::string* error) const;

  /// The scene file's schema: every key once, with its doc and range (the
  /// struct defaults are the file's defaults). source and text_hash are
  /// not keys.
  template <class Archive>
  void Describe(Archive& a) {
    using schema::Doc;
    schema_util::InlineSection header{[this](auto& s) {
      s.Visit("kind", kind, Doc("the experiment").Required());
      s.Visit("name", name, Doc("name in tables and progress lines (default: the file stem)"));
      s.Visit("description", description, Doc("free text"));
    }};
    a.Section("experiment", header);
    a.Section("bed", bed);
    a.Section("intruder", intruder);
    a.Section("motion", motion);
    a.Section("run", run);
  }
};

/// Reads a scene; relative paths are resolved against the scene's folder.
/// Throws grft::Error with file:line, key, value and allowed range.
ExperimentScene LoadExperimentScene(const std::filesystem::path& path);
ExperimentScene ExperimentSceneFromToml(const TomlDoc& doc);

/// Names accepted by SetSweptParameter (kSweepParameterNames): psi_deg,
/// alpha_deg, depth_m, speed_m_s, beta_deg, gamma_deg.
const std::vector<std::string>& SweepableParameters();
/// Whether a scene of this kind has the parameter (psi_deg: rod_drag only,
/// alpha_deg: plate_drag only, beta_deg and gamma_deg: plate_intrusion only).
bool KindHasParameter(ExperimentKind kind, const std::string& name);
/// The angle parameters a kind's tables always carry as key columns:
/// rod_drag {psi_deg}, plate_drag {alpha_deg}, plate_intrusion {beta_deg,
/// gamma_deg}, broadside {}.
std::vector<std::string> KindAngleParameters(ExperimentKind kind);
/// Sets one swept parameter; throws grft::Error (naming the parameter, the
/// value and the allowed range) for an unknown name or a bad value.
void SetSweptParameter(ExperimentScene* scene, const std::string& name, double value);
double GetSweptParameter(const ExperimentScene& scene, const std::string& name);

/// Where a plate_intrusion scene puts its plate (experiment.hpp,
/// "Conventions"), for a bed whose surface is at surface_z_m in a box
/// lx_m × ly_m. Pure geometry: no bed is loaded.
struct PlateIntrusionPath {
  Vec3 tangent;              ///< t = (cos β, 0, sin β): the plate's length direction
  Vec3 normal;               ///< n = (−sin β, 0, cos β): body x, face "front"
  Vec3 direction;            ///< v̂ = (cos γ, 0, −sin γ)
  Vec3 velocity_m_s;         ///< speed · v̂
  Vec3 start_centre_m;       ///< the plate's centre when the motion starts
  Vec3 end_centre_m;         ///< ... and after travel_m
  Vec3 half_extent_m;        ///< lab AABB half extents of the plate
  double mid_window_travel_m = 0.0;  ///< travel at the middle of the window
  double surface_z_m = 0.0;          ///< the surface it was placed for
  /// Depth of the centre below the surface after `travel_m` of travel.
  double DepthAt(double travel_m) const;
};
PlateIntrusionPath PlateIntrusionGeometry(const ExperimentScene& scene, double surface_z_m,
                                          double lx_m, double ly_m);
/// The clearance a plate_intrusion keeps from the walls and the floor:
/// intruder.clearance_m, or 2 grain diameters when it is not given.
double PlateIntrusionClearance(const ExperimentScene& scene, double grain_diameter_m);
/// Checks that the plate stays inside the bed over its whole travel: its
/// top below the surface, its lab extent at least the clearance from every
/// wall and from the floor. On failure a one-line message naming the keys.
bool CheckPlateIntrusionPath(const ExperimentScene& scene, double surface_z_m, double lx_m,
                             double ly_m, double grain_diameter_m, std::string* error);

struct SetUpOptions {
  /// Folder for prepared beds (file name from BedSpec::CacheKey). Empty:
  /// $GRFT_DEM_CACHE, else ./.grft-cache.
  std::string cache_dir;
  int threads = -1;        ///< negative: scene.run.threads
  bool progress = false;   ///< (not declared: no part of the result)

  template <class Archive>
  void Describe(Archive& a) {
    using schema::Doc;
    a.Visit("cache_dir", cache_dir,
            Doc("folder of cached prepared beds (empty: $GRFT_DEM_CACHE or ./.grft-cache)"));
    a.Visit("threads", threads, Doc("OpenMP threads (negative: the scene's run.threads)").Range(-1, 256));
  }
};

/// The fully set-up state right before the motion starts: the bed with the
/// intruder inserted (overlapping grains removed) and relaxed with the body
/// held fixed; the body's prescribed motion begins at start_time_s (= the
/// simulation's time now). The LAMMPS exporter (issue 9) starts from here.
struct PreparedExperiment {
  Simulation sim;
  std::shared_ptr<RigidIntruder> body;
  ExperimentScene scene;            ///< the scene it was made from
  std::string bed_path;             ///< the bed file used (saved or cached)
  double surface_z_m = 0.0;         ///< bed surface (MeasureBed height) before insertion
  double volume_fraction = -1.0;    ///< bed φ before insertion (interior window)
  long bed_particles = 0;
  long removed_particles = 0;
  double start_time_s = 0.0;        ///< motion starts here (after relax_s)
  double end_time_s = 0.0;          ///< start + travel / speed
  long motion_steps = 0;            ///< steps of the motion
};

PreparedExperiment SetUpExperiment(const ExperimentScene& scene, const SetUpOptions& options);

/// Loads the scene's bed (saved, or prepared and cached); returns the path used.
Simulation LoadOrPrepareBed(const ExperimentScene& scene, const SetUpOptions& options,
                            std::string* bed_path);

/// Force samples: each the mean over `sample_every` steps.
struct ForceSeries {
  std::vector<std::string> groups;          ///< face groups of the body
  std::vector<double> time_s;               ///< sample mid-time
  std::vector<double> travel_m;             ///< body travel at the sample
  std::vector<std::vector<Vec3>> face_N;    ///< [sample][face], lab frame
  std::vector<Vec3> total_N;                ///< [sample]
  std::vector<double> contacts;             ///< mean contact count
  /// Sum over the faces of one group at sample k.
  Vec3 Group(std::size_t k, const std::string& group, const Shape& shape) const;
};

enum class ExperimentStatus { NOT_RUN, COMPLETED, INTERRUPTED };
inline constexpr EnumTable<ExperimentStatus, 3> kExperimentStatusNames{
    {{{ExperimentStatus::NOT_RUN, "NOT_RUN"},
      {ExperimentStatus::COMPLETED, "COMPLETED"},
      {ExperimentStatus::INTERRUPTED, "INTERRUPTED"}}}};
constexpr const auto& EnumNames(ExperimentStatus) { return kExperimentStatusNames; }

struct ExperimentResult {
  ExperimentStatus status = ExperimentStatus::NOT_RUN;
  std::string message = "RunExperiment was not called";
  ForceSeries series;
  /// Steady means ± standard errors, in a fixed order per kind:
  ///  rod_drag:   F_perp_side_N, F_par_side_N, F_perp_cap_N, F_par_cap_N,
  ///              F_perp_total_N, F_par_total_N, F_z_total_N
  ///  plate_drag: sigma_Pa, tau_Pa, mu_peff, f_x_Pa, f_z_Pa, F_x_total_N, F_z_total_N
  ///  broadside:  F_x_N, F_z_N, drag_N, lift_N
  ///  plate_intrusion: alpha_x_N_m3, alpha_z_N_m3, F_x_N, F_z_N, depth_m
  ///              (α per sample with the sample's centre depth; depth_m is
  ///              the mean centre depth in the window)
  /// (mu_peff = mean τ / mean σ, its error propagated from theirs.)
  std::vector<std::pair<std::string, BlockAverage>> quantities;
  double window_start_s = 0.0, window_end_s = 0.0;
  /// Steadiness check: (mean of the window's 2nd half − 1st half) / |mean|
  /// of the main drag quantity (F_perp_total_N, sigma_Pa or drag_N;
  /// plate_intrusion: whichever of alpha_x_N_m3, alpha_z_N_m3 has the larger |mean|).
  double drift_rel = 0.0;
  long particles = 0;
  long removed_particles = 0;
  double volume_fraction = -1.0;
  double wall_seconds = 0.0;
  double particle_steps_per_second = 0.0;
  const BlockAverage& Get(const std::string& name) const;  ///< throws grft::Error
  bool Has(const std::string& name) const;
  std::string BriefReport() const;
};

struct RunExperimentOptions {
  bool progress = false;
  std::string label = "dem experiment";
  /// Called every 256 steps with (steps done, steps in all), from the
  /// thread running the experiment (the Python module's progress callback).
  std::function<void(long, long)> on_progress;
};

/// Drags the body of a prepared experiment to the end of its travel,
/// sampling forces; stops early (INTERRUPTED, no means) on SIGINT/SIGTERM
/// (run.hpp's flag). Throws grft::Error when the DEM guard trips.
ExperimentResult RunExperiment(PreparedExperiment& prep, const RunExperimentOptions& options);
/// SetUpExperiment + RunExperiment.
ExperimentResult RunExperiment(const ExperimentScene& scene, const SetUpOptions& setup,
                               const RunExperimentOptions& options);

/// Reduces a series (exposed for the LAMMPS import of issue 9 and for tests).
void ReduceSeries(const ExperimentScene& scene, const Shape& shape, double start_time_s,
                  ExperimentResult* result);

}  // namespace grft::dem
