// Engine: conservation, friction, determinism, checkpoints, bad input.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <random>

#include <limits>
#include <gtest/gtest.h>

#include "dem_test_util.hpp"
#include "grft/core/error.hpp"
#include "grft/core/files.hpp"
#include "grft/core/toml_util.hpp"
#include "grft/dem/io.hpp"
#include "grft/dem/run.hpp"
#include "grft/dem/system.hpp"

namespace grft::dem {
namespace {

using testing::MediumPath;
using testing::OneSpeciesScene;

// A free granular gas: 216 particles on a jittered lattice at φ ≈ 0.2 with
// random velocities, no walls, no gravity.
Simulation Gas(int threads, std::uint64_t seed = 5) {
  Medium m = LoadMedium(MediumPath("plastic-6mm"));
  Scene sc = OneSpeciesScene(m);
  sc.species.push_back({0.5 * m.diameter_large_m, m.MassOf(m.diameter_large_m)});
  std::mt19937_64 rng(seed);
  auto u = [&]() { return static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0) - 0.5; };
  Particles p;
  const double a = 1.4 * m.diameter_large_m;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j)
      for (int k = 0; k < 6; ++k)
        p.Add({a * i + 0.2 * a * u(), a * j + 0.2 * a * u(), a * k + 0.2 * a * u()},
              {u(), u(), u()}, static_cast<std::uint8_t>((i + j + k) % 2));
  EngineOptions eo;
  eo.max_impact_speed_m_s = 2.0;
  eo.dt_s = ChooseTimeStep(sc, 2.0, 40);
  eo.threads = threads;
  eo.min_rows_per_thread = 0;   // 216 grains: use the threads anyway
  eo.reorder_every_builds = 3;  // exercise the spatial re-sort
  return Simulation(sc, p, eo);
}

Vec3 Momentum(const Simulation& s) {
  Vec3 P;
  for (std::size_t i = 0; i < s.particles().size(); ++i)
    P += s.scene().species[s.particles().species[i]].mass_kg * s.particles().v[i];
  return P;
}

