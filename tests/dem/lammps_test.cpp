// LAMMPS export/import/comparison (issue 9). Tests that need `lmp` skip only
// when it is absent (CI installs Debian's lammps package).
#include <cmath>
#include <cstdio>
#include <functional>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "dem_test_util.hpp"
#include "grft/core/error.hpp"
#include "grft/core/files.hpp"
#include "grft/dem/lammps.hpp"
#include "grft/dem/lammps_validate.hpp"

namespace fs = std::filesystem;
using namespace grft::dem;

namespace {

fs::path TmpDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("grft_lammps_test_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const grft::Error& e) {
    return e.what();
  }
  return "(no error)";
}

const char* kHeader =
    "# Time-averaged data for fix gout\n"
    "# TimeStep v_gt v_gfx v_gfy v_gfz v_gnc v_gpx v_gpy v_gpz v_gvx v_gvy v_gvz v_gF0x v_gF0y "
    "v_gF0z v_gF1x v_gF1y v_gF1z\n";

std::string Row(long step, double fx) {
  // step t F(3) contacts x(3) v(3) face0(3) face1(3)
  return std::to_string(step) + " " + std::to_string(step * 1e-5) + " " + std::to_string(fx) +
         " 0 0.5 12 0.1 0 0.05 0.1 0 0 " + std::to_string(fx - 0.1) + " 0 0.5 0.1 0 0\n";
}

}  // namespace

// --- parser: no lmp needed ----------------------------------------------------

TEST(DemLammps, ParsesAveTimeOutput) {
  const std::string text = std::string(kHeader) + Row(10, -1.5) + Row(20, -2.5);
  const IntruderSeries s = ParseLammpsForces(text, "f.txt", 20, 2, {1});
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s.step[1], 20);
  EXPECT_DOUBLE_EQ(s.force_N[0].x, -1.5);
  EXPECT_DOUBLE_EQ(s.force_N[1].z, 0.5);
  EXPECT_DOUBLE_EQ(s.cap_force_N[0].x, 0.1);
  ASSERT_EQ(s.face_N[0].size(), 2u);
  EXPECT_DOUBLE_EQ(s.face_N[0][0].x, -1.6);
  EXPECT_DOUBLE_EQ(s.contacts[0], 12);
  EXPECT_DOUBLE_EQ(s.position_m[0].z, 0.05);
}

TEST(DemLammps, TruncatedOutputIsAnError) {
  // The run was to end at step 30 but the file stops at 20.
  const std::string text = std::string(kHeader) + Row(10, -1.5) + Row(20, -2.5);
  EXPECT_EQ(ErrorOf([&] { ParseLammpsForces(text, "f.txt", 30, 2); }),
            "f.txt: truncated: the last sample is at step 20 but the run ends at step 30 (LAMMPS "
            "stopped early or is still running; see log.lammps)");
  // A line cut in the middle.
  const std::string cut = std::string(kHeader) + Row(10, -1.5) + "20 0.0002 -2.5 0 0.5";
  EXPECT_EQ(ErrorOf([&] { ParseLammpsForces(cut, "f.txt", 20, 2); }),
            "f.txt:4: 5 values, expected 18 (TimeStep v_gt v_gfx v_gfy v_gfz v_gnc v_gpx v_gpy "
            "v_gpz v_gvx v_gvy v_gvz v_gF0x v_gF0y v_gF0z v_gF1x v_gF1y v_gF1z); a truncated or "
            "corrupt line");
  EXPECT_EQ(ErrorOf([&] { ParseLammpsForces("", "f.txt", 20); }),
            "f.txt: empty file (LAMMPS wrote nothing; see its log.lammps)");
  EXPECT_EQ(ErrorOf([&] { ParseLammpsForces("# Time-averaged data for fix gout\n", "f.txt", 0); }),
            "f.txt:1: truncated: no '# TimeStep ...' column header");
}

