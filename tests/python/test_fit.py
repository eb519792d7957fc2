"""grft.fit, the drag tables and grft.propagate against `grft fit --json` and
`grft predict --uncertainty --json`: the same library calls, so the same
bits."""
import inspect
import math
import subprocess
import threading
import time

import numpy as np
import pytest

import grft
from conftest import EXE, ROOT, grft_json, path

SIDEWALL = "data/synthetic/glass-3mm-lp-sidewall-noise5pct-seed1.csv"
ENDCAP = "data/synthetic/plastic-6mm-endcap-noise5pct-seed5.csv"
EQ11 = "data/synthetic/glass-0.3mm-cp-eq11-total-noise3pct-seed7.csv"
EQ10 = "data/synthetic/viscous-ratio-2-noise2pct-seed8.csv"


def same(py, js):
    """Bitwise equality of a number with its JSON (null is NaN)."""
    if js is None:
        return py is None or (isinstance(py, float) and math.isnan(py))
    return py == js


def check_fit(r, j):
    for k in ("status", "message", "model", "covariance_scaling", "points", "dof", "weighted", "loss",
              "loss_scale", "starts", "starts_converged", "starts_agreeing", "starts_agree", "seed", "warnings",
              "data_hash"):
        assert r[k] == j[k], k
    for k in ("rms_residual_N", "reduced_chi2", "r_squared", "cost"):
        assert same(r[k], j[k]), k
    assert r.parameter_names == [p["name"] for p in j["parameters"]]
    for p, d in zip(j["parameters"], r.parameter_details):
        assert same(r.parameters[p["name"]], p["value"]) and same(r.standard_errors[p["name"]], p["stderr"])
        assert d["lower_bound"] == p["lower_bound"] and d["upper_bound"] == p["upper_bound"]
        assert d["at_bound"] == p["at_bound"]
        assert same(r.parameters[p["name"]], j[p["name"]]) and same(r.standard_errors[p["name"]], j[p["name"] + "_stderr"])
    assert isinstance(r.covariance, np.ndarray) and r.covariance.shape == (len(j["parameters"]),) * 2
    assert r.covariance.tolist() == j["covariance"]
    assert r.correlation.tolist() == j["correlation"]
    assert len(r.start_results) == len(j["start_results"])
    for a, b in zip(r.start_results, j["start_results"]):
        assert a["initial"] == b["initial"] and a["final"] == b["final"] and same(a["cost"], b["cost"])
        assert a["converged"] == b["converged"] and a["iterations"] == b["iterations"]
        assert a["agrees_with_best"] == b["agrees_with_best"]


def test_eq13_with_base_matches_the_command_and_writes_the_same_set(tmp_path):
    out = tmp_path / "refit.toml"
    j = grft_json("fit", "--model", "eq13", "--data", SIDEWALL, "--base", "fits/glass-3mm-lp.toml",
                  "--starts", 3, "--out", out)
    r = grft.fit(model="eq13", data=path(SIDEWALL), base=path("fits", "glass-3mm-lp.toml"), starts=3)
    check_fit(r, j)
    assert r.from_base == j["from_base"]
    written = grft.ParameterSet.load(str(out))
    s = r.parameter_set
    assert isinstance(s, grft.ParameterSet)
    assert s.parameters == written.parameters
    assert s.covariance_parameters == written.covariance_parameters
    assert s.covariance.tolist() == written.covariance.tolist()
    assert (s.body_length_m, s.body_height_m) == (written.body_length_m, written.body_height_m)
    assert s.name == "glass-3mm-lp-sidewall-noise5pct-seed1"
    # The residuals are the fit's, per angle.
    assert r.psi_deg.shape == r.residuals_perp_N.shape == r.residuals_par_N.shape == (j["points"],)


