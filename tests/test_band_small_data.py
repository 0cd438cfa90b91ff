"""Small data sets through the band's stage (issue 23, guard rails). Slow tier (no
Snakemake; `pytest -m slow`, run by .ci/run with the workflow tier).

Two held-out cases, built here from the default virtual bench (bench_v3; small and local:
the own-data work keeps its own lab-data tier):

* a lab's 12-run polarization-only set: 12 design runs, no hfr.csv, no j = 0 point;
* 4 runs of measured-like curves: 4 operating points, 3 mV noise
  and an open-circuit point each.

Each must run through the fit, the refits and the scenario band to a band or to the
margin with its reason stated, never to an anonymous failure; the robust solve on
whatever band results gives a strategy that records the band. The bootstrap this
replaced gave coefficients up to 3.9e26 and a band of +191/-203 % of V_set on the first,
and stopped the workflow on the second. On bench_v3 the first stopped in the fit's own
cross-validation (ConvergenceError: a fold without 3 of its operating points runs every
start past fit.max_nfev along the flat mu-nu valley); the fit now returns such a fold's
best stalled point with the reason (docs/uncertainty.md, "Small data").
"""

from __future__ import annotations

import functools

import numpy as np
import pandas as pd
import pytest
from test_band import BOUNDS, REQ, ROB
from test_decision import PROFILES, RULE, SCENARIO, _files, _reach, _row, _schema, _table

from dmfcflow.bench.campaign_tables import DESIGN_RUNS
from dmfcflow.bench.channel import solve
from dmfcflow.bench.parameters import load_bench_parameters
from dmfcflow.decision.card import decision_card
from dmfcflow.identification import band
from dmfcflow.identification.band_modes import band_summary, refit_stage, scenario_band
from dmfcflow.identification.coverage import band_coverage, plant_voltages, window_sample
from dmfcflow.identification.pipeline import identify
from dmfcflow.model.parameters import load_parameter_set
from dmfcflow.strategy.problems import DecisionBounds, model_voltage_fn
from dmfcflow.strategy.requirements import Scenario
from dmfcflow.strategy.robust import finish, robust_voltage_fn, uncertainty_of
from dmfcflow.strategy.solve import solve_strategy

# Fits of whole small campaigns (about 12 s of fits in the module's cases): the slow tier.
pytestmark = pytest.mark.slow

# the band's settings as shipped (config robustness), with the unit tests' window
ROBUSTNESS = ROB | {
    "confidence": 0.95,
    "seed": 20190102,
    "cv_folds": 20,
    "n_starts": 0,
    "max_decades": 3.0,
}
PUBLISHED = load_parameter_set("yang_printed")


def bench_runs(points, j_step, noise_V, seed, ocv):
    """Compensated-table rows of the default bench's curves at ``points`` (T, C_M, F_M,
    F_A), from j_step (or 0) in steps of j_step up to 0.05 V, with Gaussian noise."""
    bench = load_bench_parameters(None)
    rng = np.random.default_rng(seed)
    rows = []
    for i, x in enumerate(points):
        j = np.arange(0.0 if ocv else j_step, 0.5, j_step)
        V = np.asarray(solve(j, *x, bench).V_V, float)
        keep = np.isfinite(V) & (V > 0.05)
        for jj, vv in zip(j[keep], V[keep] + rng.normal(0, noise_V, keep.sum()), strict=True):
            rows.append(
                dict(
                    run_id=f"L{i + 1:02d}",
                    purpose="design",
                    seq=i + 1,
                    t_h=float(i),
                    T_K=x[0],
                    C_M_mol_L=x[1],
                    F_M_ccm=x[2],
                    F_A_sccm=x[3],
                    j_A_cm2=jj,
                    V_V=vv,
                    V_comp_V=vv,
                )
            )
    return pd.DataFrame(rows)


#: the fit's settings (as rule fit_model, small budgets)
FIT = dict(
    train_purposes=["design"],
    validation_purposes=["validation"],
    V_th_V=1.21,
    n_starts=4,
    seed=1,
    max_nfev=400,
    n_screened=2,
    n_screen=100,
    cv_n_starts=1,
    bounds=BOUNDS,
    box_j_A_cm2=[0.06],
    box_grid_points=3,
)


def fit_and_refit(comp, **fit):
    """The fit (FIT with ``fit`` overrides) and the band's refits of ``comp``."""
    result = identify(comp, None, PUBLISHED, **(FIT | fit))
    ensemble, intervals, table, verdict = refit_stage(
        result.residuals,
        None,
        PUBLISHED,
        result.params,
        result.summary,
        robustness=ROBUSTNESS,
        coefficients="fitted",
        V_th_V=1.21,
        max_nfev=400,
        bounds=BOUNDS,
    )
    return result, ensemble, table, verdict


def through_the_band(comp, cv_folds):
    """fit, refits and the scenario band."""
    result, ensemble, table, verdict = fit_and_refit(comp, cv_folds=cv_folds)
    doc = scenario_band(
        "paper_baseline", REQ, ROBUSTNESS, verdict, table if len(table) else None, result.params
    )
    return result, ensemble, table, verdict, doc


