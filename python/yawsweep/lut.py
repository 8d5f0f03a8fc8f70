"""Vectorised lookups in a table, with libcore's rule (yawsweep/lut.h).

`Lut(ds)` prepares a table opened with `open_table()`; `Lut.eval()` (or
`lookup()`) answers any number of conditions at once with numpy arrays of
any shape (broadcast). The arithmetic is libcore's multilinear lookup step
for step (lut.c: the same node search, the same weights in the same order of
multiplication, the corners summed in the same order), so a value equals what
`yawsweep lookup` prints; the tests hold it to 1e-12.

The rule for what the grid cannot answer, as lut.h states it:

* a coordinate that is NaN or infinite: status value_not_finite, no value;
* outside an axis' range: status value_out_of_range, no value, `where` has
  OUTSIDE; with clamp=True the coordinate moves to the axis' nearest end and
  the axis' CLAMPED bit is set (an axis of one value has that value as its
  range);
* a cell is used when its interpolation weight is not zero (on a grid node
  along an axis only that node is used);
* a used cell that failed or was never computed: no value (NaN, never a mix
  of numbers and missing cells), FAILED set, `cell_status` that cell's status
  and the status of the lookup that status (not_found for a cell never
  computed); a cell whose status says ok but holds a non-finite ratio counts
  as failed with value_not_finite;
* used cells with operating-envelope flags: the value as computed, FLAGGED
  set, `flags` the OR of the used cells' flags.

Angles are in degrees at this interface (veer across the rotor and hub-height
yaw, as in the table file); they are turned into radians with libcore's one
factor before anything else, as `yawsweep lookup` does. The gain is in the
table's own kind (relative k = K_gamma / K_0, or absolute N m/(rad/s)^2);
None means the nominal gain. The wind speed (hub height, m/s) follows the
same rule as every axis; None means the table's only one (a table of several
wind speeds needs it: ValueError). Only the multilinear method is here;
libcore's monotone cubic (Steffen) lookup is not.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np

from .table import (AXES, RATIOS, flag_bits, gain_relative, nominal_gain, sources, status_codes,
                    turbine)

# libcore's degree-to-radian factor (yawsweep/angle.h YS_RAD_PER_DEG: the
# double nearest pi, divided by 180).
RAD_PER_DEG = math.pi / 180.0

# ys_lut_result.where bits (yawsweep/lut.h).
CLAMPED_SHEAR = 1 << 0
CLAMPED_VEER = 1 << 1
CLAMPED_YAW = 1 << 2
CLAMPED_GAIN = 1 << 3
CLAMPED_WIND_SPEED = 1 << 8
CLAMPED = 0x10F
OUTSIDE = 1 << 4
FLAGGED = 1 << 5
FAILED = 1 << 6
LINEAR_FALLBACK = 1 << 7

# The coordinates in the order eval() and ys_lut_eval() take them, with their
# CLAMPED bits; the table stores them in table.AXES's order.
QUERY_AXES = ("shear", "veer", "yaw", "gain", "wind_speed")
CLAMP_BITS = (CLAMPED_SHEAR, CLAMPED_VEER, CLAMPED_YAW, CLAMPED_GAIN, CLAMPED_WIND_SPEED)


def describe_where(where: int) -> str:
    """The `where` bits as words, as ys_lut_where_describe() writes them:
    "inside", or e.g. "clamped:yaw+gain,flagged"."""
    where = int(where)
    if where == 0:
        return "inside"
    parts = []
    if where & CLAMPED:
        parts.append("clamped:" + "+".join(a for a, b in zip(QUERY_AXES, CLAMP_BITS) if where & b))
    for bit, word in ((OUTSIDE, "outside"), (FAILED, "failed"),
                      (LINEAR_FALLBACK, "linear_fallback"), (FLAGGED, "flagged")):
        if where & bit:
            parts.append(word)
    return ",".join(parts)


@dataclass
class LookupResult:
    """Arrays of the broadcast shape of the conditions."""

    power_ratio: np.ndarray
    rotor_speed_ratio: np.ndarray
    torque_ratio: np.ndarray
    thrust_ratio: np.ndarray
    where: np.ndarray        # uint32, the bits above
    flags: np.ndarray        # uint32, OR of the used cells' flags
    cell_status: np.ndarray  # int32, the status of a failed used cell, else 0
    status: np.ndarray       # int32, what ys_lut_eval() returns: 0 = a value
    lut: "Lut"
    values: dict = None      # the Lut's further cell values by name (Lut(ds, values=...))

    @property
    def ok(self):
        return self.status == 0

    @property
    def outside(self):
        return (self.where & OUTSIDE) != 0

    @property
    def failed(self):
        return (self.where & FAILED) != 0

    @property
    def flagged(self):
        return (self.where & FLAGGED) != 0

    @property
    def clamped(self):
        return (self.where & CLAMPED) != 0

    def status_name(self):
        """The status of every lookup as its name ("ok", "value_out_of_range", ...)."""
        names = {v: k for k, v in self.lut.codes.items()}
        return np.vectorize(lambda s: names.get(int(s), str(int(s))), otypes=[object])(
            self.status)

    def where_text(self):
        return np.vectorize(describe_where, otypes=[object])(self.where)

    def flags_text(self, sep=","):
        """Flag names joined by `sep` ("-" for none): "," as ys_flags_describe()
        and `yawsweep lookup` write them, "|" as a table's CSV export does."""
        def one(f):
            names = [n for bit, n, _ in self.lut.flag_list if int(f) & bit]
            return sep.join(names) if names else "-"
        return np.vectorize(one, otypes=[object])(self.flags)


