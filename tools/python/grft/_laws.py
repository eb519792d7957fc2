"""Fitting force laws, drag tables, the error of eta, plate lift and the 3D
RFT from Python: thin wrappers over the C++ bindings (bind_fit.cpp,
bind_lift.cpp, bind_rft3d.cpp), which call the same library functions as
`grft fit`, `grft predict --uncertainty`, `grft lift` and `grft rft3d`.

Here only the Python idiom is handled: paths (str or os.PathLike), dicts of
arrays and pandas DataFrames become what the bindings take; every value is
checked in C++ (shape, dtype, finiteness, ranges, unknown keywords)."""
import os

from . import _grft
from ._api import _default, wrap
from ._grft import Error, ParameterSet

_DRAG_COLUMNS = ("psi_deg", "F_perp_N", "F_par_N", "F_perp_std_N", "F_par_std_N")
_PLATE_COLUMNS = ("alpha_deg", "sigma_Pa", "tau_Pa")
_ALPHA_COLUMNS = ("beta_deg", "gamma_deg", "alpha_x_N_m3", "alpha_z_N_m3", "alpha_x_std_N_m3", "alpha_z_std_N_m3")
# Keywords the wrappers pass to the bindings, never given by a caller.
_INTERNAL = ("data_path", "base_name", "command")


def _is_path(x):
    return isinstance(x, (str, os.PathLike))


def _refuse_internal(name, kw):
    for k in _INTERNAL:
        if k in kw:
            raise TypeError(f"{name}() got an unexpected keyword argument '{k}'")


def _columns(data, names, what, strict=True):
    """{column: values} and the metadata of a dict of arrays (as read_drag_table
    returns: 'metadata' and 'source' keys allowed) or a pandas DataFrame (its
    .attrs are the metadata). strict: refuse columns outside `names` (a
    misspelt one); else keep every column (the library ignores the others,
    as in a file)."""
    if isinstance(data, dict):
        keys = list(data.keys())
        meta = data.get("metadata")
    elif hasattr(data, "columns") and hasattr(data, "__getitem__"):
        keys = [str(c) for c in data.columns]
        meta = dict(getattr(data, "attrs", {}) or {}) or None
    else:
        raise Error(f"{what} must be a path, a dict of arrays or a pandas DataFrame, got {type(data).__name__}")
    for k in keys:
        if strict and k not in names and k not in ("metadata", "source"):
            raise Error(f"{what}: unknown column '{k}' (columns: {', '.join(names)})")
    if not strict:
        return {k: data[k] for k in keys if k not in ("metadata", "source")}, meta
    return {n: data[n] for n in names if n in keys}, meta


def _table_arg(x, names, what, strict=True):
    """A path (as str) or a dict of columns (+ 'metadata') for the bindings."""
    if x is None or _is_path(x):
        return None if x is None else os.fspath(x)
    cols, meta = _columns(x, names, what, strict)
    if meta is not None:
        cols["metadata"] = dict(meta)
    return cols


def _call_text(name, kw):
    """The call as provenance records it (scalars only; arrays are the data)."""
    shown = [f"{k}={v!r}" for k, v in kw.items() if isinstance(v, (str, int, float, bool))]
    return f"{name}({', '.join(shown)})"


def _nan_keys(cfields):
    """Declared numbers whose default is NaN, meaning 'not given' (depth_m,
    the body's sizes, ...): shown as None (and None is dropped, _signed)."""
    return {f[0] for f in cfields if f[1] == "number" and f[2] == "nan"}


def _fields(cfields, extra, first=()):
    """Signature rows: `first` declared fields, then `extra`, then the rest;
    NaN defaults ('not given') shown as None."""
    cfields = [(f[0], "optional number", "none", f[3], f[4]) if f[0] in _nan_keys([f]) else tuple(f)
               for f in cfields]
    head = [f for name in first for f in cfields if f[0] == name]
    return head + list(extra) + [f for f in cfields if f[0] not in first]


def _signed(impl, name, positional, rows, doc, kind):
    """wrap() (a real signature from the rows) around impl, where None for a
    keyword whose default is None means 'not given' and is dropped."""
    none = {r[0] for r in rows if _default(r[1], r[2]) is None}

    def call(*args, **kw):
        return impl(*args, **{k: v for k, v in kw.items() if v is not None or k not in none})

    f = wrap(call, name, positional, rows, doc, kind=kind)
    f.__module__ = "grft"
    return f


def _row(key, doc, typ="optional number", default="none", allowed=""):
    return (key, typ, default, doc, allowed)


# ---- fit -------------------------------------------------------------------

