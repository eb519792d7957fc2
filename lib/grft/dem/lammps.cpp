// LAMMPS export, import, subprocess and comparison (lammps.hpp; issue 9).
#include "grft/dem/lammps.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "grft/core/error.hpp"
#include "grft/core/files.hpp"
#include "grft/core/toml_util.hpp"

namespace fs = std::filesystem;

namespace grft::dem {

namespace {

constexpr double kPi = 3.14159265358979323846;

std::string Num(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

Vec3 Cross(Vec3 a, Vec3 b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

Vec3 Normalized(Vec3 a) {
  const double n = Norm(a);
  return n > 0 ? (1.0 / n) * a : Vec3{};
}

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

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> Split(const std::string& s) {
  std::istringstream is(s);
  std::vector<std::string> out;
  std::string w;
  while (is >> w) out.push_back(w);
  return out;
}

// Columns of intruder-force.txt: a fixed prefix, then the force on each face
// (v_gF<face>x, y, z), as many faces as the body's shape has.
const std::vector<std::string>& FixedColumns() {
  static const std::vector<std::string> c = {"TimeStep", "v_gt",  "v_gfx", "v_gfy",
                                             "v_gfz",    "v_gnc", "v_gpx", "v_gpy",
                                             "v_gpz",    "v_gvx", "v_gvy", "v_gvz"};
  return c;
}

std::vector<std::string> ForceColumns(int faces) {
  std::vector<std::string> c = FixedColumns();
  for (int f = 0; f < faces; ++f)
    for (const char* k : {"x", "y", "z"}) c.push_back("v_gF" + std::to_string(f) + k);
  return c;
}

std::string Join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& w : v) s += (s.empty() ? "" : " ") + w;
  return s;
}

// Rows of a fix ave/time file (mode scalar) whose column header is
// `columns` (TimeStep first). Throws "source:line: ..." on malformed input.
std::vector<std::vector<double>> ParseAveTime(const std::string& text, const std::string& source,
                                              const std::vector<std::string>& columns,
                                              std::vector<int>* lines) {
  std::istringstream is(text);
  std::string line;
  int ln = 0;
  bool title = false, header = false;
  std::vector<std::vector<double>> rows;
  while (std::getline(is, line)) {
    ++ln;
    const std::string t = Trim(line);
    if (t.empty()) continue;
    if (t[0] == '#') {
      if (!title) {
        if (t.rfind("# Time-averaged data for fix", 0) != 0)
          throw Error(Located(source, ln,
                              "not a LAMMPS fix ave/time file (expected '# Time-averaged data for "
                              "fix ...', got '" + t.substr(0, 60) + "')"));
        title = true;
        continue;
      }
      if (!header) {
        std::vector<std::string> got = Split(t.substr(1));
        if (got != columns)
          throw Error(Located(source, ln,
                              "column header '" + Join(got) + "' differs from the expected '" +
                                  Join(columns) + "' (was the deck edited?)"));
        header = true;
        continue;
      }
      continue;  // further comments
    }
    if (!title)
      throw Error(Located(source, ln,
                          "not a LAMMPS fix ave/time file (expected '# Time-averaged data for "
                          "fix ...', got '" + t.substr(0, 60) + "')"));
    if (!header)
      throw Error(Located(source, ln, "data before the '# TimeStep ...' column header"));
    const std::vector<std::string> cells = Split(t);
    if (cells.size() != columns.size())
      throw Error(Located(source, ln,
                          std::to_string(cells.size()) + " values, expected " +
                              std::to_string(columns.size()) + " (" + Join(columns) +
                              "); a truncated or corrupt line"));
    std::vector<double> row;
    for (std::size_t c = 0; c < cells.size(); ++c) {
      char* end = nullptr;
      const double v = std::strtod(cells[c].c_str(), &end);
      if (end == cells[c].c_str() || *end != '\0' || !std::isfinite(v))
        throw Error(Located(source, ln,
                            "column " + columns[c] + ": '" + cells[c] + "' is not a finite number"));
      row.push_back(v);
    }
    if (!rows.empty() && row[0] <= rows.back()[0])
      throw Error(Located(source, ln,
                          "step " + cells[0] + " does not increase (previous " +
                              Num(rows.back()[0]) + ")"));
    rows.push_back(std::move(row));
    if (lines) lines->push_back(ln);
  }
  if (!title) throw Error(source + ": empty file (LAMMPS wrote nothing; see its log.lammps)");
  if (!header) throw Error(Located(source, ln, "truncated: no '# TimeStep ...' column header"));
  return rows;
}

bool IsExecutable(const std::string& p) {
  struct stat st {};
  return ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(p.c_str(), X_OK) == 0;
}

std::string SearchPath(const std::string& name) {
  const char* path = std::getenv("PATH");
  if (!path) return "";
  std::istringstream is(path);
  std::string dir;
  while (std::getline(is, dir, ':')) {
    if (dir.empty()) continue;
    const std::string p = dir + "/" + name;
    if (IsExecutable(p)) return p;
  }
  return "";
}

std::string ShellQuote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'') out += "'\\''";
    else out += c;
  }
  return out + "'";
}

}  // namespace

// ---------------------------------------------------------------------------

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

void IntruderSeries::Add(long s, double t, Vec3 f, std::vector<Vec3> faces, Vec3 fcap, double nc,
                         Vec3 x, Vec3 v) {
  step.push_back(s);
  time_s.push_back(t);
  force_N.push_back(f);
  face_N.push_back(std::move(faces));
  cap_force_N.push_back(fcap);
  contacts.push_back(nc);
  position_m.push_back(x);
  velocity_m_s.push_back(v);
}

