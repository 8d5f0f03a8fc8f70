"""Opening a yawsweep table (NetCDF-4, CF-1.8) as an xarray Dataset.

`open_table(path)` reads the whole table into memory, CF-decoded by xarray
(``_FillValue`` NaN becomes NaN, attributes kept), checks it as libcore's
reader does (the five axes present, finite and strictly increasing, the gain
units one of the two kinds, no unknown flag bits) and adds, next to the bit
fields, one boolean variable per flag and per status:

* ``flag_<name>`` (shear, veer, wind_speed, yaw, gain) for each bit of
  ``flags``, named by the file's own ``flag_meanings`` (``flag_cp_above_betz``,
  ``flag_stalled``, ...), and ``aligned_flag_<name>`` (shear, veer,
  wind_speed) for ``aligned_flags``;
* ``solved`` (status == 0) and ``aligned_solved``.

A table of the layout before the wind-speed axis (four dimensions, its one
wind speed in the global attribute ``u_hub``) is opened as a table of that
one wind speed: the ``wind_speed`` dimension is added, of length 1, so that
every table has the same dimensions (libcore reads it the same way).
`turbine(ds)` gives the turbine the table carries (rotor diameter, hub
height, rated power, gearbox ratio, tilt, cone; NaN where the table does not
say).

Angles stay in degrees, as the file has them. The names and codes of the
statuses and flags are taken from the file (``flag_values``/``flag_meanings``
of ``status``, ``flag_masks``/``flag_meanings`` of ``flags``), which libcore
writes from its one list of each (yawsweep/status.h, yawsweep/flags.h).
"""

from __future__ import annotations

import os

import numpy as np

# The axes in the table's order (yawsweep/axes.h): a (shear, veer) pair at
# one wind speed is one inflow, its yaws and gains contiguous.
AXES = ("shear", "veer", "wind_speed", "yaw", "gain")
PAIR_AXES = AXES[:3]
# The turbine's global attributes (turbine() below): key -> attribute.
TURBINE_ATTRS = {"rotor_diameter": "rotor_diameter", "hub_height": "hub_height",
                 "rated_power": "rated_power", "gearbox_ratio": "gearbox_ratio",
                 "tilt_deg": "tilt_deg", "cone_deg": "cone_deg"}
RATIOS = ("power_ratio", "rotor_speed_ratio", "torque_ratio", "thrust_ratio")
GAIN_UNITS_RELATIVE = "1"
GAIN_UNITS_ABSOLUTE = "N m s2 rad-2"


class TableError(ValueError):
    """A file that is not a usable yawsweep table; the message names the file
    and the variable or attribute."""


def _words(value):
    if isinstance(value, bytes):
        value = value.decode()
    return str(value).split()


def status_codes(ds) -> dict:
    """{name: code} of the table's status vocabulary (ok 0, not_computed 1,
    value_out_of_range -5, ...), from the status variable's attributes."""
    st = ds["status"]
    values = np.atleast_1d(np.asarray(st.attrs.get("flag_values", []))).astype(int)
    names = _words(st.attrs.get("flag_meanings", ""))
    if len(values) == 0 or len(values) != len(names):
        raise TableError(f"{ds.encoding.get('source', '<table>')}: status: flag_values and "
                         "flag_meanings are missing or of different lengths")
    return dict(zip(names, (int(v) for v in values)))


def flag_bits(ds, var="flags") -> list:
    """[(bit, name, explanation)] of a flags variable, in the file's order."""
    fl = ds[var]
    masks = np.atleast_1d(np.asarray(fl.attrs.get("flag_masks", []))).astype(np.uint64)
    names = _words(fl.attrs.get("flag_meanings", ""))
    if len(masks) != len(names):
        raise TableError(f"{ds.encoding.get('source', '<table>')}: {var}: flag_masks and "
                         "flag_meanings are of different lengths")
    why = {}
    for part in str(fl.attrs.get("comment", "")).split("; "):
        key, sep, text = part.partition(": ")
        if sep:
            why[key.strip()] = text.strip()
    return [(int(m), n, why.get(n, n)) for m, n in zip(masks, names)]


