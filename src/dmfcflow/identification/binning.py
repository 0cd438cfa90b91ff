"""Densely logged curves reduced to a current grid before the fit (scales to 1 Hz logging).

A run with more than ``max_points`` points (for example a campaign logged at 1 Hz) is
cut into at most ``max_points`` current bins over its own positive range; each bin
becomes one point: the mean current, voltage, compensated voltage, CO2 and time of its
samples. The open-circuit points (j = 0) of a run become one point. Runs with at most
``max_points`` points are left as they are, so binning never changes a small data set.

The bins are the cells of two grids laid over each other: ``max_points // 2``
equal-width bins in j (the ohmic and mass-transport part of the curve) and the rest
equal-width in ln j (the activation part, eq. 1's ``ln j`` terms). Equal widths in j
alone would put the steep start of the curve into one wide first bin, whose mean
voltage lies about ``0.3 b`` off the curve at its mean current (b the Tafel slope per
e-fold: some 15 mV). Means of narrow bins keep the curve's shape and average the
measurement noise down; the fit's cost then grows with the number of runs, not with
the number of samples.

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
    run's j = 0 points, the others are the cells of the linear and the log grid."""
    j = points["j_A_cm2"].to_numpy(float)
    if (j < 0).any():
        raise ValueError("bin_curves: negative current densities cannot be binned")
    positive = j > 0
    by_run = pd.Series(np.where(positive, j, np.inf)).groupby(codes, sort=False)
    lo = by_run.transform("min").to_numpy()  # smallest positive j of the run
    hi = pd.Series(j).groupby(codes, sort=False).transform("max").to_numpy()
    lo = np.where(np.isfinite(lo), lo, 1.0)
    n_lin = max_points // 2
    n_log = max_points - n_lin
    jj = np.where(positive, j, lo)
    span = hi > lo
    lin = _grid_index(jj - lo, np.where(span, (hi - lo) / n_lin, 1.0), n_lin)
    log = _grid_index(np.log(jj / lo), np.where(span, np.log(hi / lo) / n_log, 1.0), n_log)
    frame = points.assign(_run=codes, _bin=np.where(positive, 1 + lin * n_log + log, 0))
    means = [c for c in MEAN_COLUMNS if c in frame.columns]
    constant = [c for c in frame.columns if c not in (*means, "_run", "_bin")]
    grouped = frame.groupby(["_run", "_bin"], sort=True)
    return grouped[means].mean().join(grouped[constant].first()).reset_index()


def _grid_index(x: np.ndarray, width: np.ndarray, n: int) -> np.ndarray:
    """Bin index 0..n-1 of ``x >= 0`` on an equal-width grid (the end in the last bin)."""
    return np.minimum(np.floor(x / width), n - 1).astype(np.int64)
