"""Regular strategy: one operating point for the whole current-density range (SPEC §5.6)."""

from __future__ import annotations

import numpy as np

from dmfcflow.strategy.problems import (
    DecisionBounds,
    RegularProblem,
    Scenario,
    VoltageFn,
    deviation_summary,
    operating_point_dict,
    relative_deviation,
)
from dmfcflow.strategy.runner import solve


def strategy_header(scenario: Scenario, algorithm: str, strategy: str, seed) -> dict:
    """The keys every strategy JSON starts with (interface #5)."""
    return {
        "scenario": scenario.name,
        "algorithm": algorithm,
        "strategy": strategy,
        "V_set_V": scenario.V_set_V,
        "band_pct": scenario.band_pct,
        "margin_pct": scenario.margin_pct,
        "j_min_A_cm2": scenario.j_min_A_cm2,
        "j_max_A_cm2": scenario.j_max_A_cm2,
        "seed": seed,
    }


def regular_deviation(x, scenario: Scenario, voltage_fn: VoltageFn, j_grid) -> dict:
    """Deviation range (%) of operating point ``x`` over ``j_grid``."""
    V = np.asarray(voltage_fn(np.atleast_2d(np.asarray(x, dtype=float)), j_grid))[0]
    return deviation_summary(relative_deviation(V, scenario.V_set_V))


def solve_regular(
    scenario: Scenario,
    voltage_fn: VoltageFn,
    bounds: DecisionBounds,
    algorithm: str,
    *,
    pop_size: int,
    n_gen: int,
    seed: int,
    j_grid_points: int,
    restarts: int = 0,
) -> dict:
    """Solve the regular problem with ``algorithm`` (GA|PSO); the strategy JSON as a dict.

    An infeasible run is restarted up to ``restarts`` times (new seeds).
    ``status`` is "infeasible" only when no operating point found keeps the voltage
    defined (below the limiting current) over the whole range; ``within_band`` says
    whether the best point also meets the scenario's +-band_pct %.
    """
    j = scenario.j_grid(j_grid_points)
    problem = RegularProblem(scenario, voltage_fn, bounds, j)
    res = solve(problem, algorithm, pop_size, n_gen, seed, restarts)
    x = problem.decision(res.x)[0]
    out = strategy_header(scenario, algorithm, "regular", seed)
    dev = regular_deviation(x, scenario, voltage_fn, j)
    out.update(
        operating_point=operating_point_dict(x),
        deviation_pct=dev,
        n_evaluations=res.n_evaluations,
        j_grid_points=int(j.size),
        history=res.history,
    )
    if not res.feasible:
        n_nan = int(round(res.cv))
        out.update(
            status="infeasible",
            within_band=False,
            message=(
                f"no operating point within the bounds keeps the voltage defined over "
                f"[{scenario.j_min_A_cm2}, {scenario.j_max_A_cm2}] A/cm2: the best one found "
                f"is past its limiting current at {n_nan} of {j.size} grid points"
            ),
        )
        return out
    within = bool(dev["max_abs"] <= scenario.band_pct)
    out.update(
        status="ok",
        within_band=within,
        message=(
            f"largest deviation {dev['max_abs']:.2f} % "
            + ("within" if within else "exceeds")
            + f" the +-{scenario.band_pct:g} % band"
        ),
    )
    return out