def test_arrays_dicts_and_frames_give_the_same_fit_as_the_file():
    t = grft.read_drag_table(path(SIDEWALL))
    assert set(t) >= {"psi_deg", "F_perp_N", "F_par_N", "F_perp_std_N", "F_par_std_N", "metadata", "source"}
    assert t["metadata"]["rod_width_m"] == "0.016"
    base = grft.ParameterSet.load(path("fits", "glass-3mm-lp.toml"))
    ref = grft.fit(data=path(SIDEWALL), base=base, starts=3)
    a = grft.fit(psi_deg=t["psi_deg"], F_perp_N=t["F_perp_N"], F_par_N=t["F_par_N"],
                 F_perp_std_N=t["F_perp_std_N"], F_par_std_N=list(t["F_par_std_N"]), metadata=t["metadata"],
                 base=base, starts=3)
    b = grft.fit(data=t, base=base, starts=3)
    frame = FakeFrame({k: v for k, v in t.items() if isinstance(v, np.ndarray)}, t["metadata"])
    c = grft.fit(data=frame, base=base, starts=3)
    for x in (a, b, c):
        assert x.parameters == ref.parameters
        assert x.covariance.tolist() == ref.covariance.tolist()
        assert x.data is None and x.data_hash.startswith("fnv1a64:")
        assert x.parameter_set.parameters == ref.parameter_set.parameters
    assert a.data_hash == b.data_hash == c.data_hash


class FakeFrame:
    """The part of a pandas DataFrame grft.fit uses: columns, [] and attrs."""

    def __init__(self, cols, attrs):
        self._cols = cols
        self.columns = list(cols)
        self.attrs = dict(attrs)

    def __getitem__(self, k):
        return self._cols[k]


@pytest.mark.parametrize("args,kw", [
    (["--model", "eq11", "--data", EQ11, "--starts", 3, "--loss", "huber"],
     dict(model="eq11", data=EQ11, starts=3, loss="huber")),
    (["--model", "eq10", "--data", EQ10, "--starts", 2, "--covariance-scaling", "residual"],
     dict(model="eq10", data=EQ10, starts=2, covariance_scaling="residual")),
    (["--model", "eq13", "--part", "endcap", "--data", ENDCAP, "--base", "fits/plastic-6mm.toml"],
     dict(model="eq13", part="endcap", data=ENDCAP, base="fits/plastic-6mm.toml")),
])
def test_other_models_match_the_command(args, kw):
    j = grft_json("fit", *args)
    kw = dict(kw, data=path(kw["data"]))
    if "base" in kw:
        kw["base"] = path(kw["base"])
    r = grft.fit(**kw)
    check_fit(r, j)
    if kw["model"] != "eq13":
        assert isinstance(r.parameter_set, grft.ParameterSet)  # eq10/eq11 sets need no base


def test_eq13_without_base_has_no_parameter_set():
    r = grft.fit(data=path(SIDEWALL), starts=2)
    assert r.parameter_set is None and r.status == "CONVERGED"


def test_bad_arrays_raise_errors_naming_the_argument():
    t = grft.read_drag_table(path(SIDEWALL))
    good = dict(psi_deg=t["psi_deg"], F_perp_N=t["F_perp_N"], F_par_N=t["F_par_N"])
    with pytest.raises(grft.Error, match=r"psi_deg must be a 1-D array, got shape \(2, 5\)"):
        grft.fit(**dict(good, psi_deg=np.zeros((2, 5))))
    with pytest.raises(grft.Error, match="F_perp_N must hold real numbers, got dtype <U"):
        grft.fit(**dict(good, F_perp_N=np.array(["a"] * len(t["psi_deg"]))))
    with pytest.raises(grft.Error, match="F_par_N must hold real numbers"):
        grft.fit(**dict(good, F_par_N=[1.0, "x"] + [0.0] * (len(t["psi_deg"]) - 2)))
    with pytest.raises(grft.Error, match="F_par_N has 3 values but psi_deg has"):
        grft.fit(**dict(good, F_par_N=t["F_par_N"][:3]))
    bad = t["F_perp_N"].copy()
    bad[2] = np.nan
    with pytest.raises(grft.Error, match=r"F_perp_N\[2\] = nan: every value must be finite"):
        grft.fit(**dict(good, F_perp_N=bad))
    with pytest.raises(grft.Error, match="psi_deg"):
        grft.fit(**dict(good, psi_deg=t["psi_deg"] + 100))  # outside [0, 90]: the library's check
    with pytest.raises(grft.Error, match="F_par_std_N' is missing"):
        grft.fit(**dict(good, F_perp_std_N=t["F_perp_std_N"]))
    with pytest.raises(grft.Error, match="not both"):
        grft.fit(data=t, psi_deg=t["psi_deg"])
    with pytest.raises(grft.Error, match="unknown column 'psi'"):
        grft.fit(data={"psi": t["psi_deg"]})


