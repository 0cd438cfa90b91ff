"""Densely logged curves reduced to a current grid before the fit (scales to 1 Hz logging).

A run with more than ``max_points`` points (for example a campaign logged at 1 Hz) is
cut into ``max_points`` equal-width current bins over its own range; each bin becomes
one point: the mean current, voltage, compensated voltage, CO2 and time of its
samples. The open-circuit points (j = 0) of a run become one point. Runs with at most
``max_points`` points are left as they are, so binning never changes a small data set.
Means of bins keep the curve's shape (the bins are narrow against its curvature) and
average the measurement noise down; the fit's cost then grows with the number of runs,
not with the number of samples.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

#: Columns averaged within a bin (when present); every other column is constant per run.
MEAN_COLUMNS = ("j_A_cm2", "V_V", "V_comp_V", "co2_ppm", "t_h")


def bin_curves(points: pd.DataFrame, max_points: int) -> tuple[pd.DataFrame, dict]:
    """``points`` with every run of more than ``max_points`` points binned (see module).

    Returns the table (original column order, runs in their original order) and a
    summary ``{"max_points_per_run", "runs_binned", "points_before", "points_after"}``.
    """
    if max_points < 2:
        raise ValueError(f"max_points must be >= 2, got {max_points}")
    sizes = points.groupby("run_id", sort=False)["j_A_cm2"].transform("size")
    dense = sizes > max_points
    summary = {
        "max_points_per_run": int(max_points),
        "runs_binned": sorted(points.loc[dense, "run_id"].astype(str).unique().tolist()),
        "points_before": int(len(points)),
    }
    if not dense.any():
        return points, summary | {"points_after": int(len(points))}
    binned = _bin_dense(points[dense], max_points)
    out = pd.concat([points[~dense], binned])
    order = {run: i for i, run in enumerate(points["run_id"].drop_duplicates())}
    out = out.sort_values(
        ["run_id", "j_A_cm2"], key=lambda c: c.map(order) if c.name == "run_id" else c
    )
    out = out[list(points.columns)].reset_index(drop=True)
    return out, summary | {"points_after": int(len(out))}


def _bin_dense(points: pd.DataFrame, max_points: int) -> pd.DataFrame:
    """One row per (run, current bin); bin 0 holds the run's j = 0 points."""
    j = points["j_A_cm2"].to_numpy(float)
    by_run = points.groupby("run_id", sort=False)["j_A_cm2"]
    lo, hi = by_run.transform("min").to_numpy(float), by_run.transform("max").to_numpy(float)
    width = np.where(hi > lo, (hi - lo) / max_points, 1.0)
    index = 1 + np.minimum(np.floor((j - lo) / width), max_points - 1).astype(int)
    frame = points.assign(_bin=np.where(j == 0.0, 0, index))
    means = [c for c in MEAN_COLUMNS if c in frame.columns]
    constant = [c for c in frame.columns if c not in (*means, "_bin", "run_id")]
    grouped = frame.groupby(["run_id", "_bin"], sort=False)
    return grouped[means].mean().join(grouped[constant].first()).reset_index()
