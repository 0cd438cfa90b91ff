"""Voltage change and response times of the step experiments (dmfcflow.analysis.response)."""

import logging

from dmfcflow.analysis import response
from dmfcflow.data.rawdata import read_table
from dmfcflow.report.plotting import savefig
from dmfcflow.workflow_support import run, write_csv

log = logging.getLogger("dmfcflow.analysis")


def main(snakemake):
    prm = snakemake.params
    steps = read_table(snakemake.input.steps, "steps")
    step_response = read_table(snakemake.input.step_response, "step_response")
    table = response.response_table(
        steps,
        step_response,
        level_window_s=prm.level_window_s,
        smooth_s=prm.smooth_s,
        fractions=[pct / 100 for pct in prm.levels_pct],
        noise_margin_sigma=prm.noise_margin_sigma,
    )
    for row in table.to_dict("records"):
        log.info("%s (%s): dV %.4f V", row["step_id"], row["description"], row["dV_V"])
    write_csv(table, snakemake.output.table)
    traces = response.relative_traces(steps, step_response)
    savefig(response.plot_response(table, traces), snakemake.output.figure)


run(snakemake, main)