def test_unknown_and_mistyped_keywords():
    with pytest.raises(TypeError, match=r"fit\(\) got an unexpected keyword argument 'strats'; did you mean 'starts'\?"):
        grft.fit(data=path(SIDEWALL), strats=3)
    with pytest.raises(TypeError, match="'data_path'"):
        grft.fit(data_path=path(SIDEWALL))
    with pytest.raises(grft.Error, match="starts must be an integer"):
        grft.fit(data=path(SIDEWALL), starts=2.5)
    with pytest.raises(grft.Error, match="loss"):
        grft.fit(data=path(SIDEWALL), loss="hubber")
    with pytest.raises(grft.Error, match="--base is only used with --model eq13"):
        grft.fit(model="eq11", data=path(EQ11), base=path("fits", "glass-3mm-lp.toml"))


def command_error(*args):
    out = subprocess.run([EXE, *map(str, args)], cwd=ROOT, capture_output=True, text=True)
    assert out.returncode != 0
    return out.stderr.strip().removeprefix("grft: error: ")


def test_refusals_carry_the_commands_message(tmp_path):
    t = grft.read_drag_table(path(SIDEWALL))
    few = {k: t[k][:3] for k in ("psi_deg", "F_perp_N", "F_par_N", "F_perp_std_N", "F_par_std_N")}
    f = tmp_path / "few.csv"
    grft.write_drag_table(str(f), metadata=t["metadata"], **few)
    msg = command_error("fit", "--model", "eq13", "--data", f, "--json")
    assert msg.startswith("fit refused (")
    with pytest.raises(grft.Error) as e:
        grft.fit(data=str(f))
    assert str(e.value) == msg


def test_write_drag_table_round_trips(tmp_path):
    t = grft.read_drag_table(path(SIDEWALL))
    out = tmp_path / "copy.csv"
    grft.write_drag_table(out, data=t)
    back = grft.read_drag_table(out)
    for k in ("psi_deg", "F_perp_N", "F_par_N", "F_perp_std_N", "F_par_std_N"):
        assert back[k].tolist() == t[k].tolist()
    assert back["metadata"] == t["metadata"]
    with pytest.raises(grft.Error, match="duplicate angle"):
        grft.write_drag_table(tmp_path / "dup.csv", psi_deg=[10, 10, 20], F_perp_N=[1, 2, 3], F_par_N=[1, 2, 3])
    assert not (tmp_path / "dup.csv").exists()


def test_signature_and_help_show_the_declared_keywords():
    sig = inspect.signature(grft.fit)
    assert sig.parameters["model"].default == "eq13"
    assert sig.parameters["starts"].default == 4
    assert sig.parameters["loss"].default == "none"
    assert sig.parameters["F_perp_std_N"].default is None
    assert sig.parameters["speed_m_s"].default is None
    assert "starts: number of starts" in grft.fit.__doc__
    assert "loss: robust loss (none | huber | cauchy | soft_l1)" in grft.fit.__doc__
    p = inspect.signature(grft.propagate).parameters
    assert list(p)[0] == "set" and p["amplitude_ratio"].default == 0.2 and p["uncertainty_mc"].default == 0


def test_propagate_matches_predict_uncertainty(tmp_path):
    out = tmp_path / "lp.toml"
    grft_json("fit", "--model", "eq13", "--data", SIDEWALL, "--base", "fits/glass-3mm-lp.toml", "--starts", 3,
              "--out", out)
    j = grft_json("predict", "--law", out, "--amplitude-ratio", 0.2, "--uncertainty", "--uncertainty-mc", 50,
                  "--seed", 3)
    r = grft.propagate(str(out), amplitude_ratio=0.2, uncertainty_mc=50, seed=3)
    for k in ("wave_efficiency", "speed_per_cycle", "wave_efficiency_stderr", "speed_per_cycle_stderr",
              "wave_efficiency_mc_mean", "wave_efficiency_mc_stddev"):
        assert same(r[k], j[k]), k
    for k in ("uncertainty_method", "uncertainty_status", "uncertainty_message", "uncertainty_parameters",
              "mc_samples", "mc_failed"):
        assert r[k] == j[k], k
    # The set grft.fit returns carries the same covariance: the same numbers.
    s = grft.fit(data=path(SIDEWALL), base=path("fits", "glass-3mm-lp.toml"), starts=3).parameter_set
    again = grft.propagate(s, amplitude_ratio=0.2)
    assert again.wave_efficiency_stderr == r.wave_efficiency_stderr
    assert "mc_samples" not in again.keys()
    j2 = grft_json("predict", "--law", out, "--amplitude-ratio", 0.35, "--periods", 1.5, "--body-length-m", 0.1,
                   "--uncertainty")
    r2 = grft.propagate(s, amplitude_ratio=0.35, periods=1.5, body_length_m=0.1)
    assert same(r2.wave_efficiency_stderr, j2["wave_efficiency_stderr"])
    assert same(r2.wave_efficiency, j2["wave_efficiency"])


