"""grft.lift and grft.wedge_sweep against `grft lift --json`: the same
library calls (lift/law_setup.hpp, IntegrateShape), so the same bits."""
import inspect
import math

import numpy as np
import pytest

import grft
from conftest import grft_json, path

PLATE = "data/plate/wedge-model-default.csv"
KEYS = ("drag_N", "lift_N", "force_x_N", "force_z_N", "abs_error_N", "leading_length_m", "alpha_min_deg",
        "alpha_max_deg", "evaluations", "status", "shape", "depth_m", "length_m", "depth_correction", "quadrature",
        "law_description")


def check(r, j):
    for k in KEYS:
        assert r[k] == j[k], k
    assert r.law == j["law"]
    assert (r.size_m is None and j["size_m"] is None) or r.size_m == j["size_m"]


@pytest.mark.parametrize("args,kw", [
    (["--model", "wedge", "--shape", "cylinder", "--size-m", 0.0254, "--depth-m", 0.04, "--length-m", 0.1],
     dict(model="wedge", shape="cylinder", size_m=0.0254, depth_m=0.04, length_m=0.1)),
    (["--model", "wedge", "--shape", "square", "--size-m", 0.0254, "--depth-m", 0.05],
     dict(shape="square", size_m=0.0254, depth_m=0.05)),
    (["--model", "li2013", "--shape", "half-cylinder-flat-down", "--size-m", 0.0254, "--depth-m", 0.05,
      "--li-zeta-N-m3", 3e5],
     dict(model="li2013", shape="half-cylinder-flat-down", size_m=0.0254, depth_m=0.05, li_zeta_N_m3=3e5)),
    (["--stress", PLATE, "--shape", "cylinder", "--size-m", 0.0254, "--depth-m", 0.04, "--quadrature",
      "gauss-legendre"],
     dict(stress=PLATE, shape="cylinder", size_m=0.0254, depth_m=0.04, quadrature="gauss-legendre")),
    (["--model", "wedge", "--shape", "wedge:60", "--size-m", 0.0254, "--depth-m", 0.05, "--wedge-alpha-vp-deg", 93,
      "--no-depth-correction"],
     dict(shape="wedge:60", size_m=0.0254, depth_m=0.05, wedge_alpha_vp_deg=93, depth_correction=False)),
    (["--model", "wedge", "--fit-wedge", PLATE, "--shape", "cylinder", "--size-m", 0.03, "--depth-m", 0.06],
     dict(model="wedge", fit_wedge=PLATE, shape="cylinder", size_m=0.03, depth_m=0.06)),
])
def test_lift_matches_the_command(args, kw):
    j = grft_json("lift", *args)
    for k in ("stress", "fit_wedge"):
        if k in kw:
            kw[k] = PLATE  # relative: the tests run in the repository root, as the command
    r = grft.lift(**kw)
    check(r, j)


def read_plate(p):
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


def test_stress_arrays_give_the_path_s_numbers():
    cols, meta = read_plate(PLATE)
    ref = grft.lift(stress=PLATE, shape="square", size_m=0.02, depth_m=0.05)
    arrays = {k: cols[k] for k in ("alpha_deg", "sigma_Pa", "tau_Pa")}
    r = grft.lift(stress=dict(arrays, metadata={"depth_m": float(meta["depth_m"])}), shape="square", size_m=0.02,
                  depth_m=0.05)
    assert (r.drag_N, r.lift_N) == (ref.drag_N, ref.lift_N)
    assert r.law["file"] == "<stress arrays>"
    # Without depth metadata the table is taken at the intruder's depth, as the command does.
    r2 = grft.lift(stress=arrays, shape="square", size_m=0.02, depth_m=0.05)
    assert r2.law["reference_depth_source"].startswith("--depth-m")
    r3 = grft.lift(stress=arrays, table_depth_m=float(meta["depth_m"]), shape="square", size_m=0.02, depth_m=0.05)
    assert r3.drag_N == ref.drag_N


