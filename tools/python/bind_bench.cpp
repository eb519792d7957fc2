// The C++ side of tools/bench/bench_python.py: the library's cycle-averaged
// solve timed in C++, so the script can set one grft.predict call beside it
// in the same run (issue 17: the module's overhead, target at most 2x). The
// setup is grft.predict's (bind_rft.cpp): the parameter set loaded once, the
// swimmer's defaults with this A/lambda, lateral kinematics, then
// rft::MakeCycleAveragedSetup; only rft::Solve is inside the clock.
#include <pybind11/pybind11.h>

#include <chrono>
#include <string>

#include "bindings.hpp"
#include "grft/core/error.hpp"
#include "grft/forcelaw/parameter_set.hpp"
#include "grft/rft/cycle_averaged.hpp"
#include "grft/rft/swimmer.hpp"

namespace grft::py {

namespace {

double BenchSolve(const std::string& law_path, double amplitude_ratio, int repeats) {
  if (repeats < 1) throw Error("repeats must be at least 1");
  const forcelaw::ParameterSet set = forcelaw::LoadParameterSet(law_path);
  rft::SwimmerOptions swimmer;
  swimmer.amplitude_ratio = amplitude_ratio;
  rft::Options base;
  base.kinematics = rft::Kinematics::LATERAL;
  const rft::CycleAveragedSetup s = rft::MakeCycleAveragedSetup(set, swimmer, base);
  pybind11::gil_scoped_release release;
  volatile double sink = 0;  // every result is stored, so no call can be left out
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < repeats; ++i) sink = rft::Solve(s.set.law, s.wave, s.options).wave_efficiency;
  const auto t1 = std::chrono::steady_clock::now();
  static_cast<void>(sink);
  return std::chrono::duration<double>(t1 - t0).count() / repeats;
}

}  // namespace

void BindBench(pybind11::module_& m) {
  m.def("_bench_solve", &BenchSolve, pybind11::arg("law_path"), pybind11::arg("amplitude_ratio"),
        pybind11::arg("repeats"),
        "Seconds per call of rft::Solve on grft.predict's setup of law_path at this A/lambda, the mean of "
        "`repeats` calls timed in C++ (tools/bench/bench_python.py).");
}

}  // namespace grft::py
