"""One scenario's strategy job: every kind with every algorithm, then what reads them.

The workflow runs one job per scenario (rule ``strategy_scenario``) instead of one per
kind and algorithm: the solves (paper Sec. 2.3, eq. 2; robust kinds on the prediction
band, docs/deployment.md) share one interpreter, one coefficient table and one
uncertainty ensemble. The curves and figures, the virtual-bench plant check and the
interface-methanol mechanism (paper Sec. 4.3) follow in the same process, read back from
the strategy JSONs just written, so their numbers are those of separate jobs.

Every function takes plain data and paths (no ``snakemake`` object).
"""

from __future__ import annotations

import logging
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

log = logging.getLogger("dmfcflow.strategy")


@dataclass(frozen=True)
class SolveSettings:
    """What every solve of one scenario shares (config ``optimisation``, ``bounds``).

    ``optimisation``: seed, pop_size, n_gen, j_grid_points, restarts; ``weights``: the
    eq. 2 weights w1 (1/V) and w2 (A/cm2), given to the adaptive kinds only;
    ``adjustable``: the adjustable variables of the adaptive kinds; ``objective``: the
    efficiency objective's settings ({} for the paper's deviation objective)."""

    scenario: Mapping
    bounds: Mapping
    optimisation: Mapping
    weights: Mapping = field(default_factory=dict)
    adjustable: Sequence[str] | None = None
    objective: Mapping = field(default_factory=dict)
    confidence: float | None = None


def solve_one(
    kind: str,
    algorithm: str,
    name: str,
    settings: SolveSettings,
    nominal,
    unc,
    crossover_path=None,
    coefficients_sha256: str | None = None,
):
    """The ``kind`` strategy of scenario ``name`` with ``algorithm`` (a Strategy)."""
    from dmfcflow.strategy.io import scenario_and_bounds
    from dmfcflow.strategy.kinds import kind_spec, solve_strategy
    from dmfcflow.strategy.robust import finish, robust_voltage_fn

    scenario, bounds = scenario_and_bounds(name, settings.scenario, settings.bounds)
    robust = unc is not None and kind_spec(kind).robust
    voltage_fn = robust_voltage_fn(nominal, unc, scenario.V_set_V) if robust else nominal
    objective = {}
    if settings.objective:
        from dmfcflow.strategy.efficient import efficiency_setup

        # efficiency from the nominal model; the band (and section count) on voltage_fn
        objective = efficiency_setup(
            kind,
            scenario,
            nominal,
            bounds,
            crossover_path,
            settings.objective,
            settings.optimisation["j_grid_points"],
            band_voltage_fn=voltage_fn,
        )
    regular = kind == "regular"
    strategy = solve_strategy(
        kind,
        scenario,
        voltage_fn,
        bounds,
        algorithm,
        **settings.optimisation,
        **({} if regular else settings.weights),
        adjustable=None if regular else settings.adjustable,
        **objective,
        coefficients_sha256=coefficients_sha256,
    )
    return finish(strategy, kind, nominal, unc, robust)


def solve_scenario(
    name: str,
    settings: SolveSettings,
    coefficients_path,
    outputs: Mapping[tuple[str, str], str],
    uncertainty: Mapping[str, str] | None = None,
    crossover_path=None,
    processes: int = 1,
) -> None:
    """Solve every (kind, algorithm) of ``outputs`` and write each to its JSON path.

    ``uncertainty``: the robust band's ``ensemble`` and ``mismatch`` files (empty for
    nominal coefficients or a manual margin_pct). An infeasible kind is a result. The
    solves are independent and seeded, so ``processes`` worker processes
    (:func:`dmfcflow.parallel.map_processes`) give the same JSONs as one."""
    from dmfcflow.parallel import map_processes
    from dmfcflow.strategy import model_voltage_fn
    from dmfcflow.strategy.io import coefficients_digest, load_coefficients
    from dmfcflow.strategy.robust import job_uncertainty
    from dmfcflow.workflow_support import write_json

    coefficients = load_coefficients(coefficients_path)
    nominal = model_voltage_fn(coefficients)
    unc = job_uncertainty(dict(uncertainty or {}), settings.confidence)
    digest = coefficients_digest(coefficients)

    def solve_pair(pair):
        kind, algorithm = pair
        log.info("solving %s %s with %s", name, kind, algorithm)
        strategy = solve_one(kind, algorithm, name, settings, nominal, unc, crossover_path, digest)
        return strategy.to_json()

    documents = map_processes(solve_pair, outputs, processes)
    for document, path in zip(documents, outputs.values(), strict=True):
        write_json(document, path)


def _solved(name: str, scenario: Mapping, bounds: Mapping, coefficients_path, strategy_paths):
    """The scenario, the nominal model and the strategies read back from their JSONs, as
    a separate job reading them would have them (the curves and the plant check)."""
    from dmfcflow.strategy import Strategy, model_voltage_fn
    from dmfcflow.strategy.io import load_coefficients, scenario_and_bounds

    sc, _ = scenario_and_bounds(name, scenario, bounds)
    voltage_fn = model_voltage_fn(load_coefficients(coefficients_path))
    return sc, voltage_fn, [Strategy.from_json(f) for f in strategy_paths]