// ---------------------------------------------------------------------------
// Export

LammpsExportInfo ExportLammps(const Simulation& sim, const RigidIntruder* body,
                              const LammpsRunSpec& spec, const fs::path& dir) {
  std::string err;
  if (!spec.IsValid(&err)) throw Error("LAMMPS export: " + err);
  const Scene& sc = sim.scene();
  const Particles& p = sim.particles();
  const std::size_t ns = sc.species.size();
  if (ns == 0 || ns > 250) throw Error("LAMMPS export: the scene has no species");
  const double dt = sim.dt();
  const bool free_sphere = body && body->motion().kind == Motion::Kind::FREE;
  if (body) {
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
    if (std::fabs(body->time() - sim.time()) > 0.5 * dt)
      throw Error("LAMMPS export: the intruder's time " + FormatNumber(body->time()) +
                  " s differs from the simulation's " + FormatNumber(sim.time()) + " s");
  }
  fs::create_directories(dir);

  // --- box: the walls' extent (axis-aligned walls only), then the particles.
  Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  auto grow = [&](Vec3 x, double r) {
    lo = {std::min(lo.x, x.x - r), std::min(lo.y, x.y - r), std::min(lo.z, x.z - r)};
    hi = {std::max(hi.x, x.x + r), std::max(hi.y, x.y + r), std::max(hi.z, x.z + r)};
  };
  for (std::size_t i = 0; i < p.size(); ++i) grow(p.x[i], sc.species[p.species[i]].radius_m);
  if (free_sphere) grow(body->pose().origin, body->shape().radius_m);
  struct WallCmd {
    std::string axis, lo = "NULL", hi = "NULL";
    double mu = 0;
    std::string label;
  };
  std::vector<WallCmd> walls;
  for (const PlaneWall& w : sc.walls) {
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
    walls.push_back(wc);
  }
  const double margin = 2.0 * sc.MaxRadius();
  lo = lo - Vec3{margin, margin, margin};
  hi = hi + Vec3{margin, margin, margin};

  // --- data file
  const long n_atoms = static_cast<long>(p.size()) + (free_sphere ? 1 : 0);
  const long body_id = free_sphere ? n_atoms : 0;
  {
    std::ostringstream os;
    os.precision(17);
    os << "LAMMPS data file written by grft (" << spec.name << ", step " << sim.step() << ")\n\n"
       << n_atoms << " atoms\n" << ns + (free_sphere ? 1 : 0) << " atom types\n"
       << lo.x << " " << hi.x << " xlo xhi\n" << lo.y << " " << hi.y << " ylo yhi\n" << lo.z << " "
       << hi.z << " zlo zhi\n\nAtoms # sphere\n\n";
    // atom_style sphere: id type diameter density x y z
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Species& s = sc.species[p.species[i]];
      const double rho = s.mass_kg / (4.0 / 3.0 * kPi * std::pow(s.radius_m, 3));
      os << i + 1 << " " << p.species[i] + 1 << " " << 2 * s.radius_m << " " << rho << " "
         << p.x[i].x << " " << p.x[i].y << " " << p.x[i].z << "\n";
    }
    if (free_sphere) {
      const double R = body->shape().radius_m;
      const double rho = body->motion().mass_kg / (4.0 / 3.0 * kPi * R * R * R);
      const Vec3 o = body->pose().origin;
      os << body_id << " " << ns + 1 << " " << 2 * R << " " << rho << " " << o.x << " " << o.y
         << " " << o.z << "\n";
    }
    os << "\nVelocities\n\n";
    for (std::size_t i = 0; i < p.size(); ++i)
      os << i + 1 << " " << p.v[i].x << " " << p.v[i].y << " " << p.v[i].z << " 0 0 0\n";
    if (free_sphere) {
      const Vec3 v = body->velocity();
      os << body_id << " " << v.x << " " << v.y << " " << v.z << " 0 0 0\n";
    }
    WriteFileAtomic(dir / kLammpsDataFile, os.str());
  }

  // --- deck
  const long first = sim.step(), last = sim.step() + spec.steps;
  const double skin = sim.options().skin_fraction * 2.0 * sc.MaxRadius();
  std::ostringstream in;
  in.precision(17);
  in << "# LAMMPS deck written by grft dem export-lammps: " << spec.name << "\n"
     << "# " << p.size() << " grains of " << sc.medium.name << ", dt = " << dt << " s, steps "
     << first << " -> " << last << "\n"
     << "# Eq. 29 of the thesis mapped onto pair_style granular (docs/dem-lammps.md):\n"
     << "#   k_N = k / sqrt(R_eff), eta_n0 = G_n / (m_eff sqrt(R_eff)), x_t and mu unchanged.\n"
     << "# Run: lmp -in " << kLammpsDeckFile << "   or   mpirun -np N lmp -in " << kLammpsDeckFile
     << "\n"
     << "units si\natom_style sphere\natom_modify map array\nboundary f f m\n"
     << "comm_modify vel yes\nread_data " << kLammpsDataFile << "\nreset_timestep " << first
     << "\n";
  std::string grains = "grains type";
  for (std::size_t a = 0; a < ns; ++a) {
    in << "group sp" << a + 1 << " type " << a + 1 << "\n";
    grains += " " + std::to_string(a + 1);
  }
  in << "group " << grains << "\n";
  if (free_sphere) in << "group gbody type " << ns + 1 << "\n";
  in << "pair_style granular\n";
  const ContactParams pp = sc.ParticleParticle();
  for (std::size_t a = 0; a < ns; ++a)
    for (std::size_t b = a; b < ns; ++b) {
      const Species &sa = sc.species[a], &sb = sc.species[b];
      const double R = sa.radius_m * sb.radius_m / (sa.radius_m + sb.radius_m);
      const double me = sa.mass_kg * sb.mass_kg / (sa.mass_kg + sb.mass_kg);
      in << "pair_coeff " << a + 1 << " " << b + 1 << " " << LammpsGranularArgs(pp, R, me) << "\n";
    }
  if (free_sphere) {
    const double R = body->shape().radius_m, M = body->motion().mass_kg;
    for (std::size_t a = 0; a < ns; ++a) {
      const Species& sa = sc.species[a];
      const double Re = sa.radius_m * R / (sa.radius_m + R);
      const double me = sa.mass_kg * M / (sa.mass_kg + M);
      in << "pair_coeff " << a + 1 << " " << ns + 1 << " "
         << LammpsGranularArgs(body->Params(), Re, me) << "\n";
    }
    // The intruder never touches itself; a zero-stiffness coefficient set.
    ContactParams none = body->Params();
    none.k = 0;
    none.gn = 0;
    none.mu = 0;
    in << "pair_coeff " << ns + 1 << " " << ns + 1 << " " << LammpsGranularArgs(none, R, 0.5 * M)
       << "\n";
  }
  in << "neighbor " << skin << (free_sphere ? " multi" : " bin") << "\n"
     << "neigh_modify delay 0 every 1 check yes\n";
  in << "fix gnve all nve\n";
  const double g = Norm(sc.gravity);
  if (g > 0) {
    const Vec3 gh = (1.0 / g) * sc.gravity;
    in << "fix ggrav grains gravity " << g << " vector " << gh.x << " " << gh.y << " " << gh.z
       << "\n";
  }
  if (free_sphere) {
    const Vec3 gb = body->motion().gravity_m_s2;
    const double gbn = Norm(gb);
    if (gbn > 0)
      in << "fix gbgrav gbody gravity " << gbn << " vector " << gb.x / gbn << " " << gb.y / gbn
         << " " << gb.z / gbn << "\n";
  }
  // Container walls: one fix per wall and species (R_eff = r, m_eff = m).
  for (std::size_t w = 0; w < walls.size(); ++w) {
    const ContactParams wp{sc.medium.hardness_k, sc.medium.damping_gn, walls[w].mu,
                           sc.medium.tangential_damping_ratio};
    for (std::size_t a = 0; a < ns; ++a)
      in << "fix gwall" << w << "_" << a + 1 << " sp" << a + 1 << " wall/gran granular "
         << LammpsGranularArgs(wp, sc.species[a].radius_m, sc.species[a].mass_kg) << " "
         << walls[w].axis << " " << walls[w].lo << " " << walls[w].hi << "  # " << walls[w].label
         << "\n";
  }
  in << "variable gt equal step*" << dt << "\n";
  Vec3 drag_dir, axis;
  if (body && !free_sphere) {
    const Shape& s = body->shape();
    const Motion& m = body->motion();
    const Pose& pose = body->pose();
    axis = pose.ey;
    const Vec3 o0 = pose.origin - Displacement(m, body->time());
    const bool moving = m.kind == Motion::Kind::PRESCRIBED;
    if (moving && Norm(m.velocity_m_s) > 0) drag_dir = Normalized(m.velocity_m_s);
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
    Vec3 rax;
    double ang = 0;
    AxisAngle(pose, &rax, &ang);
    std::string region;
    {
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
      region = r.str();
    }
    in << "region gbody " << region << "\n";
    // Per-face accounting as grft assigns faces (intruder.hpp): a contact
    // belongs to the face whose supporting plane has the largest signed
    // distance from the grain's centre (ties: the lower face index).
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
    const int nf = body->FaceCount();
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
    std::vector<int> cls;
    int rest = 0;
    if (s.kind == ShapeKind::BOX) cls = {4, 5};
    if (s.kind == ShapeKind::CYLINDER) cls = {1, 2};
    if (s.kind == ShapeKind::PLATE) {
      cls = {0};
      rest = 1;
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
      in << "fix gst all store/state " << spec.sample_every << store << "\n";
    std::string sum_f[3], sum_n;
    std::vector<std::array<std::string, 3>> sum_face(cls.size());
    const char* c = "xyz";
    for (std::size_t a = 0; a < ns; ++a) {
      const std::string id = "gw" + std::to_string(a + 1);
      const double Re = RegionEffectiveRadius(s, sc.species[a].radius_m);
      in << "fix " << id << " sp" << a + 1 << " wall/gran/region granular "
         << LammpsGranularArgs(body->Params(), Re, sc.species[a].mass_kg)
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
           << (f == rest ? "v_gf" + std::string(1, c[k]) + others : std::string("0.0")) << "\n";
      }
    }
    in << "variable gnc equal " << sum_n << "\n";
  } else if (free_sphere) {
    // The granular force on the body: its total force minus its weight.
    const Vec3 gb = body->motion().gravity_m_s2;
    const double M = body->motion().mass_kg;
    const char* c = "xyz";
    const double gg[3] = {gb.x, gb.y, gb.z};
    for (int k = 0; k < 3; ++k)
      in << "variable gf" << c[k] << " equal f" << c[k] << "[" << body_id << "]-(" << M * gg[k]
         << ")\n"
         << "variable gF0" << c[k] << " equal v_gf" << c[k] << "\n"
         << "variable gp" << c[k] << " equal " << c[k] << "[" << body_id << "]\n"
         << "variable gv" << c[k] << " equal v" << c[k] << "[" << body_id << "]\n";
    in << "compute gca gbody contact/atom\ncompute gcs gbody reduce sum c_gca\n"
       << "variable gnc equal c_gcs\n";
    axis = body->pose().ey;
  }
  if (body) {
    const std::vector<std::string> all = ForceColumns(body->FaceCount());
    const std::vector<std::string> cols(all.begin() + 1, all.end());
    // Each sample: the values at a step that is a multiple of sample_every
    // (instantaneous: averaging every step would evaluate the per-face
    // atom-style variables every step, which triples LAMMPS's run time).
    in << "fix gout all ave/time " << spec.sample_every << " 1 " << spec.sample_every << " "
       << Join(cols) << " file " << kLammpsForceFile << " format \" %.17g\"\n";
  }
  in << "thermo_style custom step time atoms ke cpu\nthermo_modify lost error norm no\n"
     << "thermo " << std::max(1L, spec.steps / 20) << "\n"
     << "timestep " << dt << "\nrun " << spec.steps << "\n";
  WriteFileAtomic(dir / kLammpsDeckFile, in.str());

  // --- metadata for the import
  {
    std::ostringstream m;
    m.precision(17);
    m << "# written by grft dem export-lammps; read by grft dem import-lammps\n"
      << "name = " << TomlQuote(spec.name) << "\n"
      << "dt_s = " << dt << "\nfirst_step = " << first << "\nlast_step = " << last
      << "\nsample_every = " << spec.sample_every << "\nwindow_start_s = " << spec.window_start_s
      << "\nwindow_end_s = " << spec.window_end_s << "\nblocks = " << spec.blocks
      << "\natoms = " << n_atoms << "\nhas_intruder = " << (body ? "true" : "false")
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
      << "\nbody_mass_kg = " << (free_sphere ? body->motion().mass_kg : 0.0) << "\nmetadata = [\n";
    for (const auto& kv : spec.metadata)
      m << "  [" << TomlQuote(kv.first) << ", " << TomlQuote(kv.second) << "],\n";
    m << "]\n";
    if (!spec.extra_toml.empty()) m << spec.extra_toml << "\n";
    WriteFileAtomic(dir / kLammpsMetaFile, m.str());
  }
  LammpsExportInfo info;
  info.deck = dir / kLammpsDeckFile;
  info.data = dir / kLammpsDataFile;
  info.meta = dir / kLammpsMetaFile;
  info.atoms = n_atoms;
  info.first_step = first;
  info.last_step = last;
  info.intruder_is_atom = free_sphere;
  return info;
}