TEST(DemLammps, MalformedOutputIsAnError) {
  EXPECT_EQ(ErrorOf([&] { ParseLammpsForces("Step Temp\n1 2\n", "f.txt", 0); }),
            "f.txt:1: not a LAMMPS fix ave/time file (expected '# Time-averaged data for fix "
            "...', got 'Step Temp')");
  const std::string nan = std::string(kHeader) + Row(10, -1.5) +
                          "20 0.0002 nan 0 0.5 12 0.1 0 0.05 0.1 0 0 1 1 1 1 1 1\n";
  EXPECT_EQ(ErrorOf([&] { ParseLammpsForces(nan, "f.txt", 20, 2); }),
            "f.txt:4: column v_gfx: 'nan' is not a finite number");
  const std::string word = std::string(kHeader) + Row(10, -1.5) +
                           "20 0.0002 -2.5 0 0.5 12 0.1 0 0.05 0.1 0 ERROR 1 1 1 1 1 1\n";
  EXPECT_EQ(ErrorOf([&] { ParseLammpsForces(word, "f.txt", 20, 2); }),
            "f.txt:4: column v_gvz: 'ERROR' is not a finite number");
  const std::string back = std::string(kHeader) + Row(20, -1.5) + Row(10, -2.5);
  EXPECT_EQ(ErrorOf([&] { ParseLammpsForces(back, "f.txt", 0, 2); }),
            "f.txt:4: step 10 does not increase (previous 20)");
  const std::string cols =
      "# Time-averaged data for fix gout\n# TimeStep v_gt v_gfx\n10 0.0001 1\n";
  EXPECT_EQ(ErrorOf([&] { ParseLammpsForces(cols, "f.txt", 0); }),
            "f.txt:2: column header 'TimeStep v_gt v_gfx' differs from the expected 'TimeStep "
            "v_gt v_gfx v_gfy v_gfz v_gnc v_gpx v_gpy v_gpz v_gvx v_gvy v_gvz v_gF0x v_gF0y "
            "v_gF0z' (was the deck edited?)");
}

TEST(DemLammps, LogWithoutLoopTimeIsAnError) {
  EXPECT_EQ(ErrorOf([&] { ParseLammpsLog("LAMMPS (29 Sep 2021)\nERROR: Lost atoms\n", "log"); }),
            "log: no 'Loop time of ...' line (the LAMMPS run did not finish)");
  const LammpsRunInfo i = ParseLammpsLog(
      "Loop time of 1.5 on 1 procs for 100 steps with 10 atoms\n"
      "Loop time of 2.25 on 4 procs for 200 steps with 30 atoms\n",
      "log");
  EXPECT_DOUBLE_EQ(i.loop_seconds, 2.25);
  EXPECT_EQ(i.procs, 4);
  EXPECT_EQ(i.steps, 200);
  EXPECT_EQ(i.atoms, 30);
}

// Fuzz finding (tools/scripts/fuzz.sh, kind lammps-log): a count too large
// for int, or "1.2.3" (the regex admits it), escaped as std::out_of_range /
// std::invalid_argument from std::stoi / std::stod.
TEST(DemLammps, LogNumbersOutOfRangeAreErrors) {
  EXPECT_EQ(ErrorOf([&] {
              ParseLammpsLog("Loop time of 12.5 on 2888888888888888 procs for 1 steps with 2 atoms\n",
                             "log");
            }),
            "log: 'Loop time of ...' line: processes '2888888888888888' is not a number in [0, 1000000000]");
  EXPECT_EQ(ErrorOf([&] {
              ParseLammpsLog("Loop time of 1.2.3 on 2 procs for 1 steps with 2 atoms\n", "log");
            }),
            "log: 'Loop time of ...' line: loop time '1.2.3' is not a number in [0, 1e+12]");
}

// Found while writing the fuzz harness (kind lammps-meta): a cap face
// outside the body's faces, or not an integer, was silently dropped, so the
// end-cap force of an import summed fewer faces than the export declared.
TEST(DemLammps, ExportMetaRefusesCapFacesOutsideTheBody) {
  const fs::path d = TmpDir("meta_caps");
  auto meta = [&](const std::string& caps) {
    grft::WriteFileAtomic(d / kLammpsMetaFile,
                          "name = \"x\"\ndt_s = 1e-5\nfirst_step = 0\nlast_step = 100\n"
                          "sample_every = 10\nwindow_start_s = 0\nwindow_end_s = 1\nblocks = 10\n"
                          "atoms = 5\nbody_mass_kg = 0.1\nfaces = 6\ncap_faces = " +
                              caps + "\ndrag_direction = [1, 0, 0]\nbody_axis = [0, 1, 0]\n");
  };
  meta("[2, 3]");
  EXPECT_EQ(ReadLammpsExportMeta(d).cap_faces, (std::vector<int>{2, 3}));
  const std::string where = (d / kLammpsMetaFile).string() + ":12: key 'cap_faces': ";
  meta("[2, 6]");
  EXPECT_EQ(ErrorOf([&] { ReadLammpsExportMeta(d); }),
            where + "each entry must be a face number in [0, 6) (faces = 6)");
  meta("[2.5]");
  EXPECT_EQ(ErrorOf([&] { ReadLammpsExportMeta(d); }),
            where + "each entry must be a face number in [0, 6) (faces = 6)");
  meta("3");
  EXPECT_EQ(ErrorOf([&] { ReadLammpsExportMeta(d); }), where + "must be an array of face numbers");
  fs::remove_all(d);
}

