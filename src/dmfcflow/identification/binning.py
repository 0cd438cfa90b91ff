"""Densely logged curves reduced to a current grid before the fit (scales to 1 Hz logging).

A run with more than ``max_points`` points (for example a campaign logged at 1 Hz) is
cut into ``max_points`` equal-width current bins over its own range; each bin
becomes one point: the mean current (see below), voltage, compensated voltage, CO2
and time of its samples. The open-circuit points (j = 0) of a run become one point.
Runs with at most ``max_points`` points are left as they are, so binning never
changes a small data set.

A bin's current is the geometric mean of its samples' currents, ``exp(mean ln j)``:
the activation terms of eq. 1 are linear in ln j, and with the arithmetic mean the
first bin (the steep start of the curve) would lie about ``0.3 b`` off the curve (b
the Tafel slope per e-fold: some 15 mV); elsewhere the bins are narrow against the
curvature and the two means agree. Equal widths in j keep the weight of each part of
the curve in the fit as in an evenly stepped sparse curve.

The work is a few vectorised passes (the run ids are factorised once, then integer
group-bys), about a second for 10^6 rows; the result is deterministic (stable sorts,
group means in row order).
"""

from __future__ import annotations

import numpy as np
import pandas as pd

#: Columns averaged within a bin (when present); every other column is constant per run.
MEAN_COLUMNS = ("j_A_cm2", "V_V", "V_comp_V", "co2_ppm", "t_h")


def bin_curves(points: pd.DataFrame, max_points: int) -> tuple[pd.DataFrame, dict]:
    """``points`` with every run of more than ``max_points`` points binned (see module).

    Returns the table (original column order, runs in their original order, each run
    by rising current) and a summary ``{"max_points_per_run", "runs_binned",
    "points_before", "points_after"}``. A table without a dense run is returned as is.
    """
    if max_points < 2:
        raise ValueError(f"max_points must be >= 2, got {max_points}")
    # run codes in order of first appearance
    codes, runs = pd.factorize(points["run_id"], sort=False)
    dense_run = np.bincount(codes, minlength=len(runs)) > max_points
    dense = dense_run[codes]
    summary = {
        "max_points_per_run": int(max_points),
        "runs_binned": sorted(str(r) for r in runs[dense_run]),
        "points_before": int(len(points)),
    }
    if not dense.any():
        return points, summary | {"points_after": int(len(points))}
    binned = _bin_dense(points[dense], codes[dense], max_points)
    sparse = points[~dense].assign(_run=codes[~dense])
    out = pd.concat([sparse, binned], ignore_index=True)
    out = out.sort_values(["_run", "j_A_cm2"], kind="mergesort")
    out = out[list(points.columns)].reset_index(drop=True)
    return out, summary | {"points_after": int(len(out))}


def _bin_dense(points: pd.DataFrame, codes: np.ndarray, max_points: int) -> pd.DataFrame:
    """One row per (run, current bin), with the run code ``_run``; bin 0 holds the
    run's j = 0 points. A bin's current is the geometric mean of its samples'."""
    j = points["j_A_cm2"].to_numpy(float)
    if (j < 0).any():
        raise ValueError("bin_curves: negative current densities cannot be binned")
    by_run = pd.Series(j).groupby(codes, sort=False)
    lo, hi = by_run.transform("min").to_numpy(), by_run.transform("max").to_numpy()
    width = np.where(hi > lo, (hi - lo) / max_points, 1.0)
    index = 1 + np.minimum(np.floor((j - lo) / width), max_points - 1).astype(np.int64)
    positive = j > 0
    frame = points.assign(
        _run=codes,
        _bin=np.where(positive, index, 0),
        j_A_cm2=np.log(np.where(positive, j, 1.0)),  # ln j; the j = 0 bin stays 0
    )
    means = [c for c in MEAN_COLUMNS if c in frame.columns]
    constant = [c for c in frame.columns if c not in (*means, "_run", "_bin")]
    grouped = frame.groupby(["_run", "_bin"], sort=True)
    out = grouped[means].mean().join(grouped[constant].first()).reset_index()
    out["j_A_cm2"] = np.where(out["_bin"] > 0, np.exp(out["j_A_cm2"]), 0.0)
    return out
