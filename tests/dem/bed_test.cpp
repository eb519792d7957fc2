// Bed preparation: a small settled bed of the 6 mm medium.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include <gtest/gtest.h>

#include "dem_test_util.hpp"
#include "grft/core/error.hpp"
#include "grft/dem/bed.hpp"
#include "grft/dem/io.hpp"

namespace grft::dem {
namespace {

BedOptions SmallBed(Packing packing, int threads) {
  BedOptions o;
  o.medium = LoadMedium(testing::MediumPath("plastic-6mm"));
  o.lx_m = o.ly_m = 0.048;  // ~8 d
  o.height_m = 0.030;       // ~5 d: ~ 300 particles
  o.packing = packing;
  o.seed = 11;
  o.threads = threads;
  return o;
}

// Relaxed in the medium's own law (Eq. 29, no spring): static in the law the
// pressure test evaluates.
const Simulation& LooseBed() {
  static BedResult result;
  static Simulation sim = [] {
    BedOptions o = SmallBed(Packing::LOOSE, 1);
    o.relax_with_medium_law = true;
    return PrepareBed(o, &result);
  }();
  static bool printed = [] {
    std::printf("small loose bed: %s, relax iterations %ld\n", result.BriefReport().c_str(),
                result.relax_iterations);
    return true;
  }();
  (void)printed;
  EXPECT_EQ(result.status, BedStatus::SETTLED) << result.BriefReport();
  return sim;
}

TEST(DemBed, SettledBedTransmitsItsWeightAndPressureGrowsWithDepth) {
  const Simulation& s = LooseBed();
  const auto& p = s.particles();
  const double d = 2 * s.scene().MaxRadius();
  const BedInfo info = MeasureBed(s);
  double prev = -1;
  for (double z = info.height_m - 1.5 * d; z > 0.8 * d; z -= d) {
    double weight_above = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.x[i].z > z) weight_above += 9.81 * s.scene().species[p.species[i]].mass_kg;
    const double f = VerticalForceAcross(s, z);
    SCOPED_TRACE("z = " + std::to_string(z));
    // Static bed, frictionless side walls: the contacts across a plane carry
    // exactly the weight above it (up to the residual kinetic motion).
    EXPECT_NEAR(f / weight_above, 1.0, 0.01);
    EXPECT_GT(f, prev);  // deeper planes carry more
    prev = f;
  }
}

TEST(DemBed, LoosePackingVolumeFraction) {
  const BedInfo info = MeasureBed(LooseBed());
  std::printf("loose, relaxed in Eq. 29: phi = %.4f (window %ld particles), height %.4f m\n",
              info.volume_fraction, info.window_particles, info.height_m);
  // A bed only ~5 d deep has few interior grains: a dense random packing,
  // not a lattice; the packing targets are checked on larger beds below.
  EXPECT_GT(info.volume_fraction, 0.54);
  EXPECT_LT(info.volume_fraction, 0.66);
  EXPECT_LT(info.max_overlap_fraction, 0.01);
}

// The thesis's packings (Sec. 2.2, Table 1: loose 0.58-0.60, close 0.62-0.63)
// on ~1800-grain beds (13.5 x 13.5 x 8.5 d, ~450-500 grains in the window;
// seed-to-seed spread about ±0.006): loose settles with static friction
// μ = 0.2, close with static friction at the medium's own μ_pp (bed.hpp).
TEST(DemBed, LooseAndClosePackingsReachTheThesisVolumeFractions) {
  for (Packing packing : {Packing::LOOSE, Packing::CLOSE}) {
    BedOptions o = SmallBed(packing, 1);
    o.lx_m = o.ly_m = 0.08;
    o.height_m = 0.05;
    BedResult r;
    const Simulation s = PrepareBed(o, &r);
    std::printf("%s: %s, window %ld grains\n", PackingToString(packing).c_str(),
                r.BriefReport().c_str(), r.info.window_particles);
    EXPECT_EQ(r.status, BedStatus::SETTLED) << r.BriefReport();
    EXPECT_GT(r.info.window_particles, 400);
    if (packing == Packing::LOOSE) {
      EXPECT_GT(r.info.volume_fraction, 0.575);
      EXPECT_LT(r.info.volume_fraction, 0.605);
    } else {
      EXPECT_GT(r.info.volume_fraction, 0.615);
      EXPECT_LT(r.info.volume_fraction, 0.635);
    }
  }
}

TEST(DemBed, SameSeedSameBedForOneAndTwoThreadsAndSaveLoadRoundTrip) {
  BedOptions o = SmallBed(Packing::CLOSE, 1);
  o.lx_m = o.ly_m = 0.036;
  o.height_m = 0.015;
  BedResult r1, r2;
  Simulation a = PrepareBed(o, &r1);
  o.threads = 2;
  o.min_rows_per_thread = 0;  // a small bed: use both threads anyway
  Simulation b = PrepareBed(o, &r2);
  ASSERT_EQ(a.particles().size(), b.particles().size());
  EXPECT_EQ(0, std::memcmp(a.particles().x.data(), b.particles().x.data(),
                           a.particles().size() * sizeof(Vec3)));
  const auto path = std::filesystem::temp_directory_path() / "grft_dem_bed_test.grftbed";
  SaveState(a, StateKind::BED, path);
  const LoadedState st = LoadState(path);
  EXPECT_EQ(st.kind, StateKind::BED);
  EXPECT_EQ(st.scene.medium.name, "plastic-6mm");
  const Simulation c = RestoreSimulation(st, 1);
  EXPECT_EQ(MeasureBed(c).volume_fraction, MeasureBed(a).volume_fraction);
  std::filesystem::remove(path);
}

TEST(DemBed, MemoryPerParticleIsUnder300Bytes) {
  const Simulation& s = LooseBed();
  const double bpp =
      static_cast<double>(s.MemoryBytes()) / static_cast<double>(s.particles().size());
  std::printf("bed: %.1f bytes per particle, %.2f half-list partners each\n", bpp,
              s.neighbors().MeanNeighbors());
  EXPECT_LT(bpp, 300.0);
}

// The φ measurement against a closed form: an FCC crystal of touching
// spheres has φ = π/(3√2) = 0.74048. A window cuts the crystal's layers at
// arbitrary heights, so one window deviates by the layering (up to ~1 %);
// averaged over lattice shifts spread uniformly over a period the exact
// in-window volume (SphereVolumeInBox) must give the closed form.
TEST(DemBed, VolumeFractionOfAnFccCrystalIsExact) {
  const Medium m = LoadMedium(testing::MediumPath("plastic-6mm"));
  Scene sc;
  sc.medium = m;
  sc.species.push_back({0.5 * m.diameter_small_m, m.MassOf(m.diameter_small_m)});
  const double r = sc.species[0].radius_m;
  const double a = std::sqrt(2.0) * 2.0 * r * (1.0 + 1e-9);  // cube edge, touching spheres
  const double lx = 10 * a, lz = 9 * a;
  sc.box_m = {lx, lx, lz};
  AddBoxWalls(&sc, lx, lx, 0.0, 0.0);
  EngineOptions eo;
  eo.dt_s = ChooseTimeStep(sc, 1.0, 20);
  const double basis[4][3] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
  const int shifts = 8;
  double sum = 0, lo_phi = 1, hi_phi = 0;
  for (int t = 0; t < shifts; ++t) {
    const double sx = (t + 0.5) / shifts, sy = std::fmod(0.37 + 0.61 * t, 1.0),
                 sz = std::fmod(0.11 + 0.29 * t, 1.0);
    Particles p;
    for (int i = -1; i < 11; ++i)
      for (int j = -1; j < 11; ++j)
        for (int k = -1; k < 10; ++k)
          for (const auto& b : basis) {
            const Vec3 x{(i + b[0] + sx) * a, (j + b[1] + sy) * a, (k + b[2] + sz) * a};
            if (x.x >= r && x.x <= lx - r && x.y >= r && x.y <= lx - r && x.z >= r && x.z <= lz - r)
              p.Add(x, {}, 0);
          }
    const Simulation s(sc, p, eo);
    const double phi = MeasureBed(s).volume_fraction;
    sum += phi;
    lo_phi = std::min(lo_phi, phi);
    hi_phi = std::max(hi_phi, phi);
  }
  const double phi_fcc = M_PI / (3.0 * std::sqrt(2.0));
  std::printf("FCC: mean phi over %d shifts = %.5f (closed form %.5f), single windows %.4f-%.4f\n",
              shifts, sum / shifts, phi_fcc, lo_phi, hi_phi);
  EXPECT_NEAR(sum / shifts / phi_fcc, 1.0, 0.003);
  EXPECT_NEAR(lo_phi / phi_fcc, 1.0, 0.02);
  EXPECT_NEAR(hi_phi / phi_fcc, 1.0, 0.02);
  // A sphere cut by one face: the cap formula; whole and absent spheres.
  const Vec3 lo{0, 0, 0}, hi{1, 1, 1};
  EXPECT_NEAR(SphereVolumeInBox({0.5, 0.5, 0.5}, 0.1, lo, hi), 4.0 / 3.0 * M_PI * 1e-3, 1e-15);
  EXPECT_NEAR(SphereVolumeInBox({0.5, 0.5, 0.0}, 0.1, lo, hi), 2.0 / 3.0 * M_PI * 1e-3, 1e-15);
  EXPECT_EQ(SphereVolumeInBox({0.5, 0.5, -0.2}, 0.1, lo, hi), 0.0);
}

TEST(DemBed, BadBoxAndPackingAreRejected) {
  BedOptions o = SmallBed(Packing::LOOSE, 1);
  o.lx_m = 0.01;
  std::string err;
  EXPECT_FALSE(o.IsValid(&err));
  EXPECT_NE(err.find("each side must be in [4 d, 100] m"), std::string::npos) << err;
  try {
    ParseEnum<Packing>("dense", "--packing");
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "--packing = 'dense': allowed: loose | close");
  }
  EXPECT_EQ(EnumName(Packing::CLOSE), "close");
}

}  // namespace
}  // namespace grft::dem
