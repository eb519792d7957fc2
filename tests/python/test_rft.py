"""grft.predict, grft.sweep and grft.swim against the command's --json
output on the same inputs: the same library calls, so the same bits."""
import os
import subprocess
import threading
import time
import warnings

import numpy as np
import pytest

import grft
from conftest import grft_json, path

LP = path("fits", "glass-3mm-lp.toml")
CP = path("fits", "glass-3mm-cp.toml")

PREDICT_CASES = [
    dict(amplitude_ratio=0.3),
    dict(amplitude_ratio=0.2, head="flat"),
    dict(amplitude_ratio=0.25, periods=1.5, head="flat-constant", head_scale=0.7),
    dict(amplitude_ratio=0.2, kinematics="inextensible", body_length_m=0.1),
    dict(amplitude_ratio=0.25, head="flat", thrust_scale=0.5, thrust_scale_mode="normal"),
]


def flags(kw):
    out = []
    for k, v in kw.items():
        out += ["--" + k.replace("_", "-"), str(v)]
    return out


@pytest.mark.parametrize("kw", PREDICT_CASES)
def test_predict_matches_the_command_bitwise(kw):
    j = grft_json("predict", "--law", LP, *flags(kw))
    r = grft.predict(LP, **kw)
    for key in ("wave_efficiency", "speed_per_cycle", "wavelength_over_length", "thrust_N", "body_drag_N",
                "head_force_N", "net_force_N", "iterations", "body_length_m", "body_height_m"):
        assert r[key] == j[key], key
    assert r.status == j["status"]
    assert r.options["head"] == j["options"]["head"]


def test_cylinder_head_readings_match_the_command_bitwise():
    # issue 19: the whole Eq. 11 cylinder as the head, for the 0.3 mm sets
    glass = path("fits", "glass-0.3mm-cp.toml")
    for head in ("cylinder", "cylinder-constant"):
        j = grft_json("predict", "--law", glass, "--amplitude-ratio", "0.22", "--head", head)
        r = grft.predict(glass, amplitude_ratio=0.22, head=head)
        assert r.wave_efficiency == j["wave_efficiency"]
        assert r.head_force_N == j["head_force_N"]
    with pytest.raises(grft.Error, match="is the whole measured cylinder of Eq. 11"):
        grft.predict(LP, head="cylinder")
    with pytest.raises(grft.Error, match=r"segments = 8 \(robot\): the N - 1 = 7 driven actuators"):
        grft.swim(LP, body="robot", segments=8)


def test_predict_takes_a_parameter_set_object():
    s = grft.ParameterSet.load(LP)
    assert grft.predict(s, amplitude_ratio=0.3).wave_efficiency == grft.predict(LP, amplitude_ratio=0.3).wave_efficiency


def test_sweep_matches_the_command_bitwise():
    j = grft_json("sweep", "--law", CP, "--amplitude-ratio", "0.1:0.3:0.1")
    rows = j["points"]
    q = np.array([row["amplitude_ratio"] for row in rows])
    r = grft.sweep(CP, q)
    assert isinstance(r.wave_efficiency, np.ndarray) and r.wave_efficiency.shape == q.shape
    for i, row in enumerate(rows):
        assert r.wave_efficiency[i] == row["wave_efficiency"]
        assert r.speed_per_cycle[i] == row["speed_per_cycle"]


def test_sweep_equals_separate_predicts():
    q = np.linspace(0.05, 0.5, 10)
    s = grft.sweep(LP, q, head="flat")
    for i, x in enumerate(q):
        assert s.wave_efficiency[i] == grft.predict(LP, amplitude_ratio=float(x), head="flat").wave_efficiency


@pytest.mark.parametrize("kw", [
    dict(amplitude_ratio=0.2, steps_per_cycle=40),
    dict(amplitude_ratio=0.25, head="flat", recoil="none", steps_per_cycle=40),
    dict(body="robot", segments=7, steps_per_cycle=40, cycles=1),
    dict(body="robot", segments=13, head="block", steps_per_cycle=40, cycles=1),
])
def test_swim_matches_the_command_bitwise(kw):
    j = grft_json("swim", "--law", LP, *flags(kw))
    r = grft.swim(LP, **kw)
    for key in ("speed_per_cycle", "wave_efficiency", "yaw_amplitude_deg", "lateral_amplitude",
                "actuator_power_W", "cost_of_transport_J_per_m", "peak_joint_torque_Nm", "links"):
        assert r[key] == j[key], key
    assert list(r.joint_torque_rms_Nm) == [x["torque_rms_Nm"] for x in j["joints"]]
    # (the command's "points" holds the per-point rows; the module gives
    # them as arrays, point_position, point_power_W, lateral_rms)
    assert list(r.point_power_W) == [x["power_W"] for x in j["points"]]
    assert list(r.lateral_rms) == [x["lateral_rms"] for x in j["points"]]
    n = r.history["time_s"].shape[0]
    assert n == r.options["cycles"] * r.options["steps_per_cycle"]


