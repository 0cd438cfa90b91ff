"""One strategy of one scenario, kind and algorithm -> {kind}_{algorithm}.json.

Robust kinds hold the band for the prediction band (bootstrap ensemble quantile plus the
validation mismatch) unless the scenario sets a manual margin_pct. An infeasible
scenario is a result (status "infeasible" / "infeasible_at_confidence"), not a failed job.
A scenario with ``objective: efficiency`` maximises the mean efficiency in the band
instead (the efficiency from the nominal model and the crossover sub-model).
"""

from dmfcflow.strategy import model_voltage_fn, solve_strategy
from dmfcflow.strategy.efficient import efficiency_setup
from dmfcflow.strategy.io import coefficients_digest, load_coefficients, scenario_and_bounds
from dmfcflow.strategy.kinds import kind_spec
from dmfcflow.strategy.robust import finish, job_uncertainty, robust_voltage_fn
from dmfcflow.workflow_support import run, write_json


def main(snakemake):
    p = snakemake.params
    w = snakemake.wildcards
    scenario, bounds = scenario_and_bounds(w.scenario, p.scenario, p.bounds)
    coefficients = load_coefficients(snakemake.input.coefficients)
    nominal = model_voltage_fn(coefficients)
    unc = job_uncertainty(dict(snakemake.input.items()), p.robustness["confidence"])
    robust = unc is not None and kind_spec(w.kind).robust
    voltage_fn = robust_voltage_fn(nominal, unc, scenario.V_set_V) if robust else nominal
    objective = {}
    if p.objective:
        # efficiency from the nominal model; the band (and section count) on voltage_fn
        objective = efficiency_setup(
            w.kind,
            scenario,
            nominal,
            bounds,
            snakemake.input.crossover[0],
            p.objective,
            p.optimisation["j_grid_points"],
            band_voltage_fn=voltage_fn,
        )
    strategy = solve_strategy(
        w.kind,
        scenario,
        voltage_fn,
        bounds,
        w.algorithm,
        **p.optimisation,
        **p.weights,
        adjustable=p.adjustable,
        **objective,
        coefficients_sha256=coefficients_digest(coefficients),
    )
    write_json(finish(strategy, w.kind, nominal, unc, robust).to_json(), snakemake.output[0])


run(snakemake, main)