// The batched, vectorised pair pass (system.cpp, PairBatch) must give the
// same bits as the scalar Eq. 29 kernel ContactForce() summed in the same
// order: gravity, the half-list entries of i in list order, walls, then minus
// the entries naming i in increasing i. A compressed cluster (overlaps up
// to ~3 %) with random velocities has sliding and viscous (sub-v*) contacts
// and spans several batches.
TEST(DemEngine, BatchedForcesMatchContactForceBitwise) {
  Medium m = LoadMedium(MediumPath("plastic-6mm"));
  Scene sc = OneSpeciesScene(m);
  sc.species.push_back({0.5 * m.diameter_large_m, m.MassOf(m.diameter_large_m)});
  sc.gravity = {0, 0, -9.81};
  const double a = 0.985 * m.diameter_large_m;
  AddBoxWalls(&sc, 8 * a, 8 * a, 0.3, 0.0);
  std::mt19937_64 rng(3);
  auto u = [&]() { return static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0) - 0.5; };
  Particles p;
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 8; ++j)
      for (int k = 0; k < 6; ++k) {
        const double sv = (i + j) % 3 == 0 ? 1e-3 : 0.3;  // slow grains: viscous friction
        p.Add({a * (i + 0.5) + 0.02 * a * u(), a * (j + 0.5) + 0.02 * a * u(),
               a * (k + 0.5) + 0.02 * a * u()},
              {sv * u(), sv * u(), sv * u()}, static_cast<std::uint8_t>((i + j + k) % 2));
      }
  EngineOptions eo;
  eo.max_impact_speed_m_s = 1.0;
  eo.dt_s = ChooseTimeStep(sc, 1.0, 40);
  eo.max_overlap_fraction = 0.1;
  Simulation s(sc, p, eo);
  s.RecomputeForces();
  const Particles& q = s.particles();
  const auto& nl = s.neighbors();
  const ContactParams pp = s.scene().ParticleParticle();
  const std::size_t n = q.size();
  std::vector<Vec3> f(n), pf(nl.indices().size());
  int viscous = 0, sliding = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Species& si = s.scene().species[q.species[i]];
    Vec3 fi = si.mass_kg * s.scene().gravity;
    for (std::uint32_t k = nl.offsets()[i]; k < nl.offsets()[i + 1]; ++k) {
      const std::uint32_t j = nl.indices()[k];
      const Vec3 d = q.x[i] - q.x[j];
      const double rs = si.radius_m + s.scene().species[q.species[j]].radius_m;
      if (Dot(d, d) >= rs * rs) continue;
      const double r = std::sqrt(Dot(d, d));
      const Vec3 nrm = (1.0 / r) * d;
      double fn;
      pf[k] = ContactForce(pp, nrm, rs - r, q.v[i] - q.v[j], &fn);
      fi += pf[k];
      const Vec3 vr = q.v[i] - q.v[j];
      const Vec3 vt = vr - Dot(vr, nrm) * nrm;
      const double gt = pp.x_t * pp.gn * std::sqrt(rs - r);
      (gt * Norm(vt) <= pp.mu * fn ? viscous : sliding) += 1;
    }
    for (const PlaneWall& w : s.scene().walls) {
      const double dist = Dot(w.normal, q.x[i]) - w.offset_m;
      if (dist >= si.radius_m) continue;
      const ContactParams pw{m.hardness_k, m.damping_gn, w.mu, m.tangential_damping_ratio};
      double fn;
      fi += ContactForce(pw, w.normal, si.radius_m - dist, q.v[i], &fn);
    }
    f[i] = fi;
  }
  for (std::size_t j = 0; j < n; ++j)
    for (std::uint32_t r = nl.rev_offsets()[j]; r < nl.rev_offsets()[j + 1]; ++r)
      f[j] -= pf[nl.rev_pairs()[r]];
  std::printf("contacts: %d viscous, %d sliding; %zu list entries\n", viscous, sliding,
              nl.indices().size());
  EXPECT_GT(viscous, 20);
  EXPECT_GT(sliding, 20);
  EXPECT_GT(nl.indices().size(), 600u);  // several batches of 256
  EXPECT_EQ(0, std::memcmp(f.data(), q.f.data(), n * sizeof(Vec3)));
}

TEST(DemEngine, FreeGranularGasConservesMomentumAndLosesEnergy) {
  Simulation s = Gas(1);
  const Vec3 p0 = Momentum(s);
  double scale = 0;  // Σ m|v|
  for (std::size_t i = 0; i < s.particles().size(); ++i)
    scale += s.scene().species[s.particles().species[i]].mass_kg * Norm(s.particles().v[i]);
  const double e0 = s.KineticEnergy();
  s.Advance(3000);
  const Vec3 p1 = Momentum(s);
  EXPECT_GT(s.neighbor_builds(), 3);
  EXPECT_LT(s.KineticEnergy(), 0.98 * e0);  // collisions happened and dissipated
  EXPECT_LT(Norm(p1 - p0) / scale, 1e-14);
}

TEST(DemEngine, OneAndTwoThreadsAreBitwiseIdentical) {
  Simulation a = Gas(1), b = Gas(2);
  a.Advance(1500);
  b.Advance(1500);
  const auto& pa = a.particles();
  const auto& pb = b.particles();
  ASSERT_EQ(pa.size(), pb.size());
  EXPECT_EQ(0, std::memcmp(pa.x.data(), pb.x.data(), pa.size() * sizeof(Vec3)));
  EXPECT_EQ(0, std::memcmp(pa.v.data(), pb.v.data(), pa.size() * sizeof(Vec3)));
  EXPECT_EQ(pa.id, pb.id);
}

