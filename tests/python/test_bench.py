"""tools/bench/bench_python.py runs and reports its fields (tiny counts: the
timings themselves live only in the script, docs/python.md "Performance")."""
import json
import math
import os
import subprocess
import sys

import pytest

import grft
from conftest import path

SCRIPT = path("tools", "bench", "bench_python.py")
TINY = ["--repetitions", "2", "--calls", "3", "--points", "4", "--sweep-repetitions", "1"]
FIELDS = ("cpp_solve_s", "predict_s", "predict_over_cpp", "predict_over_cpp_min", "predict_over_cpp_max",
          "predict_overhead_s", "predict_path_s", "sweep_s", "sweep_per_point_s", "predict_loop_s",
          "loop_over_sweep")


def bench(*args):
    out = subprocess.run([sys.executable, SCRIPT, *TINY, *args], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    return out.stdout


def test_json_has_every_field():
    r = json.loads(bench("--json"))
    for k in FIELDS:
        assert isinstance(r[k], float) and math.isfinite(r[k]) and r[k] > 0, k
    assert r["repetitions"] == 2 and r["calls_per_repetition"] == 3 and r["sweep_points"] == 4
    assert r["target_predict_over_cpp"] == 2.0 and isinstance(r["target_met"], bool)
    assert r["law"] == os.path.join("fits", "glass-3mm-lp.toml") and r["amplitude_ratio"] == 0.2


def test_table_names_both_comparisons():
    text = bench()
    assert "rft::Solve in C++" in text and "grft.predict(ParameterSet" in text
    assert "grft.sweep of 4 ratios" in text and "4 separate grft.predict calls" in text


def test_the_cpp_timer_checks_its_inputs_as_predict_does():
    law = path("fits", "glass-3mm-lp.toml")
    assert grft._grft._bench_solve(law, 0.3, 2) > 0
    for bad, match in ((dict(repeats=0), "repeats"), (dict(amplitude_ratio=11.0), "amplitude_ratio"),
                       (dict(law_path=path("fits", "nonexistent.toml")), "nonexistent")):
        with pytest.raises(grft.Error, match=match):
            grft._grft._bench_solve(**{"law_path": law, "amplitude_ratio": 0.3, "repeats": 1, **bad})