POLARIZATION_ONLY = [tuple(r[1:]) for r in DESIGN_RUNS[:12]]
MEASURED_LIKE = [
    (323.0, 1.0, 4.5, 108.7),
    (333.0, 0.5, 5.0, 125.2),
    (313.0, 1.5, 4.0, 93.6),
    (343.0, 1.0, 5.5, 140.8),
]


@functools.cache
def run_case(name):
    """One held-out case through the band's stage (computed once per process)."""
    if name == "polarization_only_12":
        comp = bench_runs(POLARIZATION_ONLY, 0.005, 0.002, seed=1, ocv=False)
        return through_the_band(comp, cv_folds=4)
    comp = bench_runs(MEASURED_LIKE, 0.0025, 0.003, seed=2, ocv=True)
    return through_the_band(comp, cv_folds=2)


@pytest.fixture(params=["polarization_only_12", "measured_like_4"])
def case(request):
    return request.param, run_case(request.param)


def test_small_sets_end_in_a_band_or_a_stated_fallback(case):
    name, (result, ensemble, table, verdict, doc) = case
    assert doc["mode_used"] in ("calibrated", "margin")
    if doc["mode_used"] == "margin":
        assert doc["fallback_reason"], name
        assert doc["margin_V"] == pytest.approx(0.05 * REQ["V_set_V"])
    else:  # a calibrated band on a small set is no wider than the requirement band
        assert doc["calibration"]["mean_half_width_V"] <= doc["requirement_half_width_V"]
    # no member that diverged reaches the band: every kept coefficient within max_decades
    members = ensemble[ensemble["member"] != "fitted"]
    for _, row in members.iterrows():
        k = row[[f"k{i}" for i in range(1, 25)]].to_numpy(float)
        ref = np.maximum(np.abs(result.params.k), np.abs(PUBLISHED.k))
        assert np.all(np.abs(k) <= ref * 10 ** ROBUSTNESS["max_decades"] + 1e-12)
    summary = band_summary(verdict, {"paper_baseline": doc}, None, 0.05)
    assert summary["label"] == "engineering margin"  # no plant: never called 95 %
    assert summary["mode_used"] == doc["mode_used"]
    if not verdict["identification_ok"]:
        assert "do not identify" in summary["fallback_reason"]


def test_the_measured_like_set_is_not_identified_and_says_so():
    result, ensemble, table, verdict, doc = run_case("measured_like_4")
    # 4 operating points for 16 closed-circuit parameters: refitted without one, the
    # model does not predict it; a verdict of its own, not an anonymous "infeasible"
    assert not verdict["calibration_possible"] and not verdict["identification_ok"]
    assert doc["mode_used"] == "margin"
    assert doc["fallback_reason"].startswith("the data do not identify the model")
    # the stated margin is far below what the out-of-sample residuals show: said so
    assert doc["out_of_sample_quantile_V"] > doc["margin_V"]
    assert any("smaller than the 0.95 quantile" in w for w in doc["warnings"])


def test_robust_solve_on_the_resulting_band_names_it(case):
    name, (result, ensemble, table, verdict, doc) = case
    fitted, members = band.ensemble_sets(ensemble)
    unc = uncertainty_of(doc, fitted, members)
    nominal = model_voltage_fn(result.params)
    sc = Scenario("paper_baseline", **REQ)
    bounds = DecisionBounds.from_mapping(BOUNDS)
    fn = robust_voltage_fn(nominal, unc, sc.V_set_V)
    settings = dict(pop_size=12, n_gen=4, seed=1, j_grid_points=11, restarts=0)
    s = solve_strategy("regular", sc, fn, bounds, "GA", **settings)
    out = finish(s, "regular", nominal, unc, robust=True)
    assert out.status in ("ok", "infeasible", "infeasible_at_confidence")
    assert out.robust_details["band_mode"] == doc["mode_used"]
    assert out.robust_details["identification_ok"] == verdict["identification_ok"]
    if doc["mode_used"] == "margin":
        assert out.robust_details["margin_V"] == pytest.approx(doc["margin_V"])
    # a strategy held on a model the data do not identify says so in its message
    unidentified = verdict["identification_ok"] is False
    assert out.message.startswith("the data do not identify the model") == unidentified