// Advance(n) fuses each step's opening half kick and drift into the
// previous step's force pass, and the threads' row ranges move with the
// measured pass times; single steps do neither. The results must not differ
// by a bit.
TEST(DemEngine, FusedStepsAndBalancedThreadsEqualSingleStepsBitwise) {
  Simulation a = Gas(2), b = Gas(1);
  a.Advance(1500);
  for (int k = 0; k < 1500; ++k) b.Advance(1);
  EXPECT_GT(a.neighbor_builds(), 3);
  EXPECT_EQ(a.neighbor_builds(), b.neighbor_builds());
  const auto& pa = a.particles();
  const auto& pb = b.particles();
  ASSERT_EQ(pa.size(), pb.size());
  EXPECT_EQ(0, std::memcmp(pa.x.data(), pb.x.data(), pa.size() * sizeof(Vec3)));
  EXPECT_EQ(0, std::memcmp(pa.v.data(), pb.v.data(), pa.size() * sizeof(Vec3)));
  EXPECT_EQ(0, std::memcmp(pa.f.data(), pb.f.data(), pa.size() * sizeof(Vec3)));
}

// A small system runs on fewer threads than asked (one per
// min_rows_per_thread particles), with the same results.
TEST(DemEngine, SmallSystemsUseFewerThreadsWithTheSameResults) {
  Simulation all = Gas(2);  // min_rows_per_thread = 0: both threads
  EXPECT_EQ(all.threads_in_use(), 2);
  const Simulation base = Gas(2);
  const LoadedState st = ParseState(SerializeState(base, StateKind::CHECKPOINT), "mem");
  Simulation capped = RestoreSimulation(st, 2);  // the default cap, 1000 rows per thread
  EXPECT_EQ(capped.particles().size(), 216u);
  EXPECT_EQ(capped.threads_in_use(), 1);
  EngineOptions eo = capped.options();
  eo.min_rows_per_thread = 100;
  EXPECT_EQ(Simulation(capped.scene(), capped.particles(), eo).threads_in_use(), 2);
  eo.min_rows_per_thread = 20;
  eo.threads = 4;
  EXPECT_EQ(Simulation(capped.scene(), capped.particles(), eo).threads_in_use(), 4);
  all.Advance(500);
  capped.Advance(500);
  EXPECT_EQ(0, std::memcmp(all.particles().x.data(), capped.particles().x.data(),
                           all.particles().size() * sizeof(Vec3)));
}

TEST(DemEngine, CheckpointRestartContinuesBitwise) {
  Simulation a = Gas(1);
  a.Advance(700);
  const std::string bytes = SerializeState(a, StateKind::CHECKPOINT);
  a.Advance(800);
  Simulation b = RestoreSimulation(ParseState(bytes, "mem"), 2);
  EXPECT_EQ(b.step(), 700);
  b.Advance(800);
  const auto& pa = a.particles();
  const auto& pb = b.particles();
  EXPECT_EQ(0, std::memcmp(pa.x.data(), pb.x.data(), pa.size() * sizeof(Vec3)));
  EXPECT_EQ(0, std::memcmp(pa.v.data(), pb.v.data(), pa.size() * sizeof(Vec3)));
}

TEST(DemEngine, CorruptOrTruncatedStateIsRejected) {
  Simulation a = Gas(1);
  std::string bytes = SerializeState(a, StateKind::CHECKPOINT);
  std::string flipped = bytes;
  flipped[200] ^= 1;
  try {
    ParseState(flipped, "x.ckpt");
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "x.ckpt: checksum mismatch (the file is corrupt or truncated)");
  }
  EXPECT_THROW(ParseState(bytes.substr(0, bytes.size() / 2), "x.ckpt"), Error);
  try {
    ParseState("hello world, not a state", "y.bin");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("y.bin: not a grft DEM state file"), std::string::npos);
  }
}