def write_curves(
    name: str,
    scenario: Mapping,
    bounds: Mapping,
    coefficients_path,
    strategy_paths: Sequence[str],
    reference_cases: Mapping,
    j_grid_points: int,
    outputs: Mapping[str, str],
) -> None:
    """curves.csv and the strategies, convergence and power figures (outputs ``curves``,
    ``figure``, ``convergence``, ``power``) of the strategies against the paper's
    unoptimised cases (Table 2)."""
    from dmfcflow.report.plotting import savefig
    from dmfcflow.strategy.curves import strategy_curves
    from dmfcflow.strategy.figures import convergence_figure, power_figure, strategies_figure
    from dmfcflow.strategy.io import check_cases
    from dmfcflow.workflow_support import write_csv

    sc, voltage_fn, strategies = _solved(name, scenario, bounds, coefficients_path, strategy_paths)
    cases = check_cases(reference_cases)
    curves = strategy_curves(strategies, cases, sc, voltage_fn, j_grid_points)
    write_csv(curves, outputs["curves"])
    savefig(strategies_figure(curves, sc), outputs["figure"])
    savefig(convergence_figure(strategies), outputs["convergence"])
    savefig(power_figure(curves, sc), outputs["power"])


def write_plant_check(
    name: str,
    scenario: Mapping,
    bounds: Mapping,
    coefficients_path,
    strategy_paths: Sequence[str],
    reference_cases: Mapping,
    j_grid_points: int,
    bench_path,
    degradation_h: float,
    output: str,
) -> None:
    """plant_check.csv: every strategy's operating points on the virtual bench, run at
    the cell age ``degradation_h`` (h) the model is compensated to."""
    from dmfcflow.bench import load_bench_parameters
    from dmfcflow.strategy.io import check_cases
    from dmfcflow.strategy.plant import bench_plant, plant_check
    from dmfcflow.workflow_support import write_csv

    sc, voltage_fn, strategies = _solved(name, scenario, bounds, coefficients_path, strategy_paths)
    plant = bench_plant(degradation_h=degradation_h, params=load_bench_parameters(bench_path))
    check = plant_check(
        strategies, check_cases(reference_cases), sc, voltage_fn, plant, j_grid_points
    )
    write_csv(check, output)


def write_mechanism(
    name: str,
    regular_paths: Sequence[str],
    adaptive_paths: Sequence[str],
    algorithms: Sequence[str],
    bench_path,
    degradation_h: float,
    outputs: Mapping[str, str],
) -> None:
    """Interface methanol of the regular vs the adaptive strategy per algorithm on the
    virtual bench (paper Sec. 4.3): outputs ``table``, ``profiles``, ``figure``,
    ``profiles_figure``."""
    from dmfcflow.analysis import mechanism
    from dmfcflow.bench import BenchInputError, load_bench_parameters, simulate
    from dmfcflow.errors import DmfcflowError
    from dmfcflow.report.plotting import savefig
    from dmfcflow.strategy import Strategy
    from dmfcflow.workflow_support import write_csv

    pairs = [
        (Strategy.from_json(reg), Strategy.from_json(ada))
        for reg, ada in zip(regular_paths, adaptive_paths, strict=True)
    ]
    for (reg, ada), algorithm in zip(pairs, algorithms, strict=True):
        log.info(
            "%s: regular %s, adaptive %s with %d section(s)",
            algorithm,
            reg.status,
            ada.status,
            len(ada.sections),
        )
    params = load_bench_parameters(bench_path)
    try:
        table, profiles = mechanism.mechanism_analysis(
            pairs, simulate, params=params, degradation_h=degradation_h
        )
    except BenchInputError as err:
        raise DmfcflowError(f"virtual bench cannot evaluate a strategy point: {err}") from err
    if table.empty:
        log.warning("no strategy of %s has a usable operating point", name)
    write_csv(table, outputs["table"])
    write_csv(profiles, outputs["profiles"])
    savefig(mechanism.plot_mechanism(table, title=name), outputs["figure"])
    savefig(mechanism.plot_profiles(profiles, title=name), outputs["profiles_figure"])


def certify_scenario(
    scenario,
    bounds,
    nominal,
    unc,
    regular: Mapping,
    adaptive: Mapping,
    *,
    j_grid_points: int,
    reference_grid_points: int,
    tolerance_rel: float,
    w1: float,
    w2: float,
    objective: Mapping,
    crossover_path=None,
    coefficients_sha256: str | None = None,
) -> dict:
    """The certification document of one scenario (rule ``strategy_certify``): the GA/PSO
    ``regular`` and ``adaptive`` strategies (algorithm -> Strategy) against the grid
    reference, on the voltage function they were solved on (the robust band where ``unc``
    is given). With an efficiency ``objective`` the references are the grid-exact
    efficiency optima and the gaps are in mean efficiency."""
    from dmfcflow.strategy.efficient import certify_efficiency_documents, efficiency_setup
    from dmfcflow.strategy.reference import certify, reference_adaptive, reference_regular
    from dmfcflow.strategy.robust import robust_voltage_fn

    voltage_fn = nominal
    if unc is not None:  # the regular and adaptive kinds are robust: the same band
        voltage_fn = robust_voltage_fn(nominal, unc, scenario.V_set_V)
    grid = dict(
        j_grid_points=j_grid_points,
        grid_points=reference_grid_points,
        coefficients_sha256=coefficients_sha256,
    )
    if objective:
        setup = efficiency_setup(
            "regular", scenario, nominal, bounds, crossover_path, objective, j_grid_points
        )["efficiency"]
        return certify_efficiency_documents(
            scenario, voltage_fn, bounds, setup, regular, adaptive, grid, objective, tolerance_rel
        )
    ref_regular = reference_regular(scenario, voltage_fn, bounds, **grid)
    ref_adaptive = reference_adaptive(scenario, voltage_fn, bounds, **grid, w1=w1, w2=w2)
    return certify(regular, adaptive, ref_regular, ref_adaptive, tolerance_rel)