def _fit_impl(**kw):
    _refuse_internal("fit", kw)
    call = _call_text("grft.fit", kw)
    data = kw.pop("data", None)
    base = kw.pop("base", None)
    stem = "fit"
    if data is not None:
        if any(kw.get(c) is not None for c in _DRAG_COLUMNS) or kw.get("metadata") is not None:
            raise Error("give the drag table as data= or as arrays (psi_deg, F_perp_N, F_par_N, ...), not both")
        if _is_path(data):
            kw["data_path"] = os.fspath(data)
            stem = os.path.splitext(os.path.basename(kw["data_path"]))[0]
        else:
            cols, meta = _columns(data, _DRAG_COLUMNS, "data")
            kw.update(cols)
            if meta is not None:
                kw["metadata"] = dict(meta)
    if base is not None:
        if _is_path(base):
            kw["base_name"] = os.fspath(base)
            base = ParameterSet.load(kw["base_name"])
        elif isinstance(base, ParameterSet):
            kw["base_name"] = base.source_file or base.name
        else:
            raise Error("base must be a grft.ParameterSet or the path of one")
        kw["base"] = base
    if kw.get("name") is None:
        kw["name"] = stem
    kw["command"] = call
    return _grft._fit(**kw)


fit = _signed(
    _fit_impl, "fit", [],
    _fields(_grft._fit_fields(), [
        _row("psi_deg", "angles between the intruder's axis and its velocity [deg], 1-D"),
        _row("F_perp_N", "measured force perpendicular to the axis [N], 1-D"),
        _row("F_par_N", "measured force along the axis [N], 1-D"),
        _row("F_perp_std_N", "1-sigma of F_perp_N (give both std arrays or neither)"),
        _row("F_par_std_N", "1-sigma of F_par_N"),
        _row("metadata", "the table's metadata (dict: rod_width_m, cylinder_length_m, speed_m_s, ...)"),
        _row("data", "instead of the arrays: a pandas DataFrame or dict with those column names, or a CSV path"),
        _row("base", "eq13: the parameter set (or its path) supplying the other rod part of parameter_set"),
        _row("name", "name of parameter_set (default: the data file's stem, else 'fit')"),
        _row("description", "description of parameter_set (default: 'fit of MODEL to DATA')"),
    ], first=("model",)),
    """Fits a force law of Sec. 2.3 (Eq. 10-13) to a drag table, as `grft fit
--json` does (the same library call, bitwise the same numbers): several
seeded starts, the covariance, refusals for fits that cannot determine
their parameters (raised as grft.Error with the command's message).

Returns a FitResult: parameters and standard_errors (dicts by name),
covariance and correlation (NumPy n x n, in parameter_names order),
parameter_details (bounds, at_bound), the summary (status, message,
rms_residual_N, reduced_chi2, r_squared, cost, dof, starts, start_results,
warnings, ...), psi_deg with residuals_perp_N and residuals_par_N (model -
data), and parameter_set: the grft.ParameterSet `grft fit --out` would write
(None for eq13 without base=). The GIL is released during the fit.""",
    kind="FitResult")


def read_drag_table(path):
    """Reads a drag table CSV (psi_deg, F_perp_N, F_par_N [, F_perp_std_N,
    F_par_std_N] and '# key: value' metadata) with the library's checks:
    a dict of NumPy arrays by column, 'metadata' (dict) and 'source'. The
    dict can be given to grft.fit(data=...) and write_drag_table(data=...)."""
    return _grft._read_drag_table(os.fspath(path))


def write_drag_table(path, data=None, **columns):
    """Writes a drag table CSV atomically after the library's checks (angles
    in [0, 90], no duplicates, std > 0): the arrays psi_deg, F_perp_N,
    F_par_N [, F_perp_std_N, F_par_std_N] with metadata=dict, or data= a dict
    or DataFrame of those columns."""
    if data is not None:
        cols, meta = _columns(data, _DRAG_COLUMNS, "data")
        if meta is not None:
            cols["metadata"] = dict(meta)
        cols.update(columns)
        columns = cols
    _grft._write_drag_table(os.fspath(path), **columns)


def _propagate_impl(set, **kw):
    if _is_path(set):
        set = ParameterSet.load(os.fspath(set))
    elif not isinstance(set, ParameterSet):
        raise Error("set must be a grft.ParameterSet or the path of one")
    return _grft._propagate(set, **kw)


propagate = _signed(
    _propagate_impl, "propagate", ["set"], _grft._propagate_fields(),
    """The standard error of the wave efficiency eta and of the speed per cycle
from a parameter set's [covariance] (e.g. written by grft.fit), as `grft
predict --law SET --uncertainty [--uncertainty-mc N --seed S] --json`:
linearised by central differences of the RFT solve, and with
uncertainty_mc > 0 also a seeded Monte Carlo check. Raises grft.Error for a
set without covariance.

The swimmer is the one rft::Options gives by default: no head
(--head none), lateral kinematics, thrust scale 1 (element); grft
predict's --head, --head-scale, --thrust-scale, --thrust-scale-mode and
--kinematics are not keywords here. step_in_sigma (the finite-difference
step, in sigma) is the library's and has no flag.""",
    kind="PropagationResult")


