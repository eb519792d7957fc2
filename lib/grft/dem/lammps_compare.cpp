// Both engines on the same state (lammps.hpp): grft's own force series as
// the exported deck samples it, block averages and drag components, the
// two-sphere check of the contact-law mapping, and the side-by-side
// comparison of one experiment.
#include <chrono>
#include <cmath>
#include <sstream>

#include "grft/core/error.hpp"
#include "grft/core/files.hpp"
#include "grft/dem/lammps.hpp"
#include "grft/dem/lammps_detail.hpp"
#include "grft/dem/time_step.hpp"

namespace fs = std::filesystem;

namespace grft::dem {

using lammps_detail::Normalized;
using lammps_detail::Num;
using lammps_detail::ParseAveTime;

namespace {

Vec3 Cross(Vec3 a, Vec3 b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

}  // namespace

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
  SetTimeStep(sc, v, steps_per_contact, &eo);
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
