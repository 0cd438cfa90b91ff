"""Degradation regression and compensation (rule preprocess_degradation)."""

import json
import logging
from pathlib import Path

from dmfcflow.data.degradation import (
    compensate,
    curve_readings,
    degradation_run_ids,
    fit_degradation,
    plot_degradation,
)
from dmfcflow.data.rawdata import read_table
from dmfcflow.report.plotting import savefig
from dmfcflow.workflow_support import run, write_csv, write_json

log = logging.getLogger("dmfcflow.preprocess")


def main(snakemake):
    p = snakemake.params
    runs = read_table(snakemake.input.runs, "runs")
    polarization = read_table(snakemake.input.polarization, "polarization")
    run_ids = degradation_run_ids(runs)
    readings = curve_readings(polarization, run_ids, p.j_A_cm2)
    fit = fit_degradation(readings, alpha=p.alpha, slope_model=p.slope_model)
    table = compensate(polarization, runs, fit, p.reference_time_h)
    summary = fit.summary() | {
        "reference_time_h": p.reference_time_h,
        "degradation_runs": run_ids,
        "j_A_cm2": list(p.j_A_cm2),
        "max_abs_compensation_V": float((table["V_comp_V"] - table["V_V"]).abs().max()),
    }
    for truth_file in snakemake.input.truth:  # data from the virtual bench: the true rate
        true_rate = json.loads(Path(truth_file).read_text()).get("degradation", {}).get("rate_V_h")
        if true_rate:
            summary["bench_truth_rate_V_h"] = float(true_rate)
            summary["rate_relative_error"] = -fit.common_slope_V_h / float(true_rate) - 1.0
    log.info(
        "common slope %.4f +- %.4f mV/h; trend-in-j p = %.3g, per-j p = %.3g -> %s slope",
        1e3 * fit.common_slope_V_h,
        1e3 * fit.common_slope_se_V_h,
        fit.trend_p_value,
        fit.interaction_p_value,
        fit.method,
    )
    write_csv(fit.table, snakemake.output.fit)
    write_json(summary, snakemake.output.summary)
    write_csv(table, snakemake.output.compensated)
    savefig(plot_degradation(readings, fit, table), snakemake.output.figure)


run(snakemake, main)
