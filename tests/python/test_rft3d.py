"""grft.rft3d_force and grft.rft3d_fit against `grft rft3d force|fit --json`:
the same library calls (rft3d/setup.hpp), so the same bits."""
import inspect
import math

import numpy as np
import pytest

import grft
from conftest import grft_json, path

MAP = "data/dem/plastic-6mm-plate-intrusion.csv"


def vec(s):
    return [float(x) for x in s.split(",")]


@pytest.mark.parametrize("args,kw", [
    (["--body", "plate", "--length-m", 0.05, "--width-m", 0.05, "--thickness-m", 0.005, "--position-m", "0,0,-0.03",
      "--velocity-m-s", "0,0,-0.1"],
     dict(body="plate", length_m=0.05, width_m=0.05, thickness_m=0.005, position_m=(0, 0, -0.03),
          velocity_m_s=(0, 0, -0.1))),
    (["--body", "cylinder", "--radius-m", 0.01, "--length-m", 0.1, "--medium", "fits/plastic-6mm-dem-rft3d-order12.toml",
      "--position-m", "0,0,-0.04", "--velocity-m-s", "0.1,0,0"],
     dict(body="cylinder", radius_m=0.01, length_m=0.1, medium="fits/plastic-6mm-dem-rft3d-order12.toml",
          position_m=[0, 0, -0.04], velocity_m_s=np.array([0.1, 0, 0]))),
    (["--body", "box", "--length-m", 0.03, "--width-m", 0.02, "--height-m", 0.01, "--zeta-N-m3", 3e5, "--position-m",
      "0,0,-0.05", "--orientation-deg", "0,0,30", "--velocity-m-s", "0.1,0,-0.05"],
     dict(body="box", length_m=0.03, width_m=0.02, height_m=0.01, zeta_N_m3=3e5, position_m=(0, 0, -0.05),
          orientation_deg=(0, 0, 30), velocity_m_s=(0.1, 0, -0.05))),
    (["--body", "c-leg", "--radius-m", 0.03, "--width-m", 0.01, "--thickness-m", 0.004, "--velocity-m-s", "0.05,0,-0.1",
      "--angular-velocity-rad-s", "0,2,0", "--out-of-plane", "ignore", "--surface-z-m", 0.01,
      "--element-size-m", 0.003],
     dict(body="c-leg", radius_m=0.03, width_m=0.01, thickness_m=0.004, velocity_m_s=(0.05, 0, -0.1),
          angular_velocity_rad_s=(0, 2, 0), out_of_plane="ignore", surface_z_m=0.01, element_size_m=0.003)),
])
def test_force_matches_the_command(args, kw):
    j = grft_json("rft3d", "force", *args)
    r = grft.rft3d_force(**kw)
    assert r.force_N.tolist() == j["force_N"] and r.torque_N_m.tolist() == j["torque_N_m"]
    for k in ("active_elements", "active_area_m2", "submerged_area_m2"):
        assert r[k] == j[k], k
    assert r.body == j["body"] and r.medium == j["medium"]
    assert r.pose["position_m"].tolist() == j["pose"]["position_m"]
    assert r.pose["orientation_deg"].tolist() == vec(j["pose"]["orientation_deg"])
    assert r.twist["velocity_m_s"].tolist() == j["twist"]["velocity_m_s"]


def test_force_elements_sum_to_the_total():
    r = grft.rft3d_force(body="sphere", radius_m=0.02, velocity_m_s=(0.1, 0, -0.1), keep_elements=True)
    e = r.elements
    n = r.body["elements"]
    assert e["center_m"].shape == (n, 3) and e["active"].shape == (n,)
    assert e["active"].sum() == r.active_elements
    np.testing.assert_allclose(e["force_N"].sum(axis=0), r.force_N, rtol=1e-12, atol=1e-15)


