// The drag table in the library (issue 16): its layout, the resumable sweep
// behind `grft dem table`, and import-lammps writing the same layout and
// scene metadata; the one content-keyed bed cache; the one time-step rule.
#include <algorithm>
#include <filesystem>
#include <functional>
#include <set>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "dem_test_util.hpp"
#include "grft/core/error.hpp"
#include "grft/core/files.hpp"
#include "grft/core/table.hpp"
#include "grft/dem/bed_cache.hpp"
#include "grft/dem/drag_table.hpp"
#include "grft/dem/lammps.hpp"
#include "grft/dem/lammps_detail.hpp"
#include "grft/dem/run.hpp"
#include "grft/dem/time_step.hpp"

namespace fs = std::filesystem;
using namespace grft::dem;

namespace {

std::string ScenePath(const std::string& name) {
  return std::string(GRFT_SOURCE_DIR) + "/data/scenes/" + name + ".toml";
}

fs::path TmpDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("grft_drag_table_test_" + name);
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

std::string Csv(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ",") + x;
  return s;
}

DragTableSweep Sweep(const std::string& name, std::vector<double> values) {
  DragTableSweep s;
  s.name = name;
  s.values = std::move(values);
  return s;
}

// What LAMMPS writes for an export (intruder-force.txt, fix ave/time:
// instantaneous values at the steps that are multiples of sample_every),
// here from grft's own run of the exported state.
void WriteForceFile(const IntruderSeries& s, int faces, const fs::path& file) {
  std::ostringstream os;
  os.precision(17);
  os << "# Time-averaged data for fix gout\n# "
     << lammps_detail::Join(lammps_detail::ForceColumns(faces)) << "\n";
  for (std::size_t k = 0; k < s.size(); ++k) {
    const Vec3 f = s.force_N[k], x = s.position_m[k], v = s.velocity_m_s[k];
    os << s.step[k] << " " << s.time_s[k] << " " << f.x << " " << f.y << " " << f.z << " "
       << s.contacts[k] << " " << x.x << " " << x.y << " " << x.z << " " << v.x << " " << v.y
       << " " << v.z;
    for (const Vec3& q : s.face_N[k]) os << " " << q.x << " " << q.y << " " << q.z;
    os << "\n";
  }
  grft::WriteFileAtomic(file, os.str());
}

}  // namespace

// --- layout ---------------------------------------------------------------------

TEST(DemDragTable, LayoutOfEachKind) {
  // The headers grft dem table wrote before the layout moved into the library.
  EXPECT_EQ(Csv(DragTableColumns(ExperimentKind::ROD_DRAG, {"psi_deg"})),
            "psi_deg,F_perp_N,F_par_N,F_perp_std_N,F_par_std_N,F_perp_cap_N,F_par_cap_N,"
            "F_perp_cap_std_N,F_par_cap_std_N,F_perp_total_N,F_par_total_N,F_perp_total_std_N,"
            "F_par_total_std_N,F_z_N,F_z_std_N,drift_rel,particles,removed_particles,"
            "window_start_s,window_end_s,wall_s");
  // A rod swept over depth keeps its angle as the second key column.
  const std::vector<std::string> rd = DragTableColumns(ExperimentKind::ROD_DRAG, {"depth_m"});
  ASSERT_GE(rd.size(), 2u);
  EXPECT_EQ(rd[0], "depth_m");
  EXPECT_EQ(rd[1], "psi_deg");
  EXPECT_EQ(rd.size(), 22u);
  EXPECT_EQ(Csv(DragTableColumns(ExperimentKind::PLATE_DRAG, {"alpha_deg"})),
            "alpha_deg,sigma_Pa,tau_Pa,sigma_std_Pa,tau_std_Pa,mu_peff,mu_peff_std,f_x_Pa,f_z_Pa,"
            "f_x_std_Pa,f_z_std_Pa,F_x_N,F_z_N,F_x_std_N,F_z_std_N,drift_rel,particles,"
            "removed_particles,window_start_s,window_end_s,wall_s");
  EXPECT_EQ(Csv(DragTableColumns(ExperimentKind::PLATE_INTRUSION, {"beta_deg", "gamma_deg"})),
            "beta_deg,gamma_deg,alpha_x_N_m3,alpha_z_N_m3,alpha_x_std_N_m3,alpha_z_std_N_m3,F_x_N,"
            "F_z_N,F_x_std_N,F_z_std_N,depth_mean_m,drift_rel,particles,removed_particles,"
            "window_start_s,window_end_s,wall_s");
  // Swept over gamma only: beta is still a key column, after it.
  EXPECT_EQ(DragTableKeyColumns(ExperimentKind::PLATE_INTRUSION, {"gamma_deg"}),
            (std::vector<std::string>{"gamma_deg", "beta_deg"}));
  EXPECT_EQ(Csv(DragTableColumns(ExperimentKind::BROADSIDE, {"depth_m"})),
            "depth_m,F_x_N,F_z_N,F_x_std_N,F_z_std_N,drift_rel,particles,removed_particles,"
            "window_start_s,window_end_s,wall_s");
}