def test_polygon_vertices_match_a_polygon_file(tmp_path):
    v = np.array([[0.01, -0.01], [0.0, 0.012], [-0.012, 0.0], [-0.005, -0.01]])
    f = tmp_path / "poly.csv"
    f.write_text("x_m,z_m\n" + "".join(f"{x!r},{z!r}\n" for x, z in v))
    j = grft_json("lift", "--model", "wedge", "--shape", f"polygon:{f}", "--depth-m", 0.05)
    r = grft.lift(shape=v, depth_m=0.05)
    assert (r.drag_N, r.lift_N, r.evaluations) == (j["drag_N"], j["lift_N"], j["evaluations"])
    with pytest.raises(grft.Error, match="size_m does not apply"):
        grft.lift(shape=v, size_m=0.01, depth_m=0.05)
    with pytest.raises(grft.Error, match=r"\(n, 2\) array"):
        grft.lift(shape=np.zeros((4, 3)), depth_m=0.05)


def test_wedge_sweep_matches_the_command():
    j = grft_json("lift", "--model", "wedge", "--sweep-wedge", "30:150:30", "--size-m", 0.0254, "--depth-m", 0.05)
    r = grft.wedge_sweep(np.arange(30, 151, 30), size_m=0.0254, depth_m=0.05)
    assert r.alpha_deg.tolist() == [p["alpha_deg"] for p in j["points"]]
    assert r.drag_N.tolist() == [p["drag_N"] for p in j["points"]]
    assert r.lift_N.tolist() == [p["lift_N"] for p in j["points"]]
    assert r.law == j["law"] and r.depth_m == j["depth_m"] and r.size_m == j["size_m"]
    with pytest.raises(grft.Error, match=r"alpha_deg\[1\] = 180 deg is outside \(0, 180\)"):
        grft.wedge_sweep([90, 180], size_m=0.0254, depth_m=0.05)
    with pytest.raises(grft.Error, match="size_m is required"):
        grft.wedge_sweep([90], depth_m=0.05)


def test_errors_name_the_argument():
    with pytest.raises(TypeError, match=r"lift\(\) got an unexpected keyword argument 'depht_m'; did you mean 'depth_m'\?"):
        grft.lift(shape="cylinder", size_m=0.02, depht_m=0.05)
    with pytest.raises(grft.Error, match="depth_m is required"):
        grft.lift(shape="cylinder", size_m=0.02)
    with pytest.raises(grft.Error, match="depth_m"):
        grft.lift(shape="cylinder", size_m=0.02, depth_m=-1)
    with pytest.raises(grft.Error, match="give exactly one plate law"):
        grft.lift(model="li2013", stress=PLATE, shape="cylinder", size_m=0.02, depth_m=0.05)
    cols, _ = read_plate(PLATE)
    bad = {k: cols[k].copy() for k in ("alpha_deg", "sigma_Pa", "tau_Pa")}
    bad["sigma_Pa"][1] = math.nan
    with pytest.raises(grft.Error, match=r"sigma_Pa\[1\] = nan"):
        grft.lift(stress=bad, shape="cylinder", size_m=0.02, depth_m=0.05)
    short = dict(bad, sigma_Pa=cols["sigma_Pa"][:5])
    with pytest.raises(grft.Error, match="sigma_Pa has 5 values but alpha_deg has"):
        grft.lift(stress=short, shape="cylinder", size_m=0.02, depth_m=0.05)
    with pytest.raises(grft.Error, match="alpha_deg must be a 1-D array"):
        grft.lift(stress=dict(bad, alpha_deg=cols["alpha_deg"].reshape(1, -1)), shape="cylinder", size_m=0.02,
                  depth_m=0.05)
    with pytest.raises(grft.Error, match="unknown column 'sigma'"):
        grft.lift(stress={"sigma": [1, 2]}, shape="cylinder", size_m=0.02, depth_m=0.05)
    with pytest.raises(grft.Error, match="quadrature"):
        grft.lift(shape="cylinder", size_m=0.02, depth_m=0.05, quadrature="simpson")


def test_signature_shows_the_declared_defaults():
    p = inspect.signature(grft.lift).parameters
    assert p["shape"].default == "cylinder"
    assert p["depth_m"].default is None and p["length_m"].default == 1.0
    assert p["wedge_psi_deg"].default == 44.0 and p["li_zeta_N_m3"].default == 1e6
    assert p["quadrature"].default == "adaptive"
    assert "quadrature: adaptive (GSL QAGS) or a fixed Gauss-Legendre rule (adaptive | gauss-legendre)" in grft.lift.__doc__
    # None for a number whose default means "not given" is that default.
    with pytest.raises(grft.Error, match="depth_m is required"):
        grft.lift(shape="cylinder", size_m=0.02, depth_m=None)