class Lut:
    """A table prepared for lookups (module docstring). Immutable; build it
    once per table, query it as often as needed. `values` names further cell
    values of the yawed state (e.g. "electrical_power", "ct") to interpolate
    with the same weights as the ratios; they come back in
    LookupResult.values, and a cell that says ok but holds a non-finite one
    of them counts as failed, as for the ratios."""

    def __init__(self, ds, values=()):
        self.codes = status_codes(ds)
        self.flag_list = flag_bits(ds)
        self.gain_relative = gain_relative(ds)
        self.nominal_gain = nominal_gain(ds)
        self.job_name = str(ds.attrs.get("job_name", ""))
        self.source = ds.encoding.get("source", "<table>")
        self.turbine = turbine(ds)
        self.sources = sources(ds)
        self._ok = self.codes["ok"]
        self._range = self.codes["value_out_of_range"]
        self._nonfinite = self.codes["value_not_finite"]
        self._not_found = self.codes["not_found"]
        self._not_computed = self.codes["not_computed"]
        # The axes in the table's order; veer and yaw in radians, as libcore
        # holds them.
        ax = [np.asarray(ds[a].values, dtype=float) for a in AXES]
        for a in ("veer", "yaw"):
            ax[AXES.index(a)] = ax[AXES.index(a)] * RAD_PER_DEG
        self.axes = ax
        self.n = [len(a) for a in ax]
        self.stride = [int(np.prod(self.n[k + 1:])) for k in range(len(AXES))]
        # The cells in the table's order whatever order xarray holds them in.
        cell = lambda v: np.asarray(ds[v].transpose(*AXES).values)  # noqa: E731
        self.value_names = tuple(values)
        for v in self.value_names:
            if v not in ds.variables or ds[v].dims != AXES:
                raise ValueError(f"{self.source}: {v}: not a cell value of the table "
                                 f"(a variable over {AXES})")
        vals = np.stack([cell(r).astype(float).ravel() for r in RATIOS + self.value_names],
                        axis=0)
        status = cell("status").astype(np.int32).ravel()
        flags = cell("flags").astype(np.uint32).ravel()
        # A cell that claims success with a non-finite ratio is a failed one.
        claims = status == self._ok
        status = np.where(claims & ~np.all(np.isfinite(vals), axis=0), self._nonfinite, status)
        self.values = vals
        self.status = status.astype(np.int32)
        self.flags = np.where(self.status == self._ok, flags, 0).astype(np.uint32)

    # ---- locating a coordinate (lut.c locate()) --------------------------------

    def _locate(self, a, x):
        ax = self.axes[a]
        n = self.n[a]
        if n == 1:
            return np.zeros(x.shape, dtype=np.intp), np.zeros(x.shape)
        i = np.searchsorted(ax, x, side="right") - 1
        i = np.clip(i, 0, n - 2)
        t = (x - ax[i]) / (ax[i + 1] - ax[i])
        top = t >= 1.0  # x on the upper node (the last one)
        i = np.where(top, i + 1, i)
        t = np.where(top, 0.0, t)
        return i, np.where(t < 0.0, 0.0, t)

    @property
    def wind_speeds(self):
        """The table's wind speeds, m/s."""
        return self.axes[AXES.index("wind_speed")]

    def eval(self, shear, veer, yaw, gain=None, clamp=False, wind_speed=None) -> LookupResult:
        """The ratios at (shear, veer [deg], yaw [deg], gain [table kind;
        None: nominal], wind speed [m/s; None: the table's only one]),
        broadcast against each other."""
        if gain is None:
            gain = self.nominal_gain
        if wind_speed is None:
            ws = self.wind_speeds
            if len(ws) != 1:
                raise ValueError(f"{self.source}: wind_speed: the table has {len(ws)} wind speeds "
                                 f"({ws[0]:g} to {ws[-1]:g} m/s): give wind_speed")
            wind_speed = ws[0]
        xs = np.broadcast_arrays(*(np.asarray(v, dtype=float)
                                   for v in (shear, veer, yaw, gain, wind_speed)))
        shape = xs[0].shape
        # The coordinates in the query's order (QUERY_AXES), angles in rad.
        q = [np.array(v, dtype=float).ravel() for v in xs]
        q[1] = q[1] * RAD_PER_DEG
        q[2] = q[2] * RAD_PER_DEG
        npts = q[0].size
        where = np.zeros(npts, dtype=np.uint32)
        status = np.zeros(npts, dtype=np.int32)
        active = np.ones(npts, dtype=bool)
        na = len(AXES)
        idx = np.zeros((na, npts), dtype=np.intp)
        frac = np.zeros((na, npts))
        # The axes in the query's order, as ys_lut_eval() takes them: the
        # first axis that is not finite or outside decides the status.
        for k, name in enumerate(QUERY_AXES):
            a = AXES.index(name)
            xa = q[k]
            bad = active & ~np.isfinite(xa)
            status[bad] = self._nonfinite
            active &= ~bad
            lo, hi = self.axes[a][0], self.axes[a][-1]
            out = active & ((xa < lo) | (xa > hi))
            if clamp:
                where[out] |= np.uint32(CLAMP_BITS[k])
            else:
                where[out] |= np.uint32(OUTSIDE)
                status[out] = self._range
                active &= ~out
            xa = np.where(active, np.clip(np.where(np.isfinite(xa), xa, lo), lo, hi), lo)
            idx[a], frac[a] = self._locate(a, xa)
        nv = self.values.shape[0]
        res = np.full((nv, npts), np.nan)
        flags = np.zeros(npts, dtype=np.uint32)
        cell_status = np.zeros(npts, dtype=np.int32)
        k = np.flatnonzero(active)
        if k.size:
            v, fl, bad = self._linear(idx[:, k], frac[:, k])
            flags[k] = fl
            where[k] |= np.where(fl != 0, np.uint32(FLAGGED), np.uint32(0))
            failed = bad != 0
            where[k] |= np.where(failed, np.uint32(FAILED), np.uint32(0))
            cell_status[k] = bad
            rc = np.where((bad == self._not_computed) | (bad >= 0), self._not_found, bad)
            status[k] = np.where(failed, rc, self._ok)
            res[:, k] = np.where(failed[None, :], np.nan, v)
        r = [res[q].reshape(shape) for q in range(nv)]
        return LookupResult(r[0], r[1], r[2], r[3], where.reshape(shape), flags.reshape(shape),
                            cell_status.reshape(shape), status.reshape(shape), self,
                            dict(zip(self.value_names, r[4:])))

    def _linear(self, i, t):
        """lut.c eval_linear(): the 2^5 bracketing cells in the table's axis
        order, each used only when its weight along every axis is not zero,
        the weights multiplied axis by axis and the corners summed in
        libcore's order."""
        na = len(AXES)
        npts = i.shape[1]
        v = np.zeros((self.values.shape[0], npts))
        flags = np.zeros(npts, dtype=np.uint32)
        bad = np.zeros(npts, dtype=np.int32)
        wt = [(1.0 - t[a], t[a]) for a in range(na)]
        two = [t[a] > 0.0 for a in range(na)]
        for b in itertools.product((0, 1), repeat=na):
            used = np.ones(npts, dtype=bool)
            off = np.zeros(npts, dtype=np.intp)
            w = None
            for a in range(na):
                if b[a]:
                    used &= two[a]
                off += (i[a] + b[a]) * self.stride[a]
                w = wt[a][b[a]] if w is None else w * wt[a][b[a]]
            off = np.where(used, off, 0)
            st = self.status[off]
            good = used & (st == self._ok)
            bad = np.where(used & (st != self._ok), st, bad)
            flags |= np.where(good, self.flags[off], np.uint32(0))
            v = np.where(good[None, :], v + w[None, :] * self.values[:, off], v)
        return v, flags, bad


