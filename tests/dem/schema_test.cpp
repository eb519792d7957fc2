// The declared schemas of the DEM's files (issue 16): scenes
// (ExperimentScene::Describe) and media (Medium::Describe). An unknown or
// misspelled key is refused naming the file, the line, the key and the
// closest known key; a missing required key is named; every shipped file
// still loads, and the declaration covers every key the shipped scenes use.
// Also the enum tables: each name the files and outputs use parses back.
#include <algorithm>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <toml++/toml.h>

#include "grft/core/error.hpp"
#include "grft/core/files.hpp"
#include "grft/core/schema.hpp"
#include "grft/core/toml_util.hpp"
#include "grft/dem/bed.hpp"
#include "grft/dem/experiment.hpp"
#include "grft/dem/io.hpp"
#include "grft/dem/medium.hpp"
#include "grft/dem/repose.hpp"
#include "grft/dem/run.hpp"

namespace grft::dem {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> Shipped(const std::string& folder) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(fs::path(GRFT_SOURCE_DIR) / "data" / folder))
    if (e.path().extension() == ".toml") out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

std::string SceneError(const std::string& text) {
  try {
    ExperimentSceneFromToml(TomlDoc::FromString(text, "s.toml"));
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

std::string MediumError(const std::string& text) {
  try {
    MediumFromToml(TomlDoc::FromString(text, "m.toml"));
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

// A rod scene on a saved bed (not opened by the reader); line numbers:
// 1 [experiment], 4 [bed], 6 [intruder], 12 [motion], 15 [run].
const std::string kRod = R"([experiment]
kind = "rod_drag"
name = "rod"
[bed]
file = "x.grftbed"
[intruder]
shape = "box"
width_m = 0.012
length_m = 0.03
psi_deg = 45
depth_m = 0.02
[motion]
speed_m_s = 0.1
travel_m = 0.03
[run]
blocks = 8
)";

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

TEST(DemSchema, SceneUnknownAndMisspelledKeysAreRefusedWithTheSuggestion) {
  ASSERT_EQ(SceneError(kRod), "");
  // A key no table has: file, line, key and the known keys of its table.
  std::string e = SceneError(kRod + "colour = \"red\"\n");
  EXPECT_NE(e.find("s.toml:17: unknown key 'run.colour'"), std::string::npos) << e;
  EXPECT_NE(e.find("(known in [run]: blocks, insert_margin_m, max_impact_speed_m_s, sample_every, "
                   "steps_per_contact, threads)"),
            std::string::npos)
      << e;
  // A misspelled optional key (it would silently fall back to the default).
  e = SceneError(Replace(kRod, "blocks = 8", "blokcs = 8"));
  EXPECT_NE(e.find("s.toml:16: unknown key 'run.blokcs'; did you mean 'blocks'?"), std::string::npos) << e;
  // A misspelled required key: named as the misspelling, with the key meant.
  e = SceneError(Replace(kRod, "length_m = 0.03", "lenght_m = 0.03"));
  EXPECT_NE(e.find("s.toml:9: unknown key 'intruder.lenght_m'; did you mean 'length_m'?"), std::string::npos)
      << e;
  // A misspelled section.
  e = SceneError(Replace(kRod, "[motion]", "[motoin]"));
  EXPECT_NE(e.find("s.toml:12: unknown key 'motoin'; did you mean 'motion'?"), std::string::npos) << e;
  // A misspelled enum value: its allowed names from the table.
  e = SceneError(Replace(kRod, "\"box\"", "\"bx\""));
  EXPECT_NE(e.find("s.toml:7: key 'intruder.shape': 'bx': allowed: box | cylinder | half_cylinder | plate"),
            std::string::npos)
      << e;
  // Out of the declared range.
  e = SceneError(Replace(kRod, "blocks = 8", "blocks = 1"));
  EXPECT_NE(e.find("s.toml:16: key 'run.blocks': 1 is outside [2, 1000]"), std::string::npos) << e;
}

TEST(DemSchema, SceneMissingKeysAreNamed) {
  // Always required (declared Required()).
  std::string e = SceneError(Replace(kRod, "depth_m = 0.02\n", ""));
  EXPECT_NE(e.find("s.toml: key 'intruder.depth_m': missing (a number in [0, 10] is required)"),
            std::string::npos)
      << e;
  e = SceneError(Replace(kRod, "kind = \"rod_drag\"\n", ""));
  EXPECT_NE(e.find("key 'experiment.kind': missing"), std::string::npos) << e;
  // Required by the kind or the shape.
  e = SceneError(Replace(kRod, "psi_deg = 45\n", ""));
  EXPECT_NE(e.find("key 'intruder.psi_deg': missing (required by experiment.kind = rod_drag)"),
            std::string::npos)
      << e;
  e = SceneError(Replace(kRod, "width_m = 0.012\n", ""));
  EXPECT_NE(e.find("key 'intruder.width_m': missing (required by intruder.shape = box)"), std::string::npos)
      << e;
  // A prepared bed needs its medium and box.
  e = SceneError(Replace(kRod, "file = \"x.grftbed\"", "packing = \"close\""));
  EXPECT_NE(e.find("key 'bed.medium': missing (required by a prepared bed (no bed.file))"), std::string::npos)
      << e;
  // A missing section.
  e = SceneError(Replace(kRod, "[motion]\nspeed_m_s = 0.1\ntravel_m = 0.03\n", ""));
  EXPECT_NE(e.find("s.toml: missing section [motion]"), std::string::npos) << e;
}

TEST(DemSchema, SceneKeysOfAnotherShapeOrKindAreRefused) {
  std::string e = SceneError(Replace(kRod, "width_m = 0.012", "width_m = 0.012\nradius_m = 0.01"));
  EXPECT_NE(e.find("s.toml:9: key 'intruder.radius_m': not used by intruder.shape = box"), std::string::npos)
      << e;
  e = SceneError(Replace(kRod, "psi_deg = 45", "psi_deg = 45\nalpha_deg = 30"));
  EXPECT_NE(e.find("s.toml:11: key 'intruder.alpha_deg': only a plate_drag scene has it (this is rod_drag)"),
            std::string::npos)
      << e;
  e = SceneError(Replace(kRod, "file = \"x.grftbed\"", "file = \"x.grftbed\"\nsteps_per_contact = 20"));
  EXPECT_NE(e.find("key 'bed.steps_per_contact': give either bed.file"), std::string::npos) << e;
}

TEST(DemSchema, SceneDefaultsAreTheStructs) {
  const ExperimentScene s = ExperimentSceneFromToml(TomlDoc::FromString(kRod, "s.toml"));
  const ExperimentRunSpec run;
  EXPECT_EQ(s.run.threads, run.threads);
  EXPECT_EQ(s.run.steps_per_contact, run.steps_per_contact);
  EXPECT_EQ(s.run.steps_per_contact, 12.0);  // docs/dem-experiments.md, "Time step"
  EXPECT_EQ(s.run.max_impact_speed_m_s, run.max_impact_speed_m_s);
  EXPECT_EQ(s.run.sample_every, run.sample_every);
  EXPECT_EQ(s.run.blocks, 8);
  EXPECT_EQ(s.motion.relax_s, MotionSpec{}.relax_s);
  EXPECT_EQ(s.intruder.height_m, s.intruder.width_m);  // a box's default height
  EXPECT_EQ(s.intruder.clearance_m, IntruderSpec{}.clearance_m);
  EXPECT_EQ(s.bed.steps_per_contact, BedOptions{}.steps_per_contact);  // one default for both
  EXPECT_EQ(s.bed.steps_per_contact, 40.0);
  // The listing shows the same defaults.
  std::map<std::string, schema::FieldInfo> fields;
  for (const auto& f : schema::ListFields<ExperimentScene>()) fields.emplace(f.key, f);
  EXPECT_EQ(fields.at("run.steps_per_contact").default_text, "12");
  EXPECT_EQ(fields.at("bed.steps_per_contact").default_text, "40");
  EXPECT_TRUE(fields.at("intruder.depth_m").spec.required);
  EXPECT_FALSE(fields.at("intruder.psi_deg").spec.required);  // only rod_drag's: a rule in the reader
  EXPECT_EQ(fields.at("experiment.kind").allowed, "rod_drag | plate_drag | broadside | plate_intrusion");
  EXPECT_EQ(fields.at("run.sample_every").type, "integer");
}

TEST(DemSchema, MediumUnknownMisspelledAndMissingKeys) {
  const std::string good = ReadFile(fs::path(GRFT_SOURCE_DIR) / "data/media/plastic-6mm.toml");
  ASSERT_EQ(MediumError(good), "");
  std::string e = MediumError(good + "colour = \"white\"\n");
  EXPECT_NE(e.find("m.toml:"), std::string::npos) << e;
  EXPECT_NE(e.find(": unknown key 'colour' (known at the top level: damping_gn, density_kg_m3,"),
            std::string::npos)
      << e;
  e = MediumError(Replace(good, "mu_pp =", "mu_p ="));
  const auto at = static_cast<std::ptrdiff_t>(good.find("mu_pp ="));
  const int line = 1 + static_cast<int>(std::count(good.begin(), good.begin() + at, '\n'));
  EXPECT_NE(e.find("m.toml:" + std::to_string(line) + ": unknown key 'mu_p'; did you mean 'mu_pp'?"),
            std::string::npos)
      << e;
  e = MediumError("hardness_k = 2e5\ndamping_gn = 5\nmu_pp = 0.1\ndiameter_small_m = 0.006\n"
                  "diameter_large_m = 0.006\n");
  EXPECT_EQ(e, "m.toml: key 'density_kg_m3': missing (a number in [1, 100000] is required)");
  e = MediumError("hardness_k = 2e5\ndamping_gn = 5\nmu_pp = 0.1\ndensity_kg_m3 = 1000\n"
                  "diameter_small_m = 0.006\ndiameter_large_m = 0.03\n");
  EXPECT_EQ(e, "m.toml:6: key 'diameter_large_m': 0.03 is outside [0.006, 0.024] (diameter_small_m to 4x it)");
  // A free-form provenance table is accepted.
  EXPECT_EQ(MediumError(good + "[provenance]\nsource = \"x\"\n").find("unknown"), std::string::npos);
}

TEST(DemSchema, EveryShippedSceneAndMediumLoads) {
  const auto scenes = Shipped("scenes"), media = Shipped("media");
  EXPECT_GE(scenes.size(), 12u);
  EXPECT_GE(media.size(), 2u);
  for (const auto& p : media) EXPECT_NO_THROW(LoadMedium(p)) << p;
  for (const auto& p : scenes) {
    ExperimentScene s;
    EXPECT_NO_THROW(s = LoadExperimentScene(p)) << p;
    EXPECT_EQ(s.name, p.stem().string());
  }
}

// Every dotted key (leaves, and arrays as leaves) of a TOML table.
void Keys(const toml::table& t, const std::string& prefix, std::set<std::string>* out) {
  for (const auto& [k, node] : t) {
    const std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (const auto* sub = node.as_table())
      Keys(*sub, key, out);
    else
      out->insert(key);
  }
}

TEST(DemSchema, TheDeclarationsCoverEveryKeyTheShippedFilesUse) {
  std::set<std::string> declared;
  for (const auto& f : schema::ListFields<ExperimentScene>()) declared.insert(f.key);
  std::set<std::string> used;
  for (const auto& p : Shipped("scenes")) Keys(toml::parse_file(p.string()), "", &used);
  for (const auto& k : used) EXPECT_TRUE(declared.count(k)) << "scene key " << k << " is not declared";
  EXPECT_GE(used.size(), 30u);
  // Each declared key is used by a shipped scene or is an alternative to one
  // (the saved bed's file; the shapes' and kinds' own keys).
  for (const auto& k : declared) {
    if (used.count(k)) continue;
    EXPECT_TRUE(k == "bed.file" || k == "intruder.height_m" || k == "intruder.segments" ||
                  k == "intruder.mu_body" || k == "intruder.radius_m" || k == "run.insert_margin_m" ||
                  k == "bed.packing" || k == "intruder.alpha_deg" || k == "intruder.psi_deg")
        << "declared scene key " << k << " is used by no shipped scene";
  }

  // docs/dem-experiments.md lists every declared key.
  const std::string docs = ReadFile(fs::path(GRFT_SOURCE_DIR) / "docs/dem-experiments.md");
  for (const auto& k : declared) EXPECT_NE(docs.find("| `" + k + "` |"), std::string::npos) << k;

  std::set<std::string> medium_keys;
  for (const auto& f : schema::ListFields<Medium>()) medium_keys.insert(f.key);
  for (const auto& p : Shipped("media")) {
    std::set<std::string> keys;
    Keys(toml::parse_file(p.string()), "", &keys);
    for (const auto& k : keys)
      EXPECT_TRUE(medium_keys.count(k) || k.rfind("provenance", 0) == 0) << p << ": " << k;
  }
}

TEST(DemSchema, SweptParametersTakeTheirRangesFromTheScene) {
  ExperimentScene s = ExperimentSceneFromToml(TomlDoc::FromString(kRod, "s.toml"));
  for (const std::string& name : SweepableParameters()) EXPECT_TRUE(kSweepParameterNames.Find(name)) << name;
  try {
    SetSweptParameter(&s, "depth_m", 11);
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "sweep depth_m = 11 is outside [0, 10] m");
  }
  try {
    SetSweptParameter(&s, "speed_m_s", 0);
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "sweep speed_m_s = 0 is outside [0.0001, 10] m/s");
  }
  EXPECT_EQ(KindAngleParameters(ExperimentKind::PLATE_INTRUSION), (std::vector<std::string>{"beta_deg", "gamma_deg"}));
  EXPECT_TRUE(KindAngleParameters(ExperimentKind::BROADSIDE).empty());
  EXPECT_TRUE(KindHasParameter(ExperimentKind::BROADSIDE, "speed_m_s"));
  EXPECT_FALSE(KindHasParameter(ExperimentKind::BROADSIDE, "psi_deg"));
  EXPECT_FALSE(KindHasParameter(ExperimentKind::ROD_DRAG, "width_m"));
}

// The names the files and the JSON outputs use, each parsed back by its table.
template <class E>
void RoundTrips(const std::vector<std::string>& names) {
  EXPECT_EQ(EnumNames(E{}).rows.size(), names.size());
  for (const auto& n : names) EXPECT_EQ(EnumName(ParseEnum<E>(n, "test")), n);
}

TEST(DemSchema, EnumTablesKeepTheNamesInUse) {
  RoundTrips<ExperimentKind>({"rod_drag", "plate_drag", "broadside", "plate_intrusion"});
  RoundTrips<IntruderShape>({"box", "cylinder", "half_cylinder", "plate"});
  RoundTrips<SweepParameter>({"psi_deg", "alpha_deg", "depth_m", "speed_m_s", "beta_deg", "gamma_deg"});
  RoundTrips<ExperimentStatus>({"NOT_RUN", "COMPLETED", "INTERRUPTED"});
  RoundTrips<Packing>({"loose", "close"});
  RoundTrips<BedStatus>({"NOT_RUN", "SETTLED", "NOT_SETTLED"});
  RoundTrips<ShapeKind>({"box", "cylinder", "plate", "prism", "sphere"});
  RoundTrips<Motion::Kind>({"fixed", "prescribed", "free"});
  RoundTrips<StateKind>({"bed", "checkpoint"});
  RoundTrips<RunStatus>({"NOT_RUN", "COMPLETED", "KINETIC_ENERGY_REACHED", "INTERRUPTED"});
  try {
    ParseEnum<Packing>("dense", "bed.packing");
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "bed.packing = 'dense': allowed: loose | close");
  }
}

TEST(DemSchema, OptionsStructsCheckTheirDeclaredRanges) {
  BedOptions o;
  o.medium = LoadMedium(fs::path(GRFT_SOURCE_DIR) / "data/media/plastic-6mm.toml");
  o.lx_m = o.ly_m = 0.05;
  o.height_m = 0.03;
  std::string err;
  EXPECT_TRUE(o.IsValid(&err)) << err;
  o.ke_threshold = 2.0;
  EXPECT_FALSE(o.IsValid(&err));
  EXPECT_EQ(err, "ke_threshold = 2 is outside [1e-15, 1]");
  o.ke_threshold = 1e-4;
  o.medium.mu_pp = -1;
  EXPECT_FALSE(o.IsValid(&err));
  EXPECT_EQ(err, "mu_pp = -1 is outside [0, 10]");
  // The JSON record and the listing come from the same declaration.
  std::set<std::string> keys;
  for (const auto& f : schema::ListFields<ReposeOptions>()) keys.insert(f.key);
  EXPECT_TRUE(keys.count("tilt_deg") && keys.count("bed.seed") && keys.count("bed.medium.hardness_k"));
  EXPECT_FALSE(keys.count("bed.progress"));
}

}  // namespace
}  // namespace grft::dem
