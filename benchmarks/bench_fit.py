"""Time of the degradation compensation and the staged fit on a raw-data folder.

Usage: python benchmarks/bench_fit.py [--raw data/raw] [--config config/config.yaml]

Runs exactly what the rules preprocess_degradation and fit_model run (compensation,
staged fit with the configured starts, leave-runs-out cross-validation) and prints the
wall-clock and CPU times with the headline RMSEs as JSON. Target: fit <= 30 s.
"""

from __future__ import annotations

import argparse
import json
import time

import yaml

from dmfcflow import identification as idf
from dmfcflow.data.degradation import (
    compensate,
    curve_readings,
    degradation_run_ids,
    fit_degradation,
)
from dmfcflow.data.rawdata import load_raw
from dmfcflow.model.parameters import load_parameter_set


def measure(raw_dir: str, config: dict) -> dict:
    deg, fit_cfg, model = config["degradation"], config["fit"], config["model"]
    raw = load_raw(raw_dir)
    t0, c0 = time.perf_counter(), time.process_time()
    ids = degradation_run_ids(raw.runs)
    dfit = fit_degradation(
        curve_readings(raw.polarization, ids, deg["j_A_cm2"]),
        alpha=deg.get("alpha", 0.05),
        slope_model=deg.get("slope_model", "auto"),
    )
    comp = compensate(raw.polarization, raw.runs, dfit, deg["reference_time_h"])
    t1, c1 = time.perf_counter(), time.process_time()
    published = load_parameter_set(model["published_set"])
    train = comp[comp["purpose"].isin(fit_cfg["train_purposes"])].reset_index(drop=True)
    fit = idf.fit_staged(
        train,
        raw.hfr,
        published,
        V_th_V=model["V_th_V"],
        n_starts=fit_cfg["n_starts"],
        seed=fit_cfg["seed"],
        max_nfev=fit_cfg["max_nfev"],
        n_screened=fit_cfg["n_screened_starts"],
        n_screen=fit_cfg["n_screen"],
    )
    t2, c2 = time.perf_counter(), time.process_time()
    _, cv = idf.cross_validate(
        train,
        raw.hfr,
        published,
        folds=fit_cfg["cv_folds"],
        seed=fit_cfg["seed"],
        V_th_V=model["V_th_V"],
        n_starts=fit_cfg["cv_n_starts"],
        max_nfev=fit_cfg["max_nfev"],
        warm_start=fit.closed.theta,
    )
    t3, c3 = time.perf_counter(), time.process_time()
    val = comp[comp["purpose"].isin(fit_cfg["validation_purposes"])]
    return {
        "raw_dir": raw_dir,
        "wall_s": {"compensation": t1 - t0, "staged_fit": t2 - t1, "cross_validation": t3 - t2},
        "cpu_s": {"compensation": c1 - c0, "staged_fit": c2 - c1, "cross_validation": c3 - c2},
        "degradation_slope_mV_h": 1e3 * dfit.common_slope_V_h,
        "rmse_mV": {
            "training": 1e3 * idf.rmse(idf.predict(train, fit.params) - train["V_comp_V"]),
            "cross_validation": 1e3 * cv["rmse_V"],
            "validation": 1e3 * idf.rmse(idf.predict(val, fit.params) - val["V_comp_V"]),
        },
        "starts": len(fit.closed.starts),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--raw", default=None, help="raw-data folder (default: config raw_dir)")
    parser.add_argument("--config", default="config/config.yaml")
    args = parser.parse_args()
    with open(args.config) as fh:
        config = yaml.safe_load(fh)
    print(json.dumps(measure(args.raw or config["raw_dir"], config), indent=2))


if __name__ == "__main__":
    main()
