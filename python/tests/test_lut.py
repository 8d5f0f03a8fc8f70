"""Vectorised lookups against libcore's (`yawsweep lookup --conditions`): on
the test table, on one over three wind speeds, on a table of the layout
before the wind-speed axis, and on a forged one with failed,
never-computed, NaN-with-ok and flagged cells, at random points, on grid
nodes next to those cells, outside the grid and with --clamp: every value
within 1e-12 (in practice the same bits), every `where`, `flags` and status
word the same."""
import hashlib
import json
import os
import shutil
import subprocess

import netCDF4
import numpy as np
import pytest

import yawsweep
from yawsweep.lut import (CLAMPED_WIND_SPEED, FAILED, FLAGGED, OUTSIDE, QUERY_AXES,
                          describe_where)

from conftest import SOURCE, lookup_cli, make_table

RATIOS = ("power_ratio", "rotor_speed_ratio", "torque_ratio", "thrust_ratio")
TOL = 1e-12


def axes_of(ds):
    """The axes in the query's order; the wind speed only when the table has
    several (else the lookups take its only one)."""
    names = QUERY_AXES if ds.sizes["wind_speed"] > 1 else QUERY_AXES[:4]
    return [ds[a].values for a in names]


def conditions(ds, n, seed):
    """n conditions: a third on grid nodes, a third off the nodes inside the
    grid, a third spread a little beyond every edge."""
    rng = np.random.default_rng(seed)
    ax = axes_of(ds)
    out = []
    for k in range(n):
        kind = k % 3
        row = []
        for a in ax:
            lo, hi = a[0], a[-1]
            if kind == 0:
                row.append(rng.choice(a))
            elif kind == 1:
                row.append(rng.uniform(lo, hi))
            else:
                span = hi - lo
                row.append(rng.uniform(lo - 0.08 * span, hi + 0.08 * span))
        out.append(row)
    return np.array(out)


def compare(exe, path, rows, clamp):
    ds = yawsweep.open_table(path)
    got = yawsweep.lookup(ds, rows[:, 0], rows[:, 1], rows[:, 2], rows[:, 3], clamp=clamp,
                          wind_speed=rows[:, 4] if rows.shape[1] > 4 else None)
    want = lookup_cli(exe, path, rows, clamp=clamp)
    assert len(want) == len(rows)
    where, status, flags = got.where_text(), got.status_name(), got.flags_text()
    maxdiff = 0.0
    for j, w in enumerate(want):
        for q in RATIOS:
            g = getattr(got, q)[j]
            if w[q] is None:
                assert np.isnan(g), (j, q, rows[j], g, w)
            else:
                assert abs(g - w[q]) <= TOL, (j, q, rows[j], g, w[q])
                maxdiff = max(maxdiff, abs(g - w[q]))
        assert where[j] == w["where"], (j, rows[j], where[j], w)
        assert status[j] == w["status"], (j, rows[j], status[j], w)
        assert flags[j] == w["flags"], (j, rows[j], flags[j], w)
    return got, maxdiff


@pytest.mark.parametrize("clamp", [False, True])
def test_against_libcore(exe, small_table, clamp):
    rows = conditions(yawsweep.open_table(small_table), 1500, seed=21)
    got, maxdiff = compare(exe, small_table, rows, clamp)
    n_ok = int(got.ok.sum())
    print(f"clamp {clamp}: {len(rows)} lookups, {n_ok} with a value, max |difference| {maxdiff:g}")
    # The points beyond the edges are 8 % of a span beyond each end of every
    # axis: 1 - (1/1.16)^4 = 45 % of them lie outside some axis.
    if clamp:
        assert n_ok == len(rows) and int(got.clamped.sum()) > 150
    else:
        assert 1150 < n_ok < 1400 and int(got.outside.sum()) > 150