TEST(DemLammps, MissingLmpIsAClearError) {
  EXPECT_EQ(ErrorOf([] { FindLmp("/nonexistent/lmp"); }),
            "LAMMPS executable not found: --lmp = '/nonexistent/lmp' does not exist or is not "
            "executable");
  EXPECT_EQ(ErrorOf([] { FindLmp("no-such-lmp-binary"); }),
            "LAMMPS executable not found: --lmp = 'no-such-lmp-binary' is not on PATH (install "
            "LAMMPS, e.g. apt install lammps, or pass --lmp /path/to/lmp)");
}

TEST(DemLammps, GranularArgsReproduceEq29) {
  // k_N a δ with a = √(R δ) equals k δ^{3/2} when k_N = k/√R; η_n0 m_eff a
  // equals G_n δ^{1/2} when η_n0 = G_n/(m_eff √R).
  const ContactParams p{2e5, 5, 0.08, 20};
  const double R = 1.5e-3, me = 5e-5;
  const std::string a = LammpsGranularArgs(p, R, me);
  double kn = 0, eta = 0;
  ASSERT_EQ(std::sscanf(a.c_str(), "hertz %lf %lf", &kn, &eta), 2) << a;
  const double delta = 1e-5;
  EXPECT_NEAR(kn * std::sqrt(R * delta) * delta, p.k * std::pow(delta, 1.5), 1e-12);
  EXPECT_NEAR(eta * me * std::sqrt(R * delta), p.gn * std::sqrt(delta), 1e-12);
  EXPECT_NE(a.find("tangential linear_nohistory 20 0.08"), std::string::npos) << a;
}

TEST(DemLammps, DragComponentsFollowTheTableConvention) {
  // Rod at ψ = 30° to +x motion; a force straight against the motion.
  const double psi = 30.0 * M_PI / 180.0;
  double fp = 0, fa = 0;
  DragComponents({-2.0, 0, 0}, {1, 0, 0}, {std::cos(psi), std::sin(psi), 0}, &fp, &fa);
  EXPECT_NEAR(fp, 2.0 * std::sin(psi), 1e-12);
  EXPECT_NEAR(fa, 2.0 * std::cos(psi), 1e-12);
  // The axis sign does not matter.
  DragComponents({-2.0, 0, 0}, {1, 0, 0}, {-std::cos(psi), -std::sin(psi), 0}, &fp, &fa);
  EXPECT_NEAR(fp, 2.0 * std::sin(psi), 1e-12);
  EXPECT_NEAR(fa, 2.0 * std::cos(psi), 1e-12);
}

// --- with lmp -------------------------------------------------------------------

TEST(DemLammps, TwoSphereRestitutionAndContactTimeAgree) {
  const std::string lmp = FindLmpOrEmpty("");
  if (lmp.empty()) GTEST_SKIP() << "lmp not found (set GRFT_LMP or install lammps)";
  const Medium m = LoadMedium(grft::dem::testing::MediumPath("plastic-6mm"));
  for (double vt : {0.0, 0.3}) {
    const TwoSphereCheck c = RunTwoSphereCheck(m, 0.48, vt, 200, lmp, TmpDir("pair"));
    SCOPED_TRACE("v_t = " + std::to_string(vt));
    EXPECT_GT(c.e_grft, 0.7);
    EXPECT_LT(c.e_grft, 0.95);
    EXPECT_NEAR(c.e_lammps / c.e_grft, 1.0, 1e-4);
    EXPECT_NEAR(c.tc_lammps_s / c.tc_grft_s, 1.0, 1e-4);
    EXPECT_GT(c.tc_grft_s, 100 * c.dt_s);  // resolved: ~200 steps
    if (vt > 0) {
      EXPECT_NEAR(c.vt_after_lammps / c.vt_after_grft, 1.0, 1e-4);
    }
  }
}

