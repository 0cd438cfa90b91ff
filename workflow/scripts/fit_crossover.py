"""Crossover sub-model from the cathode-exhaust CO2 (rule fit_crossover)."""

import logging

import pandas as pd

from dmfcflow.data.rawdata import load_raw
from dmfcflow.model.crossover import CrossoverError, crossover_points, fit_crossover, plot_crossover
from dmfcflow.report.plotting import savefig
from dmfcflow.workflow_support import DmfcflowError, run, write_json

log = logging.getLogger("dmfcflow.model.crossover")


def main(snakemake):
    p = snakemake.params
    raw = load_raw(p.raw_dir)
    comp = pd.read_csv(snakemake.input.compensated)
    area = raw.cell.get("active_area_cm2")
    try:
        points = crossover_points(comp[comp["purpose"].isin(p.train_purposes)], float(area))
        model = fit_crossover(points)
    except (CrossoverError, TypeError) as err:
        raise DmfcflowError(f"{snakemake.input.compensated} / cell.yaml: {err}") from None
    out = model.to_dict() | {"active_area_cm2": float(area), "runs_used": list(p.train_purposes)}
    log.info("crossover fit: %s", model.fit)
    write_json(out, snakemake.output.model)
    savefig(plot_crossover(points, model), snakemake.output.figure)


run(snakemake, main)