// ---------------------------------------------------------------------------
// Import

IntruderSeries ParseLammpsForces(const std::string& text, const std::string& source,
                                 long last_step, int faces, const std::vector<int>& cap_faces) {
  std::vector<int> lines;
  const auto rows = ParseAveTime(text, source, ForceColumns(faces), &lines);
  IntruderSeries s;
  for (const auto& r : rows) {
    std::vector<Vec3> fs(static_cast<std::size_t>(faces));
    Vec3 cap;
    for (int f = 0; f < faces; ++f) {
      const std::size_t o = 12 + 3 * static_cast<std::size_t>(f);
      fs[static_cast<std::size_t>(f)] = {r[o], r[o + 1], r[o + 2]};
    }
    for (int f : cap_faces)
      if (f >= 0 && f < faces) cap += fs[static_cast<std::size_t>(f)];
    s.Add(std::lround(r[0]), r[1], {r[2], r[3], r[4]}, std::move(fs), cap, r[5],
          {r[6], r[7], r[8]}, {r[9], r[10], r[11]});
  }
  if (last_step > 0 && (s.size() == 0 || s.step.back() < last_step))
    throw Error(source + ": truncated: the last sample is at step " +
                (s.size() ? std::to_string(s.step.back()) : std::string("(none)")) +
                " but the run ends at step " + std::to_string(last_step) +
                " (LAMMPS stopped early or is still running; see log.lammps)");
  return s;
}

