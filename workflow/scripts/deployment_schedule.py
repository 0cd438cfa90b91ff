"""Controller schedules, actuator switch report and prediction bands of one scenario."""

from pathlib import Path

import pandas as pd

from dmfcflow.report.plotting import savefig
from dmfcflow.strategy import Strategy, model_voltage_fn
from dmfcflow.strategy.actuators import Actuators, switch_table
from dmfcflow.strategy.deployment_figures import plot_schedules
from dmfcflow.strategy.io import load_coefficients
from dmfcflow.strategy.robust import band_rows, job_uncertainty
from dmfcflow.strategy.schedule import build_schedule, write_schedule
from dmfcflow.workflow_support import run, write_csv


def main(snakemake):
    p = snakemake.params
    nominal = model_voltage_fn(load_coefficients(snakemake.input.coefficients))
    unc = job_uncertainty(dict(snakemake.input.items()), p.robustness["confidence"])
    actuators = Actuators.from_mapping(p.actuators)
    strategies = {Path(f).stem: Strategy.from_json(f) for f in snakemake.input.strategies}
    schedules, switches, bands = {}, [], []
    for name, strategy in strategies.items():
        rows = build_schedule(
            strategy, nominal, p.schedule["hysteresis_A_cm2"], p.schedule["min_dwell_s"]
        )
        out = Path(snakemake.output.schedules[0]).parent.parent / name
        write_schedule(rows, strategy, out / "schedule.csv", out / "schedule.json")
        schedules[name] = rows
        switches += switch_table(strategy, actuators, p.settle_fraction)
        if unc is not None:
            bands += band_rows(
                strategy, nominal, unc, strategy.scenario.j_grid(strategy.j_grid_points or 81)
            )
    write_csv(pd.DataFrame(switches), snakemake.output.switches)
    write_csv(pd.DataFrame(bands), snakemake.output.band)
    sc = next(iter(strategies.values())).scenario
    fig = plot_schedules(
        schedules,
        (sc.j_min_A_cm2, sc.j_max_A_cm2),
        f"{sc.name}: controller set-points against j (solid rising, dashed falling)",
    )
    savefig(fig, snakemake.output.figure)


run(snakemake, main)