def check(ds, path="<table>"):
    """Raises TableError unless `ds` is a yawsweep table libcore would read."""
    for v in AXES + RATIOS + ("status", "flags", "aligned_status", "aligned_flags"):
        if v not in ds.variables:
            raise TableError(f"{path}: {v}: variable missing: not a yawsweep table")
    for a in AXES:
        x = np.asarray(ds[a].values, dtype=float)
        if x.ndim != 1 or x.size == 0:
            raise TableError(f"{path}: {a}: the axis is empty")
        if not np.all(np.isfinite(x)):
            j = int(np.flatnonzero(~np.isfinite(x))[0])
            raise TableError(f"{path}: {a}: value {j + 1} of axis '{a}' is not finite")
        bad = np.flatnonzero(~(np.diff(x) > 0))
        if bad.size:
            raise TableError(f"{path}: {a}: axis '{a}' is not strictly increasing at value "
                             f"{int(bad[0]) + 2}")
    for v in RATIOS + ("status", "flags"):
        if ds[v].dims != AXES:
            raise TableError(f"{path}: {v}: dimensions {ds[v].dims}, not {AXES}")
    for v in ("aligned_status", "aligned_flags"):
        if ds[v].dims != PAIR_AXES:
            raise TableError(f"{path}: {v}: dimensions {ds[v].dims}, not {PAIR_AXES}")
    units = ds["gain"].attrs.get("units")
    if units not in (GAIN_UNITS_RELATIVE, GAIN_UNITS_ABSOLUTE):
        raise TableError(f'{path}: gain: the units must be "{GAIN_UNITS_RELATIVE}" (relative) or '
                         f'"{GAIN_UNITS_ABSOLUTE}" (absolute), not {units!r}')
    for var in ("flags", "aligned_flags"):
        known = 0
        for bit, _, _ in flag_bits(ds, var):
            known |= bit
        vals = np.asarray(ds[var].values).astype(np.uint64)
        unknown = vals & ~np.uint64(known)
        if np.any(unknown):
            j = int(np.flatnonzero(unknown.ravel())[0])
            raise TableError(f"{path}: {var}: value {j + 1} holds unknown flag bits "
                             f"{int(unknown.ravel()[j]):#x}")
    status_codes(ds)
    for k in ("job_name", "turbine_name"):
        if k not in ds.attrs:
            raise TableError(f"{path}: {k}: global attribute missing")


def gain_relative(ds) -> bool:
    return ds["gain"].attrs.get("units") == GAIN_UNITS_RELATIVE


def nominal_gain(ds) -> float:
    """The aligned reference's gain in the table's kind: 1 for a relative
    table, K_0 (N m/(rad/s)^2, low-speed shaft) for an absolute one."""
    if gain_relative(ds):
        return 1.0
    k0 = ds.attrs.get("turbine_k0")
    if k0 is None or not np.isfinite(float(k0)):
        raise TableError(f"{ds.encoding.get('source', '<table>')}: turbine_k0: an absolute-gain "
                         "table needs the global attribute (K_0) for its nominal gain")
    return float(k0)


def turbine(ds) -> dict:
    """The turbine the table carries: {rotor_diameter (m), hub_height (m),
    rated_power (W, rotor power at rated), gearbox_ratio, tilt_deg, cone_deg},
    NaN for what the table does not say (a table from before they were kept,
    or a turbine file without a rated power)."""
    out = {}
    for key, att in TURBINE_ATTRS.items():
        v = ds.attrs.get(att)
        try:
            out[key] = float(np.asarray(v).ravel()[0]) if v is not None else float("nan")
        except (TypeError, ValueError, IndexError):
            out[key] = float("nan")
    return out


