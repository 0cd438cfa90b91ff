"""Crossover sub-model from the cathode-exhaust CO2 (rule fit_crossover)."""

import logging

from dmfcflow.data.degradation import read_compensated
from dmfcflow.data.rawdata import read_table
from dmfcflow.identification.binning import bin_curves
from dmfcflow.model.crossover import crossover_points, fit_crossover, plot_crossover
from dmfcflow.report.plotting import savefig
from dmfcflow.workflow_support import run, write_json

log = logging.getLogger("dmfcflow.model.crossover")


def main(snakemake):
    p = snakemake.params
    comp = read_compensated(snakemake.input.compensated)
    area = read_table(snakemake.input.cell, "cell")["active_area_cm2"]
    # densely logged runs binned as in the fit (bin means of co2_ppm)
    train, _ = bin_curves(comp[comp["purpose"].isin(p.train_purposes)], p.max_points_per_run)
    points = crossover_points(train, float(area))
    model = fit_crossover(points)
    out = model.to_dict() | {"active_area_cm2": float(area), "runs_used": list(p.train_purposes)}
    log.info("crossover fit: %s", model.fit)
    write_json(out, snakemake.output.model)
    savefig(plot_crossover(points, model), snakemake.output.figure)


run(snakemake, main)
