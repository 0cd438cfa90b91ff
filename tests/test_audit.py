"""Audit of the printed coefficient set."""

import numpy as np
import pytest

from dmfcflow import audit
from dmfcflow.model.parameters import published_parameters
from dmfcflow.model.semi_empirical import cell_voltage

P = published_parameters()
BOUNDS = {
    "T_K": [298.0, 343.0],
    "C_M_mol_L": [0.25, 2.0],
    "F_M_ccm": [3.5, 5.5],
    "F_A_sccm": [81.2, 140.8],
}


def test_paper_points_columns_and_values():
    t = audit.paper_points_table(P)
    assert list(t.columns) == [
        "point",
        "source",
        "T_K",
        "C_M_mol_L",
        "F_M_ccm",
        "F_A_sccm",
        "j_A_cm2",
        "reported_V_V",
        "reported_min_V",
        "reported_max_V",
        "predicted_V_V",
        "residual_V",
        "within_reported",
    ]
    row = t.set_index("point").loc["case_1_j_min"]
    assert row.reported_V_V == 0.3556
    assert row.predicted_V_V == pytest.approx(cell_voltage(0.02, 323, 0.25, 4, 81.2, P))
    assert row.predicted_V_V == pytest.approx(-0.03713, abs=1e-5)
    reg = t.set_index("point").loc[["regular_j_min", "regular_j_max"], "reported_V_V"]
    assert reg.to_list() == pytest.approx([0.3 * 1.4093, 0.3 * 0.582])
    # 4 Table-2 values, 2 regular-optimum ends, 10 adaptive section ends
    assert t.reported_V_V.notna().sum() == 6 and len(t) == 16
    # the printed set reproduces none of them: it is 0.39-0.50 V too low at every stated point
    stated = t[t.reported_V_V.notna()]
    assert (stated.residual_V < -0.35).all() and (stated.residual_V > -0.55).all()
    assert not t.within_reported.any()


def test_voltage_range_is_the_extreme_of_the_box():
    ranges = audit.voltage_range(P, BOUNDS, [0.02, 0.06], grid_points=5)
    r = ranges[0]
    # a dense random sample never beats the reported extremes
    rng = np.random.default_rng(0)
    X = rng.uniform([298, 0.25, 3.5, 81.2], [343, 2, 5.5, 140.8], size=(20000, 4))
    V = cell_voltage(0.02, *X.T, P)
    assert np.nanmax(V) <= r["V_max_V"] + 1e-9
    assert np.nanmin(V) >= r["V_min_V"] - 1e-9
    assert r["V_max_V"] == pytest.approx(0.0779, abs=1e-3)
    assert r["x_max"] == pytest.approx(
        {"T_K": 343, "C_M_mol_L": 0.25, "F_M_ccm": 5.5, "F_A_sccm": 140.8}, rel=1e-3
    )


def test_band_unreachable_with_printed_set_but_reachable_with_offset():
    out = audit.band_reachability(P, BOUNDS, 0.3, 20, 0.02, 0.06, grid_points=5)
    assert not out["pointwise_reachable"] and out["first_unreachable_j_A_cm2"] == 0.02
    assert not out["single_point_reachable"]
    # shifting V_th by +0.45 V lifts every curve into reach (the audit logic is not
    # simply always "unreachable")
    lifted = audit.band_reachability(
        P.replace(V_th_V=1.66), BOUNDS, 0.3, 20, 0.02, 0.06, grid_points=5
    )
    assert lifted["pointwise_reachable"]


def test_half_unit_of_last_digit():
    assert audit.half_unit_of_last_digit("916.91") == pytest.approx(0.005)
    assert audit.half_unit_of_last_digit("6.6200e-5") == pytest.approx(5e-10)
    assert audit.half_unit_of_last_digit("5.34657e7") == pytest.approx(50.0)
    assert audit.half_unit_of_last_digit("-0.1160") == pytest.approx(5e-5)


def test_rounding_sensitivity_k9_dominates():
    t = audit.paper_points_table(P)
    sens = audit.rounding_sensitivity(P, t)
    summary = audit.rounding_summary(sens)
    top = summary.iloc[0]
    assert top.coefficient == "k9"
    # dV = 5e-5 V/K * T * (ln j + k13 + ...) ~ 5e-5 * 323 * 40 = 0.65 V
    assert top.max_abs_delta_V_V == pytest.approx(5e-5 * 325.3 * 41.8, rel=0.05)
    assert summary.iloc[-1].coefficient.startswith("all")


def test_rounding_cannot_explain_the_paper_values():
    fit = audit.rounding_consistent_fit(P, audit.paper_points_table(P))
    assert fit["printed_rms_residual_V"] == pytest.approx(0.46, abs=0.02)
    # rounding explains the offset but leaves tens of millivolts
    assert 0.03 < fit["rms_residual_V"] < 0.1