def test_propagate_errors():
    msg = command_error("predict", "--law", "fits/glass-3mm-lp.toml", "--uncertainty", "--json")
    with pytest.raises(grft.Error) as e:
        grft.propagate("fits/glass-3mm-lp.toml")
    assert "--uncertainty: " + str(e.value) == msg
    with pytest.raises(TypeError, match="did you mean 'amplitude_ratio'"):
        grft.propagate("fits/glass-3mm-lp.toml", amplitude_ration=0.2)
    with pytest.raises(grft.Error, match="amplitude_ratio"):
        grft.propagate("fits/glass-3mm-lp.toml", amplitude_ratio=11)
    with pytest.raises(grft.Error, match="uncertainty_mc"):
        grft.propagate("fits/glass-3mm-lp.toml", uncertainty_mc=-1)


def test_a_long_fit_releases_the_gil():
    # While a fit with many starts runs in a thread, this thread keeps
    # running: no gap between its iterations near the fit's duration.
    t0 = time.perf_counter()
    grft.fit(data=path(SIDEWALL), starts=200)
    one = time.perf_counter() - t0
    starts = max(200, int(200 * 0.8 / max(one, 1e-3)))  # about 0.8 s of fitting
    done = threading.Event()
    result = {}

    def work():
        result["r"] = grft.fit(data=path(SIDEWALL), starts=starts)
        done.set()

    th = threading.Thread(target=work)
    gaps, last = [], time.perf_counter()
    start = last
    th.start()
    while not done.is_set():
        now = time.perf_counter()
        gaps.append(now - last)
        last = now
    th.join()
    duration = time.perf_counter() - start
    assert result["r"].starts == starts
    assert duration > 0.2
    assert max(gaps) < 0.5 * duration, (max(gaps), duration)


def test_repeated_angles_follow_the_option_as_the_command_does(tmp_path):
    import numpy as np
    t = grft.read_drag_table(path("data", "synthetic", "glass-3mm-lp-sidewall-noise5pct-seed1.csv"))
    cols = t["columns"] if "columns" in t.keys() else t
    psi = np.concatenate([np.asarray(cols["psi_deg"]), np.asarray(cols["psi_deg"])[:3]])
    fp = np.concatenate([np.asarray(cols["F_perp_N"]), 1.02 * np.asarray(cols["F_perp_N"])[:3]])
    fa = np.concatenate([np.asarray(cols["F_par_N"]), 0.98 * np.asarray(cols["F_par_N"])[:3]])
    base = grft.ParameterSet.load(path("fits", "glass-3mm-lp.toml"))
    with pytest.raises(grft.Error, match="repeat"):
        grft.fit(model="eq13", psi_deg=psi, F_perp_N=fp, F_par_N=fa, base=base, repeated_angles="refuse")
    kept = grft.fit(model="eq13", psi_deg=psi, F_perp_N=fp, F_par_N=fa, base=base, repeated_angles="keep")
    avg = grft.fit(model="eq13", psi_deg=psi, F_perp_N=fp, F_par_N=fa, base=base, repeated_angles="average")
    assert kept.rows_merged == 0 and avg.rows_merged == 6
    f = tmp_path / "rep.csv"
    grft.write_table(str(f), {"psi_deg": psi, "F_perp_N": fp, "F_par_N": fa})
    j = grft_json("fit", "--model", "eq13", "--data", str(f), "--base", path("fits", "glass-3mm-lp.toml"),
                  "--repeated-angles", "average")
    for p in j["parameters"]:
        assert avg.parameters[p["name"]] == p["value"], p["name"]