TEST(DemDragTable, PlanRefusesBadSweepsNamingTheField) {
  const ExperimentScene rod = LoadExperimentScene(ScenePath("rod-drag-6mm-ci"));
  EXPECT_NE(ErrorOf([&] { PlanDragTable(rod, {Sweep("psi_deg", {0}), Sweep("psi_deg", {30})}, "--sweep"); })
                .find("--sweep psi_deg is given twice"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { PlanDragTable(rod, {Sweep("psi_deg", {0, 100})}); })
                .find("sweep psi_deg = 100 is outside [0, 90] deg"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { PlanDragTable(rod, {Sweep("alpha_deg", {30})}); })
                .find("only a plate_drag scene has alpha_deg"),
            std::string::npos);
  EXPECT_EQ(ErrorOf([&] { PlanDragTable(rod, {}); }), "sweep is required");
  // The Cartesian product, the first sweep slowest, with labels and specs.
  const ExperimentScene pi = LoadExperimentScene(ScenePath("plate-intrusion-6mm-ci"));
  DragTableSweep b = Sweep("beta_deg", {0, 90});
  b.spec = "beta_deg=0:90:90";
  const DragTablePlan plan = PlanDragTable(pi, {b, Sweep("gamma_deg", {0, 45, 90})});
  ASSERT_EQ(plan.rows.size(), 6u);
  EXPECT_EQ(plan.rows[1], (std::vector<double>{0, 45}));
  EXPECT_EQ(plan.rows[3], (std::vector<double>{90, 0}));
  EXPECT_EQ(plan.RowLabel(5), "beta_deg=90, gamma_deg=90");
  EXPECT_EQ(plan.SweepText(), "beta_deg=0:90:90 gamma_deg=0,45,90");
  EXPECT_EQ(plan.SceneAt(4).motion.gamma_deg, 45.0);
  EXPECT_EQ(plan.columns, DragTableColumns(ExperimentKind::PLATE_INTRUSION, {"beta_deg", "gamma_deg"}));
}

TEST(DemDragTable, ParameterSettings) {
  EXPECT_EQ(ParseParameterSetting("psi_deg=30", "--set"), (std::pair<std::string, double>{"psi_deg", 30}));
  EXPECT_EQ(ErrorOf([] { ParseParameterSetting("psi_deg", "--set"); }),
            "--set 'psi_deg': expected NAME=VALUE, e.g. psi_deg=30");
  EXPECT_EQ(ErrorOf([] { ParseParameterSetting("psi_deg=x", "--set"); }),
            "--set 'psi_deg=x': 'x' is not a number");
  EXPECT_NE(ErrorOf([] { ParseParameterSetting("depth=0.02", "--set"); })
                .find("'depth' is not one of psi_deg | alpha_deg | depth_m"),
            std::string::npos);
}

// --- the sweep, resumed, and the import in its layout ---------------------------