def sources(ds) -> list:
    """The files the table's turbine was read from, [(sha256, path), ...] in
    the order the loader read them, from the attribute turbine_sources
    (sha256sum's format: `sha256sum -c` checks the files against it); [] for
    the built-in turbine or a table from before they were kept. Raises
    TableError naming the attribute and line when it is not such a list."""
    text = ds.attrs.get("turbine_sources")
    if text is None:
        return []
    where = ds.encoding.get("source", "<table>")
    lines = str(text).split("\n")
    if lines and lines[-1] == "":
        lines.pop()
    if len(lines) > 1024:
        raise TableError(f"{where}: turbine_sources: {len(lines)} lines, at most 1024")
    out = []
    for i, line in enumerate(lines):
        digest, sep, path = line.partition("  ")
        if (not sep or len(digest) != 64 or any(c not in "0123456789abcdef" for c in digest)
                or not path or len(path.encode("utf-8", "surrogateescape")) > 511
                or any(ord(c) < 32 or ord(c) == 127 for c in path)):
            raise TableError(f"{where}: turbine_sources line {i + 1}: needs '<64 lowercase hex "
                             "digits of SHA-256>  <path of at most 511 bytes>'")
        out.append((digest, path))
    return out


def _with_wind_axis(ds, path):
    """A table of the layout before the wind-speed axis as one of one wind
    speed (its u_hub); a table that has the axis as it is."""
    if "wind_speed" in ds.dims or "veer" not in ds.dims:
        return ds  # check() names what a file that is not a table lacks
    if "wind_speed" in ds.variables:
        raise TableError(f"{path}: wind_speed: the variable has the dimensions "
                         f"{ds['wind_speed'].dims}, but the file no dimension 'wind_speed'")
    u = ds.attrs.get("u_hub")
    try:
        u = float(np.asarray(u).ravel()[0])
    except (TypeError, ValueError, IndexError):
        u = float("nan")
    if not (np.isfinite(u) and 0.0 < u <= 100.0):
        raise TableError(f"{path}: wind_speed: dimension 'wind_speed' is missing, and no global "
                         "attribute u_hub in (0, 100] m/s gives the table's one wind speed")
    for v in list(ds.data_vars):
        dims = ds[v].dims
        if "veer" in dims and "shear" in dims:
            ds[v] = ds[v].expand_dims("wind_speed", axis=dims.index("veer") + 1)
    ds = ds.assign_coords(wind_speed=("wind_speed", np.array([u]),
                                      {"units": "m s-1", "long_name": "hub-height wind speed u_h",
                                       "standard_name": "wind_speed"}))
    return ds


def decode_flags(ds):
    """Adds the named booleans (module docstring) to `ds` in place; returns it."""
    for var, prefix, dims in (("flags", "flag_", AXES), ("aligned_flags", "aligned_flag_",
                                                          PAIR_AXES)):
        vals = np.asarray(ds[var].values).astype(np.uint64)
        for bit, name, why in flag_bits(ds, var):
            ds[prefix + name] = (ds[var].dims, (vals & np.uint64(bit)) != 0,
                                 {"long_name": why, "flag_mask": bit, "source": var})
    ds["solved"] = (ds["status"].dims, np.asarray(ds["status"].values) == 0,
                    {"long_name": "the yawed point solved (status 0)"})
    ds["aligned_solved"] = (ds["aligned_status"].dims,
                            np.asarray(ds["aligned_status"].values) == 0,
                            {"long_name": "the aligned reference solved (aligned_status 0)"})
    return ds


def open_table(path):
    """The table at `path` as an xarray Dataset (module docstring): loaded,
    CF-decoded, checked, with the flags as named booleans. Raises
    FileNotFoundError, or TableError naming the file and the variable."""
    import xarray as xr

    path = os.fspath(path)
    if not os.path.exists(path):
        raise FileNotFoundError(f"{path}: no such table")
    try:
        ds = xr.load_dataset(path, decode_cf=True, mask_and_scale=True)
    except (OSError, ValueError) as e:
        raise TableError(f"{path}: not a readable NetCDF table: {e}") from e
    ds.encoding["source"] = os.path.abspath(path)
    ds = _with_wind_axis(ds, path)
    ds.encoding["source"] = os.path.abspath(path)
    check(ds, path)
    return decode_flags(ds)
