#!/usr/bin/env python3
"""The Python module's overhead (issue 17), the Python side of tools/bench/
(Google Benchmark is C++ only).

(a) One grft.predict call against the library's rft::Solve timed in C++ in
    the same run (grft._grft._bench_solve: grft.predict's setup, only the
    solve inside the clock). Target: predict / solve <= 2.
(b) A grft.sweep of N amplitude ratios against N separate grft.predict
    calls on the same ratios.

Each figure is the median over --repetitions; within a repetition the C++
and the Python timings are taken back to back, so a slow moment of a shared
machine hits both. Run from anywhere:

    PYTHONPATH=build/release/python /usr/bin/python3 tools/bench/bench_python.py [--json]

(without PYTHONPATH the script looks for the module in build/release/python).
"""
import argparse
import gc
import json
import os
import platform
import statistics
import sys
import time

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))


def import_grft(build):
    try:
        import grft  # noqa: F401
    except ImportError:
        sys.path.insert(0, os.path.join(ROOT, build, "python"))
    import grft
    return grft


def per_call(fn, calls):
    """Seconds per call of fn() over `calls` calls (the garbage collector
    off, as timeit does)."""
    enabled = gc.isenabled()
    gc.disable()
    try:
        t0 = time.perf_counter()
        for _ in range(calls):
            fn()
        return (time.perf_counter() - t0) / calls
    finally:
        if enabled:
            gc.enable()


def run(grft, np, law, amplitude_ratio, repetitions, calls, points, sweep_repetitions):
    law_set = grft.ParameterSet.load(law)
    # Warm-up (page faults, caches, the first import of NumPy paths).
    grft.predict(law_set, amplitude_ratio=amplitude_ratio)
    grft._grft._bench_solve(law, amplitude_ratio, max(1, calls // 10))

    cpp, py, py_path, ratio = [], [], [], []
    for _ in range(repetitions):
        c = grft._grft._bench_solve(law, amplitude_ratio, calls)
        p = per_call(lambda: grft.predict(law_set, amplitude_ratio=amplitude_ratio), calls)
        cpp.append(c)
        py.append(p)
        ratio.append(p / c)
        py_path.append(per_call(lambda: grft.predict(law, amplitude_ratio=amplitude_ratio), max(1, calls // 4)))

    q = np.linspace(0.02, 0.6, points)
    floats = [float(x) for x in q]
    sweep_s, loop_s, loop_ratio = [], [], []
    for _ in range(sweep_repetitions):
        s = per_call(lambda: grft.sweep(law_set, q), 1)
        loop = per_call(lambda: [grft.predict(law_set, amplitude_ratio=x) for x in floats], 1)
        sweep_s.append(s)
        loop_s.append(loop)
        loop_ratio.append(loop / s)

    med = statistics.median
    return {
        "law": os.path.relpath(law, ROOT) if law.startswith(ROOT) else law,
        "amplitude_ratio": amplitude_ratio,
        "repetitions": repetitions,
        "calls_per_repetition": calls,
        "cpp_solve_s": med(cpp),
        "predict_s": med(py),
        "predict_over_cpp": med(ratio),
        "predict_over_cpp_min": min(ratio),
        "predict_over_cpp_max": max(ratio),
        "predict_overhead_s": med(py) - med(cpp),
        "predict_path_s": med(py_path),
        "target_predict_over_cpp": 2.0,
        "target_met": med(ratio) <= 2.0,
        "sweep_points": points,
        "sweep_repetitions": sweep_repetitions,
        "sweep_s": med(sweep_s),
        "sweep_per_point_s": med(sweep_s) / points,
        "predict_loop_s": med(loop_s),
        "loop_over_sweep": med(loop_ratio),
        "python": platform.python_version(),
        "numpy": np.__version__,
        "machine": platform.machine(),
        "cpus": os.cpu_count(),
    }


def us(x):
    return f"{x * 1e6:10.2f} us"


def ms(x):
    return f"{x * 1e3:10.2f} ms"


def table(r):
    n = r["sweep_points"]
    rows = [
        ("(a) rft::Solve in C++ (grft.predict's setup)", us(r["cpp_solve_s"]), ""),
        ("    grft.predict(ParameterSet, amplitude_ratio=...)", us(r["predict_s"]),
         f"{r['predict_over_cpp']:.2f}x the C++ solve (target <= 2; "
         f"{r['predict_over_cpp_min']:.2f}-{r['predict_over_cpp_max']:.2f})"),
        ("    grft.predict(path, ...) (reads the TOML each call)", us(r["predict_path_s"]),
         f"{r['predict_path_s'] / r['cpp_solve_s']:.2f}x"),
        (f"(b) grft.sweep of {n} ratios", ms(r["sweep_s"]), f"{us(r['sweep_per_point_s']).strip()} per point"),
        (f"    {n} separate grft.predict calls", ms(r["predict_loop_s"]),
         f"{r['loop_over_sweep']:.2f}x the sweep"),
    ]
    width = max(len(a) for a, _, _ in rows)
    out = [f"law {r['law']}, A/lambda {r['amplitude_ratio']}; medians of {r['repetitions']} repetitions "
           f"({r['calls_per_repetition']} calls each) and {r['sweep_repetitions']} sweeps; "
           f"Python {r['python']}, NumPy {r['numpy']}, {r['cpus']} CPUs"]
    out += [f"{a:<{width}}  {b}  {c}".rstrip() for a, b, c in rows]
    return "\n".join(out)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--law", default=os.path.join(ROOT, "fits", "glass-3mm-lp.toml"), help="parameter set")
    ap.add_argument("--amplitude-ratio", type=float, default=0.2, help="A/lambda of (a) (default 0.2)")
    ap.add_argument("--repetitions", type=int, default=9, help="repetitions of (a), the median reported")
    ap.add_argument("--calls", type=int, default=2000, help="calls per repetition of (a)")
    ap.add_argument("--points", type=int, default=1000, help="amplitude ratios of the sweep (b)")
    ap.add_argument("--sweep-repetitions", type=int, default=5, help="repetitions of (b)")
    ap.add_argument("--build", default=os.path.join("build", "release"),
                    help="build folder to import grft from when it is not on PYTHONPATH")
    ap.add_argument("--json", action="store_true", help="print the results as JSON")
    a = ap.parse_args(argv)
    for name in ("repetitions", "calls", "points", "sweep_repetitions"):
        if getattr(a, name) < 1:
            ap.error(f"--{name.replace('_', '-')} must be at least 1")
    grft = import_grft(a.build)
    import numpy as np
    r = run(grft, np, os.path.abspath(a.law), a.amplitude_ratio, a.repetitions, a.calls, a.points,
            a.sweep_repetitions)
    print(json.dumps(r, indent=2) if a.json else table(r))
    return 0


if __name__ == "__main__":
    sys.exit(main())