LammpsExportMeta ReadLammpsExportMeta(const fs::path& dir) {
  const fs::path f = dir / kLammpsMetaFile;
  if (!fs::exists(f))
    throw Error(f.string() + ": missing; " + dir.string() +
                " is not a directory written by grft dem export-lammps");
  const TomlDoc doc = TomlDoc::FromFile(f);
  LammpsExportMeta m;
  m.name = doc.String("name");
  m.dt_s = doc.Number("dt_s", 1e-12, 1.0);
  m.first_step = static_cast<long>(doc.Number("first_step", 0, 1e15));
  m.last_step = static_cast<long>(doc.Number("last_step", 1, 1e15));
  m.sample_every = static_cast<long>(doc.Number("sample_every", 1, 1e15));
  m.window_start_s = doc.Number("window_start_s", -1e300, 1e300);
  m.window_end_s = doc.Number("window_end_s", -1e300, 1e300);
  m.blocks = static_cast<int>(doc.Number("blocks", 2, 1000));
  m.atoms = static_cast<long>(doc.Number("atoms", 0, 1e12));
  m.body_mass_kg = doc.Number("body_mass_kg", 0, 1e12);
  m.faces = static_cast<int>(doc.Number("faces", 0, 1000));
  if (const toml::array* a = doc.root()["cap_faces"].as_array())
    for (const auto& e : *a)
      if (auto v = e.value<int64_t>()) m.cap_faces.push_back(static_cast<int>(*v));
  auto vec = [&](const char* key) {
    const toml::array* a = doc.root()[key].as_array();
    if (!a || a->size() != 3) throw Error(doc.Where(key) + "must be an array of 3 numbers");
    Vec3 v;
    double* c[3] = {&v.x, &v.y, &v.z};
    for (int k = 0; k < 3; ++k) {
      auto x = (*a)[static_cast<std::size_t>(k)].value<double>();
      if (!x) throw Error(doc.Where(key) + "must be an array of 3 numbers");
      *c[k] = *x;
    }
    return v;
  };
  m.drag_direction = vec("drag_direction");
  m.body_axis = vec("body_axis");
  if (const toml::array* a = doc.root()["metadata"].as_array()) {
    for (const auto& e : *a) {
      const toml::array* kv = e.as_array();
      if (!kv || kv->size() != 2 || !(*kv)[0].value<std::string>() ||
          !(*kv)[1].value<std::string>())
        throw Error(doc.Where("metadata") + "each entry must be [\"key\", \"value\"]");
      m.metadata.emplace_back(*(*kv)[0].value<std::string>(), *(*kv)[1].value<std::string>());
    }
  }
  return m;
}

