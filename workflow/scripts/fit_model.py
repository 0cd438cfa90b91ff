"""Staged regression of the semi-empirical model, CV and validation (rule fit_model)."""

import logging
import time
from pathlib import Path

import numpy as np
import pandas as pd

from dmfcflow import identification as idf
from dmfcflow.degradation import COMPENSATED_COLUMNS
from dmfcflow.parameters import load_parameter_set
from dmfcflow.plotting import savefig
from dmfcflow.rawdata import RawDataError, load_raw
from dmfcflow.workflow_support import DmfcflowError, run, write_csv, write_json

log = logging.getLogger("dmfcflow.fit")


def _bench_comparison(params, bounds, j_A_cm2=0.06, n=4):
    """Model against the virtual bench on a coarse grid of the box (None if no bench)."""
    try:
        from dmfcflow.bench import load_bench_parameters, simulate
    except ImportError:
        return None
    bp = load_bench_parameters()
    axes = [np.linspace(*bounds[k], n) for k in ("T_K", "C_M_mol_L", "F_M_ccm", "F_A_sccm")]
    X = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 4)
    V_model = idf.voltage_grid(X, np.array([j_A_cm2]), params)[:, 0]
    V_bench = np.array([simulate(*x, j_A_cm2, params=bp).V_V for x in X], dtype=float)
    both = np.isfinite(V_model) & np.isfinite(V_bench)
    return {
        "j_A_cm2": j_A_cm2,
        "grid_points_per_axis": n,
        "n_points": int(len(X)),
        "fraction_bench_finite": float(np.isfinite(V_bench).mean()),
        "fraction_model_finite": float(np.isfinite(V_model).mean()),
        "fraction_both_finite": float(both.mean()),
        "fraction_model_finite_where_bench_finite": float(
            both.sum() / max(np.isfinite(V_bench).sum(), 1)
        ),
        "fraction_model_finite_where_bench_limited": float(
            (np.isfinite(V_model) & ~np.isfinite(V_bench)).mean()
        ),
        "max_model_V_where_bench_limited": float(np.nanmax(V_model[~np.isfinite(V_bench)]))
        if (np.isfinite(V_model) & ~np.isfinite(V_bench)).any()
        else None,
        "rmse_model_minus_bench_V": idf.rmse(V_model[both] - V_bench[both]),
        "max_abs_model_minus_bench_V": float(np.max(np.abs(V_model[both] - V_bench[both])))
        if both.any()
        else None,
    }