# ---- lift ------------------------------------------------------------------

def _lift_law_args(kw):
    for k, names in (("stress", _PLATE_COLUMNS), ("wedge_friction", _PLATE_COLUMNS), ("fit_wedge", _PLATE_COLUMNS)):
        if kw.get(k) is not None:
            kw[k] = _table_arg(kw[k], names, k)


def _lift_impl(**kw):
    kw.setdefault("shape", "cylinder")
    if isinstance(kw["shape"], os.PathLike):
        kw["shape"] = os.fspath(kw["shape"])
    _lift_law_args(kw)
    return _grft._lift(**kw)


_LAW_ROWS = [
    _row("model", "plate law: wedge (the default without stress) | li2013"),
    _row("stress", "plate law from a table instead: a CSV path or a dict of arrays alpha_deg, sigma_Pa, tau_Pa "
                   "(+ 'metadata': {'depth_m': ...})"),
    _row("table_depth_m", "depth at which the stress table was measured [m] (default: its depth_m, else depth_m)"),
    _row("wedge_friction", "wedge model: mu_peff = tau/sigma from this plate table (path or dict)"),
    _row("fit_wedge", "wedge model: fit c, psi_bar, alpha_vp to this table's sigma(alpha), then use the fit"),
    _row("fit_gamma", "with fit_wedge: fit gamma too", "boolean", "false"),
]

lift = _signed(
    _lift_impl, "lift", [],
    _fields(_grft._lift_fields(), [
        _row("shape", "cross-section: cylinder | square | half-cylinder-flat-down | half-cylinder-flat-up | "
                      "wedge:ANGLE (deg) | polygon:FILE, or an (n, 2) array of vertices x_m, z_m", "string", "cylinder"),
        _row("size_m", "diameter / side / wedge height H [m] (not for polygons)"),
        _row("wedge_length_m", "mean length of wedge shapes (default 1.1 H; the forces do not depend on it)"),
    ] + _LAW_ROWS, first=()),
    """Drag and lift on an intruder's cross-section from plate elements
(Sec. 4.4), as `grft lift --shape ... --json`: the leading surface
integrated with the plate law (the Coulomb wedge model, Li 2013's RFT or a
sigma, tau table) at depth_m (required). Returns a LiftResult: drag_N,
lift_N, force_x_N, force_z_N, abs_error_N, leading_length_m, alpha_min_deg,
alpha_max_deg, evaluations, law (its parameters), law_description, shape
and the options used. --no-depth-correction is depth_correction=False.""",
    kind="LiftResult")


def _sweep_impl(alpha_deg, **kw):
    _lift_law_args(kw)
    return _grft._wedge_sweep(alpha_deg=alpha_deg, **kw)


wedge_sweep = _signed(
    _sweep_impl, "wedge_sweep", ["alpha_deg"],
    _fields(_grft._lift_fields(), [
        _row("size_m", "the wedges' height H [m] (required)"),
        _row("wedge_length_m", "mean length of the wedges (default: long enough for every angle)"),
    ] + _LAW_ROWS),
    """Drag and lift on the wedges of Fig. 48 at each angle of alpha_deg (a 1-D
array in (0, 180) deg), as `grft lift --sweep-wedge FROM:TO:STEP --json`
(Fig. 49). Returns a WedgeSweepResult of arrays alpha_deg, drag_N, lift_N,
force_x_N, force_z_N, with the law, depth_m, size_m, length_m and
mean_length_m.""",
    kind="WedgeSweepResult")


# ---- 3D RFT ----------------------------------------------------------------

def _paths(kw, keys):
    for k in keys:
        if isinstance(kw.get(k), os.PathLike):
            kw[k] = os.fspath(kw[k])


def _rft3d_force_impl(**kw):
    _paths(kw, ("mesh", "medium", "plate_stress"))
    return _grft._rft3d_force(**kw)