IntruderSeries ReadLammpsForces(const fs::path& dir) {
  const LammpsExportMeta m = ReadLammpsExportMeta(dir);
  const fs::path f = dir / kLammpsForceFile;
  if (!fs::exists(f))
    throw Error(f.string() + ": missing (LAMMPS has not run in " + dir.string() +
                ", or failed: see " + (dir / kLammpsLogFile).string() + ")");
  IntruderSeries s =
      ParseLammpsForces(ReadFile(f), f.string(), m.last_step / m.sample_every * m.sample_every,
                        m.faces, m.cap_faces);
  return s;
}

// ---------------------------------------------------------------------------
// Subprocess

std::string FindLmpOrEmpty(const std::string& flag) {
  try {
    return FindLmp(flag);
  } catch (const Error&) {
    return "";
  }
}

std::string FindLmp(const std::string& flag) {
  auto resolve = [](const std::string& v, const std::string& what) {
    if (v.find('/') == std::string::npos) {
      const std::string p = SearchPath(v);
      if (p.empty())
        throw Error("LAMMPS executable not found: " + what + " = '" + v +
                    "' is not on PATH (install LAMMPS, e.g. apt install lammps, or pass --lmp "
                    "/path/to/lmp)");
      return p;
    }
    if (!IsExecutable(v))
      throw Error("LAMMPS executable not found: " + what + " = '" + v +
                  "' does not exist or is not executable");
    return v;
  };
  if (!flag.empty()) return resolve(flag, "--lmp");
  if (const char* env = std::getenv("GRFT_LMP"); env && *env) return resolve(env, "GRFT_LMP");
  const std::string p = SearchPath("lmp");
  if (p.empty())
    throw Error(
        "LAMMPS executable not found: no 'lmp' on PATH and GRFT_LMP is not set (install LAMMPS, "
        "e.g. apt install lammps, or pass --lmp /path/to/lmp)");
  return p;
}

LammpsRunInfo ParseLammpsLog(const std::string& log, const std::string& source) {
  static const std::regex re(
      "Loop time of ([0-9.eE+-]+) on ([0-9]+) procs for ([0-9]+) steps with ([0-9]+) atoms");
  LammpsRunInfo info;
  info.log = log;
  bool found = false;
  for (auto it = std::sregex_iterator(log.begin(), log.end(), re); it != std::sregex_iterator();
       ++it) {
    info.loop_seconds = std::stod((*it)[1]);
    info.procs = std::stoi((*it)[2]);
    info.steps = std::stol((*it)[3]);
    info.atoms = std::stol((*it)[4]);
    found = true;
  }
  if (!found)
    throw Error(source + ": no 'Loop time of ...' line (the LAMMPS run did not finish)");
  return info;
}

LammpsRunInfo RunLammps(const std::string& lmp, const fs::path& dir, const std::string& deck,
                        int mpi_np) {
  if (!fs::exists(dir / deck)) throw Error((dir / deck).string() + ": missing LAMMPS deck");
  fs::remove(dir / kLammpsLogFile);
  fs::remove(dir / kLammpsForceFile);
  std::string cmd = "cd " + ShellQuote(dir.string()) + " && ";
  if (mpi_np > 1) cmd += "mpirun -np " + std::to_string(mpi_np) + " ";
  cmd += ShellQuote(lmp) + " -in " + ShellQuote(deck) + " -log " + kLammpsLogFile +
         " -screen none -nocite > lmp.out 2>&1";
  const int rc = std::system(cmd.c_str());
  const fs::path logf = dir / kLammpsLogFile;
  const std::string log = fs::exists(logf) ? ReadFile(logf) : "";
  if (rc != 0) {
    std::string why;
    std::istringstream is(log + "\n" + (fs::exists(dir / "lmp.out") ? ReadFile(dir / "lmp.out") : ""));
    std::string line;
    while (std::getline(is, line))
      if (line.find("ERROR") != std::string::npos && why.empty()) why = Trim(line);
    if (why.empty()) why = log.substr(log.size() > 600 ? log.size() - 600 : 0);
    throw Error("LAMMPS failed in " + dir.string() + " (exit status " + std::to_string(rc) +
                "): " + why + " (see " + logf.string() + ")");
  }
  return ParseLammpsLog(log, logf.string());
}

// ---------------------------------------------------------------------------
// grft side and reductions

