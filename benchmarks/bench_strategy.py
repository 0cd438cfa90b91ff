"""Benchmark of the strategy stage (issue 6 speed targets).

Targets: one regular GA solve <= 5 s; all default scenarios x both algorithms x both
strategies <= 60 s on 2 cores. Run from the repository root::

    python benchmarks/bench_strategy.py [--coefficients results/model/coefficients.csv]
                                        [--processes 2] [--config config/config.yaml]

Without a coefficient table (before the fit has run) it uses the printed set with k4
raised by 0.4 V, a stand-in whose curves are in the right voltage range (not physical).
Prints a JSON record of the timings and the results' headline numbers.
"""

from __future__ import annotations

import argparse
import json
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import yaml

from dmfcflow.model.parameters import load_parameter_set, published_parameters
from dmfcflow.strategy import (
    KINDS,
    DecisionBounds,
    Scenario,
    model_voltage_fn,
    reference_adaptive,
    reference_regular,
    solve_strategy,
)


def coefficients(path: str | None):
    if path and Path(path).is_file():
        return load_parameter_set(path), str(path)
    p = published_parameters()
    return p.replace(k4=p["k4"] + 0.4, name="printed_k4_plus_0.4"), "printed set, k4 + 0.4 V"


def _job(args):
    kind, name, spec, bounds, opt, algorithm, coeff_path = args
    p, _ = coefficients(coeff_path)
    scenario = Scenario.from_mapping(name, spec)
    b = DecisionBounds.from_mapping(bounds)
    weights = dict(w1=opt["w1"], w2=opt["w2"]) if kind != "regular" else {}
    t0 = time.perf_counter()
    res = solve_strategy(
        kind,
        scenario,
        model_voltage_fn(p),
        b,
        algorithm,
        pop_size=opt["pop_size"],
        n_gen=opt["n_gen"],
        seed=opt["seed"],
        j_grid_points=opt["j_grid_points"],
        restarts=opt.get("restarts", 0),
        **weights,
    )
    return {
        "kind": kind,
        "scenario": name,
        "algorithm": algorithm,
        "seconds": time.perf_counter() - t0,
        "status": res.status,
        "deviation_pct": res.deviation_pct.to_json(),
        "n_adjustments": res.n_adjustments,
        "n_evaluations": res.n_evaluations,
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--config", default="config/config.yaml")
    ap.add_argument("--coefficients", default="results/model/coefficients.csv")
    ap.add_argument("--processes", type=int, default=2)
    args = ap.parse_args()
    config = yaml.safe_load(Path(args.config).read_text())
    opt, bounds, scenarios = config["optimisation"], config["bounds"], config["scenarios"]
    p, label = coefficients(args.coefficients)
    coeff_path = args.coefficients if Path(args.coefficients).is_file() else None
    record = {"coefficients": label, "pop_size": opt["pop_size"], "n_gen": opt["n_gen"]}

    first = next(iter(scenarios))
    t0 = time.perf_counter()
    _job(("regular", first, scenarios[first], bounds, opt, "GA", coeff_path))
    record["one_regular_GA_s"] = time.perf_counter() - t0

    jobs = [
        (kind, name, spec, bounds, opt, algorithm, coeff_path)
        for name, spec in scenarios.items()
        for kind in KINDS
        for algorithm in opt["algorithms"]
    ]
    t0 = time.perf_counter()
    with ProcessPoolExecutor(max_workers=args.processes) as pool:
        results = list(pool.map(_job, jobs))
    record["all_strategies_wall_s"] = time.perf_counter() - t0
    record["all_strategies_cpu_sum_s"] = sum(r["seconds"] for r in results)
    record["n_solves"] = len(results)
    record["processes"] = args.processes

    t0 = time.perf_counter()
    b = DecisionBounds.from_mapping(bounds)
    for name, spec in scenarios.items():
        s = Scenario.from_mapping(name, spec)
        grid = dict(j_grid_points=opt["j_grid_points"], grid_points=opt["reference_grid_points"])
        reference_regular(s, model_voltage_fn(p), b, **grid)
        reference_adaptive(s, model_voltage_fn(p), b, **grid, w1=opt["w1"], w2=opt["w2"])
    record["references_all_scenarios_s"] = time.perf_counter() - t0
    record["results"] = results
    print(json.dumps(record, indent=2))


if __name__ == "__main__":
    main()