TEST(DemLammps, RegionCurvatureMapping) {
  // A grain resting with a known overlap on a block, a cylinder and a sphere
  // region: LAMMPS's force must equal Eq. 29's k δ^{3/2} with the effective
  // radii of lammps.hpp (block R = r, cylinder R = r 2ρ/(r + 2ρ), sphere
  // R = r ρ/(r + ρ)).
  const std::string lmp = FindLmpOrEmpty("");
  if (lmp.empty()) GTEST_SKIP() << "lmp not found (set GRFT_LMP or install lammps)";
  const double r = 0.003, rho = 0.01, delta = 5e-4, k = 2e5, mass = 1e-4;
  struct Case {
    std::string region;
    double r_eff;
  };
  const std::vector<Case> cases = {
      {"block -0.05 0.05 -0.05 0.05 -0.01 0.01", r},
      {"cylinder y 0 0 0.01 -0.05 0.05", r * 2 * rho / (r + 2 * rho)},
      {"sphere 0 0 0 0.01", r * rho / (r + rho)},
  };
  for (const Case& c : cases) {
    const fs::path d = TmpDir("curv");
    const double rhod = mass / (4.0 / 3.0 * M_PI * r * r * r);
    grft::WriteFileAtomic(d / "a.data", "x\n\n1 atoms\n1 atom types\n-0.1 0.1 xlo xhi\n-0.1 0.1 "
                                        "ylo yhi\n-0.1 0.1 zlo zhi\n\nAtoms # sphere\n\n1 1 " +
                                            std::to_string(2 * r) + " " + std::to_string(rhod) +
                                            " 0 0 " + std::to_string(rho + r - delta) + "\n");
    const ContactParams p{k, 0, 0, 20};
    const std::string deck =
        "units si\natom_style sphere\natom_modify map array\nboundary f f f\ncomm_modify vel "
        "yes\nread_data a.data\npair_style granular\npair_coeff * * " +
        LammpsGranularArgs(p, r, mass) + "\nregion b " + c.region +
        " side out units box\nfix w all wall/gran/region granular " +
        LammpsGranularArgs(p, c.r_eff, mass) +
        " region b contacts\nvariable fz equal fz[1]\nfix o all ave/time 1 1 1 v_fz file f.txt "
        "format \" %.17g\"\nfix n all nve\ntimestep 1e-9\nrun 0\n";
    grft::WriteFileAtomic(d / "in.c", deck);
    RunLammps(lmp, d, "in.c");
    const std::string out = grft::ReadFile(d / "f.txt");
    const auto nl = out.rfind('\n', out.size() - 2);
    double step = 0, fz = 0;
    ASSERT_EQ(std::sscanf(out.c_str() + nl + 1, "%lf %lf", &step, &fz), 2) << out;
    EXPECT_NEAR(fz / (k * std::pow(delta, 1.5)), 1.0, 1e-9) << c.region;
  }
}

