// End-to-end tests of `grft rft3d`: numbers against closed forms and
// against `grft lift`, the fit → set → prediction loop, outputs, and bad
// input (one line, exit 2, nothing written).
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "run_cli.hpp"

namespace {

using grft::testing::CliRun;
using grft::testing::FreshDir;
using grft::testing::RunGrft;
namespace fs = std::filesystem;

nlohmann::json Json(const CliRun& r) {
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  return nlohmann::json::parse(r.out);
}

void ExpectRefused(const CliRun& r, const std::string& needle) {
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find(needle), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

TEST(Rft3dCli, PlatePushedDownGivesZetaTimesAreaTimesDepth) {
  const auto d = FreshDir("rft3d-plate");
  const CliRun r = RunGrft(
      "rft3d force --body plate --length-m 0.05 --width-m 0.04 --thickness-m 0.002 --zeta-N-m3 2e5 "
      "--position-m 0,0,-0.03 --velocity-m-s 0,0,-0.1 --json",
      d);
  const auto j = Json(r);
  EXPECT_NEAR(j["force_N"][2].get<double>(), 2e5 * 0.05 * 0.04 * 0.031, 1e-9);
  EXPECT_NEAR(j["force_N"][0].get<double>(), 0.0, 1e-12);
  EXPECT_EQ(j["medium"]["kind"], "li2013-generic");
}

TEST(Rft3dCli, LongCylinderAgreesWithGrftLift) {
  const auto d = FreshDir("rft3d-lift");
  const auto a = Json(RunGrft(
      "rft3d force --body cylinder --radius-m 0.01 --length-m 0.3 --element-size-m 0.0008 "
      "--zeta-N-m3 2.569e5 --position-m 0,0,-0.04 --velocity-m-s 0.1,0,0 --json",
      d));
  const auto b = Json(RunGrft(
      "lift --model li2013 --li-zeta-N-m3 2.569e5 --shape cylinder --size-m 0.02 --depth-m 0.04 "
      "--length-m 0.3 --json",
      d));
  EXPECT_NEAR(-a["force_N"][0].get<double>(), b["drag_N"].get<double>(), 2e-3 * b["drag_N"].get<double>());
  EXPECT_NEAR(a["force_N"][2].get<double>(), b["lift_N"].get<double>(),
              2e-2 * std::fabs(b["lift_N"].get<double>()));
}

TEST(Rft3dCli, MeshFileGivesTheForcesOfThePrimitiveItDescribes) {
  // A 4 × 3 × 2 cm box written as ASCII STL in mm, 12 triangles: on flat
  // faces the element sum is exact for a depth-linear law whatever the
  // triangulation, so the coarse mesh equals the refined primitive.
  const auto d = FreshDir("rft3d-mesh");
  const double X = 20, Y = 15, Z = 10;  // half sizes in mm
  const double v[8][3] = {{-X, -Y, -Z}, {X, -Y, -Z}, {X, Y, -Z}, {-X, Y, -Z},
                          {-X, -Y, Z},  {X, -Y, Z},  {X, Y, Z},  {-X, Y, Z}};
  const int t[12][3] = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                        {1, 2, 6}, {1, 6, 5}, {2, 3, 7}, {2, 7, 6}, {3, 0, 4}, {3, 4, 7}};
  std::ofstream stl(d / "box.stl");
  stl << "solid box\n";
  for (const auto& tri : t) {
    stl << "facet normal 0 0 0\nouter loop\n";
    for (int k : tri) stl << "vertex " << v[k][0] << " " << v[k][1] << " " << v[k][2] << "\n";
    stl << "endloop\nendfacet\n";
  }
  stl << "endsolid box\n";
  stl.close();
  const std::string motion =
      " --zeta-N-m3 3e5 --position-m 0,0,-0.05 --orientation-deg 0,0,30 --velocity-m-s 0.1,0,-0.05 --json";
  const auto m = Json(RunGrft("rft3d force --mesh " + (d / "box.stl").string() + " --mesh-scale 1e-3" + motion, d));
  const auto p = Json(RunGrft(
      "rft3d force --body box --length-m 0.04 --width-m 0.03 --height-m 0.02 --element-size-m 0.003" + motion, d));
  EXPECT_EQ(m["body"]["elements"], 12);
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(m["force_N"][i].get<double>(), p["force_N"][i].get<double>(), 1e-9) << i;
  // The torque's integrand (position × depth) is quadratic: the centroid
  // rule converges at O(h²); the mesh refined on reading and the primitive
  // at the same h agree to a fraction of a per cent.
  const auto mr = Json(RunGrft("rft3d force --mesh " + (d / "box.stl").string() +
                                   " --mesh-scale 1e-3 --element-size-m 0.003" + motion, d));
  const double tn = std::hypot(p["torque_N_m"][0].get<double>(), p["torque_N_m"][1].get<double>(),
                               p["torque_N_m"][2].get<double>());
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(mr["torque_N_m"][i].get<double>(), p["torque_N_m"][i].get<double>(), 1e-2 * tn) << i;
}

TEST(Rft3dCli, WheelCarriesItsLoadAndWritesCsvPlotAndVtk) {
  const auto d = FreshDir("rft3d-wheel");
  const auto csv = d / "wheel.csv", png = d / "wheel.png", vtk = d / "wheel.vtk";
  const auto j = Json(RunGrft(
      "rft3d wheel --body wheel --radius-m 0.05 --width-m 0.04 --grousers 8 --grouser-height-m 0.006 "
      "--grouser-thickness-m 0.003 --zeta-N-m3 3e5 --slip 0.3 --load-N 15 --steps 90 --csv " +
          csv.string() + " --plot " + png.string() + " --vtk " + vtk.string() + " --json",
      d));
  EXPECT_TRUE(j["sinkage_converged"].get<bool>());
  // The mean over a revolution carries the load (the solve averages over
  // one grouser pitch; a revolution is 8 pitches, sampled every 4 deg).
  EXPECT_NEAR(j["mean"]["force_N"][2].get<double>(), 15.0, 0.3);
  EXPECT_TRUE(fs::exists(csv));
  EXPECT_TRUE(fs::exists(png));
  EXPECT_TRUE(fs::exists(vtk));
  std::ifstream in(csv);
  std::string line;
  int rows = 0;
  while (std::getline(in, line))
    if (!line.empty() && line[0] != '#') ++rows;
  EXPECT_EQ(rows, 91);  // header + 90 steps
}

TEST(Rft3dCli, FootSinkageMatchesTheClosedForm) {
  const auto d = FreshDir("rft3d-sink");
  const auto j = Json(RunGrft(
      "rft3d sink --body plate --length-m 0.05 --width-m 0.05 --thickness-m 0.002 --zeta-N-m3 4e5 "
      "--load-N 30 --json",
      d));
  EXPECT_NEAR(j["sinkage_m"].get<double>(), 30.0 / (4e5 * 0.05 * 0.05), 1e-9);
}

TEST(Rft3dCli, FitWritesASetThatReproducesTheLawItWasFittedTo) {
  // A map made from the generic shape × ζ with 1 % noise (seeded): the fit
  // gives ζ back within its error, and the written set predicts the
  // generic law's forces.
  const auto d = FreshDir("rft3d-fit");
  const double zeta = 2.2e5;
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  std::ofstream t(d / "map.csv");
  t << "# source: synthetic (test)\nbeta_deg,gamma_deg,alpha_x_N_m3,alpha_z_N_m3,alpha_x_std_N_m3,alpha_z_std_N_m3\n";
  const double k[9] = {0.206, 0.169, 0.212, 0.358, 0.055, -0.124, 0.253, 0.007, 0.088};
  for (int b = -60; b <= 90; b += 30)
    for (int g = -90; g <= 90; g += 45) {
      const double br = b * M_PI / 180, gr = g * M_PI / 180;
      const double az = k[0] + k[1] * std::cos(2 * br) + k[2] * std::sin(2 * br + gr) + k[3] * std::sin(gr) +
                        k[4] * std::sin(-2 * br + gr);
      const double ax = k[5] * std::cos(2 * br + gr) + k[6] * std::cos(gr) + k[7] * std::cos(-2 * br + gr) +
                        k[8] * std::sin(2 * br);
      const double s = 0.01 * zeta;
      t << b << "," << g << "," << zeta * ax + s * n(rng) << "," << zeta * az + s * n(rng) << "," << s << ","
        << s << "\n";
    }
  t.close();
  const auto set = d / "fit.toml", png = d / "maps.png";
  const auto j = Json(RunGrft("rft3d fit --table " + (d / "map.csv").string() + " --out " + set.string() +
                                  " --plot " + png.string() + " --json",
                              d));
  const double z = j["fit"]["zeta_N_m3"].get<double>(), ze = j["fit"]["zeta_std_N_m3"].get<double>();
  EXPECT_LT(std::fabs(z - zeta), 4 * ze);
  EXPECT_GT(j["fit"]["reduced_chi2"].get<double>(), 0.4);
  EXPECT_LT(j["fit"]["reduced_chi2"].get<double>(), 2.0);
  EXPECT_TRUE(fs::exists(png));
  const std::string body = "rft3d force --body sphere --radius-m 0.02 --position-m 0,0,-0.04 "
                           "--velocity-m-s 0.1,0,-0.1 --json ";
  const auto a = Json(RunGrft(body + "--medium " + set.string(), d));
  const auto b = Json(RunGrft(body + "--zeta-N-m3 2.2e5", d));
  for (int i : {0, 2})
    EXPECT_NEAR(a["force_N"][i].get<double>(), b["force_N"][i].get<double>(),
                0.03 * std::fabs(b["force_N"][i].get<double>()));
}

// Every JSON result records its options: the body, the medium, the
// evaluation and (trajectories) the motion, as used.
TEST(Rft3dCli, JsonRecordsTheOptionsUsed) {
  const auto d = FreshDir("rft3d-options");
  const auto w = Json(RunGrft("rft3d wheel --body wheel --radius-m 0.05 --width-m 0.03 --sinkage-m 0.01 "
                              "--slip 0.3 --steps 12 --out-of-plane ignore --json",
                              d));
  const auto& o = w["options"];
  EXPECT_EQ(o["body"]["body"], "wheel");
  EXPECT_EQ(o["body"]["radius_m"], 0.05);
  EXPECT_TRUE(o["body"]["length_m"].is_null());
  EXPECT_EQ(o["evaluate"]["out_of_plane"], "ignore");
  EXPECT_EQ(o["motion"]["slip"], 0.3);
  EXPECT_EQ(o["motion"]["steps"], 12);
  EXPECT_NEAR(o["motion"]["duration_s"].get<double>(), 2 * M_PI, 1e-12);  // one revolution at 1 rad/s
  const auto f = Json(RunGrft("rft3d force --body sphere --radius-m 0.01 --velocity-m-s 0,0,-1 --json", d));
  EXPECT_EQ(f["options"]["body"]["body"], "sphere");
  EXPECT_EQ(f["options"]["evaluate"]["surface_z_m"], 0.0);
}

TEST(Rft3dCli, BadInputIsOneLineExitTwoAndWritesNothing) {
  const auto d = FreshDir("rft3d-bad");
  const std::string box = "rft3d force --body box --length-m 0.04 --width-m 0.03 --height-m 0.02 ";
  ExpectRefused(RunGrft(box + "--velocity-m-s nan,0,0", d), "--velocity-m-s");
  ExpectRefused(RunGrft(box + "--velocity-m-s 1,0,0 --position-m 0,0,1", d), "above the free surface");
  ExpectRefused(RunGrft("rft3d force --body blob --velocity-m-s 1,0,0", d),
                "--body = 'blob': allowed: plate | box | cylinder | sphere | c-leg | wheel");
  ExpectRefused(RunGrft(box + "--velocity-m-s 1,0,0 --out-of-plane drop", d), "'drop': allowed: scale | ignore");
  ExpectRefused(RunGrft("rft3d wheel --body wheel --radius-m 0.05 --width-m 0.03 --sinkage-m 0.01 --slip 2", d),
                "--slip: 2 is outside [-1, 1]");
  ExpectRefused(RunGrft("rft3d fit --table x.csv --order-beta 5", d), "--order-beta: 5 is outside [0, 4]");
  ExpectRefused(RunGrft(box + "--arc-deg 90 --velocity-m-s 1,0,0", d), "");  // arc applies to c-leg only
  ExpectRefused(RunGrft(box + "--velocity-m-s 1,0,0 --zeta-N-m3 -5", d), "--zeta-N-m3");
  ExpectRefused(RunGrft(box + "--velocity-m-s 1,0,0 --vtk /nonexistent/x.vtk", d), "does not exist");
  // An open mesh: a box with one triangle missing.
  std::ofstream stl(d / "open.stl");
  stl << "solid o\nfacet normal 0 0 0\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\n"
         "endfacet\nendsolid o\n";
  stl.close();
  const auto vtk = d / "out.vtk";
  ExpectRefused(RunGrft("rft3d force --mesh " + (d / "open.stl").string() +
                            " --velocity-m-s 1,0,0 --vtk " + vtk.string(),
                        d),
                "open.stl");
  EXPECT_FALSE(fs::exists(vtk));
  // A zero-area triangle (a repeated vertex) and a non-manifold edge.
  std::ofstream z(d / "zero.obj");
  z << "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 3 1 4\nf 1 2 2\n";
  z.close();
  ExpectRefused(RunGrft("rft3d force --mesh " + (d / "zero.obj").string() +
                            " --velocity-m-s 1,0,0 --vtk " + vtk.string(),
                        d),
                "zero.obj");
  EXPECT_FALSE(fs::exists(vtk));
  std::ofstream nm(d / "fin.obj");  // a tetrahedron with a fin on one edge: 3 faces share it
  nm << "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nv 1 1 -1\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 3 1 4\nf 1 2 5\n";
  nm.close();
  ExpectRefused(RunGrft("rft3d force --mesh " + (d / "fin.obj").string() + " --velocity-m-s 1,0,0", d),
                "fin.obj");
  // A fit of a table with a bad angle writes no set.
  std::ofstream t(d / "bad.csv");
  t << "beta_deg,gamma_deg,alpha_x_N_m3,alpha_z_N_m3\n100,0,1,1\n";
  t.close();
  const auto set = d / "set.toml";
  ExpectRefused(RunGrft("rft3d fit --table " + (d / "bad.csv").string() + " --out " + set.string(), d),
                "bad.csv:2");
  EXPECT_FALSE(fs::exists(set));
}

}  // namespace
