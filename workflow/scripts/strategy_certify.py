"""Reference search (grid + scipy polish; greedy covering), GA/PSO gaps -> certification.json.

The search runs on the voltage function the regular and adaptive kinds were solved on
(the robust prediction band edge by default).
For ``objective: efficiency`` the references are the grid-exact efficiency optima (dynamic
programming over switch points, SLSQP-polished); the gaps are in mean efficiency.
"""

from dmfcflow.strategy import (
    Strategy,
    certify,
    model_voltage_fn,
    reference_adaptive,
    reference_regular,
)
from dmfcflow.strategy.efficient import certify_efficiency_documents, efficiency_setup
from dmfcflow.strategy.io import coefficients_digest, load_coefficients, scenario_and_bounds
from dmfcflow.strategy.robust import job_uncertainty, robust_voltage_fn
from dmfcflow.workflow_support import run, write_json


def main(snakemake):
    p = snakemake.params
    scenario, bounds = scenario_and_bounds(snakemake.wildcards.scenario, p.scenario, p.bounds)
    coefficients = load_coefficients(snakemake.input.coefficients)
    nominal = voltage_fn = model_voltage_fn(coefficients)
    unc = job_uncertainty(dict(snakemake.input.items()), p.robustness["confidence"])
    if unc is not None:
        # the regular and adaptive kinds are robust: certify them on the same band
        voltage_fn = robust_voltage_fn(voltage_fn, unc, scenario.V_set_V)
    regular = {s.algorithm: s for s in map(Strategy.from_json, snakemake.input.regular)}
    adaptive = {s.algorithm: s for s in map(Strategy.from_json, snakemake.input.adaptive)}
    grid = dict(
        j_grid_points=p.j_grid_points,
        grid_points=p.reference_grid_points,
        coefficients_sha256=coefficients_digest(coefficients),
    )
    if p.objective:
        setup = efficiency_setup(
            "regular",
            scenario,
            nominal,
            bounds,
            snakemake.input.crossover[0],
            p.objective,
            p.j_grid_points,
        )["efficiency"]
        result = certify_efficiency_documents(
            scenario,
            voltage_fn,
            bounds,
            setup,
            regular,
            adaptive,
            grid,
            p.objective,
            p.tolerance_rel,
        )
    else:
        ref_regular = reference_regular(scenario, voltage_fn, bounds, **grid)
        ref_adaptive = reference_adaptive(scenario, voltage_fn, bounds, **grid, w1=p.w1, w2=p.w2)
        result = certify(regular, adaptive, ref_regular, ref_adaptive, p.tolerance_rel)
    write_json(result, snakemake.output[0])


run(snakemake, main)