def test_the_polarization_only_set_fits_and_states_what_it_does_not_pin_down():
    result, ensemble, table, verdict, doc = run_case("polarization_only_12")
    summary = result.summary
    # the full fit converges, with the limiting current's activation temperature on
    # its bound: no curve approaches the limiting current at two temperatures
    assert summary["parameters_on_bound"] == ["k16"]
    assert "fallbacks" not in summary or "closed_circuit" not in summary["fallbacks"]
    # one 4-fold CV fold (3 of the 12 points held out) stalls along the mu-nu valley:
    # its best point predicts, and the reason is stated, not raised
    cv = summary["cross_validation"]
    assert cv["failed_folds"] == [] and len(cv["unconverged_folds"]) == 1
    message = cv["unconverged_folds"][0]["message"]
    rmse = {k: summary["rmse_V"][k] for k in ("training", "cross_validation")}
    print(message, rmse, verdict["identification"], doc["calibration"], sep="\n")  # -s
    assert "flat along mu and nu" in message and "do not identify these parameters" in message
    assert any(w.startswith("cross-validation: in 1 of 4 folds") for w in summary["warnings"])
    assert np.isfinite(cv["rmse_V"])
    # the band's own leave-one-point-out refits converge and predict within 2x the fit
    ident = verdict["identification"]
    assert verdict["identification_ok"] and verdict["calibration_possible"]
    assert ident["n_bad_folds"] == 0 and ident["parameters_on_bound"] == ["k16"]
    assert ident["out_of_fold_rmse_V"] < 2.0 * ident["training_rmse_V"]
    # ... so the band is calibrated, and the verdict says what the fit leaves open
    assert doc["mode_used"] == "calibrated" and doc["fallback_reason"] is None
    assert any("leaves k16 on its bound" in w for w in verdict["warnings"])
    assert any("stalled unconverged" in w for w in verdict["warnings"])
    summary_doc = band_summary(verdict, {"paper_baseline": doc}, None, 0.05)
    assert summary_doc["identification_ok"] and summary_doc["mode_used"] == "calibrated"
    assert any("leaves k16 on its bound" in w for w in summary_doc["warnings"])


def test_the_polarization_only_band_covers_the_bench_in_its_window():
    """The calibrated band of 12 runs, against the noise-free bench that made them: the
    calibration holds where the fit cannot pin k16 (pytest -s prints the numbers)."""
    result, ensemble, table, verdict, doc = run_case("polarization_only_12")
    fitted, members = band.ensemble_sets(ensemble)
    unc = uncertainty_of(doc, fitted, members)
    window = band.OperatingWindow(
        REQ["V_set_V"], REQ["band_pct"], REQ["j_min_A_cm2"], REQ["j_max_A_cm2"], 2.0
    )
    X, j = window_sample(BOUNDS, window, 300, 9, seed=20230)
    V = plant_voltages(load_bench_parameters(None), X, j)
    c = band_coverage(unc, fitted, X, j, V, window, ROBUSTNESS["confidence"])
    print(c)
    assert c["n_points"] > 1000
    assert 0.90 <= c["coverage"] <= 0.995
    assert c["mean_half_width_mV"] <= 1.3 * c["true_error_quantile_mV"]


def _card_of(case_name, plant):
    """The decision card of a strategy that holds its band with room on ``plant``,
    under the band facts of a case."""
    result, ensemble, table, verdict, doc = run_case(case_name)
    facts = band_summary(verdict, {SCENARIO.name: doc}, None, 0.05)
    rows = _table(_row("adaptive_GA", plant=plant))
    return decision_card(SCENARIO, rows, RULE, PROFILES, plant, _files(rows), _reach(1.0), facts)


def test_the_card_on_a_model_that_is_not_identified_says_so():
    import jsonschema

    card = _card_of("measured_like_4", "model-based")
    jsonschema.validate(card, _schema())
    # with the unidentified model as its own plant, holding the band proves nothing
    assert card["recommended"] is None
    assert card["verdict"]["cause"] == "identification"
    assert card["verdict"]["sentence"].startswith("the data do not identify the model")
    assert card["band"]["identification_ok"] is False
    assert card["band"]["label"] == "engineering margin"
    # a check on an independent plant (the bench) still stands on its own evidence,
    # and an identified model is its own plant as before
    assert _card_of("measured_like_4", "bench")["recommended"]["label"] == "adaptive_GA"
    assert _card_of("polarization_only_12", "model-based")["verdict"]["cause"] is None


def test_a_fit_that_stalls_is_not_identified_and_falls_back_to_the_margin():
    # 9 of the 12 points (the CV fold that stalls), 2 starts: the full fit itself stalls
    comp = bench_runs(POLARIZATION_ONLY, 0.005, 0.002, seed=1, ocv=False)
    comp = comp[~comp["run_id"].isin(["L04", "L07", "L09"])]
    fit = dict(n_starts=1, seed=2, n_screened=0, n_screen=0, cv_folds=0, cv_n_starts=0)
    result, ensemble, table, verdict = fit_and_refit(comp, **fit)
    assert not result.fit.closed.converged
    flat = result.fit.closed.flat
    print(flat)  # pytest -s shows where the cost is flat
    assert flat["parameters"] == ["mu", "nu"] and flat["gauss_newton_gain"] < 0.01
    stalled = result.summary["fallbacks"]["closed_circuit"]
    assert stalled.startswith("no start converged within fit.max_nfev = 400 evaluations")
    assert f"closed circuit: {stalled}" in result.summary["warnings"]
    assert not verdict["identification_ok"] and verdict["refits"] is None
    assert verdict["reason"].startswith(
        "the data do not identify the model: the closed-circuit fit: no start converged"
    )
    doc = scenario_band("paper_baseline", REQ, ROBUSTNESS, verdict, None, result.params)
    assert doc["mode_used"] == "margin" and doc["fallback_reason"] == verdict["reason"]
    facts = band_summary(verdict, {"paper_baseline": doc}, None, 0.05)
    assert facts["fallback_reason"].startswith("the data do not identify the model")