rft3d_force = _signed(
    _rft3d_force_impl, "rft3d_force", [],
    _fields(_grft._rft3d_force_fields(), [], first=("body",)),
    """The force and torque (about the body's reference point, world frame) of
the 3D granular RFT (Li, Zhang & Goldman 2013) on a rigid body at one pose
and twist, as `grft rft3d force --json`. The body: body= a primitive
(plate, box, cylinder, sphere, c-leg, wheel) with the sizes it takes, or
mesh= a closed STL/OBJ file; the medium: medium= a 3D RFT set, zeta_N_m3=
(Li's generic shape scaled; 1e6 by default) or plate_stress= a table.
Returns an Rft3dForceResult: force_N, torque_N_m (NumPy 3-vectors),
active_elements, active_area_m2, submerged_area_m2, body, medium, pose,
twist; with keep_elements=True also elements (per-element arrays).""",
    kind="Rft3dForceResult")


def _trajectory(cname, name, doc, kind):
    cfunc = getattr(_grft, "_" + cname)
    cfields = getattr(_grft, "_" + cname + "_fields")()

    def impl(**kw):
        _paths(kw, ("mesh", "medium", "plate_stress"))
        return cfunc(**kw)

    return _signed(impl, name, [], _fields(cfields, [], first=("body",)), doc, kind)


_TRAJECTORY_DOC = """
Returns a {kind}: the command's --json fields (motion, steps, mean, first,
last: force_N, torque_N_m, active_elements, active_area_m2,
submerged_area_m2; body, medium{extra}) and its --csv columns as arrays:
time_s, angle_deg, position_m (n x 3), force_N (n x 3), torque_N_m (n x 3,
about the body's reference point), active_elements."""

rft3d_wheel = _trajectory(
    "rft3d_wheel", "rft3d_wheel",
    """A wheel rolling with slip through the 3D RFT, as `grft rft3d wheel
--json`: body= wheel (or a mesh) with radius_m (the rim radius of the
slip), at sinkage_m below the surface or carrying load_N (its sinkage
solved), for one revolution unless duration_s is given.""" + _TRAJECTORY_DOC.format(
        kind="TrajectoryResult", extra="; slip, forward_speed_m_s, axle_z_m, sinkage_m, drawbar_pull_N, "
                                       "driving_torque_N_m"),
    "TrajectoryResult")

rft3d_leg = _trajectory(
    "rft3d_leg", "rft3d_leg",
    """A leg rotating about its hip (the C-leg of Li 2013), as `grft rft3d leg
--json`: the body turns by sweep_deg about +y through hip_m from start_deg,
at angular_speed_rad_s, the hip moving at hip_velocity_m_s.""" + _TRAJECTORY_DOC.format(
        kind="TrajectoryResult", extra=""),
    "TrajectoryResult")

rft3d_intrude = _trajectory(
    "rft3d_intrude", "rft3d_intrude",
    """A body translating along a line (a plate intruding at angle gamma), as
`grft rft3d intrude --json`: from start_m at orientation_deg, distance_m
along (cos gamma, 0, -sin gamma) or along direction.""" + _TRAJECTORY_DOC.format(
        kind="TrajectoryResult", extra=""),
    "TrajectoryResult")

rft3d_sink = _trajectory(
    "rft3d_sink", "rft3d_sink",
    """The depth at which a body pushed straight down carries load_N, as `grft
rft3d sink --json`: sinkage_m (of its lowest point below the surface),
reference_z_m, converged, evaluations and the forces at equilibrium.""",
    "SinkResult")


def _rft3d_fit_impl(**kw):
    _refuse_internal("rft3d_fit", kw)
    call = _call_text("grft.rft3d_fit", kw)
    if kw.get("table") is not None:
        kw["table"] = _table_arg(kw["table"], _ALPHA_COLUMNS, "table", strict=False)
    _paths(kw, ("out",))
    kw["command"] = call
    return _grft._rft3d_fit(**kw)


rft3d_fit = _signed(
    _rft3d_fit_impl, "rft3d_fit", [],
    _fields(_grft._rft3d_fit_fields(), [
        _row("table", "the alpha map: a CSV path or a dict (or DataFrame) of arrays beta_deg, gamma_deg, "
                      "alpha_x_N_m3, alpha_z_N_m3 [, alpha_x_std_N_m3, alpha_z_std_N_m3]"),
        _row("name", "name of the fitted set (default: the table's stem + '-rft3d', else 'rft3d-fit')"),
        _row("out", "also write the fitted set here (TOML), as --out"),
    ]),
    """Fits Li 2013's Fourier form to an alpha map (Ceres), as `grft rft3d fit
--json`, beside the generic shape scaled by zeta alone. Returns an
Rft3dFitResult: fit and generic_scaled (zeta_N_m3, parameters_N_m3,
standard_errors_N_m3, covariance, chi2, reduced_chi2, ...), dimensionless
(the set's coefficients), residuals (arrays beta_deg, gamma_deg,
residual_x_N_m3, residual_z_N_m3: observed - fitted), set_name and
set_toml (the 3D RFT set, as --out writes it).""",
    kind="Rft3dFitResult")