TEST(DemDragTable, SweepResumesAfterAnInterruptAndImportLammpsWritesTheSameLayout) {
  const fs::path dir = TmpDir("sweep");
  const ExperimentScene rod = LoadExperimentScene(ScenePath("rod-drag-6mm-ci"));
  DragTableSweep psi = Sweep("psi_deg", {30, 60});
  psi.spec = "psi_deg=30,60";
  const DragTablePlan plan = PlanDragTable(rod, {psi});
  DragTableOptions o;
  o.out = (dir / "rod.csv").string();
  o.set_up.cache_dir = GRFT_TEST_CACHE_DIR;
  o.grft_version = "grft test";
  o.command_line = "drag_table_test";
  EXPECT_NE(ErrorOf([&] {
              DragTableOptions bad = o;
              bad.out = (dir / "rod.txt").string();
              RunDragTable(plan, bad);
            }).find("the table must end in .csv"),
            std::string::npos);
  // A signal after the first row: the row stays in the sidecar, no table.
  DragTableOptions first = o;
  std::vector<std::size_t> done;
  first.on_row = [&](const DragTableRowDone& d) {
    done.push_back(d.row);
    SetInterruptRequested(true);
  };
  DragTableResult r = RunDragTable(plan, first);
  SetInterruptRequested(false);
  EXPECT_EQ(r.status, DragTableStatus::INTERRUPTED) << r.message;
  EXPECT_EQ(done, (std::vector<std::size_t>{0}));
  EXPECT_EQ(r.kept_rows, 1);
  EXPECT_FALSE(fs::exists(o.out));
  ASSERT_TRUE(fs::exists(r.sidecar));
  EXPECT_EQ(grft::ReadCsv(r.sidecar).rows(), 1u);
  // The rerun computes only the second row, writes both parts, drops the sidecar.
  r = RunDragTable(plan, o);
  EXPECT_EQ(r.status, DragTableStatus::COMPLETED) << r.message;
  EXPECT_EQ(r.rows, 2);
  EXPECT_EQ(r.resumed_rows, 1);
  EXPECT_EQ(r.computed_rows, 1);
  EXPECT_FALSE(fs::exists(r.sidecar));
  EXPECT_EQ(r.endcap_out, (dir / "rod-endcap.csv").string());
  const grft::Table t = grft::ReadCsv(o.out);
  EXPECT_EQ(t.columns(), plan.columns);
  ASSERT_EQ(t.rows(), 2u);
  EXPECT_EQ(t.At(0, 0), 30.0);
  EXPECT_EQ(t.At(1, 0), 60.0);
  EXPECT_EQ(t.Meta("sweep"), "psi_deg=30,60");
  EXPECT_EQ(t.Meta("grft_version"), "grft test");
  EXPECT_EQ(t.Meta("part"), "sidewall");
  EXPECT_FALSE(t.HasMeta("psi_deg"));  // a key column
  EXPECT_EQ(grft::ReadCsv(r.endcap_out).Meta("part"), "endcap");
  // A sidecar of other overrides is refused.
  {
    grft::Table side(plan.columns);
    side.SetMeta("scene_hash", rod.text_hash);
    side.SetMeta("set", "depth_m=0.02");
    grft::WriteCsv(side, r.sidecar);
    DragTableOptions again = o;
    EXPECT_NE(ErrorOf([&] { RunDragTable(plan, again); }).find("a partial table from a different scene"),
              std::string::npos);
    fs::remove(r.sidecar);
  }

  // The same scene at psi = 30 exported, "run" (grft's own series of the
  // exported state, as LAMMPS writes it) and imported: the columns of grft
  // dem table, the same scene metadata, the same set-up.
  SetUpOptions so;
  so.cache_dir = GRFT_TEST_CACHE_DIR;
  PreparedExperiment prep = SetUpExperiment(plan.SceneAt(0), so);
  const fs::path run = dir / "lammps" / "psi30";
  const LammpsExportInfo info = ExportExperiment(prep, run);
  const LammpsExportMeta meta = ReadLammpsExportMeta(run);
  const IntruderSeries s =
      RunGrftSeries(&prep.sim, *prep.body, info.last_step - info.first_step, meta.sample_every, nullptr);
  WriteForceFile(s, meta.faces, run / kLammpsForceFile);
  const grft::Table imp = ImportLammpsTable(dir / "lammps");
  EXPECT_EQ(imp.columns(), t.columns());
  ASSERT_EQ(imp.rows(), 1u);
  EXPECT_EQ(imp.At(0, 0), 30.0);
  for (const char* c : {"particles", "removed_particles"})
    EXPECT_EQ(imp.At(0, imp.ColumnIndex(c)), t.At(0, t.ColumnIndex(c))) << c;
  EXPECT_GT(imp.At(0, imp.ColumnIndex("F_perp_N")), 0.0);
  const std::set<std::string> table_only = {"source", "sweep", "set", "grft_version", "averaging",
                                            "command"};
  const std::set<std::string> import_only = {"source", "engine", "averaging", "wall_s"};
  for (const auto& [k, v] : t.metadata())
    if (!table_only.count(k)) {
      EXPECT_EQ(imp.Meta(k), v) << k;
    }
  for (const auto& [k, v] : imp.metadata())
    if (!import_only.count(k)) {
      EXPECT_TRUE(t.HasMeta(k)) << k;
    }
  fs::remove_all(dir);
}

// --- one bed cache ----------------------------------------------------------------

