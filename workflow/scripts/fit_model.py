"""Staged regression of the semi-empirical model, CV and validation (rule fit_model)."""

import logging

import pandas as pd

from dmfcflow import identification as idf
from dmfcflow.data.degradation import COMPENSATED_COLUMNS
from dmfcflow.data.rawdata import read_table
from dmfcflow.model.parameters import load_parameter_set
from dmfcflow.report.plotting import savefig
from dmfcflow.workflow_support import DmfcflowError, run, write_csv, write_json

log = logging.getLogger("dmfcflow.fit")


def main(snakemake):
    p = snakemake.params
    comp = pd.read_csv(snakemake.input.compensated)
    missing = [c for c in COMPENSATED_COLUMNS if c not in comp.columns]
    if missing:
        raise DmfcflowError(f"{snakemake.input.compensated}: missing column(s) {missing}")
    result = idf.identify(
        comp,
        read_table(snakemake.input.hfr, "hfr"),
        load_parameter_set(p.published_set),
        train_purposes=p.train_purposes,
        validation_purposes=p.validation_purposes,
        V_th_V=p.V_th_V,
        n_starts=p.n_starts,
        seed=p.seed,
        max_nfev=p.max_nfev,
        n_screened=p.n_screened_starts,
        n_screen=p.n_screen,
        cv_folds=p.cv_folds,
        cv_n_starts=p.cv_n_starts,
        bounds=p.bounds,
        box_j_A_cm2=p.box_j_A_cm2,
        box_grid_points=p.box_grid_points,
        max_points_per_run=p.max_points_per_run,
    )
    val = result.validation
    if val.empty:
        raise DmfcflowError(
            f"config fit.validation_purposes = {list(p.validation_purposes)}: no such runs"
        )
    summary, table = result.summary, result.residuals
    cv = summary["cross_validation"]
    log.info(
        "RMSE train %.2f mV, CV %.2f mV, validation %.2f mV; fit %.1f s (%.1f s with CV)",
        1e3 * summary["rmse_V"]["training"],
        1e3 * cv["rmse_V"],
        1e3 * summary["rmse_V"]["validation"],
        result.fit_seconds,
        result.total_seconds,
    )
    write_csv(result.coefficients, snakemake.output.coefficients)
    write_json(summary, snakemake.output.summary)
    write_csv(table, snakemake.output.residuals)
    savefig(idf.plot_parity(table), snakemake.output.parity)
    savefig(idf.plot_runs(result.train, result.params), snakemake.output.runs)
    savefig(idf.plot_validation(val, result.params), snakemake.output.validation)


run(snakemake, main)
