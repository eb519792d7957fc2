"""The DEM from Python: a scene run against grft dem run --json, bed
information, tables, and Ctrl-C leaving no partial output."""
import os
import signal
import threading

import numpy as np
import pytest

import grft
from conftest import grft_json, path

SCENE = path("data", "scenes", "rod-drag-6mm-ci.toml")


@pytest.fixture(scope="module")
def cache(tmp_path_factory):
    return str(tmp_path_factory.mktemp("bed-cache"))


def test_dem_run_matches_the_command_bitwise(cache, tmp_path):
    j = grft_json("dem", "run", SCENE, "--set", "psi_deg=90", "--bed-cache", cache, "--threads", "1", "--quiet")
    seen = []
    series = tmp_path / "series.csv"
    r = grft.dem_run(SCENE, set={"psi_deg": 90}, series=str(series), cache_dir=cache, threads=1,
                     progress=lambda done, total: seen.append((done, total)))
    assert r.status == j["status"] == "COMPLETED"
    for name, q in j["quantities"].items():
        assert r.quantities[name]["mean"] == q["mean"], name
        assert r.quantities[name]["standard_error"] == q["standard_error"], name
    assert r.dt_s == j["dt_s"] and r.motion_steps == j["motion_steps"] and r.particles == j["particles"]
    assert isinstance(r.series["F_x_N"], np.ndarray) and r.series["F_x_N"].size > 10
    t = grft.read_table(str(series))
    np.testing.assert_array_equal(t.columns["F_x_N"], r.series["F_x_N"])
    assert seen and seen[-1][1] == r.motion_steps and all(d <= n for d, n in seen)


def test_dem_run_refuses_unknown_keywords_and_bad_overrides(cache):
    with pytest.raises(TypeError, match="did you mean 'cache_dir'"):
        grft.dem_run(SCENE, cache_dirr=cache)
    with pytest.raises(grft.Error, match="'depth' is not one of psi_deg"):
        grft.dem_run(SCENE, set={"depth": 0.02}, cache_dir=cache)
    with pytest.raises(grft.Error, match="must be a number"):
        grft.dem_run(SCENE, set={"psi_deg": "ninety"}, cache_dir=cache)


def test_ctrl_c_stops_the_run_and_writes_nothing(cache, tmp_path):
    grft.dem_run(SCENE, cache_dir=cache, threads=1)  # the bed is cached: the motion is what runs
    series = tmp_path / "interrupted.csv"
    timer = threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        grft.dem_run(SCENE, set={"psi_deg": 60}, series=str(series), cache_dir=cache, threads=1)
    timer.join()
    assert not series.exists()
    assert not [p for p in os.listdir(tmp_path) if p.startswith("interrupted")]
    # and the next run is not stopped by a stale interrupt flag
    assert grft.dem_run(SCENE, cache_dir=cache, threads=1).status == "COMPLETED"


def test_bed_info_matches_the_command(cache):
    beds = [f for f in os.listdir(cache) if f.endswith(".grftbed")]
    assert beds
    bed = os.path.join(cache, beds[0])
    j = grft_json("dem", "info", bed)
    r = grft.dem_bed_info(bed)
    for key in ("n", "volume_fraction", "height_m", "kinetic_energy_J", "max_overlap_fraction", "step", "dt_s"):
        assert r[key] == j[key], key


def test_tables_round_trip_and_refuse_bad_columns(tmp_path):
    f = tmp_path / "t.csv"
    grft.write_table(str(f), {"psi_deg": np.array([0.0, 45.0]), "F_N": [1.5, 2.5]}, {"source": "test"})
    t = grft.read_table(str(f))
    assert t.rows == 2 and t.metadata["source"] == "test"
    np.testing.assert_array_equal(t.columns["F_N"], [1.5, 2.5])
    with pytest.raises(grft.Error, match="column 'b' has 1 rows"):
        grft.write_table(str(tmp_path / "x.csv"), {"a": [1.0, 2.0], "b": [1.0]})
    with pytest.raises(grft.Error, match="column 'a' row 1 is not finite"):
        grft.write_table(str(tmp_path / "x.csv"), {"a": [1.0, np.nan]})
    with pytest.raises(grft.Error, match="1-D"):
        grft.write_table(str(tmp_path / "x.csv"), {"a": np.zeros((2, 2))})
    assert not (tmp_path / "x.csv").exists()
