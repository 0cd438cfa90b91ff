"""Staged regression of the semi-empirical model, CV and validation (rule fit_model)."""

import logging

import pandas as pd

from dmfcflow.data.degradation import COMPENSATED_COLUMNS
from dmfcflow.data.rawdata import load_raw
from dmfcflow.identification import core as idf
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
    raw = load_raw(p.raw_dir)
    try:
        fit, table, summary, train, (t_fit, t_total) = idf.identify(
            comp,
            raw.hfr,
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
            compare_bench=bool(snakemake.input.truth),
        )
    except idf.IdentificationError as err:
        raise DmfcflowError(
            f"fit (config fit.*, data {snakemake.input.compensated}): {err}"
        ) from None
    params = fit.params
    cv = summary["cross_validation"]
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
