"""Adaptive strategy (paper eq. 2) of one scenario with one algorithm -> adaptive_{algorithm}.json.

An infeasible scenario is a result (status "infeasible"), not a failed job.
"""

from dmfcflow.strategy import model_voltage_fn, solve_adaptive
from dmfcflow.strategy.io import load_coefficients, scenario_and_bounds
from dmfcflow.workflow_support import run, write_json


def main(snakemake):
    p = snakemake.params
    scenario, bounds = scenario_and_bounds(snakemake.wildcards.scenario, p.scenario, p.bounds)
    coefficients = load_coefficients(snakemake.input.coefficients)
    result = solve_adaptive(
        scenario,
        model_voltage_fn(coefficients),
        bounds,
        snakemake.wildcards.algorithm,
        pop_size=p.pop_size,
        n_gen=p.n_gen,
        seed=p.seed,
        j_grid_points=p.j_grid_points,
        restarts=p.restarts,
        w1=p.w1,
        w2=p.w2,
    )
    write_json(result, snakemake.output[0])


run(snakemake, main)