IntruderSeries RunGrftSeries(Simulation* sim, const RigidIntruder& body, long steps,
                             long sample_every, double* seconds, bool mean_over_steps) {
  // Instantaneous samples at absolute steps that are multiples of
  // sample_every (what the exported deck writes), or (mean_over_steps) the
  // mean over the sample_every steps ending there (experiment.hpp's style).
  IntruderSeries s;
  const auto t0 = std::chrono::steady_clock::now();
  const long end = sim->step() + steps;
  Vec3 f, fc, x, v;
  std::vector<Vec3> faces(static_cast<std::size_t>(body.FaceCount()));
  const std::vector<std::string> groups = body.shape().FaceGroups();
  double nc = 0, t = 0;
  long n = 0;
  // LAMMPS's fix ave/time also writes the initial state when its step is a
  // multiple of sample_every (at setup); so does this.
  if (!mean_over_steps && sim->step() % sample_every == 0) {
    std::vector<Vec3> f0 = body.face_forces();
    Vec3 c0;
    for (std::size_t k = 0; k < f0.size(); ++k)
      if (groups[k] == "cap") c0 += f0[k];
    s.Add(sim->step(), sim->time(), body.total_force(), std::move(f0), c0,
          static_cast<double>(body.contacts()), body.pose().origin, body.velocity());
  }
  while (sim->step() < end) {
    if (!mean_over_steps) {
      const long next = std::min(end, (sim->step() / sample_every + 1) * sample_every);
      if (next - sim->step() > 1) sim->Advance(next - sim->step() - 1);
    }
    sim->Advance(1);
    if (!mean_over_steps) {
      f = fc = x = v = Vec3{};
      for (Vec3& q : faces) q = {};
      nc = t = 0;
      n = 0;
    }
    f += body.total_force();
    for (std::size_t k = 0; k < faces.size(); ++k) faces[k] += body.face_forces()[k];
    for (std::size_t k = 0; k < faces.size(); ++k)
      if (groups[k] == "cap") fc += body.face_forces()[k];
    nc += static_cast<double>(body.contacts());
    x += body.pose().origin;
    v += body.velocity();
    t += sim->time();
    ++n;
    if (sim->step() % sample_every == 0) {
      const double w = 1.0 / static_cast<double>(n);
      std::vector<Vec3> mf(faces.size());
      for (std::size_t k = 0; k < faces.size(); ++k) {
        mf[k] = w * faces[k];
        faces[k] = {};
      }
      if (!mean_over_steps || n == sample_every)
        s.Add(sim->step(), w * t, w * f, std::move(mf), w * fc, w * nc, w * x, w * v);
      f = fc = x = v = Vec3{};
      nc = t = 0;
      n = 0;
    }
  }
  if (seconds)
    *seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return s;
}

SeriesAverages AverageSeries(const IntruderSeries& s, Vec3 drag_direction, double t_start_s,
                             double t_end_s, int blocks, const std::string& what) {
  if (s.size() == 0) throw Error(what + ": no samples");
  if (t_start_s < 0) t_start_s = s.time_s.front();
  if (t_end_s < 0) t_end_s = s.time_s.back();
  std::vector<double> fx, fy, fz, d, dc;
  const bool dir = Norm(drag_direction) > 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const Vec3 f = s.force_N[i];
    fx.push_back(f.x);
    fy.push_back(f.y);
    fz.push_back(f.z);
    d.push_back(dir ? -Dot(f, drag_direction) : Norm(f));
    dc.push_back(dir ? -Dot(s.cap_force_N[i], drag_direction) : Norm(s.cap_force_N[i]));
  }
  SeriesAverages a;
  a.fx = BlockAverageInWindow(s.time_s, fx, t_start_s, t_end_s, blocks, what + " F_x");
  a.fy = BlockAverageInWindow(s.time_s, fy, t_start_s, t_end_s, blocks, what + " F_y");
  a.fz = BlockAverageInWindow(s.time_s, fz, t_start_s, t_end_s, blocks, what + " F_z");
  a.drag = BlockAverageInWindow(s.time_s, d, t_start_s, t_end_s, blocks, what + " drag");
  a.cap_drag = BlockAverageInWindow(s.time_s, dc, t_start_s, t_end_s, blocks, what + " cap drag");
  return a;
}

void DragComponents(Vec3 force, Vec3 drag_direction, Vec3 axis, double* f_perp, double* f_par) {
  const Vec3 v = Normalized(drag_direction);
  Vec3 a = Normalized(Vec3{axis.x, axis.y, 0.0});
  if (Dot(a, v) < 0) a = -a;
  Vec3 perp = Cross(Vec3{0, 0, 1}, a);  // horizontal normal to the axis
  if (Dot(perp, v) < 0) perp = -perp;
  *f_perp = -Dot(force, perp);
  *f_par = -Dot(force, a);
}

