#include "grft/dem/io.hpp"

#include <cmath>
#include <cstring>
#include <sstream>

#include "grft/core/error.hpp"
#include "grft/core/files.hpp"

namespace grft::dem {

namespace {
constexpr char kMagic[8] = {'G', 'R', 'F', 'T', 'D', 'E', 'M', '\0'};


class Writer {
 public:
  template <class T>
  void Put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    const char* p = reinterpret_cast<const char*>(&v);
    buf_.append(p, sizeof(T));
  }
  void PutString(const std::string& s) {
    Put(static_cast<std::uint32_t>(s.size()));
    buf_.append(s);
  }
  void PutVec(Vec3 v) {
    Put(v.x);
    Put(v.y);
    Put(v.z);
  }
  std::string& buf() { return buf_; }

 private:
  std::string buf_;
};

class Reader {
 public:
  Reader(const std::string& b, std::size_t end, std::string src)
      : b_(b), end_(end), src_(std::move(src)) {}
  template <class T>
  T Get() {
    T v;
    Need(sizeof(T));
    std::memcpy(&v, b_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  std::string GetString() {
    const auto n = Get<std::uint32_t>();
    Need(n);
    std::string s = b_.substr(pos_, n);
    pos_ += n;
    return s;
  }
  Vec3 GetVec() {
    Vec3 v;
    v.x = Get<double>();
    v.y = Get<double>();
    v.z = Get<double>();
    return v;
  }
  void Need(std::size_t n) const {
    if (pos_ + n > end_) throw Error(src_ + ": truncated DEM state file");
  }
  std::size_t pos() const { return pos_; }

 private:
  const std::string& b_;
  std::size_t end_;
  std::size_t pos_ = 8;
  std::string src_;
};
}  // namespace

std::uint64_t StateChecksum(std::string_view bytes) {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a 64
  for (const char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ull;
  }
  return h;
}

std::string SerializeState(const Simulation& sim, StateKind kind) {
  Writer w;
  w.buf().append(kMagic, 8);
  w.Put(kStateFormatVersion);
  w.Put(static_cast<std::uint32_t>(kind));
  const Scene& sc = sim.scene();
  const Medium& m = sc.medium;
  w.PutString(m.name);
  for (double d : {m.hardness_k, m.damping_gn, m.mu_pp, m.mu_body, m.mu_wall,
                   m.tangential_damping_ratio, m.density_kg_m3, m.diameter_small_m,
                   m.diameter_large_m, m.fraction_large, m.restitution_thesis})
    w.Put(d);
  w.Put(static_cast<std::uint32_t>(sc.species.size()));
  for (const Species& s : sc.species) {
    w.Put(s.radius_m);
    w.Put(s.mass_kg);
  }
  w.Put(static_cast<std::uint32_t>(sc.walls.size()));
  for (const PlaneWall& pw : sc.walls) {
    w.PutVec(pw.normal);
    w.Put(pw.offset_m);
    w.Put(pw.mu);
    w.PutString(pw.label);
  }
  w.PutVec(sc.gravity);
  w.PutVec(sc.box_m);
  w.Put(sc.background_damping_per_s);
  w.Put(sc.mu_pp_override);
  const EngineOptions& o = sim.options();
  w.Put(o.dt_s);
  w.Put(o.skin_fraction);
  w.Put(o.max_overlap_fraction);
  w.Put(o.max_impact_speed_m_s);
  w.Put(o.min_steps_per_contact);
  w.Put(static_cast<std::int32_t>(o.reorder_every_builds));
  w.Put(static_cast<std::int64_t>(sim.step()));
  w.Put(static_cast<std::int64_t>(sim.neighbor_builds()));
  const Particles& p = sim.particles();
  w.Put(static_cast<std::uint64_t>(p.size()));
  const auto& xb = sim.build_positions();
  for (std::size_t i = 0; i < p.size(); ++i) {
    w.Put(p.id[i]);
    w.Put(p.species[i]);
    w.Put(p.flags[i]);
    w.PutVec(p.x[i]);
    w.PutVec(p.v[i]);
    w.PutVec(p.f[i]);
    w.PutVec(xb[i]);
  }
  const std::uint64_t h = StateChecksum(w.buf());
  w.Put(h);
  return std::move(w.buf());
}

void SaveState(const Simulation& sim, StateKind kind, const std::filesystem::path& path) {
  WriteFileAtomic(path, SerializeState(sim, kind));
}

LoadedState ParseState(const std::string& b, const std::string& src) {
  if (b.size() < 8 + 8 || std::memcmp(b.data(), kMagic, 8) != 0)
    throw Error(src + ": not a grft DEM state file (bad magic; expected a .grftbed bed or a "
                      "checkpoint written by grft)");
  const std::size_t end = b.size() - 8;
  std::uint64_t stored;
  std::memcpy(&stored, b.data() + end, 8);
  Reader r(b, end, src);
  const auto version = r.Get<std::uint32_t>();
  if (version != kStateFormatVersion)
    throw Error(src + ": DEM state format version " + std::to_string(version) +
                " is not supported (this grft reads version " +
                std::to_string(kStateFormatVersion) + ")");
  if (StateChecksum(std::string_view(b).substr(0, end)) != stored)
    throw Error(src + ": checksum mismatch (the file is corrupt or truncated)");
  LoadedState s;
  const auto kind = r.Get<std::uint32_t>();
  if (kind > 1) throw Error(src + ": unknown state kind " + std::to_string(kind));
  s.kind = static_cast<StateKind>(kind);
  Medium& m = s.scene.medium;
  m.name = r.GetString();
  m.source = src;
  for (double* d : {&m.hardness_k, &m.damping_gn, &m.mu_pp, &m.mu_body, &m.mu_wall,
                    &m.tangential_damping_ratio, &m.density_kg_m3, &m.diameter_small_m,
                    &m.diameter_large_m, &m.fraction_large, &m.restitution_thesis})
    *d = r.Get<double>();
  const auto ns = r.Get<std::uint32_t>();
  if (ns > 255) throw Error(src + ": too many species (" + std::to_string(ns) + ")");
  for (std::uint32_t i = 0; i < ns; ++i) {
    Species sp;
    sp.radius_m = r.Get<double>();
    sp.mass_kg = r.Get<double>();
    s.scene.species.push_back(sp);
  }
  const auto nw = r.Get<std::uint32_t>();
  if (nw > 16) throw Error(src + ": too many walls (" + std::to_string(nw) + ")");
  for (std::uint32_t i = 0; i < nw; ++i) {
    PlaneWall pw;
    pw.normal = r.GetVec();
    pw.offset_m = r.Get<double>();
    pw.mu = r.Get<double>();
    pw.label = r.GetString();
    s.scene.walls.push_back(pw);
  }
  s.scene.gravity = r.GetVec();
  s.scene.box_m = r.GetVec();
  s.scene.background_damping_per_s = r.Get<double>();
  s.scene.mu_pp_override = r.Get<double>();
  EngineOptions& o = s.options;
  o.dt_s = r.Get<double>();
  o.skin_fraction = r.Get<double>();
  o.max_overlap_fraction = r.Get<double>();
  o.max_impact_speed_m_s = r.Get<double>();
  o.min_steps_per_contact = r.Get<double>();
  o.reorder_every_builds = r.Get<std::int32_t>();
  const auto step = r.Get<std::int64_t>(), builds = r.Get<std::int64_t>();
  // Bounds that keep the counters from overflowing while the run goes on.
  constexpr std::int64_t kMaxCount = std::int64_t{1} << 60;
  if (step < 0 || step > kMaxCount)
    throw Error(src + ": step = " + std::to_string(step) + " is outside [0, 2^60]");
  if (builds < 0 || builds > kMaxCount)
    throw Error(src + ": neighbour-list builds = " + std::to_string(builds) + " is outside [0, 2^60]");
  s.step = static_cast<long>(step);
  s.builds = static_cast<long>(builds);
  const auto n = r.Get<std::uint64_t>();
  constexpr std::size_t kPer = 4 + 1 + 1 + 4 * 24;
  r.Need(static_cast<std::size_t>(n) * kPer);
  Particles& p = s.particles;
  for (std::uint64_t i = 0; i < n; ++i) {
    p.id.push_back(r.Get<std::uint32_t>());
    p.species.push_back(r.Get<std::uint8_t>());
    p.flags.push_back(r.Get<std::uint8_t>());
    p.x.push_back(r.GetVec());
    p.v.push_back(r.GetVec());
    p.f.push_back(r.GetVec());
    s.x_build.push_back(r.GetVec());
  }
  if (r.pos() != end) throw Error(src + ": trailing bytes after the particle data");
  // Every particle inside a generous bound (1e6 m; a crafted far particle
  // would otherwise overflow the cell grid) with finite velocity and force,
  // of a known species.
  for (std::size_t i = 0; i < p.size(); ++i) {
    auto within = [](const Vec3& v, double lim) {
      return std::fabs(v.x) <= lim && std::fabs(v.y) <= lim && std::fabs(v.z) <= lim;
    };
    const std::string at = src + ": particle " + std::to_string(i + 1) + " (id " + std::to_string(p.id[i]) + ")";
    if (!within(p.x[i], 1e6) || !within(s.x_build[i], 1e6))
      throw Error(at + " at (" + FormatNumber(p.x[i].x) + ", " + FormatNumber(p.x[i].y) + ", " +
                  FormatNumber(p.x[i].z) + ") m is not within 1e6 m of the origin");
    if (!within(p.v[i], 1e6) || !within(p.f[i], 1e12))
      throw Error(at + " has a velocity or force that is not finite (or absurdly large)");
    if (p.species[i] >= s.scene.species.size())
      throw Error(at + " has species " + std::to_string(p.species[i]) + " of " +
                  std::to_string(s.scene.species.size()));
  }
  std::string err;
  if (!s.options.IsValid(s.scene, &err)) throw Error(src + ": " + err);
  return s;
}

LoadedState LoadState(const std::filesystem::path& path) {
  return ParseState(ReadFile(path), path.string());
}

Simulation RestoreSimulation(const LoadedState& s, int threads) {
  EngineOptions o = s.options;
  o.threads = threads;
  Simulation sim(s.scene, s.particles, o);
  sim.Restore(s.particles, s.step, s.builds, s.x_build);
  return sim;
}

void WriteVtk(const Simulation& sim, const std::filesystem::path& path) {
  const Particles& p = sim.particles();
  std::ostringstream os;
  os.precision(9);
  os << "# vtk DataFile Version 3.0\ngrft DEM step " << sim.step() << " t = " << sim.time()
     << " s\nASCII\nDATASET POLYDATA\nPOINTS " << p.size() << " double\n";
  for (const Vec3& x : p.x) os << x.x << ' ' << x.y << ' ' << x.z << '\n';
  os << "POINT_DATA " << p.size() << "\nSCALARS radius double 1\nLOOKUP_TABLE default\n";
  for (std::size_t i = 0; i < p.size(); ++i)
    os << sim.scene().species[p.species[i]].radius_m << '\n';
  os << "SCALARS id unsigned_int 1\nLOOKUP_TABLE default\n";
  for (std::uint32_t id : p.id) os << id << '\n';
  os << "SCALARS species int 1\nLOOKUP_TABLE default\n";
  for (std::uint8_t s : p.species) os << static_cast<int>(s) << '\n';
  os << "VECTORS velocity double\n";
  for (const Vec3& v : p.v) os << v.x << ' ' << v.y << ' ' << v.z << '\n';
  WriteFileAtomic(path, os.str());
}

}  // namespace grft::dem