def test_force_errors_name_the_argument():
    plate = dict(body="plate", length_m=0.05, width_m=0.05, thickness_m=0.005)
    with pytest.raises(grft.Error, match="velocity_m_s .* is required"):
        grft.rft3d_force(**plate)
    with pytest.raises(grft.Error, match=r"position_m must be three numbers \(x, y, z\), got 2"):
        grft.rft3d_force(**plate, position_m=(0, 0), velocity_m_s=(0, 0, -1))
    with pytest.raises(grft.Error, match=r"velocity_m_s\[2\] = nan"):
        grft.rft3d_force(**plate, velocity_m_s=(0, 0, math.nan))
    with pytest.raises(grft.Error, match="velocity_m_s must hold real numbers"):
        grft.rft3d_force(**plate, velocity_m_s=("a", "b", "c"))
    with pytest.raises(grft.Error, match="--thickness-m is required for a plate"):
        grft.rft3d_force(body="plate", length_m=0.05, width_m=0.05, velocity_m_s=(0, 0, -1))
    with pytest.raises(grft.Error, match="entirely above the free surface"):
        grft.rft3d_force(**plate, position_m=(0, 0, 1), velocity_m_s=(0, 0, -1))
    with pytest.raises(grft.Error, match="length_m"):
        grft.rft3d_force(**dict(plate, length_m=-1), velocity_m_s=(0, 0, -1))
    with pytest.raises(TypeError, match="did you mean 'velocity_m_s'"):
        grft.rft3d_force(**plate, velocity=(0, 0, -1))
    with pytest.raises(grft.Error, match="give at most one medium"):
        grft.rft3d_force(**plate, velocity_m_s=(0, 0, -1), zeta_N_m3=1e5, medium="fits/plastic-6mm-dem-rft3d.toml")


def read_map(p):
    meta, rows, header = {}, [], None
    with open(path(p)) as f:
        for line in f:
            line = line.strip()
            if line.startswith("#"):
                k, _, v = line[1:].partition(":")
                meta[k.strip()] = v.strip()
            elif header is None:
                header = line.split(",")
            elif line:
                rows.append([float(x) for x in line.split(",")])
    a = np.array(rows)
    return {c: a[:, i] for i, c in enumerate(header)}, meta


def check_fit(r, j):
    assert r.samples == j["samples"]
    for part in ("fit", "generic_scaled"):
        for k, v in j[part].items():
            assert r[part][k] == v, (part, k)
    assert r.dimensionless == j["dimensionless"]
    res = r.residuals
    assert res["beta_deg"].tolist() == [x["beta_deg"] for x in j["residuals"]]
    assert res["gamma_deg"].tolist() == [x["gamma_deg"] for x in j["residuals"]]
    assert res["residual_x_N_m3"].tolist() == [x["residual_x_N_m3"] for x in j["residuals"]]
    assert res["residual_z_N_m3"].tolist() == [x["residual_z_N_m3"] for x in j["residuals"]]


@pytest.mark.parametrize("args,kw", [
    (["--covariance-scaling", "residual"], dict(covariance_scaling="residual")),
    (["--order-gamma", 2], dict(order_gamma=2)),
    (["--form", "generic-scaled"], dict(form="generic-scaled")),
])
def test_fit_matches_the_command(tmp_path, args, kw):
    out = tmp_path / "set.toml"
    j = grft_json("rft3d", "fit", "--table", MAP, *args, "--out", out)
    r = grft.rft3d_fit(table=MAP, out=tmp_path / "py.toml", **kw)
    check_fit(r, j)
    assert r.set_name == "plastic-6mm-plate-intrusion-rft3d"
    # The written sets differ only in the command that made them.
    strip = lambda t: [x for x in t.splitlines() if not x.startswith("fit_command")]  # noqa: E731
    assert strip(r.set_toml) == strip(out.read_text())
    assert (tmp_path / "py.toml").read_text() == r.set_toml


def test_fit_from_arrays_matches_the_file():
    cols, meta = read_map(MAP)
    ref = grft.rft3d_fit(table=MAP)
    r = grft.rft3d_fit(table=dict(cols, metadata=meta), name="mine")
    assert r.fit["parameters_N_m3"] == ref.fit["parameters_N_m3"]
    assert r.fit["covariance"].tolist() == ref.fit["covariance"].tolist()
    assert r.set_name == "mine" and r.table is None
    assert "table_medium" in r.set_toml  # the metadata reaches the provenance


