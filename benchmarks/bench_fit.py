"""Time of the degradation compensation and the staged fit on a raw-data folder.

Usage: python benchmarks/bench_fit.py [--raw data/raw] [--config config/config.yaml]
                                      [--dense-rows 1000000] [--repeats N]

Without ``--dense-rows``: runs what the rules preprocess_degradation and fit_model run
(compensation, staged fit with the configured starts, leave-runs-out cross-validation)
and prints the wall-clock and CPU times with the headline RMSEs as JSON. Target: fit
<= 30 s.

``--dense-rows N`` first densifies the raw folder to about N polarization rows (every
run resampled on a fine current grid, as a 1 Hz logger would record it: linear
interpolation of the measured curve plus 2 mV noise, seeded), then times each stage as
its rules run it, files included:

* ``validation``: reading and checking the raw folder (rule validate_raw's load_raw);
* ``compensation``: degradation fit, compensation and writing the compensated CSV
  (rule preprocess_degradation);
* ``fit_stage``: rule fit_model (read the compensated CSV, ``identify``: binning,
  staged fit, CV, residuals, box check; write the tables; draw the figures) plus rule
  fit_crossover (binned CO2 points, fit, figure) -- the rules whose work depends on
  the number of rows. Target (issue 14): <= 60 s on 1,000,000 rows;
* ``fit_uncertainty``: the band's leave-operating-points-out refits and calibration
  table of rule fit_uncertainty (results/fit/ensemble.csv, band_calibration.csv), on the
  binned runs too.

Without ``--dense-rows`` the JSON also has the uncertainty band's cost (docs/uncertainty.md):
``band_refits`` (rule fit_uncertainty), ``band_scenarios`` (rule fit_band, every scenario)
and, where the raw data come from the bench, ``band_coverage`` (rule fit_band_coverage,
every scenario), each in wall and CPU seconds, with the coverage it measured.

Every stage's wall time is the median over ``--repeats`` (the dense copy is made once);
``load_average`` is the 1-min load when the measurement started and ended.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import statistics
import sys
import tempfile
import time
from pathlib import Path

# Snakemake runs every job with OMP_NUM_THREADS, OPENBLAS_NUM_THREADS, ... set to the
# rule's threads (1 for the fit rules); so does the benchmark, before numpy loads (set
# them in the environment to measure otherwise). A 2-thread BLAS on the fit's tall
# 13,000 x 5 Jacobians costs 4x the CPU, and far more wall time on a loaded machine.
from dmfcflow.parallel import BLAS_THREAD_VARIABLES  # noqa: E402 (imports no numpy)

for _name in BLAS_THREAD_VARIABLES:
    os.environ.setdefault(_name, "1")

import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
import yaml  # noqa: E402

from dmfcflow.data import availability  # noqa: E402
from dmfcflow.data.degradation import (  # noqa: E402
    compensate,
    curve_readings,
    degradation_run_ids,
    fit_degradation,
    read_compensated,
)
from dmfcflow.data.rawdata import load_raw  # noqa: E402
from dmfcflow.identification.band_modes import refit_stage, scenario_band  # noqa: E402
from dmfcflow.identification.binning import bin_curves  # noqa: E402
from dmfcflow.identification.figures import plot_parity, plot_runs, plot_validation  # noqa: E402
from dmfcflow.identification.pipeline import identifiability, identify  # noqa: E402
from dmfcflow.identification.stages import fit_staged  # noqa: E402
from dmfcflow.identification.validation import (  # noqa: E402
    cross_validate,
    predict,
    residual_table,
    rmse,
)
from dmfcflow.model.crossover import crossover_points, fit_crossover, plot_crossover  # noqa: E402
from dmfcflow.model.parameters import load_parameter_set  # noqa: E402
from dmfcflow.report.plotting import savefig  # noqa: E402
from dmfcflow.workflow_support import write_csv, write_json  # noqa: E402


def compensated(raw, deg: dict, raw_dir):
    """The degradation fit and the compensated table, as rule preprocess_degradation makes
    them (``reference_time_h`` null: the campaign's start, as the workflow resolves it)."""
    reference_h = availability.reference_time(
        deg["reference_time_h"], availability.facts(Path(raw_dir))
    )[0]
    ids = degradation_run_ids(raw.runs)
    dfit = fit_degradation(
        curve_readings(raw.polarization, ids, deg["j_A_cm2"]),
        alpha=deg.get("alpha", 0.05),
        slope_model=deg.get("slope_model", "auto"),
    )
    return dfit, compensate(raw.polarization, raw.runs, dfit, reference_h)


def identify_kwargs(config: dict) -> dict:
    """The keyword arguments rule fit_model passes to ``identify`` (its params)."""
    fit_cfg, model = config["fit"], config["model"]
    return {
        "train_purposes": fit_cfg["train_purposes"],
        "validation_purposes": fit_cfg["validation_purposes"],
        "V_th_V": model["V_th_V"],
        "n_starts": fit_cfg["n_starts"],
        "seed": fit_cfg["seed"],
        "max_nfev": fit_cfg["max_nfev"],
        "n_screened": fit_cfg["n_screened_starts"],
        "n_screen": fit_cfg["n_screen"],
        "cv_folds": fit_cfg["cv_folds"],
        "cv_n_starts": fit_cfg["cv_n_starts"],
        "bounds": config["bounds"],
        "box_j_A_cm2": fit_cfg["box_j_A_cm2"],
        "box_grid_points": fit_cfg["box_grid_points"],
        "max_points_per_run": fit_cfg["max_points_per_run"],
    }


def measure(raw_dir: str, config: dict) -> dict:
    deg, fit_cfg, model = config["degradation"], config["fit"], config["model"]
    raw = load_raw(raw_dir)
    t0, c0 = time.perf_counter(), time.process_time()
    dfit, comp = compensated(raw, deg, raw_dir)
    t1, c1 = time.perf_counter(), time.process_time()
    published = load_parameter_set(model["published_set"])
    train = comp[comp["purpose"].isin(fit_cfg["train_purposes"])].reset_index(drop=True)
    fit = fit_staged(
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
    cv_pred, cv = cross_validate(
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
    residuals = residual_table(
        comp, train, fit.params, cv_pred, fit_cfg["train_purposes"], fit_cfg["validation_purposes"]
    )
    summary = identifiability(fit) | {
        "rmse_V": {"training": rmse(predict(train, fit.params) - train["V_comp_V"])}
    }
    band_wall, band_cpu, outputs = fit_uncertainty_rule(residuals, raw, config, fit.params, summary)
    band = band_rules(raw_dir, config, fit.params, outputs)
    return {
        "raw_dir": raw_dir,
        "wall_s": {
            "compensation": t1 - t0,
            "staged_fit": t2 - t1,
            "cross_validation": t3 - t2,
            "band_refits": band_wall,
            **band["wall_s"],
        },
        "cpu_s": {
            "compensation": c1 - c0,
            "staged_fit": c2 - c1,
            "cross_validation": c3 - c2,
            "band_refits": band_cpu,
            **band["cpu_s"],
        },
        "band": {
            "folds": (outputs[2]["refits"] or {}).get("n_folds"),
            "calibration_possible": outputs[2]["calibration_possible"],
            "modes": band["modes"],
            "coverage": band.get("coverage"),
        },
        "load_average_1min": os.getloadavg()[0],
        "degradation_slope_mV_h": 1e3 * dfit.common_slope_V_h,
        "rmse_mV": {
            "training": 1e3 * rmse(predict(train, fit.params) - train["V_comp_V"]),
            "cross_validation": 1e3 * cv["rmse_V"],
            "validation": 1e3 * rmse(predict(val, fit.params) - val["V_comp_V"]),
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


def fit_model_rule(comp_csv: Path, raw, config: dict, out: Path) -> tuple[dict, object]:
    """What rule fit_model does, timed by part (s), and its IdentificationResult."""
    t0 = time.perf_counter()
    comp = read_compensated(comp_csv)
    t1 = time.perf_counter()
    published = load_parameter_set(config["model"]["published_set"])
    result = identify(comp, raw.hfr, published, **identify_kwargs(config))
    t2 = time.perf_counter()
    write_csv(result.coefficients, out / "coefficients.csv")
    write_json(result.summary, out / "fit_summary.json")
    write_csv(result.residuals, out / "residuals.csv")
    t3 = time.perf_counter()
    savefig(plot_parity(result.residuals), out / "parity.png")
    savefig(plot_runs(result.train, result.params), out / "runs.png")
    if not result.validation.empty:
        savefig(plot_validation(result.validation, result.params), out / "validation.png")
    t4 = time.perf_counter()
    parts = {"read_csv": t1 - t0, "identify": t2 - t1, "write": t3 - t2, "figures": t4 - t3}
    return parts, result


def fit_crossover_rule(comp_csv: Path, config: dict, area_cm2: float, out: Path) -> float:
    """Wall time (s) of what rule fit_crossover does (binned CO2 points)."""
    fit_cfg = config["fit"]
    t0 = time.perf_counter()
    comp = read_compensated(comp_csv)
    train, _ = bin_curves(
        comp[comp["purpose"].isin(fit_cfg["train_purposes"])], fit_cfg["max_points_per_run"]
    )
    points = crossover_points(train, area_cm2)
    model = fit_crossover(points)
    write_json(model.to_dict(), out / "crossover.json")
    savefig(plot_crossover(points, model), out / "crossover.png")
    return time.perf_counter() - t0


def fit_uncertainty_rule(residuals: pd.DataFrame, raw, config: dict, fitted, summary) -> tuple:
    """Wall and CPU time (s) of rule fit_uncertainty (the band's refits and calibration
    table, on the fit's binned points) and its outputs (ensemble, table, verdict)."""
    published = load_parameter_set(config["model"]["published_set"])
    t0, c0 = time.perf_counter(), time.process_time()
    ensemble, _, table, verdict = refit_stage(
        residuals,
        raw.hfr,
        published,
        fitted,
        summary,
        robustness=config["robustness"],
        coefficients=config["model"]["coefficients"],
        V_th_V=config["model"]["V_th_V"],
        max_nfev=config["fit"]["max_nfev"],
        bounds=config["bounds"],
    )
    return time.perf_counter() - t0, time.process_time() - c0, (ensemble, table, verdict)


def band_rules(raw_dir: str, config: dict, fitted, outputs) -> dict:
    """Wall and CPU time (s) of rules fit_band and (data from the bench) fit_band_coverage
    over every scenario, and the coverage they measured."""
    from dmfcflow.bench.parameters import bench_parameter_file, load_bench_parameters
    from dmfcflow.identification.band import OperatingWindow, ensemble_sets
    from dmfcflow.identification.coverage import band_coverage, plant_voltages, window_sample
    from dmfcflow.strategy.robust import uncertainty_of

    ensemble, table, verdict = outputs
    rob, cov = config["robustness"], config["robustness"]["coverage"]
    t0, c0 = time.perf_counter(), time.process_time()
    docs = {
        name: scenario_band(name, spec, rob, verdict, table if len(table) else None, fitted)
        for name, spec in config["scenarios"].items()
    }
    t1, c1 = time.perf_counter(), time.process_time()
    out = {"wall_s": {"band_scenarios": t1 - t0}, "cpu_s": {"band_scenarios": c1 - c0}}
    out["modes"] = {n: d["mode_used"] for n, d in docs.items()}
    if not (Path(raw_dir) / "bench_truth.json").exists():
        return out
    bench = load_bench_parameters(bench_parameter_file(config["bench"].get("parameters")))
    members = ensemble_sets(ensemble)[1]
    coverage = {}
    for name, doc in docs.items():
        unc = uncertainty_of(doc, fitted, members)
        if unc is None:
            continue
        w = doc["window"]
        spec = config["scenarios"][name]
        window = OperatingWindow(
            spec["V_set_V"], spec["band_pct"], w["j_min_A_cm2"], w["j_max_A_cm2"], w["factor"]
        )
        X, j = window_sample(
            config["bounds"], window, cov["n_points"], cov["j_points"], cov["seed"]
        )
        age_h = availability.reference_time(
            config["degradation"]["reference_time_h"], availability.facts(Path(raw_dir))
        )[0]
        V = plant_voltages(bench, X, j, age_h)
        c = band_coverage(unc, None, X, j, V, window, doc["confidence"])
        coverage[name] = {
            k: c[k]
            for k in ("coverage", "mean_half_width_mV", "true_error_quantile_mV", "n_points")
        }
    out["wall_s"]["band_coverage"] = time.perf_counter() - t1
    out["cpu_s"]["band_coverage"] = time.process_time() - c1
    out["coverage"] = coverage
    return out


def dense_once(dense: Path, config: dict, out: Path) -> tuple[dict, dict]:
    """One timing of every stage on the dense folder: (wall times in s, facts)."""
    t0 = time.perf_counter()
    raw = load_raw(dense)
    t1 = time.perf_counter()
    _, comp = compensated(raw, config["degradation"], dense)
    t2 = time.perf_counter()
    write_csv(comp, out / "polarization_compensated.csv")
    t3 = time.perf_counter()
    fit_parts, result = fit_model_rule(out / "polarization_compensated.csv", raw, config, out)
    area = float(raw.cell["active_area_cm2"])
    crossover = fit_crossover_rule(out / "polarization_compensated.csv", config, area, out)
    boot = fit_uncertainty_rule(result.residuals, raw, config, result.params, result.summary)[0]
    fit_model = sum(fit_parts.values())
    wall = {
        "validation": t1 - t0,
        "compensation": t3 - t1,
        "compensation_parts": {"compute": t2 - t1, "write_csv": t3 - t2},
        "fit_stage": fit_model + crossover,
        "fit_stage_parts": {"fit_model": fit_model, **fit_parts, "fit_crossover": crossover},
        "fit_uncertainty": boot,
    }
    binning = result.summary["binning"]
    facts = {
        "rows": int(len(raw.polarization)),
        "binning": {**binning, "runs_binned": len(binning["runs_binned"])},
        "closed_circuit_points": result.fit.stages["closed_circuit"].n_points,
        "rmse_mV": {k: 1e3 * v for k, v in result.summary["rmse_V"].items() if v is not None},
    }
    return wall, facts


def median_of(samples: list[dict]) -> dict:
    """Key-wise median of equally shaped (nested) dicts of numbers."""
    first = samples[0]
    if isinstance(first, dict):
        return {k: median_of([s[k] for s in samples]) for k in first}
    return statistics.median(samples)


def measure_dense(raw_dir: str, config: dict, rows: int, repeats: int = 1) -> dict:
    """Validation, compensation and the fit stage on a densified copy of raw_dir."""
    with tempfile.TemporaryDirectory(prefix="dmfcflow-dense-") as tmp:
        dense = densify(raw_dir, Path(tmp) / "raw", rows)
        load = [os.getloadavg()[0]]
        runs = []
        for i in range(repeats):
            out = Path(tmp) / f"results{i}"
            out.mkdir()
            runs.append(dense_once(dense, config, out))
        load.append(os.getloadavg()[0])
    walls = [w for w, _ in runs]
    return {
        **runs[0][1],
        "repeats": repeats,
        "wall_s_median": median_of(walls),
        "wall_s_each": [{k: w[k] for k in w if not k.endswith("_parts")} for w in walls],
        "target_fit_stage_s": 60.0,
        "blas_threads": os.environ["OPENBLAS_NUM_THREADS"],
        "load_average_1min": load,
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--raw", default=None, help="raw-data folder (default: config raw_dir)")
    parser.add_argument("--config", default="config/config.yaml")
    parser.add_argument("--dense-rows", type=int, help="densify to about this many rows first")
    parser.add_argument("--repeats", type=int, default=1, help="runs; the median is reported")
    parser.add_argument(
        "--write-docs",
        action="store_true",
        help="write the fit's and the band's cost to docs/performance.md (block bench-fit)",
    )
    args = parser.parse_args()
    from docs_record import conditions, write_block

    before = conditions()
    with open(args.config) as fh:
        config = yaml.safe_load(fh)
    raw_dir = args.raw or config["raw_dir"]
    if args.dense_rows:
        report = measure_dense(raw_dir, config, args.dense_rows, args.repeats)
    else:
        runs = [measure(raw_dir, config) for _ in range(args.repeats)]
        report = runs[0] | {
            "repeats": args.repeats,
            "wall_s": median_of([r["wall_s"] for r in runs]),
            "cpu_s": median_of([r["cpu_s"] for r in runs]),
        }
    print(json.dumps(report, indent=2))
    if args.write_docs and not args.dense_rows:
        command = "python benchmarks/bench_fit.py " + " ".join(sys.argv[1:])
        write_block("bench-fit", cost_table(report, config), command, before, conditions())


def cost_table(report: dict, config: dict) -> str:
    """The fit's and the band's cost as a Markdown table, with the band's share per
    scenario (the refits are shared by every scenario)."""
    wall, cpu = report["wall_s"], report["cpu_s"]
    n = len(config["scenarios"])
    rows = [
        ("staged fit (rule fit_model)", "staged_fit"),
        ("leave-runs-out cross-validation (fit_model)", "cross_validation"),
        ("band refits, all scenarios (rule fit_uncertainty)", "band_refits"),
        (f"scenario bands, {n} scenarios (rule fit_band)", "band_scenarios"),
        (f"coverage on the bench, {n} scenarios (rule fit_band_coverage)", "band_coverage"),
    ]
    lines = ["| step | wall s | CPU s |", "|---|---|---|"]
    lines += [f"| {label} | {wall[k]:.2f} | {cpu[k]:.2f} |" for label, k in rows if k in wall]
    band = [k for k in ("band_refits", "band_scenarios", "band_coverage") if k in wall]
    per = sum(wall[k] for k in band) / n
    lines.append(f"| the band per scenario (refits shared by {n}) | {per:.2f} | |")
    return "\n".join(lines) + (
        "\n\nIn-process work only, as the rules run it: each rule's job also pays its "
        "interpreter and import start-up (`benchmarks/job_profile.py` for the whole jobs)."
    )


if __name__ == "__main__":
    main()
