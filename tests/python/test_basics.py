"""Parameter sets and Li 2013's alpha from Python."""
import math

import numpy as np
import pytest

import grft
from conftest import path


def test_error_is_a_value_error():
    assert issubclass(grft.Error, ValueError)


def test_parameter_set_loads_round_trips_and_saves(tmp_path):
    s = grft.ParameterSet.load(path("fits", "glass-3mm-lp.toml"))
    assert s.model == "eq13"
    assert s.parameters["sidewall.C_S_N"] == 5.57  # Table 1 of the thesis
    again = grft.ParameterSet.from_dict(s.to_dict())
    assert again.parameters == s.parameters
    assert again.body_length_m == s.body_length_m
    out = tmp_path / "copy.toml"
    s.save(str(out))
    assert grft.ParameterSet.load(str(out)).to_toml() == s.to_toml()


def test_parameter_set_errors_name_file_and_key(tmp_path):
    with pytest.raises(grft.Error, match="nonexistent"):
        grft.ParameterSet.load(str(tmp_path / "nonexistent.toml"))
    d = grft.ParameterSet.load(path("fits", "glass-3mm-lp.toml")).to_dict()
    d["sidewall"]["C_S_N"] = -1.0
    with pytest.raises(grft.Error, match="C_S_N"):
        grft.ParameterSet.from_dict(d)


def test_parameter_set_refuses_a_misspelled_key_with_the_suggestion():
    d = grft.ParameterSet.load(path("fits", "glass-3mm-lp.toml")).to_dict()
    d["body"]["lenght_m"] = 0.30
    with pytest.raises(grft.Error, match=r"unknown key 'body.lenght_m'; did you mean 'length_m'\?"):
        grft.ParameterSet.from_dict(d)


def test_covariance_is_a_numpy_matrix():
    s = grft.ParameterSet.load(path("fits", "glass-3mm-lp.toml"))
    assert s.covariance.shape == (0, 0)


# Li, Zhang & Goldman (2013), Table S2: the generic coefficients, typed here
# from the paper, and their Eq. 2, written again with NumPy.
A00, A10, B11, B01, Bm11 = 0.206, 0.169, 0.212, 0.358, 0.055
C11, C01, Cm11, D10 = -0.124, 0.253, 0.007, 0.088


def li_reference(b, g):
    az = A00 + A10 * np.cos(2 * b) + B11 * np.sin(2 * b + g) + B01 * np.sin(g) + Bm11 * np.sin(-2 * b + g)
    ax = C11 * np.cos(2 * b + g) + C01 * np.cos(g) + Cm11 * np.cos(-2 * b + g) + D10 * np.sin(2 * b)
    return ax, az


def test_li2013_alpha_matches_the_published_series_and_broadcasts():
    beta = np.linspace(-math.pi / 2, math.pi / 2, 13)[:, None]
    gamma = np.linspace(-math.pi / 2, math.pi / 2, 7)[None, :]
    ax, az = grft.li2013_alpha(beta, gamma)
    assert ax.shape == (13, 7) and az.shape == (13, 7)
    rx, rz = li_reference(beta, gamma)
    np.testing.assert_allclose(ax, rx, rtol=0, atol=1e-15)
    np.testing.assert_allclose(az, rz, rtol=0, atol=1e-15)
    x0, z0 = grft.li2013_alpha(0.0, 0.0)
    assert x0.shape == () and float(z0) == pytest.approx(A00 + A10)


def test_li2013_alpha_refuses_nan():
    with pytest.raises(grft.Error, match="finite"):
        grft.li2013_alpha(np.array([0.1, np.nan]), 0.0)
