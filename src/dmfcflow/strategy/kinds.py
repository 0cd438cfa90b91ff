"""One solve entry point over the strategy kind (regular: paper section 2.3; adaptive: eq. 2)."""

from __future__ import annotations

from dmfcflow.strategy.adaptive import solve_adaptive
from dmfcflow.strategy.problems import DecisionBounds, Scenario, StrategyError, VoltageFn
from dmfcflow.strategy.regular import solve_regular
from dmfcflow.strategy.types import KINDS, Strategy


def solve_strategy(
    kind: str,
    scenario: Scenario,
    voltage_fn: VoltageFn,
    bounds: DecisionBounds,
    algorithm: str,
    *,
    w1: float | None = None,
    w2: float | None = None,
    **settings,
) -> Strategy:
    """Solve the ``kind`` (regular|adaptive) strategy of ``scenario`` with ``algorithm``.

    ``settings`` are the optimiser settings of :func:`~dmfcflow.strategy.regular.solve_regular`
    (pop_size, n_gen, seed, j_grid_points, restarts, coefficients_sha256). ``w1`` (1/V) and
    ``w2`` (A/cm2) weigh the adaptive objective (paper eq. 2) and are required for it
    only. An infeasible scenario is a result (status "infeasible"), not an error.
    """
    if kind == "regular":
        return solve_regular(scenario, voltage_fn, bounds, algorithm, **settings)
    if kind == "adaptive":
        if w1 is None or w2 is None:
            raise StrategyError("optimisation.w1 and optimisation.w2 are needed for adaptive")
        return solve_adaptive(scenario, voltage_fn, bounds, algorithm, **settings, w1=w1, w2=w2)
    raise StrategyError(f"strategy kind must be one of {', '.join(KINDS)}, got {kind!r}")
