"""Regular and adaptive operating strategies (paper §2.3, SPEC §5.6-5.7).

* :mod:`.problems` -- pymoo problems over a vectorised ``voltage_fn(X, j)``
* :mod:`.runner` -- GA / PSO runs, seeded, with convergence history
* :mod:`.regular`, :mod:`.adaptive` -- the strategies as interface-#5 dicts
* :mod:`.reference` -- deterministic reference search and certification
* :mod:`.curves`, :mod:`.plant`, :mod:`.figures` -- curves, bench check, figures
"""

from dmfcflow.strategy.adaptive import solve_adaptive
from dmfcflow.strategy.problems import (
    DecisionBounds,
    RegularProblem,
    Scenario,
    SectionProblem,
    StrategyError,
    model_voltage_fn,
)
from dmfcflow.strategy.reference import certify, reference_adaptive, reference_regular
from dmfcflow.strategy.regular import solve_regular
from dmfcflow.strategy.runner import ALGORITHM_NAMES, SolveResult, solve

__all__ = [
    "ALGORITHM_NAMES",
    "DecisionBounds",
    "RegularProblem",
    "Scenario",
    "SectionProblem",
    "SolveResult",
    "StrategyError",
    "certify",
    "model_voltage_fn",
    "reference_adaptive",
    "reference_regular",
    "solve",
    "solve_adaptive",
    "solve_regular",
]
