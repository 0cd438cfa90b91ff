"""Benchmark of the strategy stage (issue 6 and issue 16 speed targets).

Targets: one regular GA solve <= 5 s; all default scenarios x both algorithms x both
strategies <= 60 s on 2 cores (issue 6); all solves of the shipped config <= 6 s in one
process and the certification <= 3 s per scenario (issue 16). Run from the repository
root::

    python benchmarks/bench_strategy.py [--coefficients results/model/coefficients.csv]
                                        [--processes 2] [--config config/config.yaml]
    python benchmarks/bench_strategy.py --results results --processes 1 --certify

The default mode solves every scenario on the nominal model (the machine reference of
``bench_workflow.py``). ``--results DIR`` solves as the workflow's ``strategy_scenario``
jobs do, from a finished run's DIR: the robust kinds on the prediction band
(``fit/ensemble.csv``, ``fit/mismatch.json``), ``objective: efficiency`` scenarios with
the crossover model (``fit/crossover.json``), the decision bounds collapsed onto factors
constant in the data. ``--certify`` then times each scenario's certification
(``strategy_certify``: references and gaps) on those solves.

Without a coefficient table (before the fit has run) it uses the printed set with k4
raised by 0.4 V, a stand-in whose curves are in the right voltage range (not physical).
Prints a JSON record of the timings and the results' headline numbers.
"""

from __future__ import annotations

import os

from dmfcflow.parallel import BLAS_THREAD_VARIABLES  # noqa: E402 (imports no numpy)

# one BLAS thread, as Snakemake gives a one-thread job: SLSQP's last digits depend on it
for _var in BLAS_THREAD_VARIABLES:
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import json  # noqa: E402
import time  # noqa: E402
from concurrent.futures import ProcessPoolExecutor  # noqa: E402
from pathlib import Path  # noqa: E402

import yaml  # noqa: E402

