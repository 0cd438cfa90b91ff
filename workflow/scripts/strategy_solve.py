"""One strategy (regular|adaptive) of one scenario and algorithm -> {kind}_{algorithm}.json.

An infeasible scenario is a result (status "infeasible"), not a failed job. A scenario
with ``objective: efficiency`` maximises the mean efficiency in the band instead.
"""

from dmfcflow.strategy import model_voltage_fn, solve_strategy
from dmfcflow.strategy.efficient import efficiency_setup
from dmfcflow.strategy.io import coefficients_digest, load_coefficients, scenario_and_bounds
from dmfcflow.workflow_support import run, write_json


def main(snakemake):
    p = snakemake.params
    w = snakemake.wildcards
    scenario, bounds = scenario_and_bounds(w.scenario, p.scenario, p.bounds)
    coefficients = load_coefficients(snakemake.input.coefficients)
    voltage_fn = model_voltage_fn(coefficients)
    objective = {}
    if p.objective:
        objective = efficiency_setup(
            w.kind,
            scenario,
            voltage_fn,
            bounds,
            snakemake.input.crossover[0],
            p.objective,
            p.optimisation["j_grid_points"],
        )
    strategy = solve_strategy(
        w.kind,
        scenario,
        voltage_fn,
        bounds,
        w.algorithm,
        **p.optimisation,
        **p.weights,
        **objective,
        coefficients_sha256=coefficients_digest(coefficients),
    )
    write_json(strategy.to_json(), snakemake.output[0])


run(snakemake, main)