Table ImportLammpsTable(const fs::path& dir) {
  std::vector<fs::path> runs;
  if (fs::exists(dir / kLammpsMetaFile)) {
    runs.push_back(dir);
  } else if (fs::is_directory(dir)) {
    for (const auto& e : fs::directory_iterator(dir))
      if (e.is_directory() && fs::exists(e.path() / kLammpsMetaFile)) runs.push_back(e.path());
    std::sort(runs.begin(), runs.end());
  } else {
    throw Error(dir.string() + ": no such directory");
  }
  if (runs.empty())
    throw Error(dir.string() + ": neither it nor a subdirectory holds " + kLammpsMetaFile +
                " (write one with grft dem export-lammps)");
  if (IsExperimentExport(runs.front())) return ImportLammpsExperimentTable(runs, dir);
  struct Row {
    double psi;
    std::vector<double> v;
  };
  std::vector<Row> rows;
  std::vector<std::pair<std::string, std::string>> common;
  bool drag = true;
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const LammpsExportMeta m = ReadLammpsExportMeta(runs[r]);
    const IntruderSeries s = ReadLammpsForces(runs[r]);
    const std::string what = (runs[r] / kLammpsForceFile).string();
    const bool is_drag = Norm(m.drag_direction) > 0;
    if (r == 0) {
      drag = is_drag;
      common = m.metadata;
    } else {
      if (drag != is_drag)
        throw Error(runs[r].string() + ": mixes drag and non-drag runs in one table");
      std::vector<std::pair<std::string, std::string>> keep;
      for (const auto& kv : common)
        for (const auto& kv2 : m.metadata)
          if (kv == kv2) keep.push_back(kv);
      common = keep;
    }
    double t0 = m.window_start_s, t1 = m.window_end_s;
    if (t0 < 0) t0 = s.time_s.front();
    if (t1 < 0) t1 = s.time_s.back();
    std::vector<double> fp, fa, fpc, fac;
    for (std::size_t i = 0; i < s.size(); ++i) {
      double a = 0, b = 0, c = 0, d = 0;
      if (is_drag) {
        DragComponents(s.force_N[i], m.drag_direction, m.body_axis, &a, &b);
        DragComponents(s.cap_force_N[i], m.drag_direction, m.body_axis, &c, &d);
      }
      fp.push_back(a);
      fa.push_back(b);
      fpc.push_back(c);
      fac.push_back(d);
    }
    const SeriesAverages av = AverageSeries(s, m.drag_direction, t0, t1, m.blocks, what);
    Row row;
    const Vec3 v = Normalized(m.drag_direction);
    const Vec3 ax = Normalized(Vec3{m.body_axis.x, m.body_axis.y, 0});
    row.psi = is_drag ? std::acos(std::min(1.0, std::fabs(Dot(v, ax)))) * 180.0 / kPi : 0.0;
    row.psi = std::round(row.psi * 1e9) / 1e9;
    if (is_drag) {
      const BlockAverage p = BlockAverageInWindow(s.time_s, fp, t0, t1, m.blocks, what + " F_perp");
      const BlockAverage q = BlockAverageInWindow(s.time_s, fa, t0, t1, m.blocks, what + " F_par");
      const BlockAverage pc =
          BlockAverageInWindow(s.time_s, fpc, t0, t1, m.blocks, what + " F_perp cap");
      const BlockAverage qc =
          BlockAverageInWindow(s.time_s, fac, t0, t1, m.blocks, what + " F_par cap");
      row.v = {row.psi,          p.mean,           q.mean,         p.standard_error,
               q.standard_error, pc.mean,          qc.mean,        av.fx.mean,
               av.fy.mean,       av.fz.mean,       av.fx.standard_error, av.fz.standard_error,
               static_cast<double>(p.samples), p.t_start_s, p.t_end_s};
    } else {
      row.v = {av.fx.mean, av.fy.mean, av.fz.mean, av.fx.standard_error, av.fy.standard_error,
               av.fz.standard_error, static_cast<double>(av.fx.samples), av.fx.t_start_s,
               av.fx.t_end_s};
    }
    rows.push_back(row);
  }
  Table t(drag ? std::vector<std::string>{"psi_deg", "F_perp_N", "F_par_N", "F_perp_std_N",
                                          "F_par_std_N", "F_perp_cap_N", "F_par_cap_N", "F_x_N",
                                          "F_y_N", "F_z_N", "F_x_std_N", "F_z_std_N", "samples",
                                          "window_start_s", "window_end_s"}
               : std::vector<std::string>{"F_x_N", "F_y_N", "F_z_N", "F_x_std_N", "F_y_std_N",
                                          "F_z_std_N", "samples", "window_start_s",
                                          "window_end_s"});
  for (const auto& kv : common)
    if (kv.first != "psi_deg") t.SetMeta(kv.first, kv.second);
  t.SetMeta("engine", "LAMMPS (pair_style granular, imported by grft dem import-lammps)");
  t.SetMeta("source", "LAMMPS runs in " + dir.string());
  t.SetMeta("averaging", "block average over the steady window (lib/grft/dem/averaging.hpp); "
                         "*_std_N are standard errors of the mean");
  if (drag) {
    std::sort(rows.begin(), rows.end(), [](const Row& a, const Row& b) { return a.psi < b.psi; });
    for (std::size_t i = 1; i < rows.size(); ++i)
      if (rows[i].psi == rows[i - 1].psi)
        throw Error(dir.string() + ": two runs at psi_deg = " + FormatNumber(rows[i].psi));
  }
  for (const Row& r : rows) t.AddRow(r.v);
  return t;
}

// ---------------------------------------------------------------------------
// Two spheres

namespace {

// Time between the two crossings of gap = 0 (linear interpolation).
double ContactDuration(const std::vector<double>& t, const std::vector<double>& gap) {
  double t_in = NAN;
  for (std::size_t i = 1; i < t.size(); ++i) {
    if (std::isnan(t_in) && gap[i - 1] >= 0 && gap[i] < 0)
      t_in = t[i - 1] + (t[i] - t[i - 1]) * gap[i - 1] / (gap[i - 1] - gap[i]);
    else if (!std::isnan(t_in) && gap[i - 1] < 0 && gap[i] >= 0)
      return t[i - 1] + (t[i] - t[i - 1]) * gap[i - 1] / (gap[i - 1] - gap[i]) - t_in;
  }
  return NAN;
}

}  // namespace