// Crafted states whose checksum is re-sealed (the fuzzing of issue 18 found
// them): every field is bounded on read and the message names the file.
std::string Reseal(std::string b) {
  // The state format's checksum (io.cpp): FNV-1a over all but the last 8
  // bytes, with the format's own offset basis 1469598103934665603 (one digit
  // short of the published 14695981039346656037; kept, it is the format).
  std::uint64_t h = 1469598103934665603ull;
  for (std::size_t i = 0; i + 8 < b.size(); ++i) {
    h ^= static_cast<unsigned char>(b[i]);
    h *= 1099511628211ull;
  }
  std::memcpy(b.data() + b.size() - 8, &h, 8);
  return b;
}

TEST(DemEngine, ResealedStatesWithAbsurdFieldsAreRejectedNamingTheFile) {
  Simulation a = Gas(1);
  const std::string good = SerializeState(a, StateKind::CHECKPOINT);
  ASSERT_NO_THROW(ParseState(Reseal(good), "ok.ckpt"));
  // Layout from the end: n particles of 102 bytes (id 4, species 1, flags 1,
  // x, v, f, x_build 24 each), before them n (8), builds (8), step (8),
  // reorder_every_builds (4), seven doubles, and box_m (24).
  const std::size_t n = a.particles().size(), end = good.size() - 8;
  const std::size_t p0 = end - n * 102, step_at = p0 - 24, box_at = step_at - 4 - 7 * 8 - 24;
  auto with = [&](std::size_t at, const void* bytes, std::size_t len) {
    std::string b = good;
    std::memcpy(b.data() + at, bytes, len);
    return Reseal(b);
  };
  auto message = [](const std::string& b) {
    try {
      ParseState(b, "crafted.ckpt");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  const std::int64_t huge_step = std::numeric_limits<std::int64_t>::max();
  EXPECT_NE(message(with(step_at, &huge_step, 8)).find("crafted.ckpt: step"), std::string::npos);
  const std::int64_t negative = -5;
  EXPECT_NE(message(with(step_at, &negative, 8)).find("crafted.ckpt: step"), std::string::npos);
  const double far = 1e17;  // x of the last particle: overflowed the cell grid before
  const std::string m_far = message(with(end - 102 + 6, &far, 8));
  EXPECT_NE(m_far.find("crafted.ckpt: particle " + std::to_string(n)), std::string::npos) << m_far;
  const double neg_inf = -std::numeric_limits<double>::infinity();
  EXPECT_NE(message(with(box_at, &neg_inf, 8)).find("box_m"), std::string::npos);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(message(with(end - 102 + 6 + 24, &nan, 8)).find("velocity"), std::string::npos);  // v.x
  const std::uint8_t bad_species = 200;
  EXPECT_NE(message(with(end - 102 + 4, &bad_species, 1)).find("species"), std::string::npos);
}

TEST(DemEngine, SceneValidationRejectsNanWallNormalsAndFarWalls) {
  Medium m = LoadMedium(MediumPath("plastic-6mm"));
  Scene sc = OneSpeciesScene(m);
  std::string err;
  sc.walls.push_back({{std::nan(""), 0, 1}, 0.0, 0.3, "floor"});
  EXPECT_FALSE(sc.IsValid(&err));
  EXPECT_NE(err.find("floor"), std::string::npos);
  sc.walls.back() = {{0, 0, 1}, -1e300, 0.3, "floor"};
  EXPECT_FALSE(sc.IsValid(&err));
  sc.walls.back() = {{0, 0, 1}, 0.0, 0.3, "floor"};
  EXPECT_TRUE(sc.IsValid(&err)) << err;
}

// A 4×4 monolayer sliding on a floor with friction μ: every grain
// decelerates at μ g and the cluster stops at t = v0 / (μ g).
TEST(DemEngine, FrictionStopsASlidingClusterAtMuG) {
  Medium m = LoadMedium(MediumPath("plastic-6mm"));
  Scene sc = OneSpeciesScene(m);
  const double mu = 0.3, g = 9.81, v0 = 0.2;
  sc.gravity = {0, 0, -g};
  sc.walls.push_back({{0, 0, 1}, 0.0, mu, "floor"});
  const double r = sc.species[0].radius_m, mass = sc.species[0].mass_kg;
  const double delta_eq = std::pow(mass * g / m.hardness_k, 2.0 / 3.0);  // k δ^{3/2} = m g
  Particles p;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) p.Add({2 * r * i, 2 * r * j, r - delta_eq}, {v0, 0, 0}, 0);
  EngineOptions eo;
  eo.max_impact_speed_m_s = 0.5;
  eo.dt_s = ChooseTimeStep(sc, 0.5, 50);
  Simulation s(sc, p, eo);
  auto mean_vx = [&]() {
    double v = 0;
    for (const Vec3& vi : s.particles().v) v += vi.x;
    return v / 16.0;
  };
  const double t_stop = v0 / (mu * g);
  // Deceleration over the first half of the slide.
  const long n_half = static_cast<long>(0.5 * t_stop / eo.dt_s);
  s.Advance(n_half);
  const double decel = (v0 - mean_vx()) / s.time();
  EXPECT_NEAR(decel / (mu * g), 1.0, 5e-3);
  // Time to slow to 5 % of v0: 0.95 t_stop. (Below the regularisation speed
  // v* = μ F_n / γ_t ≈ 2 mm/s here friction turns viscous and the last
  // ~1 % of v0 decays exponentially, see contact.hpp.)
  while (mean_vx() > 0.05 * v0 && s.time() < 2 * t_stop) s.Advance(1);
  EXPECT_NEAR(s.time() / (0.95 * t_stop), 1.0, 0.005);
}

TEST(DemEngine, TimeStepTooLargeForContactTimeIsRejected) {
  Medium m = LoadMedium(MediumPath("plastic-6mm"));
  Scene sc = OneSpeciesScene(m);
  Particles p;
  p.Add({0, 0, 0}, {}, 0);
  EngineOptions eo;
  eo.max_impact_speed_m_s = 1.0;
  eo.dt_s = 1e-3;
  try {
    Simulation s(sc, p, eo);
    FAIL();
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("dt = 0.001 s is outside (0, "), std::string::npos) << msg;
    EXPECT_NE(msg.find("Hertz contact time at the largest expected impact speed 1 m/s"),
              std::string::npos) << msg;
  }
}

