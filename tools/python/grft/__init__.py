"""grft: resistive forces and sand-swimming in dry granular media.

The C++ library from Python (docs/python.md): parameter sets, predictions,
fits, gaits, plate lift and the DEM, NumPy arrays in and out. Every function
takes the library's options as keyword arguments with its defaults (the same
names as the command's flags, with underscores: --body-length-m is
body_length_m), and raises grft.Error (a ValueError) with the command's
one-line message on bad input.
"""
import numpy as _np

from ._grft import Error, ParameterSet  # noqa: F401
from . import _grft

Error.__module__ = "grft"
ParameterSet.__module__ = "grft"

from ._laws import (  # noqa: F401,E402
    fit, lift, propagate, read_drag_table, rft3d_fit, rft3d_force, rft3d_intrude, rft3d_leg, rft3d_sink, rft3d_wheel,
    wedge_sweep, write_drag_table)

__all__ = ["Error", "ParameterSet", "li2013_alpha", "fit", "read_drag_table", "write_drag_table", "propagate",
           "lift", "wedge_sweep", "rft3d_force", "rft3d_fit", "rft3d_wheel", "rft3d_leg", "rft3d_intrude",
           "rft3d_sink"]


def li2013_alpha(beta_rad, gamma_rad):
    """Li et al. (2013)'s generic alpha_x, alpha_z (dimensionless, times zeta
    for a stress per depth) at attack angle beta and intrusion angle gamma
    [rad], both in [-pi/2, pi/2]; NumPy arrays broadcast. Returns
    (alpha_x, alpha_z) arrays of the broadcast shape."""
    b, g = _np.broadcast_arrays(_np.asarray(beta_rad, dtype=float), _np.asarray(gamma_rad, dtype=float))
    if not (_np.all(_np.isfinite(b)) and _np.all(_np.isfinite(g))):
        raise Error("li2013_alpha: beta_rad and gamma_rad must be finite")
    ax, az = _grft._li2013_alpha(_np.ascontiguousarray(b).ravel(), _np.ascontiguousarray(g).ravel())
    return ax.reshape(b.shape), az.reshape(b.shape)


from . import _api  # noqa: E402

predict = _api.wrap(
    _grft._predict, "predict", ["law"], _grft._fields_predict(),
    """Wave efficiency eta and speed per cycle of one waveform: the
cycle-averaged RFT of Eq. 9 (grft predict). `law` is a parameter set (a path
or a grft.ParameterSet). Returns a Result with the fields of
`grft predict --json` (wave_efficiency, speed_per_cycle, thrust_N, ...) and
`options`, the full configuration used.""",
    kind="Prediction")

def _sweep(law, amplitude_ratio, progress=None, **options):
    return _grft._sweep(law, amplitude_ratio, progress, **options)


sweep = _api.wrap(
    _sweep, "sweep", ["law", "amplitude_ratio", ("progress", None)], _grft._fields_predict(),
    """predict over an array of amplitude ratios A/lambda (grft sweep): the
result's wave_efficiency, speed_per_cycle, thrust_N, ... are NumPy arrays of
the same length. `amplitude_ratio` must be a 1-D array of numbers.
`progress(done, total)` is called as points are solved; the GIL is released
and Ctrl-C stops the sweep (KeyboardInterrupt).""",
    kind="Sweep")

swim = _api.wrap(
    _grft._swim, "swim", ["law"], _grft._fields_swim(),
    """The time-resolved RFT of a finite swimmer with lateral and yaw recoil
(grft swim): speed, yaw, lateral motion, joint torques, power and cost of
transport, with the time history as NumPy arrays in `history` and the traced
points in `tracked` ({fraction of L: (x_m, y_m)}).""",
    kind="Swim")

__all__ += ["predict", "sweep", "swim"]


def _dem_run(scene, set=None, series=None, progress=None, **options):
    return _grft._dem_run(scene, set, series, progress, **options)


dem_run = _api.wrap(
    _dem_run, "dem_run", ["scene", ("set", None), ("series", None), ("progress", None)], _grft._fields_dem_run(),
    """Runs a DEM experiment scene (data/scenes/*.toml; grft dem run SCENE.toml):
`set` overrides swept parameters ({"psi_deg": 30}), `series` writes the force
time series (CSV), `progress(done, total)` is called as the run goes. The
GIL is released; Ctrl-C raises KeyboardInterrupt and writes nothing.
Returns the fields of `grft dem run SCENE --json` with the series as arrays.""",
    kind="DemRun")


def dem_bed_info(path):
    """N, volume fraction, height and kinetic energy of a bed or checkpoint
    file (grft dem info)."""
    return _api.Result(_grft._dem_bed_info(path), "BedInfo")


def read_table(path):
    """A grft CSV table: Result with `columns` ({name: NumPy array}),
    `metadata` ({key: text}) and `rows`. Errors name the file and line."""
    return _api.Result(_grft._read_table(path), "Table")


def write_table(path, columns, metadata=None):
    """Writes {name: 1-D array} (equal lengths, finite numbers) and optional
    {key: text} metadata as a grft CSV table, whole or not at all."""
    _grft._write_table(path, dict(columns), metadata)


__all__ += ["dem_run", "dem_bed_info", "read_table", "write_table"]


def _optimize(law, constraints=None, progress=None, **options):
    return _grft._optimize(law, constraints, progress, **options)


optimize = _api.wrap(
    _optimize, "optimize", ["law", ("constraints", None), ("progress", None)], _grft._fields_optimize(),
    """Gait optimization, NLopt global then local (grft optimize): maximize
or minimize `objective` over the decision variables `vars` (comma-separated)
within `bounds` ("NAME=LO:HI,..."), under `constraints` ({name: limit} in the
names' units, e.g. {"max_joint_angle_deg": 60}). Returns the optimum
(`variables`, `gait`), its `metrics`, the constraint report and the
evaluation counts; the same optimization as the command (one library call,
optimize::PrepareGait). `progress(evaluations, budget)` is called after each
model evaluation; the GIL is released and Ctrl-C stops the run
(KeyboardInterrupt).""",
    kind="Optimization")

__all__ += ["optimize"]


regions = _api.wrap(
    _grft._regions, "regions", ["law", "amplitude_ratio"], _grft._fields_regions(),
    """The analytic region solutions of Sec. 2.5 (Eq. 15-28) against the
numerical eta of Eq. 9 over an array of A/lambda (grft regions): per point
the region, eta_printed, eta_best, eta_numerical and the mean |psi|; the
piecewise-linear coefficients and the region bounds.""",
    kind="Regions")

__all__ += ["regions"]
