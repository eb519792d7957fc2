#include "grft/dem/experiment.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <sstream>

#include "grft/core/error.hpp"
#include "grft/core/progress.hpp"
#include "grft/core/files.hpp"
#include "grft/core/toml_util.hpp"
#include "grft/dem/bed_cache.hpp"
#include "grft/core/units.hpp"
#include "grft/dem/io.hpp"
#include "grft/dem/run.hpp"
#include "grft/dem/time_step.hpp"

namespace grft::dem {

namespace fs = std::filesystem;

namespace {
int LineOf(const toml::node& n) { return static_cast<int>(n.source().begin.line); }

// The sections of a scene (their keys are ExperimentScene::Describe's):
// each one present must be a table; the first four must be present.
void CheckSectionsAreTables(const TomlDoc& doc) {
  for (const auto& [key, node] : doc.root())
    if (!node.is_table())
      throw Error(Located(doc.source(), LineOf(node),
                          "'" + std::string(key.str()) + "' must be a table [" + std::string(key.str()) + "]"));
}
void CheckRequiredSections(const TomlDoc& doc) {
  for (const char* req : {"experiment", "bed", "intruder", "motion"})
    if (!doc.root().contains(req))  // (not doc.Has: that would declare the whole table)
      throw Error(Located(doc.source(), 0, std::string("missing section [") + req + "]"));
}

// Keys by shape and kind: what one shape or kind needs, the others refuse.
void RequireKey(const TomlDoc& doc, const std::string& key, const std::string& by) {
  if (!doc.Has(key))
    throw Error(doc.Where(key) + ": missing (required by " + by + ")" + doc.MisspellingHint(key));
}
void RefuseKey(const TomlDoc& doc, const std::string& key, const std::string& why) {
  if (doc.Has(key)) throw Error(doc.Where(key) + ": " + why);
}

// The kind that owns an angle parameter (none for depth_m and speed_m_s),
// and the scene key a swept parameter sets.
std::optional<ExperimentKind> OnlyKindOf(SweepParameter p) {
  switch (p) {
    case SweepParameter::PSI_DEG: return ExperimentKind::ROD_DRAG;
    case SweepParameter::ALPHA_DEG: return ExperimentKind::PLATE_DRAG;
    case SweepParameter::BETA_DEG:
    case SweepParameter::GAMMA_DEG: return ExperimentKind::PLATE_INTRUSION;
    case SweepParameter::DEPTH_M:
    case SweepParameter::SPEED_M_S: return std::nullopt;
  }
  return std::nullopt;
}
std::string SceneKeyOf(SweepParameter p) {
  const bool motion = p == SweepParameter::SPEED_M_S || p == SweepParameter::GAMMA_DEG;
  return std::string(motion ? "motion." : "intruder.") + std::string(EnumName(p));
}
template <class SceneT>  // ExperimentScene or const ExperimentScene
auto& SweptField(SceneT& s, SweepParameter p) {
  switch (p) {
    case SweepParameter::PSI_DEG: return s.intruder.psi_deg;
    case SweepParameter::ALPHA_DEG: return s.intruder.alpha_deg;
    case SweepParameter::DEPTH_M: return s.intruder.depth_m;
    case SweepParameter::SPEED_M_S: return s.motion.speed_m_s;
    case SweepParameter::BETA_DEG: return s.intruder.beta_deg;
    case SweepParameter::GAMMA_DEG: return s.motion.gamma_deg;
  }
  return s.intruder.depth_m;
}
// The declared spec of a scene key ("intruder.psi_deg").
const schema::Spec& SceneSpec(const std::string& key) {
  static const std::vector<schema::FieldInfo> fields = schema::ListFields<ExperimentScene>();
  for (const auto& f : fields)
    if (f.key == key) return f.spec;
  throw Error("experiment: no scene key '" + key + "'");
}
// "deg", "m/s", "m": the unit a parameter's name ends in.
std::string UnitOf(std::string_view name) {
  auto ends = [&](std::string_view t) {
    return name.size() >= t.size() && name.substr(name.size() - t.size()) == t;
  };
  return ends("_deg") ? "deg" : ends("_m_s") ? "m/s" : ends("_m") ? "m" : "";
}

fs::path Resolve(const TomlDoc& doc, const std::string& p) {
  fs::path q(p);
  if (q.is_absolute() || doc.source().empty()) return q;
  const fs::path dir = fs::path(doc.source()).parent_path();
  return dir.empty() ? q : dir / q;
}

// Lab frame of the body (experiment.hpp, "Conventions").
Pose Orientation(const ExperimentScene& s) {
  Pose p;
  if (s.kind == ExperimentKind::ROD_DRAG) {
    const double psi = s.intruder.psi_deg * kDeg;
    p.ey = {std::cos(psi), std::sin(psi), 0.0};  // rod axis t
    p.ex = {std::sin(psi), -std::cos(psi), 0.0}; // in-plane normal n
    p.ez = {0.0, 0.0, 1.0};
  } else if (s.kind == ExperimentKind::PLATE_DRAG) {
    const double a = s.intruder.alpha_deg * kDeg;
    p.ex = {std::sin(a), 0.0, -std::cos(a)};  // leading normal n (face "front")
    p.ey = {0.0, 1.0, 0.0};                   // plate length
    p.ez = {std::cos(a), 0.0, std::sin(a)};   // tangent t (towards the upper edge)
  } else if (s.kind == ExperimentKind::PLATE_INTRUSION) {
    // Li's plate: its length l (body y, Shape::Plate's half_length) along
    // the tangent t, its width w (body z) along lab y; n × t = ŷ, so the
    // frame is right-handed and face "front" (body +x) looks up at β = 0.
    const double b = s.intruder.beta_deg * kDeg;
    p.ex = {-std::sin(b), 0.0, std::cos(b)};  // normal n
    p.ey = {std::cos(b), 0.0, std::sin(b)};   // tangent t (length l)
    p.ez = {0.0, 1.0, 0.0};                   // width w
  }
  return p;  // broadside: the identity (axis along lab y)
}

// Lab AABB of the body's body-frame AABB (centre and half extents).
void LabBox(const Shape& shape, const Pose& pose, Vec3* centre, Vec3* half) {
  Vec3 lo, hi;
  shape.BodyBounds(&lo, &hi);
  const Vec3 c = 0.5 * (lo + hi), h = 0.5 * (hi - lo);
  *centre = pose.DirToLab(c);
  const Vec3 ax = pose.DirToLab({h.x, 0, 0}), ay = pose.DirToLab({0, h.y, 0}),
             az = pose.DirToLab({0, 0, h.z});
  *half = {std::fabs(ax.x) + std::fabs(ay.x) + std::fabs(az.x),
           std::fabs(ax.y) + std::fabs(ay.y) + std::fabs(az.y),
           std::fabs(ax.z) + std::fabs(ay.z) + std::fabs(az.z)};
}

int FaceIndex(const Shape& shape, const std::string& name) {
  const auto names = shape.FaceNames();
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<int>(i);
  throw Error("experiment: the " + ShapeKindToString(shape.kind) + " has no face '" + name + "'");
}

// Plate face accounting for σ and τ (docs/dem-experiments.md, "Plate faces"):
// the intruder assigns a contact at an edge of the thin plate to the face
// with the largest plane distance, so a grain touching the leading edge of a
// 0.6 mm plate at up to 45° from the face normal counts on the face, and its
// normal force, tilted along t, would enter τ. For the plate's stresses only
// contacts whose normal is the face normal (the grain's centre projects onto
// the face) count on "front"/"back"; edge contacts go to the edge faces
// (group "edge"). The total force is unchanged.
class StrictPlateFaces : public Intruder {
 public:
  explicit StrictPlateFaces(std::shared_ptr<RigidIntruder> body) : body_(std::move(body)) {}
  void Bounds(Vec3* lo, Vec3* hi) const override { body_->Bounds(lo, hi); }
  bool Query(Vec3 centre, double radius, SurfaceContact* out) const override {
    if (!body_->Query(centre, radius, out)) return false;
    if (out->face == 0 || out->face == 1) {  // PLATE: 0 "x+" (front), 1 "x-" (back)
      const Vec3 nb = body_->pose().DirToBody(out->normal);
      if (std::fabs(nb.x) < 1.0 - 1e-9)  // edge contact: to the edge it leans towards
        out->face = std::fabs(nb.z) >= std::fabs(nb.y) ? (nb.z > 0 ? 2 : 3) : (nb.y > 0 ? 5 : 4);
    }
    return true;
  }
  ContactParams Params() const override { return body_->Params(); }
  int FaceCount() const override { return body_->FaceCount(); }
  void ReceiveForces(const std::vector<Vec3>& f, long contacts) override {
    body_->ReceiveForces(f, contacts);
  }
  void AdvanceTo(double t) override { body_->AdvanceTo(t); }