TEST(DemEngine, NonFiniteInitialStateIsRejected) {
  Medium m = LoadMedium(MediumPath("plastic-6mm"));
  Scene sc = OneSpeciesScene(m);
  Particles p;
  p.Add({0, 0, 0}, {}, 0);
  p.Add({0.1, 0, std::nan("")}, {}, 0);
  EngineOptions eo;
  eo.dt_s = ChooseTimeStep(sc, 1.0, 40);
  try {
    Simulation s(sc, p, eo);
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "particle 1: position or velocity is not finite (NaN or infinite)");
  }
}

TEST(DemEngine, UnknownMediumKeyIsRejected) {
  try {
    MediumFromToml(TomlDoc::FromString("hardness_k = 2e5\nhardnes_k = 3\n", "m.toml"));
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("m.toml:2: unknown key 'hardnes_k'; did you mean 'hardness_k'? "
                                         "(known at the top level: "),
              std::string::npos)
        << e.what();
  }
  try {
    MediumFromToml(TomlDoc::FromString(
        "hardness_k = 2e5\ndamping_gn = 5\nmu_pp = -0.1\ndensity_kg_m3 = 1000\n"
        "diameter_small_m = 0.006\ndiameter_large_m = 0.006\n",
        "m.toml"));
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "m.toml:3: key 'mu_pp': -0.1 is outside [0, 10]");
  }
}

