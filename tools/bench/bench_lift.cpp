// Benchmarks for the lift module: the shape integral of a cylinder (GSL
// QAGS to 1e-10 vs a fixed 8-point Gauss-Legendre rule split at the table
// knots, both against one plate-law evaluation as the baseline unit), and
// the wedge model evaluation (double, and a Ceres Jet as the fit uses it).
// Compare ratios between rows of one run, not absolute times.
#include <benchmark/benchmark.h>

#include "grft/core/units.hpp"
#include "grft/lift/li2013.hpp"
#include "grft/lift/shape_integral.hpp"
#include "grft/lift/wedge_model.hpp"

namespace {
using namespace grft::lift;
using grft::kDeg;

TablePlateLaw WedgeTable() {
  const WedgeModel m;
  std::vector<double> a, s, t;
  for (int d = 0; d <= 180; ++d) {
    const WedgeEvaluation e = m.Evaluate(d * kDeg);
    a.push_back(d * kDeg);
    s.push_back(e.sigma_Pa);
    t.push_back(e.tau_Pa);
  }
  return TablePlateLaw(a, s, t, 0.04, "bench");
}

void BM_TableLawEvaluate(benchmark::State& st) {  // baseline unit
  const TablePlateLaw law = WedgeTable();
  double a = 0.1;
  for (auto _ : st) {
    benchmark::DoNotOptimize(law.Evaluate(a, 0.04));
    a = a > 3.0 ? 0.1 : a + 0.013;
  }
}
BENCHMARK(BM_TableLawEvaluate);

void BM_CylinderIntegral(benchmark::State& st) {
  const TablePlateLaw law = WedgeTable();
  const Shape cyl = Shape::Cylinder(0.0254);
  IntegrationOptions o;
  o.depth_m = 0.04;
  o.quadrature = st.range(0) == 0 ? QuadratureMethod::ADAPTIVE : QuadratureMethod::GAUSS_LEGENDRE;
  int evals = 0;
  for (auto _ : st) {
    const ShapeForces f = IntegrateShape(cyl, law, o);
    evals = f.evaluations;
    benchmark::DoNotOptimize(f.lift_N);
  }
  st.counters["evaluations"] = evals;
  st.SetLabel(st.range(0) == 0 ? "adaptive QAGS 1e-10" : "Gauss-Legendre 8/knot interval");
}
BENCHMARK(BM_CylinderIntegral)->Arg(0)->Arg(1);

void BM_CylinderIntegralWedgeModel(benchmark::State& st) {
  const WedgePlateLaw law{WedgeModel{}};
  const Shape cyl = Shape::Cylinder(0.0254);
  IntegrationOptions o;
  o.depth_m = 0.04;
  o.quadrature = QuadratureMethod::GAUSS_LEGENDRE;
  for (auto _ : st) benchmark::DoNotOptimize(IntegrateShape(cyl, law, o).lift_N);
}
BENCHMARK(BM_CylinderIntegralWedgeModel);

void BM_WedgeModelEvaluate(benchmark::State& st) {
  const WedgeModel m;
  double a = 0.1;
  for (auto _ : st) {
    benchmark::DoNotOptimize(m.Evaluate(a).sigma_Pa);
    a = a > 3.0 ? 0.1 : a + 0.013;
  }
}
BENCHMARK(BM_WedgeModelEvaluate);

void BM_WedgeSigmaJet(benchmark::State& st) {
  // The residual kernel of the Ceres fit: σ and its 4 parameter derivatives.
  using J = ceres::Jet<double, 4>;
  const WedgeModel m;
  const WedgeParameters& p = m.parameters();
  const J c(p.c_N, 0), psi(p.psi_bar_rad, 1), gam(p.gamma_rad, 2), avp(p.alpha_vp_rad, 3);
  double a = 0.1;
  for (auto _ : st) {
    J s;
    benchmark::DoNotOptimize(WedgeSigma(J(a), c, psi, gam, avp, m.friction(), p.plate_area_m2(), &s));
    benchmark::DoNotOptimize(s);
    a = a > 3.0 ? 0.1 : a + 0.013;
  }
}
BENCHMARK(BM_WedgeSigmaJet);

void BM_Li2013Evaluate(benchmark::State& st) {
  const Li2013PlateLaw law(1e6);
  double a = 0.1;
  for (auto _ : st) {
    benchmark::DoNotOptimize(law.Evaluate(a, 0.04));
    a = a > 3.0 ? 0.1 : a + 0.013;
  }
}
BENCHMARK(BM_Li2013Evaluate);

}  // namespace

BENCHMARK_MAIN();