def lookup(table, shear, veer, yaw, gain=None, clamp=False, wind_speed=None) -> LookupResult:
    """One-off lookups in `table` (an open_table() Dataset or a Lut); see
    Lut.eval(). A Dataset's Lut is made once and kept with it
    (``ds.yawsweep.lut``)."""
    lut = table if isinstance(table, Lut) else lut_of(table)
    return lut.eval(shear, veer, yaw, gain, wind_speed=wind_speed, clamp=clamp)


def lut_of(ds) -> Lut:
    """The Lut of a Dataset, made on first use and kept by its accessor."""
    return ds.yawsweep.lut


def _register_accessor():
    import xarray as xr

    if hasattr(xr.Dataset, "yawsweep"):
        return

    @xr.register_dataset_accessor("yawsweep")
    class YawsweepAccessor:
        """``ds.yawsweep.lookup(shear, veer, yaw, gain=None, clamp=False,
        wind_speed=None)`` on a table from open_table(); ``ds.yawsweep.lut``
        the prepared Lut, ``ds.yawsweep.turbine`` the turbine it carries,
        ``ds.yawsweep.sources`` the files it was read from, [(sha256, path)]."""

        def __init__(self, ds):
            self._ds = ds
            self._lut = None

        @property
        def lut(self) -> Lut:
            if self._lut is None:
                self._lut = Lut(self._ds)
            return self._lut

        @property
        def turbine(self) -> dict:
            return self.lut.turbine

        @property
        def sources(self) -> list:
            return self.lut.sources

        def lookup(self, shear, veer, yaw, gain=None, clamp=False,
                   wind_speed=None) -> LookupResult:
            return self.lut.eval(shear, veer, yaw, gain, wind_speed=wind_speed, clamp=clamp)


_register_accessor()
