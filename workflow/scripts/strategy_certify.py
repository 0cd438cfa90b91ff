"""Reference search (grid + scipy polish; greedy covering), GA/PSO gaps -> certification.json.

The search runs on the voltage function the regular and adaptive kinds were solved on
(the robust prediction band edge by default).
For ``objective: efficiency`` the references are the grid-exact efficiency optima (dynamic
programming over switch points, SLSQP-polished); the gaps are in mean efficiency
(dmfcflow.strategy.scenario_job.certify_scenario).
"""

from dmfcflow.strategy import Strategy, model_voltage_fn
from dmfcflow.strategy.io import coefficients_digest, load_coefficients, scenario_and_bounds
from dmfcflow.strategy.robust import job_uncertainty
from dmfcflow.strategy.scenario_job import certify_scenario
from dmfcflow.workflow_support import run, write_json


def main(snakemake):
    p = snakemake.params
    scenario, bounds = scenario_and_bounds(snakemake.wildcards.scenario, p.scenario, p.bounds)
    coefficients = load_coefficients(snakemake.input.coefficients)
    result = certify_scenario(
        scenario,
        bounds,
        model_voltage_fn(coefficients),
        job_uncertainty(dict(snakemake.input.items()), p.robustness["confidence"]),
        {s.algorithm: s for s in map(Strategy.from_json, snakemake.input.regular)},
        {s.algorithm: s for s in map(Strategy.from_json, snakemake.input.adaptive)},
        j_grid_points=p.j_grid_points,
        reference_grid_points=p.reference_grid_points,
        tolerance_rel=p.tolerance_rel,
        w1=p.w1,
        w2=p.w2,
        objective=p.objective,
        crossover_path=snakemake.input.crossover[0] if p.objective else None,
        coefficients_sha256=coefficients_digest(coefficients),
    )
    write_json(result, snakemake.output[0])


run(snakemake, main)