from dmfcflow.model.parameters import load_parameter_set, published_parameters  # noqa: E402
from dmfcflow.strategy import (  # noqa: E402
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
    return _record(kind, name, algorithm, time.perf_counter() - t0, res)


def _record(kind, name, algorithm, seconds, res) -> dict:
    return {
        "kind": kind,
        "scenario": name,
        "algorithm": algorithm,
        "seconds": seconds,
        "status": res.status,
        "deviation_pct": res.deviation_pct.to_json(),
        "n_adjustments": res.n_adjustments,
        "n_evaluations": res.n_evaluations,
    }


class WorkflowJobs:
    """The workflow's strategy jobs (src/dmfcflow/strategy/scenario_job.py and
    strategy_certify.py) on plain data: the config and a finished run's results."""

    def __init__(self, config: dict, results: str):
        from dmfcflow.data import availability

        self.config = config
        self.results = Path(results)
        fit = config["fit"]
        constant = availability.constant_factors(config["raw_dir"], fit["train_purposes"])
        self.bounds_config = availability.collapse_bounds(config["bounds"], constant)
        self.bounds = DecisionBounds.from_mapping(self.bounds_config)

    def setup(self, name: str):
        """Scenario, nominal model, uncertainty (None for a manual margin), objective
        settings and the coefficients' digest."""
        from dmfcflow.strategy.io import coefficients_digest, load_coefficients
        from dmfcflow.strategy.robust import load_uncertainty

        spec = self.config["scenarios"][name]
        scenario = Scenario.from_mapping(name, spec)
        p = load_coefficients(self.results / "model/coefficients.csv")
        nominal = model_voltage_fn(p)
        unc = None
        if not spec.get("margin_pct", 0.0) > 0:
            unc = load_uncertainty(
                self.results / "fit/ensemble.csv",
                self.results / "fit/mismatch.json",
                self.config["robustness"]["confidence"],
            )
        settings = {}
        if spec.get("objective") == "efficiency":
            objectives = self.config.get("objectives", {})
            settings = {
                "LHV_kJ_mol": self.config["efficiency"]["LHV_kJ_mol"],
                "load_weighting": spec.get(
                    "load_weighting", objectives.get("load_weighting", "uniform")
                ),
                "reference_grid_points": self.config["optimisation"]["reference_grid_points"],
                "max_sections": objectives.get("max_sections", 4),
            }
        return scenario, nominal, unc, settings, coefficients_digest(p)

    def solve(self, args) -> tuple[dict, dict]:
        """One solve of a strategy_scenario job ``(scenario, kind, algorithm)``: (timing,
        JSON), through the job's own :func:`dmfcflow.strategy.scenario_job.solve_one`."""
        from dmfcflow.strategy.scenario_job import SolveSettings, solve_one

        name, kind, algorithm = args
        opt = self.config["optimisation"]
        t0 = time.perf_counter()
        scenario, nominal, unc, objective, digest = self.setup(name)
        settings = SolveSettings(
            scenario=self.config["scenarios"][name],
            bounds=self.bounds_config,
            optimisation={
                k: opt[k] for k in ("seed", "pop_size", "n_gen", "j_grid_points", "restarts")
            },
            weights={k: opt[k] for k in ("w1", "w2")},
            adjustable=[k for k, a in self.config["actuators"].items() if a["adjustable"]],
            objective=objective,
        )
        strategy = solve_one(
            kind,
            algorithm,
            name,
            settings,
            nominal,
            unc,
            self.results / "fit/crossover.json",
            digest,
        )
        record = _record(kind, name, algorithm, time.perf_counter() - t0, strategy)
        return record, strategy.to_json()

    def certify(self, name: str, documents: dict) -> tuple[float, dict]:
        """The strategy_certify job of scenario ``name`` on its solved ``documents``
        (``{(kind, algorithm): JSON}``): (seconds, certification document), through the
        job's own :func:`dmfcflow.strategy.scenario_job.certify_scenario`."""
        from dmfcflow.strategy import Strategy
        from dmfcflow.strategy.scenario_job import certify_scenario

        opt = self.config["optimisation"]
        t0 = time.perf_counter()
        scenario, nominal, unc, settings, digest = self.setup(name)
        found = {
            kind: {a: Strategy.from_json(d) for (k, a), d in documents.items() if k == kind}
            for kind in ("regular", "adaptive")
        }
        result = certify_scenario(
            scenario,
            self.bounds,
            nominal,
            unc,
            found["regular"],
            found["adaptive"],
            j_grid_points=opt["j_grid_points"],
            reference_grid_points=opt["reference_grid_points"],
            tolerance_rel=opt["tolerance_rel"],
            w1=opt["w1"],
            w2=opt["w2"],
            objective=settings,
            crossover_path=self.results / "fit/crossover.json",
            coefficients_sha256=digest,
        )
        return time.perf_counter() - t0, result


def _workflow_solve(args):
    config, results, job = args
    return WorkflowJobs(config, results).solve(job)


def workflow_record(config: dict, results: str, processes: int, do_certify: bool) -> dict:
    """Timings of the workflow's solves (and certifications) of every scenario."""
    algorithms = config["optimisation"]["algorithms"]
    jobs = [(n, k, a) for n in config["scenarios"] for k in KINDS for a in algorithms]
    t0 = time.perf_counter()
    if processes > 1:
        with ProcessPoolExecutor(max_workers=processes) as pool:
            out = list(pool.map(_workflow_solve, [(config, results, j) for j in jobs]))
    else:
        wf = WorkflowJobs(config, results)
        out = [wf.solve(j) for j in jobs]
    record = {
        "mode": "workflow",
        "results_dir": str(results),
        "all_strategies_wall_s": time.perf_counter() - t0,
        "all_strategies_cpu_sum_s": sum(r["seconds"] for r, _ in out),
        "n_solves": len(out),
        "processes": processes,
    }
    if do_certify:
        wf = WorkflowJobs(config, results)
        certification = {}
        for name in config["scenarios"]:
            docs = {(k, a): d for (n, k, a), (_, d) in zip(jobs, out, strict=True) if n == name}
            seconds, result = wf.certify(name, docs)
            certification[name] = {"seconds": seconds, "all_targets_met": result["all_targets_met"]}
        record["certify"] = certification
        record["certify_total_s"] = sum(c["seconds"] for c in certification.values())
    record["identical_to_results"] = _identical_to_results(results, jobs, [d for _, d in out])
    record["results"] = [r for r, _ in out]
    return record


def _identical_to_results(results: str, jobs, documents) -> str:
    """How many solved documents, written as the workflow writes them (write_json), are
    byte-identical to the finished run's ``strategy/{scenario}/{kind}_{algorithm}.json``."""
    import tempfile

    from dmfcflow.workflow_support import write_json

    same = 0
    with tempfile.TemporaryDirectory() as tmp:
        for (name, kind, algorithm), document in zip(jobs, documents, strict=True):
            path = Path(tmp) / "strategy.json"
            write_json(document, path)
            shipped = Path(results) / "strategy" / name / f"{kind}_{algorithm}.json"
            same += shipped.is_file() and path.read_bytes() == shipped.read_bytes()
    return f"{same} of {len(jobs)}"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--config", default="config/config.yaml")
    ap.add_argument("--coefficients", default="results/model/coefficients.csv")
    ap.add_argument("--processes", type=int, default=2)
    ap.add_argument(
        "--results", help="solve as the workflow does, from this finished run's results folder"
    )
    ap.add_argument(
        "--certify", action="store_true", help="with --results: time each certification too"
    )
    args = ap.parse_args()
    config = yaml.safe_load(Path(args.config).read_text())
    if args.certify and not args.results:
        ap.error("--certify needs --results (the ensemble, mismatch and crossover model)")
    if args.results:
        record = workflow_record(config, args.results, args.processes, args.certify)
        print(json.dumps(record, indent=2))
        return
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