TwoSphereCheck RunTwoSphereCheck(const Medium& medium, double v, double vt,
                                 double steps_per_contact, const std::string& lmp,
                                 const fs::path& workdir) {
  Scene sc;
  sc.medium = medium;
  AddMediumSpecies(&sc);
  sc.gravity = {0, 0, 0};
  const double r0 = sc.species[0].radius_m, r1 = sc.species[1].radius_m;
  EngineOptions eo;
  eo.dt_s = ChooseTimeStep(sc, v, steps_per_contact);
  eo.max_impact_speed_m_s = v;
  eo.reorder_every_builds = 0;
  Particles p;
  const double gap0 = 1e-4;
  p.Add({-r0 - gap0, 0, 0}, {0.5 * v, 0.5 * vt, 0}, 0);
  p.Add({r1 + gap0, 0, 0}, {-0.5 * v, -0.5 * vt, 0}, 1);
  // Long enough to approach (2 gap0 / v), collide and separate.
  const double tc = HertzContactTime(medium.hardness_k,
                                     sc.species[0].mass_kg * sc.species[1].mass_kg /
                                         (sc.species[0].mass_kg + sc.species[1].mass_kg),
                                     v);
  const long steps = static_cast<long>(std::ceil((2 * gap0 / v + 2.0 * tc) / eo.dt_s)) + 10;
  TwoSphereCheck out;
  out.dt_s = eo.dt_s;
  {
    Simulation s(sc, p, eo);
    std::vector<double> t{0.0}, gap{Norm(p.x[1] - p.x[0]) - r0 - r1};
    for (long k = 0; k < steps; ++k) {
      s.Advance(1);
      const auto& q = s.particles();
      // arrays are not reordered (reorder_every_builds = 0): index 0 is species 0
      t.push_back(s.time());
      gap.push_back(Norm(q.x[1] - q.x[0]) - r0 - r1);
    }
    const Vec3 dv = s.particles().v[1] - s.particles().v[0];
    out.e_grft = dv.x / v;
    out.vt_after_grft = dv.y;
    out.tc_grft_s = ContactDuration(t, gap);
  }
  if (lmp.empty()) return out;
  fs::create_directories(workdir);
  Simulation s0(sc, p, eo);
  LammpsRunSpec spec;
  spec.steps = steps;
  spec.sample_every = 1;
  spec.name = "two-sphere check";
  ExportLammps(s0, nullptr, spec, workdir);
  // Per-step centre distance and the relative velocity, from the exported deck.
  std::string deck = ReadFile(workdir / kLammpsDeckFile);
  const std::string run = "run " + std::to_string(steps) + "\n";
  const auto pos = deck.rfind(run);
  if (pos == std::string::npos) throw Error("two-sphere check: unexpected deck");
  deck.insert(pos,
              "variable gdist equal sqrt((x[2]-x[1])^2+(y[2]-y[1])^2+(z[2]-z[1])^2)-" +
                  Num(r0 + r1) +
                  "\nvariable gdvx equal vx[2]-vx[1]\nvariable gdvy equal vy[2]-vy[1]\n"
                  "fix gpair all ave/time 1 1 1 v_gt v_gdist v_gdvx v_gdvy file pair.txt format "
                  "\" %.17g\"\n");
  WriteFileAtomic(workdir / "in.pair", deck);
  RunLammps(lmp, workdir, "in.pair");
  const fs::path pf = workdir / "pair.txt";
  const auto rows = ParseAveTime(ReadFile(pf), pf.string(),
                                 {"TimeStep", "v_gt", "v_gdist", "v_gdvx", "v_gdvy"}, nullptr);
  std::vector<double> t, gap;
  for (const auto& r : rows) {
    t.push_back(r[1]);
    gap.push_back(r[2]);
  }
  if (rows.empty()) throw Error(pf.string() + ": no samples");
  out.e_lammps = rows.back()[3] / v;
  out.vt_after_lammps = rows.back()[4];
  out.tc_lammps_s = ContactDuration(t, gap);
  return out;
}

// ---------------------------------------------------------------------------
// Comparison

std::string EngineComparison::BriefReport() const {
  std::ostringstream os;
  os.precision(4);
  os << "mean drag: grft " << grft.drag.mean << " ± " << grft.drag.standard_error
     << " N, LAMMPS " << lammps.drag.mean << " ± " << lammps.drag.standard_error
     << " N (standard errors, " << grft.drag.blocks << " blocks); LAMMPS/grft = " << drag_ratio
     << " ± " << drag_ratio_se << "; throughput grft/LAMMPS = " << throughput_ratio << " ("
     << atoms << " atoms, " << steps << " steps, 1 thread each)";
  return os.str();
}

EngineComparison CompareEngines(Simulation* sim, const RigidIntruder& body,
                                const LammpsRunSpec& spec, const std::string& lmp,
                                const fs::path& dir) {
  const LammpsExportInfo info = ExportLammps(*sim, &body, spec, dir);
  const LammpsRunInfo run = RunLammps(lmp, dir);
  const LammpsExportMeta meta = ReadLammpsExportMeta(dir);
  const IntruderSeries ls = ReadLammpsForces(dir);
  EngineComparison c;
  double secs = 0;
  const IntruderSeries gs = RunGrftSeries(sim, body, spec.steps, spec.sample_every, &secs);
  c.grft = AverageSeries(gs, meta.drag_direction, spec.window_start_s, spec.window_end_s,
                         spec.blocks, "grft");
  c.lammps = AverageSeries(ls, meta.drag_direction, spec.window_start_s, spec.window_end_s,
                           spec.blocks, (dir / kLammpsForceFile).string());
  const double G = c.grft.drag.mean, L = c.lammps.drag.mean;
  c.drag_ratio = L / G;
  c.drag_ratio_se = std::fabs(c.drag_ratio) *
                    std::sqrt(std::pow(c.grft.drag.standard_error / G, 2) +
                              std::pow(c.lammps.drag.standard_error / L, 2));
  c.grft_seconds = secs;
  c.lammps_seconds = run.loop_seconds;
  c.throughput_ratio = run.loop_seconds / secs;
  c.atoms = info.atoms;
  c.steps = spec.steps;
  return c;
}

}  // namespace grft::dem
