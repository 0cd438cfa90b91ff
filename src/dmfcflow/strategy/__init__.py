"""Stage 6-7: regular and adaptive operating strategies (paper section 2.3, eq. 2).

* :mod:`.types` -- the one :class:`Strategy` type (sections, each with one operating
  point) and its JSON reader/writer
* :mod:`.problems` -- pymoo problems over a vectorised ``voltage_fn(X, j)``
* :mod:`.runner` -- GA / PSO runs, seeded, with convergence history
* :mod:`.kinds` -- the solve entry point over the kind; :mod:`.regular`, :mod:`.adaptive`
* :mod:`.reference` -- deterministic reference search and certification
* :mod:`.objectives`, :mod:`.efficient`, :mod:`.scan`, :mod:`.fronts` -- the efficiency
  objective (``efficiency_fn``, load weights), its GA/PSO problems, the grid-exact
  reference (dynamic programming over switch points) and the trade-off fronts
* :mod:`.curves`, :mod:`.plant`, :mod:`.figures` -- curves, bench check, figures
"""

from typing import TYPE_CHECKING

from dmfcflow._lazy import lazy_package

if TYPE_CHECKING:
    from dmfcflow.strategy.adaptive import solve_adaptive
    from dmfcflow.strategy.kinds import solve_strategy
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
    from dmfcflow.strategy.types import (
        KINDS,
        Deviation,
        OperatingPoint,
        Provenance,
        Section,
        Strategy,
        StrategyFormatError,
    )

__getattr__, __dir__, __all__ = lazy_package(__name__, __file__)
