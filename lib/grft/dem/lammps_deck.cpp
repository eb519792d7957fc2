// Writing a LAMMPS run (lammps.hpp, ExportLammps): the data file, the deck
// and grft-export.toml for a simulation's current state. The deck is
// written section by section, each by its own function below, in the order
// LAMMPS reads them: header and data, groups, pair coefficients, neighbour
// lists and integration, container walls, the intruder (a moving region
// with per-face force accounting, or a FREE sphere atom), the force output
// and the run.
#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>

#include "grft/core/error.hpp"
#include "grft/core/files.hpp"
#include "grft/core/toml_util.hpp"
#include "grft/core/units.hpp"
#include "grft/dem/lammps.hpp"
#include "grft/dem/lammps_detail.hpp"

namespace fs = std::filesystem;

namespace grft::dem {

using lammps_detail::ForceColumns;
using lammps_detail::Join;
using lammps_detail::Normalized;
using lammps_detail::Num;

namespace {

std::string TomlVec(Vec3 v) { return "[" + Num(v.x) + ", " + Num(v.y) + ", " + Num(v.z) + "]"; }

// Displacement of a PRESCRIBED motion at time t (intruder.hpp: x(t) = x0 +
// v τ + A sin(2π f τ), τ = max(t − t_start, 0)).
Vec3 Displacement(const Motion& m, double t) {
  if (m.kind != Motion::Kind::PRESCRIBED) return {};
  const double tau = std::max(t - m.start_time_s, 0.0);
  return tau * m.velocity_m_s + std::sin(2.0 * kPi * m.frequency_Hz * tau) * m.amplitude_m;
}

// Rotation (columns ex, ey, ez) as an axis and an angle [rad].
void AxisAngle(const Pose& p, Vec3* axis, double* angle) {
  const double R[3][3] = {{p.ex.x, p.ey.x, p.ez.x}, {p.ex.y, p.ey.y, p.ez.y}, {p.ex.z, p.ey.z, p.ez.z}};
  const double tr = R[0][0] + R[1][1] + R[2][2];
  const double c = std::clamp(0.5 * (tr - 1.0), -1.0, 1.0);
  *angle = std::acos(c);
  Vec3 a{R[2][1] - R[1][2], R[0][2] - R[2][0], R[1][0] - R[0][1]};
  if (Norm(a) > 1e-9) {
    *axis = Normalized(a);
    return;
  }
  if (c > 0) {  // identity
    *axis = {0, 0, 1};
    *angle = 0.0;
    return;
  }
  // angle = π: axis from the largest diagonal of (R + I)/2 = a aᵀ.
  int k = 0;
  for (int i = 1; i < 3; ++i)
    if (R[i][i] > R[k][k]) k = i;
  double col[3];
  for (int i = 0; i < 3; ++i) col[i] = 0.5 * (R[i][k] + (i == k ? 1.0 : 0.0));
  *axis = Normalized({col[0], col[1], col[2]});
}

// LAMMPS's wall-contact effective radius for a grain of radius r on the
// intruder's surface (header comment of lammps.hpp).
double RegionEffectiveRadius(const Shape& s, double r) {
  switch (s.kind) {
    case ShapeKind::SPHERE: return r * s.radius_m / (r + s.radius_m);
    case ShapeKind::CYLINDER: return r * 2.0 * s.radius_m / (r + 2.0 * s.radius_m);
    default: return r;
  }
}

// What every section needs to know about the export.
struct Export {
  Export(const Simulation& s, const RigidIntruder* b, const LammpsRunSpec& r)
      : sim(s), sc(s.scene()), p(s.particles()), body(b), spec(r) {}
  const Simulation& sim;
  const Scene& sc;
  const Particles& p;
  const RigidIntruder* body;  ///< may be null
  const LammpsRunSpec& spec;
  std::size_t ns = 0;         ///< grain species (LAMMPS types 1..ns)
  double dt = 0.0;
  bool free_sphere = false;   ///< the body is a LAMMPS atom of type ns + 1
  long n_atoms = 0;
  long body_id = 0;           ///< atom id of a FREE sphere (0: none)
  long first = 0, last = 0;   ///< steps
};

// One `fix wall/gran` container wall.
struct WallCmd {
  std::string axis, lo = "NULL", hi = "NULL";
  double mu = 0;
  std::string label;
};

// The simulation box (grains, a FREE sphere, walls, plus a margin) and the
// walls as LAMMPS planes.
struct Geometry {
  Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  std::vector<WallCmd> walls;
};

// Throws for what LAMMPS cannot express (the header of lammps.hpp).
void CheckExportable(const Simulation& sim, const RigidIntruder* body, const LammpsRunSpec& spec) {
  std::string err;
  if (!spec.IsValid(&err)) throw Error("LAMMPS export: " + err);
  const std::size_t ns = sim.scene().species.size();
  if (ns == 0 || ns > 250) throw Error("LAMMPS export: the scene has no species");
  if (!body) return;
  const bool free_sphere = body->motion().kind == Motion::Kind::FREE;
  const ShapeKind k = body->shape().kind;
  if (k == ShapeKind::PRISM)
    throw Error("LAMMPS export: intruder '" + body->name() +
                "' is a prism; LAMMPS regions express box, plate, cylinder and sphere "
                "intruders only");
  if (free_sphere && k != ShapeKind::SPHERE)
    throw Error("LAMMPS export: intruder '" + body->name() + "' has FREE motion but is a " +
                ShapeKindToString(k) +
                "; only a FREE sphere can be exported (as a LAMMPS atom), other shapes need "
                "PRESCRIBED or FIXED motion");
  if (std::fabs(body->time() - sim.time()) > 0.5 * sim.dt())
    throw Error("LAMMPS export: the intruder's time " + FormatNumber(body->time()) +
                " s differs from the simulation's " + FormatNumber(sim.time()) + " s");
}

// The box: the walls' extent (axis-aligned walls only), then the particles.
Geometry BoxAndWalls(const Export& x) {
  Geometry g;
  Vec3& lo = g.lo;
  Vec3& hi = g.hi;
  auto grow = [&](Vec3 c, double r) {
    lo = {std::min(lo.x, c.x - r), std::min(lo.y, c.y - r), std::min(lo.z, c.z - r)};
    hi = {std::max(hi.x, c.x + r), std::max(hi.y, c.y + r), std::max(hi.z, c.z + r)};
  };
  for (std::size_t i = 0; i < x.p.size(); ++i) grow(x.p.x[i], x.sc.species[x.p.species[i]].radius_m);
  if (x.free_sphere) grow(x.body->pose().origin, x.body->shape().radius_m);
  for (const PlaneWall& w : x.sc.walls) {
    const Vec3 n = w.normal;
    int ax = -1;
    double sign = 0;
    const double c[3] = {n.x, n.y, n.z};
    for (int k = 0; k < 3; ++k)
      if (std::fabs(std::fabs(c[k]) - 1.0) < 1e-12) {
        ax = k;
        sign = c[k] > 0 ? 1.0 : -1.0;
      }
    if (ax < 0)
      throw Error("LAMMPS export: wall '" + w.label + "' with normal (" + FormatNumber(n.x) + ", " +
                  FormatNumber(n.y) + ", " + FormatNumber(n.z) +
                  ") is not axis-aligned; fix wall/gran expresses xplane/yplane/zplane walls only");
    WallCmd wc;
    wc.axis = std::string(1, "xyz"[ax]) + "plane";
    wc.mu = w.mu;
    wc.label = w.label;
    const double pos = sign * w.offset_m;  // n·x = offset with n = ±e_k
    if (sign > 0) wc.lo = Num(pos);
    else wc.hi = Num(pos);
    double* plo = ax == 0 ? &lo.x : ax == 1 ? &lo.y : &lo.z;
    double* phi = ax == 0 ? &hi.x : ax == 1 ? &hi.y : &hi.z;
    if (sign > 0) *plo = std::min(*plo, pos);
    else *phi = std::max(*phi, pos);
    g.walls.push_back(wc);
  }
  const double margin = 2.0 * x.sc.MaxRadius();
  lo = lo - Vec3{margin, margin, margin};
  hi = hi + Vec3{margin, margin, margin};
  return g;
}

// grft.data (read_data, atom_style sphere): grains and a FREE sphere.
std::string DataFile(const Export& x, const Geometry& g) {
  const Scene& sc = x.sc;
  const Particles& p = x.p;
  std::ostringstream os;
  os.precision(17);
  os << "LAMMPS data file written by grft (" << x.spec.name << ", step " << x.sim.step() << ")\n\n"
     << x.n_atoms << " atoms\n" << x.ns + (x.free_sphere ? 1 : 0) << " atom types\n"
     << g.lo.x << " " << g.hi.x << " xlo xhi\n" << g.lo.y << " " << g.hi.y << " ylo yhi\n" << g.lo.z << " "
     << g.hi.z << " zlo zhi\n\nAtoms # sphere\n\n";
  // atom_style sphere: id type diameter density x y z
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Species& s = sc.species[p.species[i]];
    const double rho = s.mass_kg / (4.0 / 3.0 * kPi * std::pow(s.radius_m, 3));
    os << i + 1 << " " << p.species[i] + 1 << " " << 2 * s.radius_m << " " << rho << " "
       << p.x[i].x << " " << p.x[i].y << " " << p.x[i].z << "\n";
  }
  if (x.free_sphere) {
    const double R = x.body->shape().radius_m;
    const double rho = x.body->motion().mass_kg / (4.0 / 3.0 * kPi * R * R * R);
    const Vec3 o = x.body->pose().origin;
    os << x.body_id << " " << x.ns + 1 << " " << 2 * R << " " << rho << " " << o.x << " " << o.y
       << " " << o.z << "\n";
  }
  os << "\nVelocities\n\n";
  for (std::size_t i = 0; i < p.size(); ++i)
    os << i + 1 << " " << p.v[i].x << " " << p.v[i].y << " " << p.v[i].z << " 0 0 0\n";
  if (x.free_sphere) {
    const Vec3 v = x.body->velocity();
    os << x.body_id << " " << v.x << " " << v.y << " " << v.z << " 0 0 0\n";
  }
  return os.str();
}

// Comments, units, the data file and the starting step.
void DeckHeader(const Export& x, std::ostream& in) {
  in << "# LAMMPS deck written by grft dem export-lammps: " << x.spec.name << "\n"
     << "# " << x.p.size() << " grains of " << x.sc.medium.name << ", dt = " << x.dt << " s, steps "
     << x.first << " -> " << x.last << "\n"
     << "# Eq. 29 of the thesis mapped onto pair_style granular (docs/dem-lammps.md):\n"
     << "#   k_N = k / sqrt(R_eff), eta_n0 = G_n / (m_eff sqrt(R_eff)), x_t and mu unchanged.\n"
     << "# Run: lmp -in " << kLammpsDeckFile << "   or   mpirun -np N lmp -in " << kLammpsDeckFile
     << "\n"
     << "units si\natom_style sphere\natom_modify map array\nboundary f f m\n"
     << "comm_modify vel yes\nread_data " << kLammpsDataFile << "\nreset_timestep " << x.first
     << "\n";
}

// One group per species (sp1, sp2, ...), `grains` for all of them, and
// `gbody` for a FREE sphere.
void DeckGroups(const Export& x, std::ostream& in) {
  std::string grains = "grains type";
  for (std::size_t a = 0; a < x.ns; ++a) {
    in << "group sp" << a + 1 << " type " << a + 1 << "\n";
    grains += " " + std::to_string(a + 1);
  }
  in << "group " << grains << "\n";
  if (x.free_sphere) in << "group gbody type " << x.ns + 1 << "\n";
}

// pair_style granular: one coefficient set per species pair (exact R_eff,
// m_eff), and for a FREE sphere one per species with the body.
void DeckPairCoefficients(const Export& x, std::ostream& in) {
  const Scene& sc = x.sc;
  in << "pair_style granular\n";
  const ContactParams pp = sc.ParticleParticle();
  for (std::size_t a = 0; a < x.ns; ++a)
    for (std::size_t b = a; b < x.ns; ++b) {
      const Species &sa = sc.species[a], &sb = sc.species[b];
      const double R = sa.radius_m * sb.radius_m / (sa.radius_m + sb.radius_m);
      const double me = sa.mass_kg * sb.mass_kg / (sa.mass_kg + sb.mass_kg);
      in << "pair_coeff " << a + 1 << " " << b + 1 << " " << LammpsGranularArgs(pp, R, me) << "\n";
    }
  if (!x.free_sphere) return;
  const double R = x.body->shape().radius_m, M = x.body->motion().mass_kg;
  for (std::size_t a = 0; a < x.ns; ++a) {
    const Species& sa = sc.species[a];
    const double Re = sa.radius_m * R / (sa.radius_m + R);
    const double me = sa.mass_kg * M / (sa.mass_kg + M);
    in << "pair_coeff " << a + 1 << " " << x.ns + 1 << " "
       << LammpsGranularArgs(x.body->Params(), Re, me) << "\n";
  }
  // The intruder never touches itself; a zero-stiffness coefficient set.
  ContactParams none = x.body->Params();
  none.k = 0;
  none.gn = 0;
  none.mu = 0;
  in << "pair_coeff " << x.ns + 1 << " " << x.ns + 1 << " " << LammpsGranularArgs(none, R, 0.5 * M)
     << "\n";
}

// Neighbour lists (grft's skin), velocity Verlet, gravity on the grains and
// on a FREE sphere.
void DeckIntegration(const Export& x, std::ostream& in) {
  const double skin = x.sim.options().skin_fraction * 2.0 * x.sc.MaxRadius();
  in << "neighbor " << skin << (x.free_sphere ? " multi" : " bin") << "\n"
     << "neigh_modify delay 0 every 1 check yes\n";
  in << "fix gnve all nve\n";
  const double g = Norm(x.sc.gravity);
  if (g > 0) {
    const Vec3 gh = (1.0 / g) * x.sc.gravity;
    in << "fix ggrav grains gravity " << g << " vector " << gh.x << " " << gh.y << " " << gh.z
       << "\n";
  }
  if (x.free_sphere) {
    const Vec3 gb = x.body->motion().gravity_m_s2;
    const double gbn = Norm(gb);
    if (gbn > 0)
      in << "fix gbgrav gbody gravity " << gbn << " vector " << gb.x / gbn << " " << gb.y / gbn
         << " " << gb.z / gbn << "\n";
  }
}

// Container walls: one fix per wall and species (R_eff = r, m_eff = m).
void DeckWalls(const Export& x, const std::vector<WallCmd>& walls, std::ostream& in) {
  const Scene& sc = x.sc;
  for (std::size_t w = 0; w < walls.size(); ++w) {
    const ContactParams wp{sc.medium.hardness_k, sc.medium.damping_gn, walls[w].mu,
                           sc.medium.tangential_damping_ratio};
    for (std::size_t a = 0; a < x.ns; ++a)
      in << "fix gwall" << w << "_" << a + 1 << " sp" << a + 1 << " wall/gran granular "
         << LammpsGranularArgs(wp, sc.species[a].radius_m, sc.species[a].mass_kg) << " "
         << walls[w].axis << " " << walls[w].lo << " " << walls[w].hi << "  # " << walls[w].label
         << "\n";
  }
}

// The origin of a region body (v_gox, v_goy, v_goz), its velocity (v_gvx,
// ...) and, when it moves, its displacement (v_gdx, ...) as equal-style
// variables of the time v_gt; o0 is the origin at τ = 0.
void DeckRegionMotion(const Motion& m, Vec3 o0, bool moving, std::ostream& in) {
  if (moving) {
    const Vec3 v = m.velocity_m_s, A = m.amplitude_m;
    const double w = 2.0 * kPi * m.frequency_Hz;
    // τ = max(t − t_start, 0) (LAMMPS's max() is a vector function: use a step)
    in << "variable gon equal v_gt>" << m.start_time_s << "\n"
       << "variable gtau equal (v_gt-" << m.start_time_s << ")*v_gon\n";
    const char* c = "xyz";
    const double vv[3] = {v.x, v.y, v.z}, aa[3] = {A.x, A.y, A.z};
    const double oo[3] = {o0.x, o0.y, o0.z};
    for (int k = 0; k < 3; ++k) {
      in << "variable gd" << c[k] << " equal " << vv[k] << "*v_gtau+" << aa[k] << "*sin(" << w
         << "*v_gtau)\n"
         << "variable go" << c[k] << " equal " << oo[k] << "+v_gd" << c[k] << "\n"
         << "variable gv" << c[k] << " equal (" << vv[k] << "+" << aa[k] * w << "*cos(" << w
         << "*v_gtau))*v_gon\n";
    }
  } else {
    in << "variable gox equal " << o0.x << "\nvariable goy equal " << o0.y
       << "\nvariable goz equal " << o0.z << "\n"
       << "variable gvx equal 0.0\nvariable gvy equal 0.0\nvariable gvz equal 0.0\n";
  }
  in << "variable gpx equal v_gox\nvariable gpy equal v_goy\nvariable gpz equal v_goz\n";
}

// `region gbody ...`: the body's shape at o0, moved by v_gd* and rotated
// into its pose (the rotation angle goes to v_gang).
void DeckRegion(const Shape& s, const Pose& pose, Vec3 o0, bool moving, std::ostream& in) {
  Vec3 rax;
  double ang = 0;
  AxisAngle(pose, &rax, &ang);
  std::ostringstream r;
  r.precision(17);
  if (s.kind == ShapeKind::SPHERE) {
    r << "sphere " << o0.x << " " << o0.y << " " << o0.z << " " << s.radius_m;
  } else if (s.kind == ShapeKind::CYLINDER) {
    // body y axis; c1, c2 = the x and z of the axis before rotation
    r << "cylinder y " << o0.x << " " << o0.z << " " << s.radius_m << " "
      << o0.y - s.half_length_m << " " << o0.y + s.half_length_m;
  } else {  // BOX, PLATE
    r << "block " << o0.x - s.hx_m << " " << o0.x + s.hx_m << " " << o0.y - s.half_length_m
      << " " << o0.y + s.half_length_m << " " << o0.z - s.hz_m << " " << o0.z + s.hz_m;
  }
  r << " side out";
  if (moving) r << " move v_gdx v_gdy v_gdz";
  if (ang > 1e-15 && s.kind != ShapeKind::SPHERE) {
    in << "variable gang equal " << ang << "\n";
    r << " rotate v_gang " << o0.x << " " << o0.y << " " << o0.z << " " << rax.x << " "
      << rax.y << " " << rax.z;
  }
  r << " units box";
  in << "region gbody " << r.str() << "\n";
}

// The faces of a region body whose forces are summed separately, and the
// face that takes the rest.
struct FaceSplit {
  std::vector<int> classified;
  int rest = 0;
};

// Per-face accounting as grft assigns faces (intruder.hpp): a contact
// belongs to the face whose supporting plane has the largest signed
// distance from the grain's centre (ties: the lower face index). Writes the
// body-frame coordinates of every atom (v_gbx, ...), the plane distances
// (v_gd<f>) and the indicator of each classified face (v_gi<f>), stored once
// per sample by fix store/state.
FaceSplit DeckFaceClassification(const Export& x, std::ostream& in) {
  const Shape& s = x.body->shape();
  const Pose& pose = x.body->pose();
  const Vec3 ex = pose.ex, ey = pose.ey, ez = pose.ez;
  auto proj = [&](const char* name, Vec3 e) {
    in << "variable " << name << " atom " << e.x << "*(x-v_gox)+" << e.y << "*(y-v_goy)+" << e.z
       << "*(z-v_goz)\n";
  };
  std::vector<std::string> dist;  // plane distance of each face (atom-style formula)
  if (s.kind != ShapeKind::SPHERE) {
    proj("gbx", ex);
    proj("gby", ey);
    proj("gbz", ez);
    const std::string L = Num(s.half_length_m);
    if (s.kind == ShapeKind::CYLINDER) {
      dist = {"sqrt(v_gbx^2+v_gbz^2)-" + Num(s.radius_m), "-v_gby-" + L, "v_gby-" + L};
    } else {
      const std::string hx = Num(s.hx_m), hz = Num(s.hz_m);
      dist = {"v_gbx-" + hx, "-v_gbx-" + hx, "v_gbz-" + hz, "-v_gbz-" + hz,
              "-v_gby-" + L, "v_gby-" + L};
    }
  }
  const int nf = x.body->FaceCount();
  if (!dist.empty() && static_cast<int>(dist.size()) != nf)
    throw Error("LAMMPS export: face count mismatch for " + ShapeKindToString(s.kind));
  for (std::size_t f = 0; f < dist.size(); ++f)
    in << "variable gd" << f << " atom " << dist[f] << "\n";
  // Only the faces the reductions need separately are classified (per atom,
  // once per step through fix store/state: LAMMPS re-evaluates nested
  // atom-style variables at every reference); the rest of the force goes to
  // one face of the remaining group, so group sums and the total are exact:
  //   BOX: caps 4, 5 (rest: side face 0);  CYLINDER: caps 1, 2 (rest: side 0);
  //   PLATE: front 0 (rest: back 1);       SPHERE: none (rest: 0).
  // (The rest is not split further: the reductions use only the total,
  // the side group, the leading cap and the plate's front.)
  FaceSplit split;
  std::vector<int>& cls = split.classified;
  if (s.kind == ShapeKind::BOX) cls = {4, 5};
  if (s.kind == ShapeKind::CYLINDER) cls = {1, 2};
  if (s.kind == ShapeKind::PLATE) {
    cls = {0};
    split.rest = 1;
  }
  std::string store;
  for (std::size_t q = 0; q < cls.size(); ++q) {
    const int f = cls[q];
    if (s.kind == ShapeKind::PLATE) {
      // experiment.cpp's plate accounting (StrictPlateFaces): a contact
      // counts on the front only when its normal is the face normal, i.e.
      // the grain's centre projects onto the face; edge contacts go to the edges.
      in << "variable gi" << f << " atom (v_gbx>0)&&(abs(v_gby)<=" << s.half_length_m
         << ")&&(abs(v_gbz)<=" << s.hz_m << ")\n";
      store += " v_gi" + std::to_string(f);
      continue;
    }
    std::string cond;
    for (int j = 0; j < nf; ++j) {
      if (j == f) continue;
      cond += std::string(cond.empty() ? "" : "&&") + "(v_gd" + std::to_string(f) +
              (j < f ? ">" : ">=") + "v_gd" + std::to_string(j) + ")";
    }
    in << "variable gi" << f << " atom " << cond << "\n";
    store += " v_gi" + std::to_string(f);
  }
  if (!cls.empty())
    in << "fix gst all store/state " << x.spec.sample_every << store << "\n";
  return split;
}

// The region as a wall for each species (fix wall/gran/region), the sums of
// its forces on the grains per face, and the force on the body (minus
// their sum): v_gfx, ..., v_gF<face>x, ..., and the contact count v_gnc.
void DeckRegionForces(const Export& x, const FaceSplit& split, std::ostream& in) {
  const Scene& sc = x.sc;
  const Shape& s = x.body->shape();
  const std::vector<int>& cls = split.classified;
  const int nf = x.body->FaceCount();
  std::string sum_f[3], sum_n;
  std::vector<std::array<std::string, 3>> sum_face(cls.size());
  const char* c = "xyz";
  for (std::size_t a = 0; a < x.ns; ++a) {
    const std::string id = "gw" + std::to_string(a + 1);
    const double Re = RegionEffectiveRadius(s, sc.species[a].radius_m);
    in << "fix " << id << " sp" << a + 1 << " wall/gran/region granular "
       << LammpsGranularArgs(x.body->Params(), Re, sc.species[a].mass_kg)
       << " region gbody contacts\n";
    std::string reduce = "compute gf" + std::to_string(a + 1) + " sp" + std::to_string(a + 1) +
                         " reduce sum f_" + id + "[1] f_" + id + "[2] f_" + id + "[3] f_" + id +
                         "[4]";
    for (std::size_t q = 0; q < cls.size(); ++q)
      for (int k = 0; k < 3; ++k) {
        const std::string v = "gF" + std::to_string(cls[q]) + c[k] + "_" + std::to_string(a + 1);
        // one stored value makes store/state a per-atom vector, more an array
        in << "variable " << v << " atom f_" << id << "[" << k + 2 << "]*f_gst"
           << (cls.size() == 1 ? std::string() : "[" + std::to_string(q + 1) + "]") << "\n";
        reduce += " v_" + v;
      }
    in << reduce << "\n";
    const std::string cf = "c_gf" + std::to_string(a + 1);
    for (int k = 0; k < 3; ++k) {
      sum_f[k] += (a ? "+" : "") + cf + "[" + std::to_string(k + 2) + "]";
      for (std::size_t q = 0; q < cls.size(); ++q)
        sum_face[q][static_cast<std::size_t>(k)] +=
            (a ? "+" : "") + cf + "[" + std::to_string(5 + 3 * q + static_cast<std::size_t>(k)) + "]";
    }
    sum_n += (a ? "+" : "") + cf + "[1]";
  }
  // The force on the body is minus the sum of the wall forces on the grains.
  for (int k = 0; k < 3; ++k) {
    in << "variable gf" << c[k] << " equal -(" << sum_f[k] << ")\n";
    std::string others;
    for (std::size_t q = 0; q < cls.size(); ++q) {
      in << "variable gF" << cls[q] << c[k] << " equal -(" << sum_face[q][static_cast<std::size_t>(k)]
         << ")\n";
      others += "-v_gF" + std::to_string(cls[q]) + c[k];
    }
    for (int f = 0; f < nf; ++f) {
      if (std::find(cls.begin(), cls.end(), f) != cls.end()) continue;
      in << "variable gF" << f << c[k] << " equal "
         << (f == split.rest ? "v_gf" + std::string(1, c[k]) + others : std::string("0.0")) << "\n";
    }
  }
  in << "variable gnc equal " << sum_n << "\n";
}

// A PRESCRIBED or FIXED body as a region: its motion, the region, the face
// classification and the forces. Returns the drag direction (the unit
// constant velocity, 0 if none) for grft-export.toml.
Vec3 DeckRegionBody(const Export& x, std::ostream& in) {
  const Motion& m = x.body->motion();
  const Pose& pose = x.body->pose();
  const Vec3 o0 = pose.origin - Displacement(m, x.body->time());
  const bool moving = m.kind == Motion::Kind::PRESCRIBED;
  Vec3 drag_dir;
  if (moving && Norm(m.velocity_m_s) > 0) drag_dir = Normalized(m.velocity_m_s);
  DeckRegionMotion(m, o0, moving, in);
  DeckRegion(x.body->shape(), pose, o0, moving, in);
  const FaceSplit split = DeckFaceClassification(x, in);
  DeckRegionForces(x, split, in);
  return drag_dir;
}

// A FREE sphere (a LAMMPS atom): the granular force on it is its total
// force minus its weight; its position, velocity and contacts.
void DeckFreeSphere(const Export& x, std::ostream& in) {
  const Vec3 gb = x.body->motion().gravity_m_s2;
  const double M = x.body->motion().mass_kg;
  const char* c = "xyz";
  const double gg[3] = {gb.x, gb.y, gb.z};
  for (int k = 0; k < 3; ++k)
    in << "variable gf" << c[k] << " equal f" << c[k] << "[" << x.body_id << "]-(" << M * gg[k]
       << ")\n"
       << "variable gF0" << c[k] << " equal v_gf" << c[k] << "\n"
       << "variable gp" << c[k] << " equal " << c[k] << "[" << x.body_id << "]\n"
       << "variable gv" << c[k] << " equal v" << c[k] << "[" << x.body_id << "]\n";
  in << "compute gca gbody contact/atom\ncompute gcs gbody reduce sum c_gca\n"
     << "variable gnc equal c_gcs\n";
}

// intruder-force.txt: each sample the values at a step that is a multiple
// of sample_every (instantaneous: averaging every step would evaluate the
// per-face atom-style variables every step, which triples LAMMPS's run time).
void DeckForceOutput(const Export& x, std::ostream& in) {
  const std::vector<std::string> all = ForceColumns(x.body->FaceCount());
  const std::vector<std::string> cols(all.begin() + 1, all.end());
  in << "fix gout all ave/time " << x.spec.sample_every << " 1 " << x.spec.sample_every << " "
     << Join(cols) << " file " << kLammpsForceFile << " format \" %.17g\"\n";
}

void DeckRun(const Export& x, std::ostream& in) {
  in << "thermo_style custom step time atoms ke cpu\nthermo_modify lost error norm no\n"
     << "thermo " << std::max(1L, x.spec.steps / 20) << "\n"
     << "timestep " << x.dt << "\nrun " << x.spec.steps << "\n";
}

// The whole deck; *drag_dir and *axis for grft-export.toml.
std::string Deck(const Export& x, const Geometry& g, Vec3* drag_dir, Vec3* axis) {
  std::ostringstream in;
  in.precision(17);
  DeckHeader(x, in);
  DeckGroups(x, in);
  DeckPairCoefficients(x, in);
  DeckIntegration(x, in);
  DeckWalls(x, g.walls, in);
  in << "variable gt equal step*" << x.dt << "\n";
  if (x.body && !x.free_sphere) {
    *axis = x.body->pose().ey;
    *drag_dir = DeckRegionBody(x, in);
  } else if (x.free_sphere) {
    DeckFreeSphere(x, in);
    *axis = x.body->pose().ey;
  }
  if (x.body) DeckForceOutput(x, in);
  DeckRun(x, in);
  return in.str();
}

// grft-export.toml: what the import needs to read the run back.
std::string ExportMeta(const Export& x, Vec3 drag_dir, Vec3 axis) {
  const RigidIntruder* body = x.body;
  const LammpsRunSpec& spec = x.spec;
  std::ostringstream m;
  m.precision(17);
  m << "# written by grft dem export-lammps; read by grft dem import-lammps\n"
    << "name = " << TomlQuote(spec.name) << "\n"
    << "dt_s = " << x.dt << "\nfirst_step = " << x.first << "\nlast_step = " << x.last
    << "\nsample_every = " << spec.sample_every << "\nwindow_start_s = " << spec.window_start_s
    << "\nwindow_end_s = " << spec.window_end_s << "\nblocks = " << spec.blocks
    << "\natoms = " << x.n_atoms << "\nhas_intruder = " << (body ? "true" : "false")
    << "\nfaces = " << (body ? body->FaceCount() : 0) << "\ncap_faces = [";
  if (body) {
    const std::vector<std::string> groups = body->shape().FaceGroups();
    bool first_cap = true;
    for (std::size_t f = 0; f < groups.size(); ++f)
      if (groups[f] == "cap") {
        m << (first_cap ? "" : ", ") << f;
        first_cap = false;
      }
  }
  m << "]"
    << "\ndrag_direction = " << TomlVec(drag_dir) << "\nbody_axis = " << TomlVec(axis)
    << "\nbody_mass_kg = " << (x.free_sphere ? body->motion().mass_kg : 0.0) << "\nmetadata = [\n";
  for (const auto& kv : spec.metadata)
    m << "  [" << TomlQuote(kv.first) << ", " << TomlQuote(kv.second) << "],\n";
  m << "]\n";
  if (!spec.extra_toml.empty()) m << spec.extra_toml << "\n";
  return m.str();
}

}  // namespace

