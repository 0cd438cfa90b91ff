"""Degradation regression and compensation on synthetic campaigns with a known drift."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from dmfcflow.data import degradation as dg

J_GRID = [0.0, 0.01, 0.02, 0.03, 0.04, 0.05, 0.06]


def curve(j):
    """A fresh-cell I-V curve (V) of the reference point."""
    return 0.62 - 0.06 * np.log1p(j / 0.002) - 1.2 * j


def campaign(slope_V_h, slope_j=0.0, n_runs=20, sigma=0.002, seed=0, hours_per_run=6.0):
    """Degradation runs G01.. spread over the campaign, with design runs in between.

    The true voltage loss rate is ``slope_V_h + slope_j * j`` (V/h).
    """
    rng = np.random.default_rng(seed)
    runs, pts = [], []
    t = 0.0
    for i in range(n_runs):
        for kind, run_id in (("design", f"D{i + 1:02d}"), ("degradation", f"G{i + 1:02d}")):
            runs.append(
                dict(
                    run_id=run_id,
                    purpose=kind,
                    seq=len(runs) + 1,
                    start_h=t,
                    T_K=323.0,
                    C_M_mol_L=1.0,
                    F_M_ccm=4.5,
                    F_A_sccm=108.7,
                )
            )
            j = np.linspace(0.0, 0.07, 15)
            t_pts = t + np.linspace(0.0, 0.5, j.size)
            V = curve(j) + (slope_V_h + slope_j * j) * t_pts + rng.normal(0, sigma, j.size)
            pts += [
                dict(run_id=run_id, t_h=tt, j_A_cm2=jj, V_V=vv, V_true0=v0)
                for tt, jj, vv, v0 in zip(t_pts, j, V, curve(j))
            ]
            t += hours_per_run
    return pd.DataFrame(runs), pd.DataFrame(pts)


def test_recovers_known_linear_drift_and_compensates():
    runs, pol = campaign(-2.0e-3, sigma=0.002)
    ids = dg.degradation_run_ids(runs)
    assert ids == [f"G{i:02d}" for i in range(1, 21)]
    readings = dg.curve_readings(pol, ids, J_GRID)
    fit = dg.fit_degradation(readings)
    assert fit.method == "common"
    assert fit.common_slope_V_h == pytest.approx(-2.0e-3, rel=0.03)
    assert abs(fit.common_slope_V_h + 2.0e-3) < 4 * fit.common_slope_se_V_h
    assert np.allclose(fit.table["slope_V_h"], -2.0e-3, rtol=0.1)
    comp = dg.compensate(pol.drop(columns="V_true0"), runs, fit, reference_time_h=0.0)
    assert list(comp.columns) == list(dg.COMPENSATED_COLUMNS)
    merged = comp.merge(pol[["run_id", "j_A_cm2", "V_true0"]], on=["run_id", "j_A_cm2"])
    # compensated to the fresh cell: only the noise (and the slope error) remain
    err = merged["V_comp_V"] - merged["V_true0"]
    assert np.sqrt(np.mean(err**2)) < 1.5 * 0.002
    assert abs(err.mean()) < 1e-3
    # before compensation the late runs are far below the fresh curve
    assert (merged["V_V"] - merged["V_true0"]).min() < -0.2


def test_reference_time_shifts_the_compensation():
    runs, pol = campaign(-1.0e-3, sigma=0.0)
    fit = dg.fit_degradation(dg.curve_readings(pol, dg.degradation_run_ids(runs), J_GRID))
    c0 = dg.compensate(pol, runs, fit, 0.0)
    c100 = dg.compensate(pol, runs, fit, 100.0)
    np.testing.assert_allclose(c100["V_comp_V"] - c0["V_comp_V"], -1.0e-3 * 100.0, rtol=1e-6)


def test_detects_a_current_dependent_slope():
    runs, pol = campaign(-1.0e-3, slope_j=-0.05, sigma=0.001)
    readings = dg.curve_readings(pol, dg.degradation_run_ids(runs), J_GRID)
    fit = dg.fit_degradation(readings, alpha=0.05)
    assert fit.slope_depends_on_j
    assert fit.trend_p_value < 1e-6
    assert fit.method == "linear_j"
    s0, s1 = fit.trend_slope_V_h
    assert abs(s0 + 1.0e-3) < 4 * fit.trend_slope_se_V_h[0]
    assert abs(s1 + 0.05) < 4 * fit.trend_slope_se_V_h[1]
    j = np.array(J_GRID)
    np.testing.assert_allclose(fit.slope_V_h(j), -1.0e-3 - 0.05 * j, atol=1e-4)
    per_j = dg.fit_degradation(readings, slope_model="per_j")
    np.testing.assert_allclose(per_j.slope_V_h(j), -1.0e-3 - 0.05 * j, atol=3e-4)
    forced = dg.fit_degradation(readings, slope_model="common")
    assert forced.method == "common"
    assert np.ptp(forced.slope_V_h(j)) == 0


def test_uniform_drift_keeps_the_common_slope():
    # the trend test keeps its level: seeded campaigns with a uniform drift
    rejected = [
        dg.fit_degradation(
            dg.curve_readings(pol, dg.degradation_run_ids(runs), J_GRID)
        ).slope_depends_on_j
        for runs, pol in (campaign(-1.0e-3, seed=s) for s in range(10))
    ]
    assert sum(rejected) <= 2


def test_readings_do_not_extrapolate():
    pol = pd.DataFrame(
        dict(run_id="G1", t_h=[0.0, 0.1, 0.2], j_A_cm2=[0.0, 0.01, 0.03], V_V=[0.6, 0.4, 0.3])
    )
    out = dg.curve_readings(pol, ["G1"], [0.0, 0.02, 0.05])
    assert out["j_A_cm2"].tolist() == [0.0, 0.02]
    assert out["V_V"].tolist() == pytest.approx([0.6, 0.35])
    assert out["t_h"].tolist() == pytest.approx([0.0, 0.15])


def test_too_few_degradation_runs_is_an_error():
    runs, _ = campaign(-1e-3, n_runs=2)
    with pytest.raises(dg.DegradationError, match="at least 3 runs of purpose 'degradation'"):
        dg.degradation_run_ids(runs)
    with pytest.raises(dg.DegradationError, match="slope_model"):
        dg.fit_degradation(
            pd.DataFrame(columns=["run_id", "j_A_cm2", "t_h", "V_V"]), slope_model="quadratic"
        )


def test_compensated_table_is_read_with_its_own_types(tmp_path):
    path = tmp_path / "polarization_compensated.csv"
    path.write_text(
        "run_id,purpose,seq,t_h,T_K,C_M_mol_L,F_M_ccm,F_A_sccm,j_A_cm2,V_V,V_comp_V\n"
        "007,design,1,0.5,323,1,4.5,108.7,0,0.55,0.56\n"
    )
    table = dg.read_compensated(path)
    assert table["run_id"].tolist() == ["007"]  # inferred, it would be the integer 7
    assert table["T_K"].dtype == np.float64 and table["seq"].dtype == np.int64
    path.write_text("run_id,purpose,seq\n007,design,1\n")
    with pytest.raises(dg.DegradationError, match=r"polarization_compensated.csv: missing"):
        dg.read_compensated(path)
    path.write_text("run_id,purpose,seq,t_h\n007,design,1,soon\n")
    with pytest.raises(dg.DegradationError, match=r"polarization_compensated.csv: .*'soon'"):
        dg.read_compensated(path)
