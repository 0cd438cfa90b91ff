"""Hours until every compared strategy leaves its band under the measured degradation,
the band edges against operating hours, and the robust adaptive strategy re-planned at
the age it leaves its band."""

import json
from pathlib import Path

import pandas as pd

from dmfcflow.analysis.lifetime import degradation_rate, edge_history, lifetime_rows, shifted
from dmfcflow.report.plotting import savefig
from dmfcflow.strategy import Strategy, model_voltage_fn, solve_strategy
from dmfcflow.strategy.deployment_figures import plot_lifetime
from dmfcflow.strategy.io import coefficients_digest, load_coefficients, scenario_and_bounds
from dmfcflow.strategy.robust import finish, load_uncertainty, robust_voltage_fn
from dmfcflow.workflow_support import run, write_csv, write_json

REPLANNED_KIND = "adaptive"


def main(snakemake):
    p = snakemake.params
    scenario, bounds = scenario_and_bounds(snakemake.wildcards.scenario, p.scenario, p.bounds)
    coefficients = load_coefficients(snakemake.input.coefficients)
    nominal = model_voltage_fn(coefficients)
    unc = None
    if "ensemble" in snakemake.input.keys():
        unc = load_uncertainty(
            snakemake.input.ensemble, snakemake.input.mismatch, p.robustness["confidence"]
        )

    def band_fn_of(_strategy, fn=nominal):
        if unc is None:
            return lambda X, j: (fn(X, j), fn(X, j))
        return lambda X, j: unc.band(X, j, fn)[1:]

    strategies = [Strategy.from_json(f) for f in snakemake.input.strategies]
    rates = degradation_rate(json.loads(Path(snakemake.input.degradation).read_text()),
                             p.lifetime["confidence"])
    rows = lifetime_rows(strategies, band_fn_of, rates, p.lifetime["max_h"])
    for r in rows:
        r["reference_time_h"] = p.reference_time_h
    write_csv(pd.DataFrame(rows), snakemake.output.table)
    savefig(
        plot_lifetime(edge_history(rows, p.lifetime["max_h"]), scenario.V_set_V,
                      scenario.band_pct, f"{scenario.name}: band edges under degradation"),
        snakemake.output.figure,
    )
    # re-plan the robust adaptive strategy of the first algorithm at the age it leaves
    base = next(r for r in rows if r["strategy"] == REPLANNED_KIND)
    age_h = base["lifetime_h"]
    aged = shifted(nominal, rates[0] * age_h)
    opt = dict(p.optimisation)
    weights = {k: opt.pop(k) for k in ("w1", "w2")}
    fn = robust_voltage_fn(aged, unc, scenario.V_set_V) if unc is not None else aged
    replanned = solve_strategy(
        REPLANNED_KIND, scenario, fn, bounds, base["algorithm"], **opt, **weights,
        adjustable=p.adjustable, coefficients_sha256=coefficients_digest(coefficients),
    )
    replanned = finish(replanned, REPLANNED_KIND, aged, unc, unc is not None)
    write_json(
        {
            "age_h": p.reference_time_h + age_h,
            "hours_after_reference": age_h,
            "voltage_shift_V": -rates[0] * age_h,
            "replanned_from": f"{REPLANNED_KIND}_{base['algorithm']}",
            "strategy": replanned.to_json(),
        },
        snakemake.output.replanned,
    )


run(snakemake, main)