std::string LammpsGranularArgs(const ContactParams& p, double r_eff_m, double m_eff_kg) {
  // k_N = k/√R, η_n0 = G_n/(m_eff √R): Eq. 29 in LAMMPS's hertz + viscoelastic form.
  std::ostringstream os;
  os.precision(17);
  os << "hertz " << p.k / std::sqrt(r_eff_m) << " " << p.gn / (m_eff_kg * std::sqrt(r_eff_m))
     << " damping viscoelastic tangential linear_nohistory " << p.x_t << " " << p.mu
     << " limit_damping";
  return os.str();
}

bool LammpsRunSpec::IsValid(std::string* error) const {
  if (steps < 1 || steps > 1000000000L)
    return ValidationFail(error, OutsideRange("steps", static_cast<double>(steps), "[1, 1e9]"));
  if (sample_every < 1 || sample_every > steps)
    return ValidationFail(error, OutsideRange("sample_every", static_cast<double>(sample_every),
                                              "[1, steps = " + std::to_string(steps) + "]"));
  if (blocks < 2 || blocks > 1000)
    return ValidationFail(error, OutsideRange("blocks", blocks, "[2, 1000]"));
  if (window_start_s >= 0 && window_end_s >= 0 && window_end_s <= window_start_s)
    return ValidationFail(error, "window_end_s = " + FormatNumber(window_end_s) +
                                     " must exceed window_start_s = " +
                                     FormatNumber(window_start_s));
  if (name.empty() || name.find_first_of("\n\r") != std::string::npos)
    return ValidationFail(error, "name must be one non-empty line");
  return true;
}