TEST(DemBedCache, KeyNamesEveryOptionThatShapesTheBed) {
  const BedSpec spec = LoadExperimentScene(ScenePath("rod-drag-6mm-ci")).bed;
  // The key of the experiments' caches written before it moved to
  // bed_cache.cpp (tools/scripts/json-commands.txt's dem run prints it).
  EXPECT_EQ(spec.CacheKey(), "plastic-6mm-loose-a71d0eeda6ff37d3");
  const BedOptions base = spec.ToBedOptions(1, false);
  EXPECT_EQ(BedCacheKey(base), spec.CacheKey());
  // Threads and progress do not change the bed: the same key.
  EXPECT_EQ(BedCacheKey(spec.ToBedOptions(4, true)), spec.CacheKey());
  BedOptions rows = base;
  rows.min_rows_per_thread = 10;
  EXPECT_EQ(BedCacheKey(rows), spec.CacheKey());
  // Every option that does: a key of its own.
  std::vector<std::function<void(BedOptions*)>> changes = {
      [](BedOptions* o) { o->seed += 1; },
      [](BedOptions* o) { o->lx_m += 1e-3; },
      [](BedOptions* o) { o->height_m += 1e-3; },
      [](BedOptions* o) { o->packing = Packing::CLOSE; },
      [](BedOptions* o) { o->ke_threshold *= 2; },
      [](BedOptions* o) { o->max_settle_time_s += 0.1; },
      [](BedOptions* o) { o->steps_per_contact += 1; },
      [](BedOptions* o) { o->relax_with_medium_law = !o->relax_with_medium_law; },
      [](BedOptions* o) { o->place_fraction = 0.3; },
      [](BedOptions* o) { o->mu_settle_loose = 0.3; },
      [](BedOptions* o) { o->mu_settle_close = 0.1; },
      [](BedOptions* o) { o->background_damping_per_s = 5; },
      [](BedOptions* o) { o->settle_spring_ratio = 0.5; },
      [](BedOptions* o) { o->medium.mu_pp += 0.01; },
      [](BedOptions* o) { o->medium.hardness_k *= 1.1; },
  };
  std::set<std::string> keys{BedCacheKey(base)};
  for (std::size_t i = 0; i < changes.size(); ++i) {
    BedOptions o = base;
    changes[i](&o);
    EXPECT_TRUE(keys.insert(BedCacheKey(o)).second) << "change " << i << " kept the key";
    EXPECT_NE(BedCacheFile(o, "c"), BedCacheFile(base, "c")) << i;
  }
}

TEST(DemBedCache, AChangedOptionMakesItsOwnBed) {
  // The validations' beds (lammps_validate.cpp) go through this cache: a
  // bed cached for one option is not reused for another.
  const fs::path dir = TmpDir("cache");
  BedOptions o;
  o.medium = LoadMedium(grft::dem::testing::MediumPath("plastic-6mm"));
  o.lx_m = 0.03;
  o.ly_m = 0.03;
  o.height_m = 0.015;
  o.seed = 1;
  o.steps_per_contact = 10;
  o.ke_threshold = 1e-3;
  o.max_settle_time_s = 0.3;
  std::string path1, path2, path3;
  const Simulation a = LoadOrPrepareCachedBed(o, dir, "test", &path1);
  EXPECT_EQ(path1, BedCacheFile(o, dir).string());
  EXPECT_TRUE(fs::exists(path1));
  BedOptions o2 = o;
  o2.seed = 2;
  const Simulation b = LoadOrPrepareCachedBed(o2, dir, "test", &path2);
  EXPECT_NE(path2, path1);
  EXPECT_TRUE(fs::exists(path2));
  // The first options again: loaded, the same grains.
  const Simulation c = LoadOrPrepareCachedBed(o, dir, "test", &path3);
  EXPECT_EQ(path3, path1);
  ASSERT_EQ(c.particles().size(), a.particles().size());
  for (std::size_t i = 0; i < a.particles().size(); ++i) EXPECT_EQ(c.particles().x[i].z, a.particles().x[i].z);
  // No folder: prepared, not cached.
  std::string none = "x";
  LoadOrPrepareCachedBed(o, "", "test", &none);
  EXPECT_EQ(none, "");
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 2u);
  fs::remove_all(dir);
}

// --- one time-step rule -----------------------------------------------------------

TEST(DemTimeStep, OneRuleForEverySetUp) {
  Scene sc = grft::dem::testing::OneSpeciesScene(LoadMedium(grft::dem::testing::MediumPath("plastic-6mm")));
  EngineOptions eo;
  SetTimeStep(sc, 0.7, 12.0, &eo);
  EXPECT_EQ(eo.max_impact_speed_m_s, 0.7);
  EXPECT_EQ(eo.dt_s, ChooseTimeStep(sc, 0.7, 12.0));
  std::string err;
  EXPECT_TRUE(eo.IsValid(sc, &err)) << err;
  // An experiment's dt: the rule at max(run.max_impact_speed_m_s, 2 x speed).
  const ExperimentScene rod = LoadExperimentScene(ScenePath("rod-drag-6mm-ci"));
  SetUpOptions so;
  so.cache_dir = GRFT_TEST_CACHE_DIR;
  const PreparedExperiment prep = SetUpExperiment(rod, so);
  EXPECT_EQ(prep.sim.dt(), ChooseTimeStep(prep.sim.scene(),
                                          std::max(rod.run.max_impact_speed_m_s, 2.0 * rod.motion.speed_m_s),
                                          rod.run.steps_per_contact));
}