def test_swim_warns_as_the_command_does():
    # docs/swim.md, "Physically impossible outputs": A/lambda = 2 on 60
    # elements is under-resolved (eta > 1); the command prints the same lines.
    kw = dict(amplitude_ratio=2.0, steps_per_cycle=40, cycles=1)
    j = grft_json("swim", "--law", LP, *flags(kw))
    r = grft.swim(LP, **kw)
    assert r.wave_efficiency > 1
    assert list(r.warnings) == j["warnings"]
    assert any("under-resolved" in w for w in r.warnings)
    assert list(grft.swim(LP, steps_per_cycle=40, cycles=1).warnings) == []


def test_a_read_set_in_millinewtons_warns_as_the_command_does(tmp_path):
    # issue 18: forces in mN under _N keys, at the depth the provenance
    # states, are about 1000x rho g z; grft.ParameterSet.load and every
    # law= path give the command's warning line as a UserWarning.
    text = open(LP, encoding="utf-8").read()
    for k in ("C_S_N = ", "C_F_N = ", "C_L_N = "):
        head, _, rest = text.partition(k)
        value, _, tail = rest.partition("\n")
        text = head + k + repr(float(value) * 1000) + "\n" + tail  # first (sidewall) row only
    prov = '[provenance]\ndepth_m = "0.05"\n'  # the set names its medium (glass)
    text = text.replace("[provenance]\n", prov) if "[provenance]\n" in text else text + "\n" + prov
    mn = tmp_path / "mn.toml"
    mn.write_text(text, encoding="utf-8")
    with pytest.warns(UserWarning, match="mN entered as N") as w:
        grft.ParameterSet.load(mn)
    proc = subprocess.run([os.environ["GRFT_EXE"], "predict", "--law", str(mn), "--amplitude-ratio", "0.2"],
                          capture_output=True, text=True, check=True)
    assert "grft: warning: " + str(w[0].message) in proc.stderr
    with pytest.warns(UserWarning, match="mN entered as N"):
        grft.predict(str(mn), amplitude_ratio=0.2)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # the shipped sets stay quiet
        for f in ("glass-3mm-lp", "glass-3mm-cp", "glass-0.3mm-lp", "glass-0.3mm-cp", "plastic-6mm"):
            grft.ParameterSet.load(path("fits", f + ".toml"))


def test_unknown_keywords_are_type_errors_with_a_suggestion():
    with pytest.raises(TypeError, match="unexpected keyword argument 'perods'; did you mean 'periods'"):
        grft.predict(LP, perods=1.0)
    with pytest.raises(TypeError, match="'stepz_per_cycle'"):
        grft.swim(LP, stepz_per_cycle=10)


@pytest.mark.parametrize("kw, match", [
    (dict(amplitude_ratio=float("nan")), "amplitude_ratio = nan is not finite"),
    (dict(amplitude_ratio=11.0), "amplitude_ratio = 11 is outside"),
    (dict(head="round"), "head = 'round': allowed: none \\| flat \\| flat-constant"),
    (dict(amplitude_ratio="0.2"), "amplitude_ratio must be a number"),
    (dict(head_scale=True), "head_scale must be a number"),
])
def test_bad_values_raise_grft_error_naming_the_argument(kw, match):
    with pytest.raises(grft.Error, match=match):
        grft.predict(LP, **kw)


@pytest.mark.parametrize("arg, match", [
    (np.array([[0.1, 0.2]]), "1-D"),
    (np.array(["a", "b"]), "dtype"),
    (np.array([0.1, np.nan]), r"amplitude_ratio\[1\] = nan"),
    (np.array([0.1, 20.0]), r"amplitude_ratio\[1\] = 20 is outside"),
])
def test_sweep_refuses_bad_arrays(arg, match):
    with pytest.raises(grft.Error, match=match):
        grft.sweep(LP, arg)


def test_signature_and_help_show_the_declared_defaults():
    import inspect
    sig = inspect.signature(grft.predict)
    assert sig.parameters["amplitude_ratio"].default == 0.2
    assert sig.parameters["head"].default == "none"
    assert "thrust_scale_mode" in grft.predict.__doc__
    assert inspect.signature(grft.swim).parameters["steps_per_cycle"].default == 100


def test_sweeps_release_the_gil_and_overlap():
    # While one thread is inside a long sweep, Python code keeps running on
    # this thread (the GIL is released), and a second sweep in a third
    # thread runs at the same time. Counted, not timed: with the GIL held
    # for the call, the counter could not move until the sweep returned.
    q = np.linspace(0.02, 0.6, 20000)  # ~0.15 s: longer than the 50 ms progress poll
    started, finished = threading.Event(), threading.Event()
    out = {}

    def run(name):
        out[name] = grft.sweep(LP, q, head="flat", progress=lambda d, t: started.set())
        finished.set()

    a = threading.Thread(target=run, args=("a",))
    a.start()
    assert started.wait(30)
    ticks = 0
    while not finished.is_set():
        ticks += 1
        if ticks == 1000:
            b = threading.Thread(target=run, args=("b",))
            b.start()
    a.join()
    if ticks >= 1000:
        b.join()
    assert ticks > 1000, ticks
    np.testing.assert_array_equal(out["a"].wave_efficiency, out["b"].wave_efficiency)


