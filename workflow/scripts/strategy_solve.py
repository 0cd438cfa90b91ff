"""One strategy (regular|adaptive) of one scenario and algorithm -> {kind}_{algorithm}.json.

An infeasible scenario is a result (status "infeasible"), not a failed job.
"""

from dmfcflow.strategy import model_voltage_fn, solve_strategy
from dmfcflow.strategy.io import coefficients_digest, load_coefficients, scenario_and_bounds
from dmfcflow.workflow_support import run, write_json


def main(snakemake):
    p = snakemake.params
    w = snakemake.wildcards
    scenario, bounds = scenario_and_bounds(w.scenario, p.scenario, p.bounds)
    coefficients = load_coefficients(snakemake.input.coefficients)
    strategy = solve_strategy(
        w.kind,
        scenario,
        model_voltage_fn(coefficients),
        bounds,
        w.algorithm,
        **p.optimisation,
        **p.weights,
        coefficients_sha256=coefficients_digest(coefficients),
    )
    write_json(strategy.to_json(), snakemake.output[0])


run(snakemake, main)
