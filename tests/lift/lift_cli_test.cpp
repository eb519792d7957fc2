// End-to-end tests of `grft lift`: exit codes, messages, outputs.
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "grft/lift/shape_integral.hpp"
#include "grft/lift/wedge_model.hpp"

namespace {

struct CliRun {
  int rc;
  std::string out;
};

CliRun Grft(const std::string& args) {
  const std::string cmd = std::string(GRFT_EXE) + " lift " + args + " 2>&1";
  FILE* p = ::popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  const int st = ::pclose(p);
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, out};
}

const std::string kSrc = GRFT_SOURCE_DIR;
const std::string kTable = kSrc + "/data/plate/wedge-model-default.csv";
const std::string kBin = GRFT_BINARY_DIR;

std::string Write(const std::string& name, const std::string& text) {
  const std::string path = kBin + "/" + name;
  std::ofstream(path) << text;
  return path;
}

TEST(LiftCli, PrintsDragAndLiftForATable) {
  const CliRun r = Grft("--stress " + kTable + " --shape cylinder --size-m 0.0254 --depth-m 0.04 --length-m 0.1");
  ASSERT_EQ(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find("drag_N"), std::string::npos);
  EXPECT_NE(r.out.find("lift_N"), std::string::npos);
}

TEST(LiftCli, JsonAgreesWithTheModelOnTheSameShape) {
  // The shipped table is the wedge model tabulated every 1°: a cylinder's
  // lift from it agrees with the model itself to the interpolation error.
  const CliRun t = Grft("--stress " + kTable + " --shape cylinder --size-m 0.0254 --depth-m 0.04 --length-m 0.1 --json");
  const CliRun m = Grft("--model wedge --shape cylinder --size-m 0.0254 --depth-m 0.04 --length-m 0.1 --json");
  ASSERT_EQ(t.rc, 0) << t.out;
  ASSERT_EQ(m.rc, 0) << m.out;
  const auto jt = nlohmann::json::parse(t.out), jm = nlohmann::json::parse(m.out);
  EXPECT_NEAR(jt["lift_N"].get<double>(), jm["lift_N"].get<double>(), 0.01 * jm["lift_N"].get<double>());
  EXPECT_NEAR(jt["drag_N"].get<double>(), jm["drag_N"].get<double>(), 0.01 * jm["drag_N"].get<double>());
  EXPECT_GT(jm["lift_N"].get<double>(), 0);
  EXPECT_EQ(jm["status"], "ok");
}

TEST(LiftCli, APolygonFileMatchesTheBuiltInSquare) {
  // Clockwise vertices, z = 0 at the mid-point: the same square as --shape square.
  const std::string poly = Write("lift_cli_square.csv", "x_m,z_m\n-0.0127,-0.0127\n-0.0127,0.0127\n"
                                                        "0.0127,0.0127\n0.0127,-0.0127\n");
  const CliRun p = Grft("--stress " + kTable + " --shape polygon:" + poly + " --depth-m 0.05 --json");
  const CliRun s = Grft("--stress " + kTable + " --shape square --size-m 0.0254 --depth-m 0.05 --json");
  ASSERT_EQ(p.rc, 0) << p.out;
  ASSERT_EQ(s.rc, 0) << s.out;
  const auto jp = nlohmann::json::parse(p.out), js = nlohmann::json::parse(s.out);
  EXPECT_NEAR(jp["lift_N"].get<double>(), js["lift_N"].get<double>(), 1e-12);
  EXPECT_NEAR(jp["drag_N"].get<double>(), js["drag_N"].get<double>(), 1e-12);
  const CliRun bad = Grft("--stress " + kTable + " --shape polygon:" + poly + " --size-m 0.1 --depth-m 0.05");
  EXPECT_EQ(bad.rc, 2);
  EXPECT_NE(bad.out.find("--size-m does not apply to --shape polygon:FILE"), std::string::npos) << bad.out;
}

TEST(LiftCli, SweepWritesACsvWithLiftChangingSign) {
  const std::string out = kBin + "/lift_sweep.csv";
  std::filesystem::remove(out);
  const CliRun r = Grft("--model wedge --sweep-wedge 10:170:10 --size-m 0.05 --depth-m 0.065 --length-m 0.055 --output " + out);
  ASSERT_EQ(r.rc, 0) << r.out;
  std::ifstream in(out);
  std::string line, header;
  int rows = 0;
  double first = 0, last = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (header.empty()) {
      header = line;
      continue;
    }
    double a, drag, lift;
    ASSERT_EQ(std::sscanf(line.c_str(), "%lf,%lf,%lf", &a, &drag, &lift), 3) << line;
    if (rows == 0) first = lift;
    last = lift;
    ++rows;
  }
  EXPECT_EQ(header, "alpha_deg,drag_N,lift_N,force_x_N,force_z_N");
  EXPECT_EQ(rows, 17);
  EXPECT_GT(first, 0);
  EXPECT_LT(last, 0);
}