@pytest.mark.parametrize("kw, args", [
    (dict(vars="amplitude_ratio", bounds="amplitude_ratio=0.05:0.6"),
     ["--vars", "amplitude_ratio", "--bounds", "amplitude_ratio=0.05:0.6"]),
    (dict(vars="amplitude_ratio", head="flat", objective="efficiency", max_evaluations=40,
          local_max_evaluations=60),
     ["--vars", "amplitude_ratio", "--head", "flat", "--objective", "efficiency", "--max-evaluations", "40",
      "--local-max-evaluations", "60"]),
    (dict(vars="amplitude_ratio", model="time-resolved", max_evaluations=8, local_max_evaluations=8,
          steps_per_cycle=20, elements=20, global_="crs2", seed=3),
     ["--vars", "amplitude_ratio", "--model", "time-resolved", "--max-evaluations", "8",
      "--local-max-evaluations", "8", "--steps-per-cycle", "20", "--elements", "20", "--global", "crs2",
      "--seed", "3"]),
])
def test_optimize_matches_the_command_bitwise(kw, args):
    j = grft_json("optimize", "--law", LP, *args)
    r = grft.optimize(LP, **kw)
    assert r.variables == j["variables"]
    assert r.objective_value == j["objective_value"]
    assert r.evaluations == j["evaluations"]
    for k, v in j["metrics"].items():
        assert r.metrics[k] == v or (v is None and np.isnan(r.metrics[k])), k


def test_optimize_constraints_and_errors():
    r = grft.optimize(LP, vars="amplitude_ratio", model="time-resolved", max_evaluations=8, local_max_evaluations=8,
                      steps_per_cycle=20, elements=20, constraints={"max_lateral_excursion_m": 0.02})
    assert r.constraints[0]["name"] == "max_lateral_excursion_m" and r.constraints[0]["limit"] == 0.02
    with pytest.raises(grft.Error, match="vars = 'speed': allowed: amplitude_ratio"):
        grft.optimize(LP, vars="speed")
    with pytest.raises(grft.Error, match="constraint = 'max_speed': allowed"):
        grft.optimize(LP, constraints={"max_speed": 1})
    with pytest.raises(TypeError, match="did you mean 'objective'"):
        grft.optimize(LP, objectve="speed")
    with pytest.raises(TypeError, match="joint_amplitude_deg"):
        grft.optimize(LP, joint_amplitude_deg=30)


def test_regions_match_the_command_bitwise():
    j = grft_json("regions", "--law", LP, "--amplitude-ratio", "0.05:0.5:0.05")
    q = np.array([p["amplitude_ratio"] for p in j["points"]])
    r = grft.regions(LP, q)
    assert list(r.region) == [p["region"] for p in j["points"]]
    assert list(r.eta_printed) == [p["eta_printed"] for p in j["points"]]
    assert list(r.eta_best) == [p["eta_best"] for p in j["points"]]
    assert list(r.eta_numerical) == [p["eta_numerical"] for p in j["points"]]
    assert r.coefficients == j["coefficients"]
    with pytest.raises(grft.Error, match="boundary"):
        grft.regions(LP, q, boundary_12=0.3, boundary_23=0.2)


def test_sweep_reports_progress_and_stops_on_ctrl_c():
    seen = []
    q = np.linspace(0.02, 0.6, 50)
    grft.sweep(LP, q, progress=lambda done, total: seen.append((done, total)))
    assert seen and seen[-1] == (50.0, 50.0)

    def interrupt(done, total):
        raise KeyboardInterrupt
    with pytest.raises(KeyboardInterrupt):
        grft.sweep(LP, np.linspace(0.02, 0.6, 20000), progress=interrupt)


def test_optimize_reports_progress_and_stops_on_ctrl_c():
    import os
    import signal
    seen = []
    r = grft.optimize(LP, vars="amplitude_ratio", progress=lambda d, t: seen.append(d))
    assert seen and seen[-1] == r.evaluations
    timer = threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        grft.optimize(LP, vars="amplitude_ratio", model="time-resolved", max_evaluations=100000,
                      local_max_evaluations=100000, steps_per_cycle=100, elements=60)
    timer.join()


def test_parameter_set_takes_paths(tmp_path):
    import pathlib
    s = grft.ParameterSet.load(pathlib.Path(LP))
    s.save(tmp_path / "copy.toml")
    assert grft.ParameterSet.load(tmp_path / "copy.toml").parameters == s.parameters