def test_fit_errors():
    cols, _ = read_map(MAP)
    with pytest.raises(grft.Error, match="table is required"):
        grft.rft3d_fit()
    with pytest.raises(TypeError, match="did you mean 'order_gamma'"):
        grft.rft3d_fit(table=MAP, order_gama=2)
    with pytest.raises(grft.Error, match="order_beta"):
        grft.rft3d_fit(table=MAP, order_beta=9)
    bad = dict(cols)
    bad["alpha_x_N_m3"] = cols["alpha_x_N_m3"][:-1]
    with pytest.raises(grft.Error, match="alpha_x_N_m3 has .* values but beta_deg has"):
        grft.rft3d_fit(table=bad)
    with pytest.raises(grft.Error, match="beta_deg"):  # the library names the missing column
        grft.rft3d_fit(table={"alpha": [1.0]})


def test_signatures():
    p = inspect.signature(grft.rft3d_force).parameters
    assert p["position_m"].default == (0.0, 0.0, -0.05)
    assert p["out_of_plane"].default == "scale" and p["radius_m"].default is None
    assert "out_of_plane" in grft.rft3d_force.__doc__
    q = inspect.signature(grft.rft3d_fit).parameters
    assert q["form"].default == "series" and q["order_beta"].default == 1


def check_trajectory(r, j, csv_path):
    for k in ("motion", "steps"):
        assert r[k] == j[k], k
    for part in ("mean", "first", "last"):
        for k, v in j[part].items():
            got = r[part][k]
            assert (got.tolist() if isinstance(got, np.ndarray) else got) == v, (part, k)
    assert r.body == j["body"] and r.medium == j["medium"]
    cols, _ = read_map(csv_path)
    assert r.time_s.tolist() == cols["time_s"].tolist()
    assert r.angle_deg.tolist() == cols["angle_deg"].tolist()
    assert r.position_m.tolist() == np.column_stack([cols["x_m"], cols["y_m"], cols["z_m"]]).tolist()
    assert r.force_N.tolist() == np.column_stack([cols["F_x_N"], cols["F_y_N"], cols["F_z_N"]]).tolist()
    assert r.torque_N_m.tolist() == np.column_stack([cols["T_x_N_m"], cols["T_y_N_m"], cols["T_z_N_m"]]).tolist()
    assert r.active_elements.tolist() == cols["active_elements"].tolist()


WHEEL = dict(body="wheel", radius_m=0.05, width_m=0.03, grousers=6, grouser_height_m=0.005, grouser_thickness_m=0.002)
WHEEL_ARGS = ["--body", "wheel", "--radius-m", 0.05, "--width-m", 0.03, "--grousers", 6, "--grouser-height-m", 0.005,
              "--grouser-thickness-m", 0.002]


@pytest.mark.parametrize("args,kw", [
    (["--sinkage-m", 0.01, "--slip", 0.2, "--steps", 36], dict(sinkage_m=0.01, slip=0.2, steps=36)),
    (["--load-N", 5, "--slip", 0.3, "--steps", 24, "--phases", 8], dict(load_N=5, slip=0.3, steps=24, phases=8)),
])
def test_wheel_matches_the_command(tmp_path, args, kw):
    csv = tmp_path / "w.csv"
    j = grft_json("rft3d", "wheel", *WHEEL_ARGS, *args, "--csv", csv)
    r = grft.rft3d_wheel(**WHEEL, **kw)
    check_trajectory(r, j, csv)
    for k in ("slip", "angular_speed_rad_s", "forward_speed_m_s", "axle_z_m", "sinkage_m", "drawbar_pull_N",
              "driving_torque_N_m"):
        assert r[k] == j[k], k
    if "load_N" in kw:
        assert r.sinkage_converged == j["sinkage_converged"] and r.load_N == j["load_N"]


