"""Curves of the strategies and the unoptimised cases -> curves.csv and the figures."""

from dmfcflow.report.plotting import savefig
from dmfcflow.strategy import Strategy, model_voltage_fn
from dmfcflow.strategy.curves import strategy_curves
from dmfcflow.strategy.figures import convergence_figure, power_figure, strategies_figure
from dmfcflow.strategy.io import check_cases, load_coefficients, scenario_and_bounds
from dmfcflow.workflow_support import run, write_csv


def main(snakemake):
    p = snakemake.params
    scenario, _ = scenario_and_bounds(snakemake.wildcards.scenario, p.scenario, p.bounds)
    voltage_fn = model_voltage_fn(load_coefficients(snakemake.input.coefficients))
    strategies = [Strategy.from_json(f) for f in snakemake.input.strategies]
    cases = check_cases(p.reference_cases)
    curves = strategy_curves(strategies, cases, scenario, voltage_fn, p.j_grid_points)
    write_csv(curves, snakemake.output.curves)
    savefig(strategies_figure(curves, scenario), snakemake.output.figure)
    savefig(convergence_figure(strategies), snakemake.output.convergence)
    savefig(power_figure(curves, scenario), snakemake.output.power)


run(snakemake, main)
