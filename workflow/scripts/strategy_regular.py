"""Regular strategy of one scenario with one algorithm (GA|PSO) -> regular_{algorithm}.json."""

from dmfcflow.strategy import model_voltage_fn, solve_regular
from dmfcflow.strategy.io import load_coefficients, scenario_and_bounds
from dmfcflow.workflow_support import run, write_json


def main(snakemake):
    p = snakemake.params
    scenario, bounds = scenario_and_bounds(snakemake.wildcards.scenario, p.scenario, p.bounds)
    coefficients = load_coefficients(snakemake.input.coefficients)
    result = solve_regular(
        scenario,
        model_voltage_fn(coefficients),
        bounds,
        snakemake.wildcards.algorithm,
        pop_size=p.pop_size,
        n_gen=p.n_gen,
        seed=p.seed,
        j_grid_points=p.j_grid_points,
        restarts=p.restarts,
    )
    write_json(result, snakemake.output[0])


run(snakemake, main)