def test_leg_and_intrude_match_the_command(tmp_path):
    csv = tmp_path / "l.csv"
    j = grft_json("rft3d", "leg", "--body", "c-leg", "--radius-m", 0.03, "--width-m", 0.01, "--thickness-m", 0.004,
                  "--hip-m", "0,0,0.01", "--steps", 19, "--start-deg", 10, "--sweep-deg", 150, "--csv", csv)
    r = grft.rft3d_leg(body="c-leg", radius_m=0.03, width_m=0.01, thickness_m=0.004, hip_m=(0, 0, 0.01), steps=19,
                       start_deg=10, sweep_deg=150)
    check_trajectory(r, j, csv)
    csv2 = tmp_path / "i.csv"
    plate = dict(body="plate", length_m=0.04, width_m=0.04, thickness_m=0.004)
    j = grft_json("rft3d", "intrude", "--body", "plate", "--length-m", 0.04, "--width-m", 0.04, "--thickness-m", 0.004,
                  "--start-m", "0,0,-0.01", "--gamma-deg", 60, "--distance-m", 0.03, "--steps", 11, "--csv", csv2)
    r = grft.rft3d_intrude(**plate, start_m=(0, 0, -0.01), gamma_deg=60, distance_m=0.03, steps=11)
    check_trajectory(r, j, csv2)
    csv3 = tmp_path / "d.csv"
    j = grft_json("rft3d", "intrude", "--body", "plate", "--length-m", 0.04, "--width-m", 0.04, "--thickness-m", 0.004,
                  "--orientation-deg", "0,20,0", "--direction", "1,0,-2", "--distance-m", 0.03, "--steps", 5,
                  "--csv", csv3)
    r = grft.rft3d_intrude(**plate, orientation_deg=(0, 20, 0), direction=(1, 0, -2), distance_m=0.03, steps=5)
    check_trajectory(r, j, csv3)


def test_sink_matches_the_command():
    j = grft_json("rft3d", "sink", "--body", "sphere", "--radius-m", 0.02, "--load-N", 5)
    r = grft.rft3d_sink(body="sphere", radius_m=0.02, load_N=5)
    for k in ("load_N", "sinkage_m", "reference_z_m", "converged", "evaluations", "active_elements",
              "active_area_m2", "submerged_area_m2"):
        assert r[k] == j[k], k
    assert r.force_N.tolist() == j["force_N"] and r.body == j["body"] and r.medium == j["medium"]


def test_trajectory_errors():
    with pytest.raises(grft.Error, match="--radius-m is required"):
        grft.rft3d_wheel(body="wheel", width_m=0.03, sinkage_m=0.01)
    with pytest.raises(grft.Error, match="give exactly one of --sinkage-m"):
        grft.rft3d_wheel(**WHEEL, sinkage_m=0.01, load_N=5)
    with pytest.raises(TypeError, match="axle_z_m"):
        grft.rft3d_wheel(**WHEEL, sinkage_m=0.01, axle_z_m=0.1)
    with pytest.raises(TypeError, match="keep_elements"):
        grft.rft3d_leg(body="c-leg", radius_m=0.03, width_m=0.01, thickness_m=0.004, keep_elements=True)
    with pytest.raises(grft.Error, match="distance_m is required"):
        grft.rft3d_intrude(body="sphere", radius_m=0.01, gamma_deg=90)
    with pytest.raises(grft.Error, match="exactly one of gamma_deg"):
        grft.rft3d_intrude(body="sphere", radius_m=0.01, distance_m=0.01)
    with pytest.raises(grft.Error, match="must not be zero"):
        grft.rft3d_intrude(body="sphere", radius_m=0.01, distance_m=0.01, direction=(0, 0, 0))
    with pytest.raises(grft.Error, match="above the free surface"):
        grft.rft3d_intrude(body="sphere", radius_m=0.01, distance_m=0.01, gamma_deg=-90, start_m=(0, 0, 1))
    with pytest.raises(TypeError, match="did you mean 'sweep_deg'"):
        grft.rft3d_leg(body="c-leg", radius_m=0.03, width_m=0.01, thickness_m=0.004, swep_deg=90)
    with pytest.raises(grft.Error, match="load_N is required"):
        grft.rft3d_sink(body="sphere", radius_m=0.02)
    p = inspect.signature(grft.rft3d_wheel).parameters
    assert p["steps"].default == 360 and p["phases"].default == 16 and "axle_z_m" not in p
    assert inspect.signature(grft.rft3d_leg).parameters["steps"].default == 181
    assert inspect.signature(grft.rft3d_intrude).parameters["steps"].default == 101
