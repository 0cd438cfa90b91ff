"""Binning of densely logged curves before the fit (identification.binning)."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from dmfcflow.identification.binning import bin_curves


def dense_run(run_id, n, slope=-2.0, v0=0.7, sigma=0.002, seed=0):
    rng = np.random.default_rng(seed)
    j = np.concatenate([np.zeros(5), np.linspace(0.001, 0.2, n)])
    V = v0 + slope * j + sigma * rng.standard_normal(j.size)
    return pd.DataFrame(
        {
            "run_id": run_id,
            "purpose": "design",
            "seq": 1,
            "t_h": np.linspace(10.0, 11.0, j.size),
            "T_K": 323.0,
            "C_M_mol_L": 1.0,
            "F_M_ccm": 4.5,
            "F_A_sccm": 108.7,
            "j_A_cm2": j,
            "V_V": V,
            "V_comp_V": V + 0.01,
        }
    )


def test_small_runs_are_left_as_they_are():
    points = pd.concat([dense_run("A", 30), dense_run("B", 40, seed=1)], ignore_index=True)
    out, summary = bin_curves(points, 200)
    assert out is points
    assert summary == {
        "max_points_per_run": 200,
        "runs_binned": [],
        "points_before": 80,
        "points_after": 80,
    }


def test_dense_runs_become_bin_means_on_a_current_grid():
    points = pd.concat([dense_run("A", 20000), dense_run("B", 30, seed=1)], ignore_index=True)
    out, summary = bin_curves(points, 100)
    assert summary["runs_binned"] == ["A"] and summary["points_after"] == len(out)
    a = out[out["run_id"] == "A"]
    # 100 current bins plus one open-circuit point, in order of rising current
    assert len(a) == 101 and a["j_A_cm2"].is_monotonic_increasing
    assert a["j_A_cm2"].iloc[0] == 0.0
    # each bin mean lies on the line to well below the single-sample noise (2 mV / sqrt(200))
    residual = a["V_V"] - (0.7 - 2.0 * a["j_A_cm2"])
    assert np.abs(residual).max() < 1e-3
    np.testing.assert_allclose(a["V_comp_V"] - a["V_V"], 0.01, atol=1e-12)
    # constants per run are kept, the small run is untouched, the column order is kept
    assert (a["T_K"] == 323.0).all() and (a["purpose"] == "design").all()
    pd.testing.assert_frame_equal(
        out[out["run_id"] == "B"].reset_index(drop=True),
        points[points["run_id"] == "B"].reset_index(drop=True),
    )
    assert list(out.columns) == list(points.columns)


def test_max_points_must_make_a_grid():
    with pytest.raises(ValueError, match="max_points must be >= 2"):
        bin_curves(dense_run("A", 10), 1)
