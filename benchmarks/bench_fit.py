"""Time of the degradation compensation and the staged fit on a raw-data folder.

Usage: python benchmarks/bench_fit.py [--raw data/raw] [--config config/config.yaml]
                                      [--dense-rows 1000000]

Runs exactly what the rules preprocess_degradation and fit_model run (compensation,
staged fit with the configured starts, leave-runs-out cross-validation) and prints the
wall-clock and CPU times with the headline RMSEs as JSON. Target: fit <= 30 s.

``--dense-rows N`` first densifies the raw folder to about N polarization rows (every
run resampled on a fine current grid, as a 1 Hz logger would record it: linear
interpolation of the measured curve plus 2 mV noise, seeded) and times validation,
compensation and the whole fit stage (``identify``: binning, staged fit, CV, box
check) on it. Target (issue 14): <= 60 s for the fit stage on 1,000,000 rows.
"""

from __future__ import annotations

import argparse
import json
import shutil
import tempfile
import time
from pathlib import Path

import numpy as np
import pandas as pd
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


def compensated(raw, deg: dict):
    """The degradation fit and the compensated table, as rule preprocess_degradation makes them."""
    ids = degradation_run_ids(raw.runs)
    dfit = fit_degradation(
        curve_readings(raw.polarization, ids, deg["j_A_cm2"]),
        alpha=deg.get("alpha", 0.05),
        slope_model=deg.get("slope_model", "auto"),
    )
    return dfit, compensate(raw.polarization, raw.runs, dfit, deg["reference_time_h"])


def measure(raw_dir: str, config: dict) -> dict:
    deg, fit_cfg, model = config["degradation"], config["fit"], config["model"]
    raw = load_raw(raw_dir)
    t0, c0 = time.perf_counter(), time.process_time()
    dfit, comp = compensated(raw, deg)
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


def densify(raw_dir: str, dest: Path, rows: int, seed: int = 1) -> Path:
    """Copy ``raw_dir`` to ``dest`` with about ``rows`` polarization rows (see module)."""
    shutil.copytree(raw_dir, dest)
    pol = pd.read_csv(Path(raw_dir) / "polarization.csv")
    per_run = max(rows // pol["run_id"].nunique(), 4)
    rng = np.random.default_rng(seed)
    dense = []
    for run_id, g in pol.groupby("run_id", sort=False):
        g = g.sort_values("j_A_cm2")
        j = np.linspace(g["j_A_cm2"].iloc[0], g["j_A_cm2"].iloc[-1], per_run)
        frame = pd.DataFrame({"run_id": run_id, "j_A_cm2": j})
        frame["t_h"] = np.interp(j, g["j_A_cm2"], g["t_h"])
        frame["V_V"] = np.interp(j, g["j_A_cm2"], g["V_V"]) + 0.002 * rng.standard_normal(j.size)
        if "co2_ppm" in g:
            frame["co2_ppm"] = np.interp(j, g["j_A_cm2"], g["co2_ppm"])
        dense.append(frame[list(pol.columns)])
    table = pd.concat(dense, ignore_index=True)
    # time rises along every run: spread the samples over the run's duration
    step = table.groupby("run_id", sort=False).cumcount() * 1e-9
    table["t_h"] = table["t_h"] + step
    table.to_csv(dest / "polarization.csv", index=False, float_format="%.10g")
    return dest


def measure_dense(raw_dir: str, config: dict, rows: int) -> dict:
    """Validation, compensation and the whole fit stage on a densified copy of raw_dir."""
    deg, fit_cfg, model = config["degradation"], config["fit"], config["model"]
    with tempfile.TemporaryDirectory(prefix="dmfcflow-dense-") as tmp:
        dense = densify(raw_dir, Path(tmp) / "raw", rows)
        t0 = time.perf_counter()
        raw = load_raw(dense)
        t1 = time.perf_counter()
        _, comp = compensated(raw, deg)
        t2 = time.perf_counter()
        result = idf.identify(
            comp,
            raw.hfr,
            load_parameter_set(model["published_set"]),
            train_purposes=fit_cfg["train_purposes"],
            validation_purposes=fit_cfg["validation_purposes"],
            V_th_V=model["V_th_V"],
            n_starts=fit_cfg["n_starts"],
            seed=fit_cfg["seed"],
            max_nfev=fit_cfg["max_nfev"],
            n_screened=fit_cfg["n_screened_starts"],
            n_screen=fit_cfg["n_screen"],
            cv_folds=fit_cfg["cv_folds"],
            cv_n_starts=fit_cfg["cv_n_starts"],
            bounds=config["bounds"],
            box_j_A_cm2=fit_cfg["box_j_A_cm2"],
            box_grid_points=fit_cfg["box_grid_points"],
            max_points_per_run=fit_cfg.get("max_points_per_run", 100),
        )
        t3 = time.perf_counter()
    binning = result.summary["binning"]
    return {
        "rows": int(len(raw.polarization)),
        "wall_s": {"validation": t1 - t0, "compensation": t2 - t1, "fit_stage": t3 - t2},
        "binning": {**binning, "runs_binned": len(binning["runs_binned"])},
        "rmse_mV": {k: 1e3 * v for k, v in result.summary["rmse_V"].items() if v is not None},
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--raw", default=None, help="raw-data folder (default: config raw_dir)")
    parser.add_argument("--config", default="config/config.yaml")
    parser.add_argument("--dense-rows", type=int, help="densify to about this many rows first")
    args = parser.parse_args()
    with open(args.config) as fh:
        config = yaml.safe_load(fh)
    raw_dir = args.raw or config["raw_dir"]
    if args.dense_rows:
        print(json.dumps(measure_dense(raw_dir, config, args.dense_rows), indent=2))
    else:
        print(json.dumps(measure(raw_dir, config), indent=2))


if __name__ == "__main__":
    main()
