// End-to-end tests of `grft regions` (tools/grft/cmd_regions.cpp).
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <string>
#include <sys/wait.h>

namespace {

struct CmdRun {
  int code;
  std::string out;
};

CmdRun Grft(const std::string& args) {
  const std::string cmd = std::string(GRFT_EXE) + " " + args + " 2>&1";
  FILE* p = ::popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf;
  while (std::fgets(buf.data(), buf.size(), p)) out += buf.data();
  const int st = ::pclose(p);
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, out};
}

const std::string kLaw = std::string(GRFT_SOURCE_DIR) + "/fits/glass-3mm-lp.toml";

TEST(CmdRegions, JsonHasBoundsCoefficientsAndPoints) {
  const CmdRun r = Grft("regions --law " + kLaw + " --amplitude-ratio 0.01:0.3:0.1 --json");
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* key : {"\"amplitude_12\": 0.05", "\"C2_S_perp_Pa\"", "\"eta_numerical\"",
                          "\"eta_limit\"", "\"max_abs_error\"", "\"region\": 3"})
    EXPECT_NE(r.out.find(key), std::string::npos) << key << "\n" << r.out;
}

TEST(CmdRegions, TableListsRegionsAndDifferences) {
  const CmdRun r = Grft("regions --law " + kLaw + " --amplitude-ratio 0.1:0.1:0.1");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("diff_printed"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Eq. 19 (psi"), std::string::npos) << r.out;
}

TEST(CmdRegions, BadInputExitsTwoNamingTheFlag) {
  CmdRun r = Grft("regions --law " + kLaw + " --boundary-23 0.01");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("--boundary-23 0.01 is outside (0.05, 10] (must exceed --boundary-12)"),
            std::string::npos)
      << r.out;
  r = Grft("regions --law " + kLaw + " --split middle");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("--split: 'middle': allowed: mean-psi | fixed-psi | fixed-both"), std::string::npos)
      << r.out;
  r = Grft("regions --law " + kLaw + " --plot out.jpg");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("must end in .png or .svg"), std::string::npos) << r.out;
}

}  // namespace