 private:
  std::shared_ptr<RigidIntruder> body_;
};

std::string CacheDir(const SetUpOptions& o) {
  if (!o.cache_dir.empty()) return o.cache_dir;
  if (const char* env = std::getenv("GRFT_DEM_CACHE"); env && *env) return env;
  return ".grft-cache";
}
}  // namespace

BedOptions BedSpec::ToBedOptions(int threads, bool progress) const {
  BedOptions o;
  o.medium = medium;
  o.lx_m = lx_m;
  o.ly_m = ly_m;
  o.height_m = height_m;
  o.packing = packing;
  o.seed = seed;
  o.ke_threshold = ke_threshold;
  o.max_settle_time_s = max_settle_time_s;
  o.steps_per_contact = steps_per_contact;
  // A drag experiment needs a bed at rest in the law it runs with: after the
  // static-friction settling the bed relaxes in Eq. 29 itself (bed.hpp, stage
  // 4), otherwise a loose bed compacts while the intruder moves and the
  // forces drift with time (docs/dem-experiments.md, "Beds").
  o.relax_with_medium_law = true;
  o.threads = threads;
  o.progress = progress;
  return o;
}

std::string BedSpec::CacheKey() const {
  // Everything that determines the bed (bed_cache.hpp), with the options
  // ToBedOptions fixes for every experiment bed (taken from it, not repeated).
  return BedCacheKey(ToBedOptions(1, false));
}

// ---------------------------------------------------------------------------
// plate_intrusion geometry (experiment.hpp, "Conventions").

double PlateIntrusionPath::DepthAt(double travel) const {
  return surface_z_m - (start_centre_m.z + travel * direction.z);
}

PlateIntrusionPath PlateIntrusionGeometry(const ExperimentScene& s, double surface_z_m,
                                          double lx_m, double ly_m) {
  PlateIntrusionPath g;
  const Pose pose = Orientation(s);  // ex = n, ey = t, ez = lab y
  g.normal = pose.ex;
  g.tangent = pose.ey;
  const double gam = s.motion.gamma_deg * kDeg;
  g.direction = {std::cos(gam), 0.0, -std::sin(gam)};
  g.velocity_m_s = s.motion.speed_m_s * g.direction;
  Vec3 c, h;
  LabBox(s.intruder.MakeShape(), pose, &c, &h);  // the plate is centred: c = 0
  g.half_extent_m = h;
  const double travel = s.motion.travel_m;
  g.mid_window_travel_m = 0.5 * (s.motion.AverageFrom() + travel);
  g.surface_z_m = surface_z_m;
  // Horizontally the path is centred in the box (equal room to both end
  // walls); vertically the centre is depth_m below the surface at the
  // middle of the averaging window.
  g.start_centre_m = {0.5 * lx_m - 0.5 * travel * g.direction.x, 0.5 * ly_m,
                      surface_z_m - s.intruder.depth_m - g.mid_window_travel_m * g.direction.z};
  g.end_centre_m = g.start_centre_m + travel * g.direction;
  return g;
}

double PlateIntrusionClearance(const ExperimentScene& s, double grain_diameter_m) {
  return s.intruder.clearance_m >= 0 ? s.intruder.clearance_m : 2.0 * grain_diameter_m;
}

bool CheckPlateIntrusionPath(const ExperimentScene& s, double surface_z_m, double lx_m,
                             double ly_m, double grain_diameter_m, std::string* error) {
  const PlateIntrusionPath g = PlateIntrusionGeometry(s, surface_z_m, lx_m, ly_m);
  const double c = PlateIntrusionClearance(s, grain_diameter_m);
  const Vec3 h = g.half_extent_m;
  const Vec3 a = g.start_centre_m, b = g.end_centre_m;
  const double x0 = std::min(a.x, b.x) - h.x, x1 = std::max(a.x, b.x) + h.x;
  const double z0 = std::min(a.z, b.z) - h.z, z1 = std::max(a.z, b.z) + h.z;
  const std::string at = "plate_intrusion (beta_deg = " + FormatNumber(s.intruder.beta_deg) +
                         ", gamma_deg = " + FormatNumber(s.motion.gamma_deg) + "): ";
  const std::string cl = "the clearance " + FormatNumber(c) + " m (intruder.clearance_m" +
                         (s.intruder.clearance_m >= 0 ? "" : ", default 2 grain diameters") + ")";
  if (z1 > surface_z_m)
    return ValidationFail(error, at + "the plate's top rises to " + FormatNumber(z1 - surface_z_m) +
                                     " m above the bed surface during its travel (its centre is " +
                                     FormatNumber(g.DepthAt(0)) + " m deep at the start, " +
                                     FormatNumber(g.DepthAt(s.motion.travel_m)) +
                                     " m at the end): increase intruder.depth_m or shorten "
                                     "motion.travel_m or intruder.length_m");
  if (z0 < c)
    return ValidationFail(error, at + "the plate's bottom comes down to " + FormatNumber(z0) +
                                     " m above the floor, within " + cl +
                                     ": reduce intruder.depth_m or motion.travel_m, or use a deeper "
                                     "bed (bed.box_m[2])");
  if (x0 < c || x1 > lx_m - c)
    return ValidationFail(error, at + "the plate's path spans x = " + FormatNumber(x0) + " .. " +
                                     FormatNumber(x1) + " m, within " + cl + " of the end walls "
                                     "at 0 and " + FormatNumber(lx_m) +
                                     " m: shorten motion.travel_m or intruder.length_m, or use a "
                                     "longer bed (bed.box_m[0])");
  if (2.0 * h.y > ly_m - 2.0 * c)
    return ValidationFail(error, at + "the plate is " + FormatNumber(2.0 * h.y) +
                                     " m wide (intruder.width_m) in a bed " + FormatNumber(ly_m) +
                                     " m wide (bed.box_m[1]): it needs " + cl + " to each side wall");
  return true;
}

Shape IntruderSpec::MakeShape() const {
  const double hl = 0.5 * length_m;
  switch (Kind()) {
    case IntruderShape::BOX: return Shape::Box(0.5 * width_m, hl, 0.5 * (height_m > 0 ? height_m : width_m));
    case IntruderShape::CYLINDER: return Shape::Cylinder(radius_m, hl);
    case IntruderShape::HALF_CYLINDER: return Shape::HalfCylinder(radius_m, hl, segments);
    case IntruderShape::PLATE: return Shape::Plate(0.5 * thickness_m, hl, 0.5 * width_m);
  }
  return Shape::Box(0.5 * width_m, hl, 0.5 * width_m);
}

bool ExperimentScene::IsValid(std::string* error) const {
  const IntruderSpec& in = intruder;
  const auto shape = kIntruderShapeNames.Find(in.shape);
  if (!shape)
    return ValidationFail(error, "intruder.shape = '" + in.shape.substr(0, 60) +
                                     "': allowed: " + EnumAllowed<IntruderShape>());
  const bool plate_kind = kind == ExperimentKind::PLATE_DRAG || kind == ExperimentKind::PLATE_INTRUSION;
  if (plate_kind && *shape != IntruderShape::PLATE)
    return ValidationFail(error, "experiment.kind = " + ExperimentKindToString(kind) +
                                     " needs intruder.shape = plate, got '" + in.shape + "'");
  if (!plate_kind && *shape == IntruderShape::PLATE)
    return ValidationFail(error, "intruder.shape = plate needs experiment.kind = plate_drag or "
                                 "plate_intrusion");
  if (kind == ExperimentKind::BROADSIDE && in.psi_deg != 90.0)
    return ValidationFail(error, "broadside: intruder.psi_deg must be 90 (got " +
                                     FormatNumber(in.psi_deg) + ")");
  // The declared ranges (Describe), each "default" sentinel replaced by what
  // it stands for; a saved bed's [bed] holds no box to check.
  ExperimentScene eff = *this;
  if (eff.intruder.height_m < 0) eff.intruder.height_m = eff.intruder.width_m;
  if (eff.intruder.mu_body < 0) eff.intruder.mu_body = 0.0;          // the medium's
  if (eff.intruder.clearance_m < 0) eff.intruder.clearance_m = 0.0;  // 2 grain diameters
  eff.motion.average_from_m = eff.motion.AverageFrom();
  schema_util::InlineSection checked{[&eff](auto& a) {
    a.Section("intruder", eff.intruder);
    a.Section("motion", eff.motion);
    a.Section("run", eff.run);
    if (eff.bed.prepared()) a.Section("bed", eff.bed);
  }};
  if (!schema::CheckRanges(checked, error)) return false;
  if (!InRange(motion.AverageFrom(), 0.0, 0.95 * motion.travel_m))
    return ValidationFail(error, OutsideRange("motion.average_from_m", motion.AverageFrom(),
                                              "[0, 0.95 x travel_m = " +
                                                  FormatNumber(0.95 * motion.travel_m) + "] m"));
  std::string err;
  if (!in.MakeShape().IsValid(&err)) return ValidationFail(error, "intruder: " + err);
  // plate_intrusion with a prepared bed: the path is checked before any bed
  // exists, against the fill height (SetUpExperiment checks it again against
  // the measured surface, which lies a few millimetres lower).
  if (kind == ExperimentKind::PLATE_INTRUSION && bed.prepared() && bed.lx_m > 0 &&
      !CheckPlateIntrusionPath(*this, bed.height_m, bed.lx_m, bed.ly_m,
                               bed.medium.diameter_large_m, &err))
    return ValidationFail(error, err + " (checked against the fill height bed.box_m[2] = " +
                                     FormatNumber(bed.height_m) + " m)");
  return true;
}

ExperimentScene ExperimentSceneFromToml(const TomlDoc& doc) {
  CheckSectionsAreTables(doc);
  ExperimentScene s;
  s.source = doc.source();
  // Unknown keys first (a misspelled key is named as such, with the key
  // meant); then every key of ExperimentScene::Describe: types, ranges,
  // enum names and the always-required keys, absent keys keeping the
  // structs' defaults.
  schema_util::DeclareKeys(doc, "", s);
  doc.RefuseUnknownKeys();
  CheckRequiredSections(doc);
  schema::ReadToml(doc, "", s);
  if (!doc.Has("experiment.name"))
    s.name = doc.source().empty() ? std::string("experiment") : fs::path(doc.source()).stem().string();

  // [bed]: a saved bed, or the keys of a prepared one.
  BedSpec& b = s.bed;
  if (doc.Has("bed.file")) {
    for (const char* k : {"bed.medium", "bed.box_m", "bed.packing", "bed.seed", "bed.ke_threshold",
                          "bed.max_settle_time_s", "bed.steps_per_contact"})
      RefuseKey(doc, k,
                "give either bed.file (a saved bed) or the keys of a prepared bed (medium, box_m, "
                "packing, seed, ke_threshold, max_settle_time_s, steps_per_contact), not both");
    b.file = Resolve(doc, b.file).string();
  } else {
    RequireKey(doc, "bed.medium", "a prepared bed (no bed.file)");
    RequireKey(doc, "bed.box_m", "a prepared bed (no bed.file)");
    const toml::array* box = doc.root()["bed"]["box_m"].as_array();
    if (!box || box->size() != 3)
      throw Error(doc.Where("bed.box_m") + ": must be an array [lx, ly, height] of 3 numbers in m");
    const fs::path mf = Resolve(doc, b.medium_file);
    if (!fs::exists(mf))
      throw Error(doc.Where("bed.medium") + ": medium file " + mf.string() + " does not exist");
    b.medium_file = mf.string();
    b.medium = LoadMedium(mf);
    std::string err;
    if (!b.ToBedOptions(1, false).IsValid(&err)) throw Error(doc.Where("bed") + ": " + err);
  }

  // [intruder], [motion]: the keys one shape or kind needs, the others
  // refuse (all refusals first: a key in the wrong place is the likelier
  // mistake than one left out).
  IntruderSpec& in = s.intruder;
  const IntruderShape shape = in.Kind();
  const bool box = shape == IntruderShape::BOX, plate = shape == IntruderShape::PLATE;
  const bool round = shape == IntruderShape::CYLINDER || shape == IntruderShape::HALF_CYLINDER;
  struct Rule {
    std::string key;
    bool used, required;
    std::string refused, required_by;
  };
  const std::string by_shape = "intruder.shape = " + in.shape;
  std::vector<Rule> rules = {
      {"intruder.width_m", box || plate, true, "not used by " + by_shape, by_shape},
      {"intruder.height_m", box, false, "not used by " + by_shape, by_shape},
      {"intruder.radius_m", round, true, "not used by " + by_shape, by_shape},
      {"intruder.thickness_m", plate, true, "not used by " + by_shape, by_shape},
      {"intruder.segments", shape == IntruderShape::HALF_CYLINDER, false, "not used by " + by_shape, by_shape}};
  for (const auto& row : kSweepParameterNames.rows)  // the kinds' angles
    if (const std::optional<ExperimentKind> only = OnlyKindOf(row.value))
      rules.push_back({SceneKeyOf(row.value), s.kind == *only, true,
                       "only a " + ExperimentKindToString(*only) + " scene has it (this is " +
                           ExperimentKindToString(s.kind) + ")",
                       "experiment.kind = " + ExperimentKindToString(s.kind)});
  for (const Rule& r : rules)
    if (!r.used) RefuseKey(doc, r.key, r.refused);
  for (const Rule& r : rules)
    if (r.used && r.required) RequireKey(doc, r.key, r.required_by);
  // Defaults that depend on the shape or kind.
  if (box && !doc.Has("intruder.height_m")) in.height_m = in.width_m;
  if (s.kind == ExperimentKind::PLATE_INTRUSION && !doc.Has("intruder.clearance_m"))
    in.clearance_m = -1.0;  // 2 grain diameters
  // A range that depends on another key.
  MotionSpec& m = s.motion;
  if (doc.Has("motion.average_from_m") && !(m.average_from_m <= 0.95 * m.travel_m))
    throw Error(doc.Where("motion.average_from_m") + ": " + FormatNumber(m.average_from_m) +
                " is outside [0, " + FormatNumber(0.95 * m.travel_m) + "] (at most 0.95 x travel_m)");

  std::string err;
  if (!s.IsValid(&err)) throw Error(doc.source() + ": " + err);
  return s;
}

ExperimentScene LoadExperimentScene(const fs::path& path) {
  const std::string text = ReadFile(path);
  ExperimentScene s = ExperimentSceneFromToml(TomlDoc::FromString(text, path.string()));
  s.text_hash = Fnv1a64Hex(text);
  return s;
}

const std::vector<std::string>& SweepableParameters() {
  static const std::vector<std::string> k = [] {
    std::vector<std::string> v;
    for (const auto& row : kSweepParameterNames.rows) v.emplace_back(row.name);
    return v;
  }();
  return k;
}

bool KindHasParameter(ExperimentKind kind, const std::string& name) {
  const std::optional<SweepParameter> p = kSweepParameterNames.Find(name);
  if (!p) return false;
  const std::optional<ExperimentKind> only = OnlyKindOf(*p);
  return !only || *only == kind;
}

std::vector<std::string> KindAngleParameters(ExperimentKind kind) {
  std::vector<std::string> out;
  for (const auto& row : kSweepParameterNames.rows)
    if (OnlyKindOf(row.value) == kind) out.emplace_back(row.name);
  return out;
}

void SetSweptParameter(ExperimentScene* s, const std::string& name, double value) {
  const SweepParameter p = ParseEnum<SweepParameter>(name, "sweep parameter");
  if (!std::isfinite(value)) throw Error("sweep " + name + ": " + FormatNumber(value) + " is not finite");
  if (const auto only = OnlyKindOf(p); only && s->kind != *only)
    throw Error("sweep " + name + ": only a " + ExperimentKindToString(*only) + " scene has " + name +
                " (this is " + ExperimentKindToString(s->kind) + ")");
  const schema::Spec& spec = SceneSpec(SceneKeyOf(p));  // the scene key's declared range
  if (!InRange(value, spec.lo, spec.hi))
    throw Error(OutsideRange("sweep " + name, value, schema::RangeText(spec) + " " + UnitOf(name)));
  SweptField(*s, p) = value;
}

double GetSweptParameter(const ExperimentScene& s, const std::string& name) {
  return SweptField(s, ParseEnum<SweepParameter>(name, "sweep parameter"));
}

Simulation LoadOrPrepareBed(const ExperimentScene& scene, const SetUpOptions& o, std::string* path) {
  const int threads = o.threads > 0 ? o.threads : scene.run.threads;
  if (!scene.bed.prepared()) {
    if (path) *path = scene.bed.file;
    return RestoreSimulation(LoadState(scene.bed.file), threads);
  }
  return LoadOrPrepareCachedBed(scene.bed.ToBedOptions(threads, o.progress), CacheDir(o),
                                scene.name, path);
}

PreparedExperiment SetUpExperiment(const ExperimentScene& scene, const SetUpOptions& o) {
  std::string err;
  if (!scene.IsValid(&err)) throw Error(scene.source + ": " + err);
  const int threads = o.threads > 0 ? o.threads : scene.run.threads;
  std::string bed_path;
  const Simulation bed = LoadOrPrepareBed(scene, o, &bed_path);
  const BedInfo info = MeasureBed(bed);
  Scene sc = bed.scene();
  sc.background_damping_per_s = 0.0;
  sc.mu_pp_override = -1.0;
  Particles p = bed.particles();
  for (Vec3& v : p.v) v = {};  // start from rest (the settled bed's residual creep removed)
  const double surface = info.height_m;
  if (!(surface > 0)) throw Error("bed " + bed_path + ": could not measure its surface height");
  const double lx = sc.box_m.x, ly = sc.box_m.y;
  const double d = 2.0 * sc.MaxRadius();

  // Pose: orientation by kind, then placed so that the body's vertical
  // mid-point is depth_m below the surface, centred in y, its trailing
  // extent clearance_m from the x- wall (plate_intrusion: placed by
  // PlateIntrusionGeometry, its whole path checked against the measured
  // surface; IsValid checked it against the fill height).
  const Shape shape = scene.intruder.MakeShape();
  Pose pose = Orientation(scene);
  Vec3 velocity{scene.motion.speed_m_s, 0.0, 0.0};
  auto where = [&]() { return scene.source + ": " + scene.name + ": "; };
  if (scene.kind == ExperimentKind::PLATE_INTRUSION) {
    if (!CheckPlateIntrusionPath(scene, surface, lx, ly, d, &err))
      throw Error(where() + err + " (bed surface measured at " + FormatNumber(surface) + " m)");
    const PlateIntrusionPath g = PlateIntrusionGeometry(scene, surface, lx, ly);
    pose.origin = g.start_centre_m;
    velocity = g.velocity_m_s;
  } else {
    Vec3 c, h;
    LabBox(shape, pose, &c, &h);
    pose.origin = {scene.intruder.clearance_m + h.x - c.x, 0.5 * ly - c.y,
                   surface - scene.intruder.depth_m - c.z};
    const double lead_end = pose.origin.x + c.x + h.x + scene.motion.travel_m;
    if (lead_end > lx - 2.0 * d)
      throw Error(where() + "the body's leading extent reaches x = " + FormatNumber(lead_end) +
                  " m at the end of its travel, closer than 2 grain diameters to the far wall at " +
                  FormatNumber(lx) + " m (shorten motion.travel_m or intruder.clearance_m, or use a "
                  "longer bed)");
    if (2.0 * h.y > ly - 2.0 * d)
      throw Error(where() + "the body spans " + FormatNumber(2.0 * h.y) +
                  " m across the bed, which is " + FormatNumber(ly) +
                  " m wide; it needs one grain diameter to each side wall");
    const double bottom = pose.origin.z + c.z - h.z, top = pose.origin.z + c.z + h.z;
    if (bottom < 2.0 * d)
      throw Error(where() + "the body's bottom is " + FormatNumber(bottom) +
                  " m above the floor, less than 2 grain diameters (reduce intruder.depth_m = " +
                  FormatNumber(scene.intruder.depth_m) + " m)");
    if (top > surface)
      throw Error(where() + "the body's top is above the bed surface (depth_m = " +
                  FormatNumber(scene.intruder.depth_m) + " m < half its height " + FormatNumber(h.z) +
                  " m)");
  }

  EngineOptions eo;
  SetTimeStep(sc, std::max(scene.run.max_impact_speed_m_s, 2.0 * scene.motion.speed_m_s),
              scene.run.steps_per_contact, &eo);
  eo.min_steps_per_contact = 10.0;
  eo.threads = threads;
  const long relax_steps = std::lround(scene.motion.relax_s / eo.dt_s);
  const long motion_steps = std::max(1L, std::lround(scene.motion.travel_m / scene.motion.speed_m_s / eo.dt_s));

  Motion mo;
  mo.kind = Motion::Kind::PRESCRIBED;
  mo.velocity_m_s = velocity;
  mo.start_time_s = static_cast<double>(relax_steps) * eo.dt_s;
  ContactParams cp = sc.medium.ParticleBody();
  if (scene.intruder.mu_body >= 0) cp.mu = scene.intruder.mu_body;
  auto body = std::make_shared<RigidIntruder>(shape, pose, mo, cp, scene.name);
  const long removed = RemoveOverlappingParticles(*body, scene.run.insert_margin_m, &p, sc.species);
  if (p.size() == 0) throw Error(where() + "no grains are left after inserting the body");

  Simulation sim(sc, std::move(p), eo);
  if (scene.kind == ExperimentKind::PLATE_DRAG)
    sim.AddIntruder(std::make_shared<StrictPlateFaces>(body));
  else
    sim.AddIntruder(body);
  sim.RecomputeForces();
  // Relaxation with the body held (its motion starts at start_time_s): the
  // grains above the body's cavity settle onto it (docs/dem-experiments.md).
  long done = 0;
  while (done < relax_steps) {
    if (InterruptRequested()) throw Error(where() + "interrupted during the relaxation");
    const long chunk = std::min(1000L, relax_steps - done);
    sim.Advance(chunk);
    done += chunk;
  }
  PreparedExperiment prep{std::move(sim), body, scene, bed_path, surface, info.volume_fraction,
                          info.n, removed, mo.start_time_s, 0.0, motion_steps};
  prep.end_time_s = prep.start_time_s + static_cast<double>(motion_steps) * eo.dt_s;
  return prep;
}

Vec3 ForceSeries::Group(std::size_t k, const std::string& group, const Shape& shape) const {
  const auto g = shape.FaceGroups();
  Vec3 s{};
  for (std::size_t f = 0; f < g.size(); ++f)
    if (g[f] == group) s += face_N.at(k).at(f);
  return s;
}

const BlockAverage& ExperimentResult::Get(const std::string& name) const {
  for (const auto& [k, v] : quantities)
    if (k == name) return v;
  std::string have;
  for (const auto& q : quantities) have += (have.empty() ? "" : ", ") + q.first;
  throw Error("experiment result has no quantity '" + name + "' (it has: " + have + ")");
}

bool ExperimentResult::Has(const std::string& name) const {
  for (const auto& q : quantities)
    if (q.first == name) return true;
  return false;
}

std::string ExperimentResult::BriefReport() const {
  std::ostringstream os;
  os << EnumName(status) << ": " << message;
  for (const auto& [k, v] : quantities)
    os << "\n  " << k << " = " << FormatNumber(v.mean) << " +- " << FormatNumber(v.standard_error);
  return os.str();
}

void ReduceSeries(const ExperimentScene& scene, const Shape& shape, double /*start_time_s*/,
                  ExperimentResult* r) {
  const ForceSeries& s = r->series;
  const std::size_t n = s.time_s.size();
  const double from = scene.motion.AverageFrom();
  double t0 = -1, t1 = -1;
  for (std::size_t k = 0; k < n; ++k) {
    if (s.travel_m[k] < from) continue;
    if (t0 < 0) t0 = s.time_s[k];
    t1 = s.time_s[k];
  }
  if (t0 < 0 || !(t1 > t0))
    throw Error(scene.name + ": no force samples in the steady window (travel >= " +
                FormatNumber(from) + " m)");
  r->window_start_s = t0;
  r->window_end_s = t1;
  const int blocks = scene.run.blocks;
  std::vector<std::pair<std::string, std::vector<double>>> cols;
  auto col = [&](const std::string& name) -> std::vector<double>& {
    cols.emplace_back(name, std::vector<double>(n));
    return cols.back().second;
  };
  std::string main;
  if (scene.kind == ExperimentKind::ROD_DRAG) {
    const double psi = scene.intruder.psi_deg * kDeg;
    const Vec3 t{std::cos(psi), std::sin(psi), 0}, nn{std::sin(psi), -std::cos(psi), 0};
    const int lead_cap = FaceIndex(shape, "cap+");  // body +y = t: the leading cap for ψ < 90°
    std::vector<std::vector<double>> v(7, std::vector<double>(n));
    for (std::size_t k = 0; k < n; ++k) {
      const Vec3 side = s.Group(k, "side", shape);
      const Vec3 cap = s.face_N[k][static_cast<std::size_t>(lead_cap)];
      const Vec3 tot = s.total_N[k];
      v[0][k] = -Dot(side, nn);  // Eq. 13 sidewall F⊥
      v[1][k] = -Dot(side, t);   // Eq. 13 sidewall F∥
      v[2][k] = -Dot(cap, nn);   // end cap, rod frame (across the axis)
      v[3][k] = -Dot(cap, t);    // end cap, rod frame (along the axis)
      v[4][k] = -Dot(tot, nn);
      v[5][k] = -Dot(tot, t);
      v[6][k] = tot.z;
    }
    const char* names[7] = {"F_perp_side_N", "F_par_side_N", "F_perp_cap_N", "F_par_cap_N",
                            "F_perp_total_N", "F_par_total_N", "F_z_total_N"};
    for (int q = 0; q < 7; ++q) col(names[q]) = v[static_cast<std::size_t>(q)];
    main = "F_perp_total_N";
    if (scene.intruder.psi_deg < 5.0) main = "F_par_total_N";
  } else if (scene.kind == ExperimentKind::PLATE_DRAG) {
    const double a = scene.intruder.alpha_deg * kDeg;
    const Vec3 nn{std::sin(a), 0, -std::cos(a)}, t{std::cos(a), 0, std::sin(a)};
    // The leading face: the plate's "front" group (its +x face, whose
    // outward normal is n).
    int front = -1;
    const auto groups = shape.FaceGroups();
    for (std::size_t f = 0; f < groups.size() && front < 0; ++f)
      if (groups[f] == "front") front = static_cast<int>(f);
    if (front < 0) throw Error(scene.name + ": the plate has no 'front' face group");
    const double area = shape.FaceAreas().at(static_cast<std::size_t>(front));
    std::vector<std::vector<double>> v(6, std::vector<double>(n));
    for (std::size_t k = 0; k < n; ++k) {
      const Vec3 f = s.face_N[k][static_cast<std::size_t>(front)];
      v[0][k] = -Dot(f, nn) / area;  // σ (compression > 0)
      v[1][k] = Dot(f, t) / area;    // τ (> 0: grains slide up the face)
      v[2][k] = f.x / area;          // f_x = −σ sin α + τ cos α
      v[3][k] = f.z / area;          // f_z =  σ cos α + τ sin α
      v[4][k] = s.total_N[k].x;
      v[5][k] = s.total_N[k].z;
    }
    col("sigma_Pa") = v[0];
    col("tau_Pa") = v[1];
    col("f_x_Pa") = v[2];
    col("f_z_Pa") = v[3];
    col("F_x_total_N") = v[4];
    col("F_z_total_N") = v[5];
    main = "sigma_Pa";
  } else if (scene.kind == ExperimentKind::PLATE_INTRUSION) {
    // Li 2013's stress per unit depth from the TOTAL force on the plate (all
    // faces, as Li measured the whole plate), each sample normalised by the
    // depth of the centre at that sample: z_c = depth_m + (s − s_mid) sin γ
    // for travel s (PlateIntrusionPath::DepthAt; the surface cancels).
    const PlateIntrusionPath g = PlateIntrusionGeometry(scene, 0.0, 0.0, 0.0);
    const double area = scene.intruder.length_m * scene.intruder.width_m;  // one face
    std::vector<double> ax(n), az(n), fx(n), fz(n), zc(n);
    for (std::size_t k = 0; k < n; ++k) {
      zc[k] = g.DepthAt(s.travel_m[k]);
      if (!(zc[k] > 0))
        throw Error(scene.name + ": the plate's centre is at depth " + FormatNumber(zc[k]) +
                    " m at travel " + FormatNumber(s.travel_m[k]) + " m (above the surface)");
      fx[k] = s.total_N[k].x;
      fz[k] = s.total_N[k].z;
      ax[k] = -fx[k] / (area * zc[k]);  // > 0: opposes +x
      az[k] = fz[k] / (area * zc[k]);   // > 0: up
    }
    col("alpha_x_N_m3") = ax;
    col("alpha_z_N_m3") = az;
    col("F_x_N") = fx;
    col("F_z_N") = fz;
    col("depth_m") = zc;
    main = "alpha_z_N_m3";  // or alpha_x_N_m3, whichever is larger (below)
  } else {
    std::vector<double> fx(n), fz(n), dr(n), li(n);
    for (std::size_t k = 0; k < n; ++k) {
      fx[k] = s.total_N[k].x;
      fz[k] = s.total_N[k].z;
      dr[k] = -fx[k];
      li[k] = fz[k];
    }
    col("F_x_N") = fx;
    col("F_z_N") = fz;
    col("drag_N") = dr;
    col("lift_N") = li;
    main = "drag_N";
  }
  r->quantities.clear();
  for (const auto& [name, values] : cols)
    r->quantities.emplace_back(name, BlockAverageInWindow(s.time_s, values, t0, t1, blocks,
                                                          scene.name + " " + name));
  if (scene.kind == ExperimentKind::PLATE_DRAG) {
    // μ_peff = τ/σ from the means; standard error by first-order propagation.
    const BlockAverage sg = r->Get("sigma_Pa"), ta = r->Get("tau_Pa");
    BlockAverage mu = sg;
    mu.mean = ta.mean / sg.mean;
    mu.standard_error = std::fabs(mu.mean) *
                        std::sqrt(std::pow(ta.standard_error / ta.mean, 2) +
                                  std::pow(sg.standard_error / sg.mean, 2));
    if (!std::isfinite(mu.standard_error))
      mu.standard_error = std::hypot(ta.standard_error, std::fabs(mu.mean) * sg.standard_error) /
                          std::fabs(sg.mean);
    r->quantities.insert(r->quantities.begin() + 2, {"mu_peff", mu});
  }
  if (scene.kind == ExperimentKind::PLATE_INTRUSION &&
      std::fabs(r->Get("alpha_x_N_m3").mean) > std::fabs(r->Get("alpha_z_N_m3").mean))
    main = "alpha_x_N_m3";
  // Drift: second half of the window against the first half.
  for (const auto& [name, values] : cols) {
    if (name != main) continue;
    double a = 0, b = 0;
    long na = 0, nb = 0;
    const double tm = 0.5 * (t0 + t1);
    for (std::size_t k = 0; k < n; ++k) {
      if (s.time_s[k] < t0 || s.time_s[k] > t1) continue;
      if (s.time_s[k] < tm) { a += values[k]; ++na; } else { b += values[k]; ++nb; }
    }
    const double mean = r->Get(name).mean;
    r->drift_rel = (na > 0 && nb > 0 && mean != 0) ? (b / nb - a / na) / std::fabs(mean) : 0.0;
  }
}

ExperimentResult RunExperiment(PreparedExperiment& prep, const RunExperimentOptions& o) {
  using Clock = std::chrono::steady_clock;
  const auto t_wall0 = Clock::now();
  ProgressLine line;  // in place on a terminal, whole lines every 10 s in a log
  ExperimentResult r;
  const ExperimentScene& scene = prep.scene;
  RigidIntruder& body = *prep.body;
  Simulation& sim = prep.sim;
  const Shape& shape = body.shape();
  const std::size_t nf = static_cast<std::size_t>(shape.FaceCount());
  ForceSeries& s = r.series;
  s.groups = shape.FaceGroups();
  const long every = scene.run.sample_every;
  std::vector<Vec3> acc(nf);
  double acc_contacts = 0.0;
  long in_sample = 0;
  const Vec3 x0 = body.pose().origin;
  const long total = prep.motion_steps;
  r.status = ExperimentStatus::COMPLETED;
  r.message = "dragged " + FormatNumber(scene.motion.travel_m) + " m at " +
              FormatNumber(scene.motion.speed_m_s) + " m/s";
  long done = 0;
  for (; done < total; ++done) {
    if ((done & 127) == 0 && InterruptRequested()) {
      r.status = ExperimentStatus::INTERRUPTED;
      r.message = "interrupted by a signal after " + std::to_string(done) + " of " +
                  std::to_string(total) + " steps";
      break;
    }
    sim.Advance(1);
    const auto& ff = body.face_forces();
    for (std::size_t f = 0; f < nf; ++f) acc[f] += ff[f];
    acc_contacts += static_cast<double>(body.contacts());
    if (++in_sample == every || done + 1 == total) {
      const double inv = 1.0 / static_cast<double>(in_sample);
      std::vector<Vec3> fs(nf);
      Vec3 tot{};
      for (std::size_t f = 0; f < nf; ++f) {
        fs[f] = inv * acc[f];
        tot += fs[f];
        acc[f] = {};
      }
      const double t_mid = sim.time() - 0.5 * static_cast<double>(in_sample - 1) * sim.dt();
      s.time_s.push_back(t_mid);
      s.travel_m.push_back(scene.motion.speed_m_s * (t_mid - prep.start_time_s));
      s.face_N.push_back(std::move(fs));
      s.total_N.push_back(tot);
      s.contacts.push_back(inv * acc_contacts);
      acc_contacts = 0.0;
      in_sample = 0;
    }
    if (o.on_progress && (done & 255) == 0) o.on_progress(done + 1, total);
    if (o.progress && (done & 255) == 0 && line.Due()) {
      const double el = std::chrono::duration<double>(Clock::now() - t_wall0).count();
      const double rate = static_cast<double>(done + 1) / el;
      const double eta = static_cast<double>(total - done - 1) / rate;
      char buf[512];
      std::snprintf(buf, sizeof buf, "[%s] step %ld/%ld  travel %.4g m  F = (%.3g, %.3g, %.3g) N  ETA %02ld:%02ld",
                    o.label.c_str(), done + 1, total, Norm(body.pose().origin - x0),
                    s.total_N.empty() ? 0.0 : s.total_N.back().x,
                    s.total_N.empty() ? 0.0 : s.total_N.back().y,
                    s.total_N.empty() ? 0.0 : s.total_N.back().z, static_cast<long>(eta) / 60,
                    static_cast<long>(eta) % 60);
      line.Print(buf);
    }
  }
  if (o.progress) line.Finish();
  r.particles = static_cast<long>(sim.particles().size());
  r.removed_particles = prep.removed_particles;
  r.volume_fraction = prep.volume_fraction;
  r.wall_seconds = std::chrono::duration<double>(Clock::now() - t_wall0).count();
  r.particle_steps_per_second =
      r.wall_seconds > 0 ? static_cast<double>(done) * static_cast<double>(r.particles) / r.wall_seconds : 0;
  if (r.status == ExperimentStatus::COMPLETED) ReduceSeries(scene, shape, prep.start_time_s, &r);
  return r;
}

ExperimentResult RunExperiment(const ExperimentScene& scene, const SetUpOptions& setup,
                               const RunExperimentOptions& options) {
  PreparedExperiment prep = SetUpExperiment(scene, setup);
  return RunExperiment(prep, options);
}

}  // namespace grft::dem