def forged(small_table, work):
    path = os.path.join(work, "forged-lut.nc")
    shutil.copy(small_table, path)
    with netCDF4.Dataset(path, "a") as nc:
        # (shear, veer, wind_speed, yaw, gain); the table has one wind speed
        nc["status"][1, 1, 0, 10, 1] = -7          # failed: no_torque_balance_in_range
        nc["power_ratio"][1, 1, 0, 10, 1] = np.nan
        nc["status"][2, 2, 0, 20, 0] = 1           # never computed
        nc["power_ratio"][0, 1, 0, 25, 2] = np.nan  # claims ok, holds NaN
        nc["status"][3, 0, 0, 3, 2] = -9           # solver_failed
        nc["flags"][1, 1, 0, 11, 1] = 8            # stalled, next to the failed cell
        nc["flags"][2, 1, 0, 15, 0] = 16 | 1       # outside_region2, cp_above_betz
        nc["flags"][0, 0, 0, 0, 0] = 32            # momentum_unsolved, a corner
    return path


def near_cells(ds, seed):
    """Points in every cell around the forged ones, on their nodes, and
    between them along one axis only."""
    rng = np.random.default_rng(seed)
    ax = axes_of(ds)
    rows = []
    for c in ((1, 1, 10, 1), (2, 2, 20, 0), (0, 1, 25, 2), (3, 0, 3, 2), (1, 1, 11, 1),
              (2, 1, 15, 0), (0, 0, 0, 0)):
        node = [a[i] for a, i in zip(ax, c)]
        rows.append(node)
        for _ in range(40):
            r = []
            for a, i in zip(ax, c):
                lo, hi = a[max(i - 1, 0)], a[min(i + 1, len(a) - 1)]
                r.append(rng.choice([a[i], rng.uniform(lo, hi)]))
            rows.append(r)
    return np.array(rows)


@pytest.mark.parametrize("clamp", [False, True])
def test_failed_and_flagged_cells(exe, small_table, work, clamp):
    path = forged(small_table, work)
    ds = yawsweep.open_table(path)
    rows = np.vstack([near_cells(ds, 7), conditions(ds, 300, seed=8)])
    got, maxdiff = compare(exe, path, rows, clamp)
    assert int(got.failed.sum()) > 40 and int(got.flagged.sum()) > 40
    names = set(got.status_name()[got.failed])
    assert {"not_found", "no_torque_balance_in_range", "value_not_finite",
            "solver_failed"} <= names, names
    # No value is ever a mix: a failed lookup has NaN in every ratio.
    for q in RATIOS:
        assert np.all(np.isnan(getattr(got, q)[got.failed]))
    print(f"forged table, clamp {clamp}: {int(got.failed.sum())} failed, "
          f"{int(got.flagged.sum())} flagged of {len(rows)}; max |difference| {maxdiff:g}")


def test_nodes_and_rules(small_table, work):
    ds = yawsweep.open_table(small_table)
    # On a node the value is the table's own.
    r = yawsweep.lookup(ds, 0.2, 10.0, -14.0, 1.1)
    assert r.power_ratio == float(ds["power_ratio"].sel(shear=0.2, veer=10.0, yaw=-14.0, gain=1.1))
    assert r.status == 0 and r.where == 0 and describe_where(r.where) == "inside"
    # Broadcasting: a yaw sweep at one profile, the nominal gain by default.
    r = ds.yawsweep.lookup(0.1, 10.0, np.array([[-30.0, 0.0, 30.0]]))
    assert r.power_ratio.shape == (1, 3) and r.power_ratio[0, 1] == 1.0
    # NaN coordinates: value_not_finite, no value; outside: out of range.
    r = yawsweep.lookup(ds, [np.nan, 0.1, 0.1], [0.0, np.inf, 0.0], [0.0, 0.0, 31.0])
    assert list(r.status_name()) == ["value_not_finite", "value_not_finite",
                                     "value_out_of_range"]
    assert np.all(np.isnan(r.power_ratio)) and r.where[2] == OUTSIDE
    # The accessor keeps one Lut per Dataset.
    assert ds.yawsweep.lut is ds.yawsweep.lut
    path = forged(small_table, work)
    f = yawsweep.open_table(path)
    r = yawsweep.lookup(f, 0.1, 10.0, -10.0, 1.0)   # the failed node itself
    assert r.where == FAILED and r.cell_status == -7 and r.status == -7
    r = yawsweep.lookup(f, 0.1, 10.0, -8.0, 1.0)    # the flagged node beside it
    assert r.where == FLAGGED and r.flags == 8 and r.status == 0 and np.isfinite(r.power_ratio)
    r = yawsweep.lookup(f, 0.1, 10.0, -9.0, 1.0)    # between the two: uses the failed one
    assert r.where == FAILED | FLAGGED and np.isnan(r.power_ratio)
    assert describe_where(r.where) == "failed,flagged"


