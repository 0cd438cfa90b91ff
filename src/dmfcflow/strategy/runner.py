"""Run a pymoo algorithm (GA or PSO) on a strategy problem, seeded, with its history."""

from __future__ import annotations

import logging
from dataclasses import dataclass, field

import numpy as np
from pymoo.algorithms.soo.nonconvex.ga import GA
from pymoo.algorithms.soo.nonconvex.pso import PSO
from pymoo.core.callback import Callback
from pymoo.optimize import minimize

ALGORITHM_NAMES: tuple[str, ...] = ("GA", "PSO")
#: Progress lines per optimiser run written to the log (first and last generation included).
PROGRESS_LINES = 5

log = logging.getLogger("dmfcflow.strategy")


def make_algorithm(name: str, pop_size: int):
    """A pymoo single-objective algorithm by name: ``"GA"`` or ``"PSO"``.

    Both return the least infeasible solution when nothing feasible is found, so the
    caller can report where and by how much the constraint fails.
    """
    if pop_size < 4:
        raise ValueError(f"optimisation.pop_size: need >= 4, got {pop_size}")
    if name == "GA":
        return GA(pop_size=int(pop_size), eliminate_duplicates=True, return_least_infeasible=True)
    if name == "PSO":
        return PSO(pop_size=int(pop_size), return_least_infeasible=True)
    raise ValueError(f"optimisation.algorithms: unknown algorithm {name!r}; expected GA or PSO")


class _History(Callback):
    """Best objective and constraint violation after every generation; a few of them
    go to the log as progress lines."""

    def __init__(self, n_gen: int = 0, label: str = ""):
        super().__init__()
        self.rows: list[dict] = []
        self.every = max(1, int(n_gen) // (PROGRESS_LINES - 1)) if n_gen else 0
        self.label = label

    def notify(self, algorithm):
        opt = algorithm.opt
        F = opt.get("F")
        CV = opt.get("CV")
        self.rows.append(
            {
                "generation": int(algorithm.n_gen),
                "n_evaluations": int(algorithm.evaluator.n_eval),
                "f_best": float(F[0, 0]),
                "cv_best": float(CV[0, 0]),
            }
        )
        gen = int(algorithm.n_gen)
        if self.every and (gen == 1 or gen % self.every == 0):
            log.info(
                "%s generation %d: best objective %.6g, constraint violation %.3g",
                self.label,
                gen,
                float(F[0, 0]),
                float(CV[0, 0]),
            )


@dataclass
class SolveResult:
    """Best decision vector ``x``, its objective ``f`` and constraint violation ``cv``."""

    x: np.ndarray
    f: float
    cv: float
    n_evaluations: int
    history: list[dict] = field(default_factory=list)

    @property
    def feasible(self) -> bool:
        return bool(self.cv <= 0.0)


#: Seed offset between restarts of an infeasible run (a prime, so restarts of different
#: sections, which use seed + section index, do not share seeds).
RESTART_SEED_STEP = 7919


def _run_once(problem, algorithm: str, pop_size: int, n_gen: int, seed: int) -> SolveResult:
    history = _History(n_gen, f"{algorithm} (seed {seed})")
    res = minimize(
        problem,
        make_algorithm(algorithm, pop_size),
        ("n_gen", int(n_gen)),
        seed=int(seed),
        callback=history,
        verbose=False,
    )
    X = np.atleast_2d(res.X)[0]
    F = float(np.ravel(res.F)[0])
    CV = float(np.ravel(res.CV)[0])
    n_eval = int(res.algorithm.evaluator.n_eval)
    return SolveResult(np.asarray(X, dtype=float), F, CV, n_eval, history.rows)


def solve(
    problem, algorithm: str, pop_size: int, n_gen: int, seed: int, restarts: int = 0
) -> SolveResult:
    """Minimise ``problem`` with ``algorithm`` for ``n_gen`` generations from ``seed``.

    When the best solution is infeasible, up to ``restarts`` further runs follow, from
    seeds ``seed + k * RESTART_SEED_STEP``; the best result (feasible first, then lowest
    objective) is returned, with the evaluations and history of all runs (history rows
    carry the run number ``attempt``).
    """
    if n_gen < 1:
        raise ValueError(f"optimisation.n_gen: need >= 1, got {n_gen}")
    if restarts < 0:
        raise ValueError(f"optimisation.restarts: need >= 0, got {restarts}")
    best, n_eval, history = None, 0, []
    for attempt in range(int(restarts) + 1):
        res = _run_once(problem, algorithm, pop_size, n_gen, seed + attempt * RESTART_SEED_STEP)
        n_eval += res.n_evaluations
        history.extend({"attempt": attempt, **row} for row in res.history)
        if best is None or (res.cv, res.f) < (best.cv, best.f):
            best = res
        if best.feasible:
            break
    return SolveResult(best.x, best.f, best.cv, n_eval, history)