TEST(DemLammps, RodDragMeanDragAgreesWithin5Percent) {
  // A CI-size rod drag: the bed of data/scenes/rod-drag-6mm-ci.toml (issue
  // 8) with the rod set here (so that the test does not move with that
  // scene): a 1.2 cm square rod 4.5 cm long, 3 cm deep, dragged broadside
  // 5 cm at 10 cm/s, steady window 1.2-5 cm. The same exported state runs in
  // both engines; each engine's standard error (10 blocks) is printed and
  // must be below 4 %; the ratio of the mean drags must be within 5 % of 1.
  const std::string lmp = FindLmpOrEmpty("");
  if (lmp.empty()) GTEST_SKIP() << "lmp not found (set GRFT_LMP or install lammps)";
  ExperimentScene sc =
      LoadExperimentScene(std::string(GRFT_SOURCE_DIR) + "/data/scenes/rod-drag-6mm-ci.toml");
  sc.intruder.shape = "box";
  sc.intruder.width_m = 0.012;
  sc.intruder.height_m = 0.012;
  sc.intruder.length_m = 0.045;
  sc.intruder.psi_deg = 90;
  sc.intruder.depth_m = 0.03;
  sc.intruder.clearance_m = 0.01;
  sc.motion.speed_m_s = 0.1;
  sc.motion.travel_m = 0.05;
  sc.motion.average_from_m = 0.012;
  SetUpOptions so;
  so.cache_dir = GRFT_TEST_CACHE_DIR;
  PreparedExperiment prep = SetUpExperiment(sc, so);
  const LammpsRunSpec spec = ExperimentLammpsSpec(prep);
  const fs::path dir = TmpDir("rod");
  const EngineComparison c = CompareEngines(&prep.sim, *prep.body, spec, lmp, dir);
  std::printf("[ rod drag ] %s\n", c.BriefReport().c_str());
  EXPECT_GT(c.grft.drag.mean, 0.1);
  EXPECT_LT(c.grft.drag.standard_error / c.grft.drag.mean, 0.04);
  EXPECT_LT(c.lammps.drag.standard_error / c.lammps.drag.mean, 0.04);
  EXPECT_NEAR(c.drag_ratio, 1.0, 0.05);
  // Importing the LAMMPS run gives the drag-table row grft fit reads.
  const grft::Table t = ImportLammpsTable(dir);
  ASSERT_EQ(t.rows(), 1u);
  EXPECT_EQ(t.At(0, t.ColumnIndex("psi_deg")), 90.0);
  EXPECT_GT(t.At(0, t.ColumnIndex("F_perp_N")), 0.0);
  EXPECT_GT(t.At(0, t.ColumnIndex("F_perp_std_N")), 0.0);
  EXPECT_EQ(t.Meta("engine"), "lammps");
}

TEST(DemLammps, OscillationMetricsOfASquareWaveAndARamp) {
  // x = A sin(2π f t); a speed-independent law gives F = −F0 sign(ẋ) (mean/peak
  // = 1, no recovery travel); a force that recovers linearly over a travel ℓ
  // after each reversal reaches 80 % after 0.8 ℓ.
  const double A = 0.0159, f = 4.0, F0 = 2.0, ell = 0.005;
  for (int ramp = 0; ramp < 2; ++ramp) {
    IntruderSeries s;
    for (int k = 0; k < 1000; ++k) {
      const double t = 0.1 + k * 5e-4;  // motion starts at 0.1 s, two cycles
      const double ph = 2 * M_PI * f * (t - 0.1);
      const double x = A * std::sin(ph), v = std::cos(ph);
      // travel since the last reversal (x at ±A)
      const double travel = v > 0 ? x + A : A - x;
      const double mag = ramp ? F0 * std::min(1.0, travel / ell) : F0;
      s.Add(k, t, {v > 0 ? -mag : mag, 0, 0}, {}, {}, 0, {x, 0, 0}, {});
    }
    const OscillationMetrics m = AnalyzeOscillation(s, A, f, 0.1, 0.8);
    SCOPED_TRACE(ramp ? "ramp" : "square");
    EXPECT_EQ(m.half_cycles, 3);
    EXPECT_NEAR(m.peak_force_N, F0, 1e-9);
    if (ramp) {
      EXPECT_NEAR(m.recovery_travel_m, 0.8 * ell, 0.1 * ell);
      EXPECT_LT(m.mean_over_peak, 0.95);
    } else {
      EXPECT_LT(m.recovery_travel_m, 1e-3);
      EXPECT_NEAR(m.mean_over_peak, 1.0, 1e-9);
    }
  }
}