def test_absolute_gain_table(exe, work):
    """A table over absolute gains: the nominal gain is K_0 (the file's
    turbine_k0), between the nodes, as `yawsweep lookup` takes it by default."""
    from conftest import HERE, make_table, lookup_cli

    path = make_table(os.path.join(HERE, "data", "absolute-gain.yaml"),
                      os.path.join(work, "absolute-gain.nc"), exe)
    ds = yawsweep.open_table(path)
    k0 = float(ds.attrs["turbine_k0"])
    assert yawsweep.nominal_gain(ds) == k0 and 1.9e6 < k0 < 2.0e6
    rows = np.array([(0.1, 10.0, y, k0) for y in (-10.0, -2.5, 0.0, 7.0)])
    want = lookup_cli(exe, path, rows)
    got = yawsweep.lookup(ds, rows[:, 0], rows[:, 1], rows[:, 2])   # gain: nominal
    for j, w in enumerate(want):
        assert abs(got.power_ratio[j] - w["power_ratio"]) <= TOL and w["gain"] == k0
    import json
    import subprocess

    r = subprocess.run([exe, "lookup", path, "--shear", "0.1", "--veer", "10", "--yaw", "-2.5",
                        "--format", "json"], capture_output=True, text=True, check=True)
    row = json.loads(r.stdout)["lookups"][0]    # no --gain: the nominal one
    assert row["gain"] == k0 and abs(row["power_ratio"] - got.power_ratio[1]) <= TOL
    assert row["wind_speed"] == 8.0
    # At gamma 0 and K_0 every ratio is 1 only to the interpolation in gain:
    # K_0 is not a node.
    assert abs(got.power_ratio[2] - 1.0) < 1e-2


@pytest.mark.parametrize("clamp", [False, True])
def test_wind_speeds_against_libcore(exe, winds_table, clamp):
    """Five axes: random conditions, nodes and beyond the edges of every axis
    (the wind speed too), the same as libcore's."""
    ds = yawsweep.open_table(winds_table)
    assert ds.sizes["wind_speed"] == 3 and list(ds["wind_speed"].values) == [6.0, 9.0, 12.0]
    assert ds["power_ratio"].dims == ("shear", "veer", "wind_speed", "yaw", "gain")
    rows = conditions(ds, 1200, seed=33)
    got, maxdiff = compare(exe, winds_table, rows, clamp)
    print(f"three wind speeds, clamp {clamp}: {int(got.ok.sum())} of {len(rows)} with a value, "
          f"max |difference| {maxdiff:g}")
    if clamp:
        assert int(((got.where & CLAMPED_WIND_SPEED) != 0).sum()) > 50
    # A table of several wind speeds needs one.
    with pytest.raises(ValueError, match="wind_speed: the table has 3 wind speeds"):
        yawsweep.lookup(ds, 0.1, 10.0, 0.0)
    r = yawsweep.lookup(ds, 0.1, 10.0, 0.0, wind_speed=[6.0, 7.5, 12.0, 13.0])
    assert list(r.status_name()) == ["ok", "ok", "ok", "value_out_of_range"]
    assert np.all(r.power_ratio[:3] == 1.0)
    r = yawsweep.lookup(ds, 0.1, 10.0, 0.0, wind_speed=13.0, clamp=True)
    assert r.where & CLAMPED_WIND_SPEED and describe_where(r.where).startswith(
        "clamped:wind_speed")


