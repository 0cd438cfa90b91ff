"""Coverage of the shipped data's band against the noise-free bench (issue 23, "Done
when"). Slow tier (-m slow): the shipped campaign is compensated and fitted with the shipped
config (as rules preprocess_degradation, fit_model and fit_uncertainty do), then each
scenario's band is calibrated and its coverage measured on 1,000 seeded operating points
x 9 current densities in the scenario's operating window (docs/uncertainty.md). The
test measures: it pins no number of the data, only the issue's tolerances."""

from __future__ import annotations

import numpy as np
import pytest
import yaml
from conftest import ROOT

from dmfcflow.bench.parameters import bench_parameter_file, load_bench_parameters
from dmfcflow.data import availability
from dmfcflow.data.degradation import (
    compensate,
    curve_readings,
    degradation_run_ids,
    fit_degradation,
)
from dmfcflow.data.rawdata import read_table
from dmfcflow.identification.band import OperatingWindow, ensemble_sets
from dmfcflow.identification.band_modes import refit_stage, scenario_band
from dmfcflow.identification.coverage import band_coverage, plant_voltages, window_sample
from dmfcflow.identification.pipeline import identify
from dmfcflow.model.parameters import load_parameter_set
from dmfcflow.strategy.robust import uncertainty_of

# the shipped campaign fitted and refitted at the shipped budgets: a slow-tier check
pytestmark = pytest.mark.slow

CONFIG = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
RAW = ROOT / "data" / "raw"
# degradation.reference_time_h: null is the start of the campaign, as the workflow resolves it
REFERENCE_H = availability.reference_time(
    CONFIG["degradation"]["reference_time_h"], availability.facts(RAW)
)[0]


@pytest.fixture(scope="module")
def shipped_band():
    """The shipped data's fit, refits and calibration table (shipped config)."""
    runs = read_table(RAW / "runs.csv", "runs")
    pol = read_table(RAW / "polarization.csv", "polarization")
    hfr = read_table(RAW / "hfr.csv", "hfr")
    deg, fit, model = CONFIG["degradation"], CONFIG["fit"], CONFIG["model"]
    readings = curve_readings(pol, degradation_run_ids(runs), deg["j_A_cm2"])
    trend = fit_degradation(readings, alpha=deg["alpha"], slope_model=deg["slope_model"])
    comp = compensate(pol, runs, trend, REFERENCE_H)
    published = load_parameter_set(model["published_set"])
    result = identify(
        comp,
        hfr,
        published,
        train_purposes=fit["train_purposes"],
        validation_purposes=fit["validation_purposes"],
        V_th_V=model["V_th_V"],
        n_starts=fit["n_starts"],
        seed=fit["seed"],
        max_nfev=fit["max_nfev"],
        n_screened=fit["n_screened_starts"],
        n_screen=fit["n_screen"],
        cv_folds=fit["cv_folds"],
        cv_n_starts=fit["cv_n_starts"],
        bounds=CONFIG["bounds"],
        box_j_A_cm2=fit["box_j_A_cm2"],
        box_grid_points=fit["box_grid_points"],
        max_points_per_run=fit["max_points_per_run"],
    )
    ensemble, _, table, verdict = refit_stage(
        result.residuals,
        hfr,
        published,
        result.params,
        result.summary,
        robustness=CONFIG["robustness"],
        coefficients="fitted",
        V_th_V=model["V_th_V"],
        max_nfev=fit["max_nfev"],
        bounds=CONFIG["bounds"],
    )
    fitted, members = ensemble_sets(ensemble)
    assert fitted == result.params
    return fitted, members, table, verdict


@pytest.fixture(scope="module")
def bench():
    """The plant's voltages per operating window, solved once per window."""
    params = load_bench_parameters(bench_parameter_file(CONFIG["bench"].get("parameters")))
    cache = {}

    def plant(window):
        key = (window.V_set_V, window.band_pct, window.j_min_A_cm2, window.j_max_A_cm2)
        if key not in cache:
            X, j = window_sample(CONFIG["bounds"], window, 1000, 9, seed=20230)
            V = plant_voltages(params, X, j, REFERENCE_H)
            cache[key] = X, j, V
        return cache[key]

    return plant


def coverage(shipped_band, bench, name, confidence):
    fitted, members, table, verdict = shipped_band
    req = CONFIG["scenarios"][name]
    rob = CONFIG["robustness"] | {"confidence": confidence}
    doc = scenario_band(name, req, rob, verdict, table, fitted)
    assert doc["mode_used"] == "calibrated", doc["fallback_reason"]
    unc = uncertainty_of(doc, fitted, members)
    window = OperatingWindow(
        req["V_set_V"],
        req["band_pct"],
        req["j_min_A_cm2"],
        req["j_max_A_cm2"],
        rob["window_factor"],
    )
    X, j, V_plant = bench(window)
    c = band_coverage(unc, fitted, X, j, V_plant, window, confidence)
    print(f"{name} at {confidence:g}: {c}")  # pytest -s shows what was measured
    return c


SCENARIOS = [n for n, s in CONFIG["scenarios"].items() if not s.get("margin_pct")]


def test_the_shipped_data_are_calibrated_without_fallback(shipped_band):
    _, members, table, verdict = shipped_band
    assert verdict["calibration_possible"] and verdict["identification_ok"], verdict["reason"]
    assert len(members) == min(CONFIG["robustness"]["cv_folds"], 46)
    assert set(table["source"]) == {"cv", "held_out"}


@pytest.mark.parametrize("name", SCENARIOS)
def test_nominal_95_band_covers_the_bench_in_the_operating_window(shipped_band, bench, name):
    c = coverage(shipped_band, bench, name, CONFIG["robustness"]["confidence"])
    assert c["n_points"] > 1000 and c["n_undefined"] <= 0.01 * c["n_points"]
    assert 0.90 <= c["coverage"] <= 0.98, c
    assert c["mean_half_width_mV"] <= 1.3 * c["true_error_quantile_mV"], c


@pytest.mark.parametrize("name", SCENARIOS)
def test_the_same_band_at_80_percent_covers_75_to_86_percent(shipped_band, bench, name):
    c = coverage(shipped_band, bench, name, 0.8)
    assert 0.75 <= c["coverage"] <= 0.86, c
    assert np.isfinite(c["mean_half_width_mV"])
