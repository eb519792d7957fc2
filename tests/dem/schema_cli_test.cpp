// grft dem bed / repose / run flags and JSON from the declared options
// (issue 16): the defaults --help shows are the structs' own, the flags
// check the declared ranges and enum names, and every JSON result records
// the options it was computed with ("options").
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "dem_test_util.hpp"
#include "grft/core/schema.hpp"
#include "grft/dem/bed.hpp"
#include "grft/dem/repose.hpp"

namespace grft::dem {
namespace {

using Out = testing::CommandOutput;
Out Sh(const std::string& args) { return testing::RunGrft(args); }

std::string Media(const std::string& name) {
  return std::string(GRFT_SOURCE_DIR) + "/data/media/" + name + ".toml";
}

// The help line of `flag`, up to the next flag.
std::string HelpOf(const std::string& help, const std::string& flag) {
  const auto at = help.find("  " + flag + " ");
  if (at == std::string::npos) return "";
  const auto end = help.find("\n  --", at + 3);
  return help.substr(at, end == std::string::npos ? std::string::npos : end - at);
}

TEST(DemSchemaCli, HelpShowsTheStructsDefaults) {
  const Out bed = Sh("dem bed --help");
  ASSERT_EQ(bed.rc, 0) << bed.text;
  const BedOptions b;
  EXPECT_NE(HelpOf(bed.text, "--ke-threshold").find("(default " + schema::FormatDefault(b.ke_threshold) + ")"),
            std::string::npos)
      << bed.text;
  EXPECT_NE(HelpOf(bed.text, "--max-settle-time").find("(default " + schema::FormatDefault(b.max_settle_time_s) + ")"),
            std::string::npos)
      << bed.text;
  EXPECT_NE(HelpOf(bed.text, "--packing").find("(default loose)"), std::string::npos) << bed.text;
  EXPECT_NE(HelpOf(bed.text, "--threads").find("[1, 256]"), std::string::npos) << bed.text;
  const Out rep = Sh("dem repose --help");
  ASSERT_EQ(rep.rc, 0) << rep.text;
  const ReposeOptions r;
  for (const auto& [flag, v] : {std::pair<std::string, double>{"--tilt-deg", r.tilt_deg},
                                {"--rate-deg-s", r.rate_deg_s},
                                {"--hold-s", r.hold_s},
                                {"--sample-every-s", r.sample_every_s},
                                {"--still-window-s", r.still_window_s},
                                {"--still-deg", r.still_deg}})
    EXPECT_NE(HelpOf(rep.text, flag).find("(default " + schema::FormatDefault(v) + ")"), std::string::npos)
        << flag << ": " << rep.text;
}

TEST(DemSchemaCli, FlagsCheckTheDeclaredRangesAndNames) {
  const std::string bed = "dem bed --medium " + Media("plastic-6mm") + " --box 0.05x0.05x0.03 --out /tmp/x.grftbed ";
  Out o = Sh(bed + "--ke-threshold 5");
  EXPECT_EQ(o.rc, 2);
  EXPECT_NE(o.text.find("--ke-threshold: 5 is outside [1e-15, 1]"), std::string::npos) << o.text;
  o = Sh(bed + "--max-settle-time 0");
  EXPECT_EQ(o.rc, 2);
  EXPECT_NE(o.text.find("--max-settle-time: 0 is outside [0.001, 10000]"), std::string::npos) << o.text;
  o = Sh(bed + "--packing tight");
  EXPECT_EQ(o.rc, 2);
  EXPECT_NE(o.text.find("--packing: 'tight': allowed: loose | close"), std::string::npos) << o.text;
  o = Sh("dem repose --medium " + Media("glass-3mm") + " --box 0.03x0.014x0.01 --still-deg -1");
  EXPECT_EQ(o.rc, 2);
  EXPECT_NE(o.text.find("--still-deg: -1 is outside [0, inf]"), std::string::npos) << o.text;
}

TEST(DemSchemaCli, JsonRecordsTheOptionsUsed) {
  const auto dir = std::filesystem::temp_directory_path() / "grft_dem_schema_cli";
  std::filesystem::create_directories(dir);
  const std::string bed = (dir / "bed.grftbed").string();
  Out o = Sh("dem bed --medium " + Media("plastic-6mm") +
             " --box 0.036x0.036x0.02 --packing close --seed 3 --threads 2 --max-settle-time 0.5 --relax "
             "--quiet --json --out " + bed);
  ASSERT_EQ(o.rc, 0) << o.text;
  auto j = nlohmann::json::parse(o.text);
  const auto& b = j["options"];
  EXPECT_EQ(b["packing"], "close");
  EXPECT_EQ(b["seed"], 3);
  EXPECT_EQ(b["threads"], 2);
  EXPECT_EQ(b["max_settle_time_s"], 0.5);
  EXPECT_EQ(b["relax_with_medium_law"], true);
  EXPECT_EQ(b["ke_threshold"], BedOptions{}.ke_threshold);
  EXPECT_EQ(b["lx_m"], 0.036);
  EXPECT_EQ(b["height_m"], 0.02);
  EXPECT_EQ(b["medium"]["name"], "plastic-6mm");
  EXPECT_EQ(b["medium"]["hardness_k"], 2e5);
  EXPECT_FALSE(b.contains("progress"));

  o = Sh("dem run " + bed + " --steps 20 --threads 1 --quiet --json --out " + (dir / "bed2.grftbed").string());
  ASSERT_EQ(o.rc, 0) << o.text;
  j = nlohmann::json::parse(o.text);
  EXPECT_EQ(j["options"]["steps"], 20);
  EXPECT_EQ(j["options"]["threads"], 1);
  EXPECT_EQ(j["options"]["checkpoint_path"], (dir / "bed2.grftbed").string() + ".ckpt");

  o = Sh("dem repose --medium " + Media("glass-3mm") +
         " --box 0.03x0.014x0.01 --seeds 4,5 --tilt-deg 20 --rate-deg-s 100 --hold-s 0.1 --sample-every-s 0.05 "
         "--still-window-s 0.05 --tangential-damping-ratio 30 --quiet --json");
  ASSERT_EQ(o.rc, 0) << o.text;
  j = nlohmann::json::parse(o.text);
  const auto& r = j["options"];
  EXPECT_EQ(r["tilt_deg"], 20.0);
  EXPECT_EQ(r["rate_deg_s"], 100.0);
  EXPECT_EQ(r["still_deg"], ReposeOptions{}.still_deg);
  EXPECT_EQ(r["tilt_tangential_damping_ratio"], 30.0);
  EXPECT_EQ(r["seeds"], nlohmann::json::array({4, 5}));
  EXPECT_EQ(r["bed"]["medium"]["name"], "glass-3mm");
  EXPECT_EQ(r["bed"]["lx_m"], 0.03);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace grft::dem