TEST(DemLammps, ExportRejectsWhatLammpsCannotExpress) {
  const Medium m = LoadMedium(grft::dem::testing::MediumPath("plastic-6mm"));
  Scene sc = grft::dem::testing::OneSpeciesScene(m);
  EngineOptions eo;
  eo.dt_s = ChooseTimeStep(sc, 1.0, 20);
  Particles p;
  p.Add({0, 0, 0}, {0, 0, 0}, 0);
  const Simulation sim(sc, p, eo);
  LammpsRunSpec spec;
  spec.steps = 10;
  spec.sample_every = 5;
  const fs::path dir = TmpDir("reject");
  const RigidIntruder prism(Shape::HalfCylinder(0.01, 0.02, 8), Pose{}, Motion{},
                            m.ParticleBody(), "half");
  EXPECT_EQ(ErrorOf([&] { ExportLammps(sim, &prism, spec, dir); }),
            "LAMMPS export: intruder 'half' is a prism; LAMMPS regions express box, plate, "
            "cylinder and sphere intruders only");
  Motion free;
  free.kind = Motion::Kind::FREE;
  free.mass_kg = 0.1;
  const RigidIntruder box(Shape::Box(0.01, 0.02, 0.01), Pose{}, free, m.ParticleBody(), "rod");
  EXPECT_EQ(ErrorOf([&] { ExportLammps(sim, &box, spec, dir); }),
            "LAMMPS export: intruder 'rod' has FREE motion but is a box; only a FREE sphere can "
            "be exported (as a LAMMPS atom), other shapes need PRESCRIBED or FIXED motion");
  Scene tilted = sc;
  tilted.walls.push_back({{0.6, 0, 0.8}, 0.0, 0.0, "tilted"});
  const Simulation sim2(tilted, p, eo);
  EXPECT_EQ(ErrorOf([&] { ExportLammps(sim2, nullptr, spec, dir); }),
            "LAMMPS export: wall 'tilted' with normal (0.6, 0, 0.8) is not axis-aligned; fix "
            "wall/gran expresses xplane/yplane/zplane walls only");
  spec.sample_every = 20;
  EXPECT_EQ(ErrorOf([&] { ExportLammps(sim, nullptr, spec, dir); }),
            "LAMMPS export: sample_every = 20 is outside [1, steps = 10]");
}

TEST(DemLammps, FreeSphereImpactAgrees) {
  // The Fig. 21 sphere (6.35 cm, 385 g, FREE motion; a LAMMPS atom of its
  // own type) at 1.4 m/s into a small 6 mm bed, the first 15 ms (the peak
  // comes 3-5 ms after release, before the two trajectories separate): peak
  // deceleration and the sphere's travel agree to 1e-3.
  const std::string lmp = FindLmpOrEmpty("");
  if (lmp.empty()) GTEST_SKIP() << "lmp not found (set GRFT_LMP or install lammps)";
  ImpactOptions o;
  o.bed.medium = LoadMedium(grft::dem::testing::MediumPath("plastic-6mm"));
  o.bed.lx_m = 0.09;
  o.bed.ly_m = 0.09;
  o.bed.height_m = 0.04;
  o.bed.seed = 5;
  o.bed.steps_per_contact = 10;
  o.bed.ke_threshold = 1e-3;
  o.bed.max_settle_time_s = 0.6;
  o.bed_cache = GRFT_TEST_CACHE_DIR;  // keyed by the bed's options (bed_cache.hpp)
  o.speed_m_s = 1.4;
  o.duration_s = 0.015;
  PreparedRun run = SetUpSphereImpact(o);
  LammpsRunSpec spec;
  spec.steps = run.steps;
  spec.sample_every = 5;
  const fs::path dir = TmpDir("impact");
  const LammpsExportInfo info = ExportLammps(run.sim, run.body.get(), spec, dir);
  EXPECT_TRUE(info.intruder_is_atom);
  RunLammps(lmp, dir);
  const IntruderSeries ls = ReadLammpsForces(dir);
  const double z0 = run.body->pose().origin.z;
  const IntruderSeries gs = RunGrftSeries(&run.sim, *run.body, run.steps, 5, nullptr);
  ASSERT_EQ(gs.size(), ls.size());
  const double pg = PeakDecelerationG(gs, o.mass_kg), pl = PeakDecelerationG(ls, o.mass_kg);
  std::printf("[ impact ] peak deceleration grft %.6g g, LAMMPS %.6g g; travel grft %.6g m, "
              "LAMMPS %.6g m\n", pg, pl, z0 - gs.position_m.back().z, z0 - ls.position_m.back().z);
  EXPECT_GT(pg, 1.0);
  EXPECT_NEAR(pl / pg, 1.0, 1e-3);
  EXPECT_NEAR((z0 - ls.position_m.back().z) / (z0 - gs.position_m.back().z), 1.0, 1e-3);
}