def main(snakemake):
    p = snakemake.params
    comp = pd.read_csv(snakemake.input.compensated)
    missing = [c for c in COMPENSATED_COLUMNS if c not in comp.columns]
    if missing:
        raise DmfcflowError(f"{snakemake.input.compensated}: missing column(s) {missing}")
    try:
        raw = load_raw(p.raw_dir)
    except RawDataError as err:
        raise DmfcflowError(str(err)) from None
    published = load_parameter_set(p.published_set)
    train = comp[comp["purpose"].isin(p.train_purposes)].reset_index(drop=True)
    if train.empty:
        raise DmfcflowError(
            f"config fit.train_purposes = {list(p.train_purposes)}: no such runs in runs.csv"
        )
    t0 = time.perf_counter()
    try:
        fit = idf.fit_staged(
            train,
            raw.hfr,
            published,
            V_th_V=p.V_th_V,
            n_starts=p.n_starts,
            seed=p.seed,
            max_nfev=p.max_nfev,
            n_screened=p.n_screened_starts,
            n_screen=p.n_screen,
        )
        t_fit = time.perf_counter() - t0
        cv_pred, cv = idf.cross_validate(
            train,
            raw.hfr,
            published,
            folds=p.cv_folds,
            seed=p.seed,
            V_th_V=p.V_th_V,
            n_starts=p.cv_n_starts,
            max_nfev=p.max_nfev,
            warm_start=fit.closed.theta,
        )
    except idf.IdentificationError as err:
        raise DmfcflowError(
            f"fit (config fit.*, data {snakemake.input.compensated}): {err}"
        ) from None
    t_total = time.perf_counter() - t0
    params = fit.params

    table = comp.copy()
    table["role"] = np.where(
        table["purpose"].isin(p.train_purposes),
        "train",
        np.where(table["purpose"].isin(p.validation_purposes), "validation", "held_out"),
    )
    table["V_model_V"] = idf.predict(table, params)
    table["residual_V"] = table["V_model_V"] - table["V_comp_V"]
    cv_col = pd.Series(cv_pred, index=train.index)
    key = ["run_id", "j_A_cm2", "t_h"]
    cv_frame = train[key].assign(V_cv_V=cv_col.to_numpy())
    table = table.merge(cv_frame, on=key, how="left", validate="one_to_one")
    table["cv_residual_V"] = table["V_cv_V"] - table["V_comp_V"]

    def role_rmse(role):
        return idf.rmse(table.loc[table["role"] == role, "residual_V"])

    warnings = list(fit.warnings)
    n_nan = {role: int(g["V_model_V"].isna().sum()) for role, g in table.groupby("role", sort=True)}
    for role, count in n_nan.items():
        if count:
            warnings.append(
                f"{count} {role} point(s) lie at/after the fitted model's limiting current "
                "(model NaN); they are left out of that RMSE"
            )
    if cv["n_nonfinite_predictions"]:
        warnings.append(
            f"cross-validation: {cv['n_nonfinite_predictions']} held-out point(s) beyond the "
            "fold model's limiting current (left out of the CV RMSE)"
        )
    box = idf.box_check(params, p.bounds, p.box_j_A_cm2, p.box_grid_points)
    bench = None
    if (Path(p.raw_dir) / "bench_truth.json").is_file():  # data from the virtual bench
        try:
            bench = _bench_comparison(params, p.bounds)
        except Exception as err:  # a comparison only; never fail the fit on it
            bench = {"error": str(err)}
    stages = fit.stages
    summary = {
        "rmse_V": {
            "training": role_rmse("train"),
            "training_closed_circuit": stages["closed_circuit"].rmse,
            "training_open_circuit": stages["open_circuit"].rmse,
            "cross_validation": cv["rmse_V"],
            "validation": role_rmse("validation"),
            "held_out": role_rmse("held_out"),
        },
        "rmse_resistance_ohm_cm2": stages["resistance"].rmse,
        "rmse_per_run_V": idf.per_run_rmse(table, table["residual_V"].to_numpy()),
        "stages": {
            name: {
                "n_points": s.n_points,
                "rmse": s.rmse,
                "rmse_unit": s.rmse_unit,
                "info": s.info,
            }
            for name, s in stages.items()
        },
        "cross_validation": cv,
        "n_points": {
            role: int((table["role"] == role).sum()) for role in ("train", "validation", "held_out")
        },
        "n_model_nan": n_nan,
        "runs": {
            role: sorted(table.loc[table["role"] == role, "run_id"].unique().tolist())
            for role in ("train", "validation", "held_out")
        },
        "condition_number_fitted_parametrisation": fit.info.get(
            "condition_number_fitted_parametrisation"
        ),
        "condition_number_k_parametrisation": fit.info.get("condition_number_k_parametrisation"),
        "strongest_correlations": fit.info.get("strongest_correlations_k"),
        "strongest_correlations_fitted_parametrisation": fit.info.get(
            "strongest_correlations_fitted_parametrisation"
        ),
        "non_identifiable": {
            "k5*exp(k7)": "k7 fixed at the published value",
            "V_th_V + k4": "V_th_V fixed at config model.V_th_V",
            "k13 - k23 (scale of k9..k12, k14, k22)": "fixed at the published difference",
        },
        "decision_box": box,
        "bench_comparison": bench,
        "published_set": str(p.published_set),
        "warnings": warnings,
    }
    log.info(
        "RMSE train %.2f mV, CV %.2f mV, validation %.2f mV; fit %.1f s (%.1f s with CV)",
        1e3 * summary["rmse_V"]["training"],
        1e3 * cv["rmse_V"],
        1e3 * summary["rmse_V"]["validation"],
        t_fit,
        t_total,
    )
    write_csv(fit.coefficients, snakemake.output.coefficients)
    write_json(summary, snakemake.output.summary)
    write_csv(table, snakemake.output.residuals)
    savefig(idf.plot_parity(table), snakemake.output.parity)
    savefig(idf.plot_runs(train, params), snakemake.output.runs)
    val = table[table["role"] == "validation"]
    if val.empty:
        raise DmfcflowError(
            f"config fit.validation_purposes = {list(p.validation_purposes)}: no such runs"
        )
    savefig(idf.plot_validation(val, params), snakemake.output.validation)


run(snakemake, main)