def test_four_axis_table(exe):
    """A table of the layout before the wind-speed axis (tests/data/tables,
    written by that version) opens as one wind speed, its u_hub, and looks up
    as libcore does; it carries no turbine attributes but its gearbox ratio."""
    path = os.path.join(SOURCE, "tests", "data", "tables", "four-axis.nc")
    with netCDF4.Dataset(path) as nc:
        assert "wind_speed" not in nc.dimensions and float(nc.u_hub) == 9.0
    ds = yawsweep.open_table(path)
    assert ds.sizes["wind_speed"] == 1 and float(ds["wind_speed"][0]) == 9.0
    assert ds["power_ratio"].dims == ("shear", "veer", "wind_speed", "yaw", "gain")
    assert ds["aligned_status"].dims == ("shear", "veer", "wind_speed")
    assert ds["pp_all"].dims == ("shear", "veer", "wind_speed")
    rows = conditions(ds, 300, seed=5)
    got, maxdiff = compare(exe, path, rows, False)
    assert int(got.ok.sum()) > 100
    t = ds.yawsweep.turbine
    assert np.isnan(t["rotor_diameter"]) and np.isnan(t["hub_height"]) and t["gearbox_ratio"] > 0
    r = yawsweep.lookup(ds, 0.0, 0.0, 0.0, wind_speed=8.0)
    assert r.status_name()[()] == "value_out_of_range"


def test_turbine_attributes(small_table):
    """The turbine the table carries, as the job's turbine has it."""
    ds = yawsweep.open_table(small_table)
    t = ds.yawsweep.turbine
    assert 100.0 < t["rotor_diameter"] < 200.0 and t["hub_height"] > t["rotor_diameter"] / 2
    assert t["rated_power"] > 1e6 and t["gearbox_ratio"] > 0
    assert t["tilt_deg"] == 0.0 and t["cone_deg"] == 0.0
    assert ds.yawsweep.lut.turbine == t


def test_turbine_sources(exe, work):
    """The files the turbine was read from, as `yawsweep turbine` lists
    them (the project's OpenFAST deck fixture: nine files, the .fst first);
    none for the built-in turbine; an attribute that is not such a list is
    an error naming it."""
    deck = os.path.join(SOURCE, "tests", "data", "parsers", "fst", "Turbine", "Turbine.fst")
    job = os.path.join(work, "sources.yaml")
    with open(job, "w") as f:
        f.write(f"name: sources\nturbine: {deck}\nmodel: {{preset: paper, resolution: "
                "{radial: 12, azimuth: 8}}\ngrid:\n  shear: [0.0, 0.2]\n  veer_deg: [0]\n"
                "  yaw_deg: [-10, 0, 10]\n  gain: [1.0]\n")
    ds = yawsweep.open_table(make_table(job, os.path.join(work, "sources.nc"), exe))
    got = ds.yawsweep.sources
    assert len(got) == 9 and got[0][1] == deck
    for digest, path in got:
        with open(path, "rb") as f:
            assert hashlib.sha256(f.read()).hexdigest() == digest, path
    listed = subprocess.run([exe, "turbine", deck, "--format", "json"], check=True,
                            capture_output=True, text=True).stdout
    assert [(s["sha256"], s["path"]) for s in json.loads(listed)["sources"]] == got
    bad = ds.copy()
    bad.attrs["turbine_sources"] = got[0][0] + " " + got[0][1] + "\n"
    with pytest.raises(yawsweep.TableError, match="turbine_sources line 1"):
        yawsweep.table.sources(bad)
    bad.attrs["turbine_sources"] = got[0][0].upper() + "  x\n"
    with pytest.raises(yawsweep.TableError, match="turbine_sources line 1"):
        yawsweep.table.sources(bad)


def test_builtin_turbine_has_no_sources(small_table):
    assert yawsweep.open_table(small_table).yawsweep.sources == []