// "options" records the declared structs used: the integration and the
// chosen model law's options, their defaults those of the library.
TEST(LiftCli, JsonRecordsTheOptionsUsed) {
  const CliRun w = Grft("--model wedge --wedge-gamma-deg 20 --shape square --size-m 0.02 --depth-m 0.05 "
                        "--quadrature gauss-legendre --json");
  ASSERT_EQ(w.rc, 0) << w.out;
  const auto o = nlohmann::json::parse(w.out)["options"];
  EXPECT_EQ(o["integration"]["quadrature"], "gauss-legendre");
  EXPECT_EQ(o["integration"]["depth_m"], 0.05);
  EXPECT_EQ(o["integration"]["rel_tol"], grft::lift::IntegrationOptions{}.rel_tol);
  EXPECT_EQ(o["wedge"]["gamma_deg"], 20.0);
  EXPECT_EQ(o["wedge"]["c_N"], grft::lift::WedgeModelOptions{}.c_N);
  EXPECT_FALSE(o.contains("li"));
  const CliRun l = Grft("--model li2013 --shape cylinder --size-m 0.02 --depth-m 0.05 --json");
  ASSERT_EQ(l.rc, 0) << l.out;
  EXPECT_EQ(nlohmann::json::parse(l.out)["options"]["li"]["zeta_N_m3"], 1e6);
}

TEST(LiftCli, RejectsBadInputWithClearMessages) {
  CliRun r = Grft("--model wedge --shape triangle --size-m 0.02 --depth-m 0.04");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.out.find("grft: error: --shape triangle: unknown shape (allowed: cylinder"), std::string::npos) << r.out;

  r = Grft("--model wedge --shape cylinder --size-m 0.02 --depth-m 0");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.out.find("grft: error: --depth-m: 0 is outside [1e-09, 1000]"), std::string::npos) << r.out;

  // Enum and range checks come from the declared schemas.
  r = Grft("--model wedge --shape cylinder --size-m 0.02 --depth-m 0.04 --quadrature simpson");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.out.find("'simpson': allowed: adaptive | gauss-legendre"), std::string::npos) << r.out;
  r = Grft("--model wedge --shape cylinder --size-m 0.02 --depth-m 0.04 --wedge-mu-pi 3");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.out.find("--wedge-mu-pi: 3 is outside [0, 2]"), std::string::npos) << r.out;
  r = Grft("--model cone --shape cylinder --size-m 0.02 --depth-m 0.04");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.out.find("grft: error: --model = 'cone': allowed: wedge | li2013"), std::string::npos) << r.out;

  const std::string bad = Write("lift_cli_bad.csv", "alpha_deg,sigma_Pa,tau_Pa\n0,1,2\n90,x,4\n");
  r = Grft("--stress " + bad + " --shape cylinder --size-m 0.02 --depth-m 0.04");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.out.find(bad + ":3"), std::string::npos) << r.out;

  const std::string range = Write("lift_cli_range.csv", "# depth_m: 0.04\nalpha_deg,sigma_Pa,tau_Pa\n0,1,2\n200,3,4\n");
  r = Grft("--stress " + range + " --shape cylinder --size-m 0.02 --depth-m 0.04");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.out.find(range + ":4: alpha_deg = 200 is outside [0, 180]"), std::string::npos) << r.out;

  const std::string part = Write("lift_cli_part.csv", "# depth_m: 0.04\nalpha_deg,sigma_Pa,tau_Pa\n30,1,2\n150,3,4\n");
  r = Grft("--stress " + part + " --shape cylinder --size-m 0.02 --depth-m 0.04");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.out.find("is outside the table"), std::string::npos) << r.out;

  r = Grft("--model wedge --wedge-alpha-vp-deg 55 --shape cylinder --size-m 0.02 --depth-m 0.04");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.out.find("wedge model has no solution at alpha"), std::string::npos) << r.out;

  r = Grft("--shape cylinder --size-m 0.02 --depth-m 0.04");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.out.find("give exactly one plate law"), std::string::npos) << r.out;

  r = Grft("--model wedge --shape cylinder --size-m 0.02 --depth-m 0.04 --plot out.jpg");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.out.find("must end in .png or .svg"), std::string::npos) << r.out;
}

TEST(LiftCli, FitsTheWedgeModelToItsOwnTable) {
  const CliRun r = Grft("--model wedge --fit-wedge " + kTable + " --wedge-c-N 4 --wedge-psi-deg 40 " +
                     "--wedge-alpha-vp-deg 93 --shape square --size-m 0.0254 --depth-m 0.04 --json");
  ASSERT_EQ(r.rc, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["law"]["c_N"].get<double>(), 5.7, 1e-3);
  EXPECT_NEAR(j["law"]["psi_bar_deg"].get<double>(), 44, 1e-3);
  EXPECT_NEAR(j["law"]["alpha_vp_deg"].get<double>(), 97, 1e-3);
}

}  // namespace
