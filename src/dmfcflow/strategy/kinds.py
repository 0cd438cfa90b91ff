"""One solve entry point over the strategy kind (regular: paper section 2.3; adaptive: eq. 2)."""

from __future__ import annotations

from dmfcflow.strategy.adaptive import solve_adaptive
from dmfcflow.strategy.efficient import solve_efficiency
from dmfcflow.strategy.objectives import check_objective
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
    objective: str = "deviation",
    efficiency: dict | None = None,
    **settings,
) -> Strategy:
    """Solve the ``kind`` (regular|adaptive) strategy of ``scenario`` with ``algorithm``.

    ``settings`` are the optimiser settings of :func:`~dmfcflow.strategy.regular.solve_regular`
    (pop_size, n_gen, seed, j_grid_points, restarts, coefficients_sha256). ``w1`` (1/V) and
    ``w2`` (A/cm2) weigh the adaptive objective (paper eq. 2) and are required for it
    only. An infeasible scenario is a result (status "infeasible"), not an error.

    ``objective="efficiency"`` maximises the mean efficiency in the band instead
    (:func:`~dmfcflow.strategy.efficient.solve_efficiency`); ``efficiency`` then holds
    ``efficiency_fn``, ``weights`` and (adaptive) ``n_sections``, ``load_weighting``.
    """
    if objective == "efficiency":
        if not efficiency or "efficiency_fn" not in efficiency:
            raise StrategyError("objective efficiency needs an efficiency_fn (crossover model)")
        if kind not in KINDS:
            raise StrategyError(f"strategy kind must be one of {', '.join(KINDS)}, got {kind!r}")
        fn = efficiency["efficiency_fn"]
        extra = {k: v for k, v in efficiency.items() if k != "efficiency_fn"}
        return solve_efficiency(
            kind, scenario, voltage_fn, fn, bounds, algorithm, **extra, **settings
        )
    check_objective(objective)
    if kind == "regular":
        return solve_regular(scenario, voltage_fn, bounds, algorithm, **settings)
    if kind == "adaptive":
        if w1 is None or w2 is None:
            raise StrategyError("optimisation.w1 and optimisation.w2 are needed for adaptive")
        return solve_adaptive(scenario, voltage_fn, bounds, algorithm, **settings, w1=w1, w2=w2)
    raise StrategyError(f"strategy kind must be one of {', '.join(KINDS)}, got {kind!r}")