// The guard: particles hitting much faster than the time step was chosen
// for overlap too far; the run stops with a clear error and the last
// checkpoint written before the failure survives and loads.
TEST(DemEngine, GuardStopsRunAndKeepsLastCheckpoint) {
  Medium m = LoadMedium(MediumPath("plastic-6mm"));
  m.damping_gn = 0;
  Scene sc = OneSpeciesScene(m);
  const double r = sc.species[0].radius_m;
  Particles p;
  p.Add({-r - 2e-3, 0, 0}, {20.0, 0, 0}, 0);  // 20 m/s: δ_max ≈ 11% of d
  p.Add({r + 2e-3, 0, 0}, {-20.0, 0, 0}, 0);
  EngineOptions eo;
  eo.max_impact_speed_m_s = 1.0;
  eo.dt_s = ChooseTimeStep(sc, 40.0, 40);
  Simulation s(sc, p, eo);
  const auto path = std::filesystem::temp_directory_path() / "grft_dem_guard_test.ckpt";
  std::filesystem::remove(path);
  RunOptions ro;
  ro.steps = 100000;
  ro.check_every = 5;
  ro.checkpoint_path = path.string();
  ro.checkpoint_every = 5;
  try {
    dem::Run(s, ro);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("DEM guard stopped the run at step"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("exceeds max_overlap_fraction = 5%"), std::string::npos)
        << e.what();
  }
  const LoadedState st = LoadState(path);
  EXPECT_GT(st.step, 0);
  EXPECT_LT(st.step, s.step());
  std::filesystem::remove(path);
  // The stopped run is left at the step the guard stopped on (the fused
  // drift of the next step is not done): the same as single steps.
  Simulation one(sc, p, eo);
  EXPECT_THROW(
      for (;;) one.Advance(1), Error);
  EXPECT_EQ(one.step(), s.step());
  EXPECT_EQ(0, std::memcmp(one.particles().x.data(), s.particles().x.data(), 2 * sizeof(Vec3)));
  EXPECT_EQ(0, std::memcmp(one.particles().v.data(), s.particles().v.data(), 2 * sizeof(Vec3)));
}

TEST(DemEngine, InterruptWritesCheckpointAndReturns) {
  Simulation s = Gas(1);
  const auto path = std::filesystem::temp_directory_path() / "grft_dem_interrupt_test.ckpt";
  RunOptions ro;
  ro.steps = 1000;
  ro.checkpoint_path = path.string();
  SetInterruptRequested(true);
  const RunResult r = dem::Run(s, ro);
  SetInterruptRequested(false);
  EXPECT_EQ(r.status, RunStatus::INTERRUPTED);
  EXPECT_EQ(LoadState(path).step, s.step());
  std::filesystem::remove(path);
}

TEST(DemEngine, RunWritesVtkSnapshots) {
  Simulation s = Gas(1);
  const auto dir = std::filesystem::temp_directory_path() / "grft_dem_vtk_test";
  std::filesystem::create_directories(dir);
  RunOptions ro;
  ro.steps = 200;
  ro.vtk_prefix = (dir / "gas").string();
  ro.vtk_every = 100;
  const RunResult r = dem::Run(s, ro);
  EXPECT_EQ(r.status, RunStatus::COMPLETED);
  const std::string text = ReadFile(dir / "gas_000000200.vtk");
  EXPECT_EQ(text.rfind("# vtk DataFile Version 3.0\n", 0), 0u);
  EXPECT_NE(text.find("POINTS 216 double"), std::string::npos);
  EXPECT_NE(text.find("VECTORS velocity double"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(dir / "gas_000000000.vtk"));
  EXPECT_TRUE(std::filesystem::exists(dir / "gas_000000100.vtk"));
  std::filesystem::remove_all(dir);
}

TEST(DemEngine, MemoryPerParticleIsUnder300Bytes) {
  Simulation s = Gas(1);
  s.Advance(10);
  const double bpp = static_cast<double>(s.MemoryBytes()) / static_cast<double>(s.particles().size());
  std::printf("bytes per particle (gas, %.1f neighbors each): %.1f\n", s.neighbors().MeanNeighbors(), bpp);
  EXPECT_LT(bpp, 300.0);
}

}  // namespace
}  // namespace grft::dem