LammpsExportInfo ExportLammps(const Simulation& sim, const RigidIntruder* body,
                              const LammpsRunSpec& spec, const fs::path& dir) {
  CheckExportable(sim, body, spec);
  fs::create_directories(dir);
  Export x(sim, body, spec);
  x.ns = x.sc.species.size();
  x.dt = sim.dt();
  x.free_sphere = body && body->motion().kind == Motion::Kind::FREE;
  x.n_atoms = static_cast<long>(x.p.size()) + (x.free_sphere ? 1 : 0);
  x.body_id = x.free_sphere ? x.n_atoms : 0;
  x.first = sim.step();
  x.last = sim.step() + spec.steps;
  const Geometry g = BoxAndWalls(x);
  WriteFileAtomic(dir / kLammpsDataFile, DataFile(x, g));
  Vec3 drag_dir, axis;
  WriteFileAtomic(dir / kLammpsDeckFile, Deck(x, g, &drag_dir, &axis));
  WriteFileAtomic(dir / kLammpsMetaFile, ExportMeta(x, drag_dir, axis));
  LammpsExportInfo info;
  info.deck = dir / kLammpsDeckFile;
  info.data = dir / kLammpsDataFile;
  info.meta = dir / kLammpsMetaFile;
  info.atoms = x.n_atoms;
  info.first_step = x.first;
  info.last_step = x.last;
  info.intruder_is_atom = x.free_sphere;
  return info;
}

}  // namespace grft::dem
