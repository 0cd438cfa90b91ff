"""Bounded Nelder-Mead from several starts in lockstep, with batched evaluations.

:func:`nelder_mead_steps` is scipy's ``minimize(method="Nelder-Mead", bounds=...)``
(``scipy.optimize._optimize._minimize_neldermead``: the standard coefficients rho = 1,
chi = 2, psi = 1/2, sigma = 1/2, the 5 % initial simplex, vertices clipped onto the
bounds) written as a generator: it yields the points it needs evaluated and receives
their values. :func:`lockstep_nelder_mead` runs one generator per start and evaluates
the requests of all of them in one call of a vectorised objective, so the minimax
polish of :mod:`dmfcflow.strategy.reference` evaluates the robust band for all starts
(and a whole simplex) at once. Every start follows exactly the path scipy takes from it
on its own: the arithmetic is scipy's, only the evaluations are grouped.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

#: Reflection, expansion, contraction and shrink coefficients (scipy, ``adaptive=False``).
RHO, CHI, PSI, SIGMA = 1, 2, 0.5, 0.5
#: Relative (and, for a zero coordinate, absolute) size of the initial simplex (scipy).
NONZDELT, ZDELT = 0.05, 0.00025


@dataclass(frozen=True)
class NelderMeadResult:
    """Best vertex ``x``, its value ``fun``, iterations ``nit`` and evaluations ``nfev``."""

    x: np.ndarray
    fun: float
    nit: int
    nfev: int


def _initial_simplex(x0, lb, ub) -> np.ndarray:
    N = len(x0)
    sim = np.empty((N + 1, N), dtype=x0.dtype)
    sim[0] = x0
    for k in range(N):
        y = np.array(x0, copy=True)
        if y[k] != 0:
            y[k] = (1 + NONZDELT) * y[k]
        else:
            y[k] = ZDELT
        sim[k + 1] = y
    # vertices beyond the upper bound are reflected into the box, then clipped (scipy)
    sim = np.where(sim > ub, 2 * ub - sim, sim)
    return np.clip(sim, lb, ub)


def _sorted(sim, fsim):
    ind = fsim.argsort()  # np.argsort, then np.take along axis 0 (scipy)
    return sim[ind], fsim[ind]


def nelder_mead_steps(x0, lb, ub, *, xatol: float, fatol: float, maxiter: int):
    """One bounded Nelder-Mead run from ``x0`` as a generator (scipy's algorithm).

    Yields arrays (k, n) of points to evaluate, is sent their values (k,), and returns a
    :class:`NelderMeadResult`. ``maxiter`` bounds the iterations; evaluations are not
    capped (scipy's ``maxfev=None`` with ``maxiter`` given).
    """
    x0 = np.atleast_1d(np.asarray(x0, dtype=float)).flatten()
    lb = np.asarray(lb, dtype=float)
    ub = np.asarray(ub, dtype=float)
    x0 = np.clip(x0, lb, ub)
    N = len(x0)
    sim = _initial_simplex(x0, lb, ub)
    fsim = np.full((N + 1,), np.inf, dtype=float)
    fsim[:] = yield sim.copy()
    nfev = N + 1
    # scipy sorts twice here (argsort is not stable, so ties may move): so do we
    sim, fsim = _sorted(sim, fsim)
    sim, fsim = _sorted(sim, fsim)
    iterations = 1
    while iterations < maxiter:
        if np.abs(sim[1:] - sim[0]).max() <= xatol and np.abs(fsim[0] - fsim[1:]).max() <= fatol:
            break
        xbar = np.add.reduce(sim[:-1], 0) / N
        xr = ((1 + RHO) * xbar - RHO * sim[-1]).clip(lb, ub)
        fxr = (yield xr[None, :])[0]
        nfev += 1
        if fxr < fsim[0]:
            xe = ((1 + RHO * CHI) * xbar - RHO * CHI * sim[-1]).clip(lb, ub)
            fxe = (yield xe[None, :])[0]
            nfev += 1
            sim[-1], fsim[-1] = (xe, fxe) if fxe < fxr else (xr, fxr)
        elif fxr < fsim[-2]:
            sim[-1], fsim[-1] = xr, fxr
        else:
            outside = fxr < fsim[-1]
            if outside:  # outside contraction
                xc = ((1 + PSI * RHO) * xbar - PSI * RHO * sim[-1]).clip(lb, ub)
            else:  # inside contraction
                xc = ((1 - PSI) * xbar + PSI * sim[-1]).clip(lb, ub)
            fxc = (yield xc[None, :])[0]
            nfev += 1
            if (fxc <= fxr) if outside else (fxc < fsim[-1]):
                sim[-1], fsim[-1] = xc, fxc
            else:  # shrink towards the best vertex; the N new vertices in one batch
                for j in range(1, N + 1):
                    sim[j] = np.clip(sim[0] + SIGMA * (sim[j] - sim[0]), lb, ub)
                fsim[1:] = yield sim[1:].copy()
                nfev += N
        iterations += 1
        sim, fsim = _sorted(sim, fsim)
    return NelderMeadResult(sim[0], float(np.min(fsim)), iterations, nfev)


def lockstep(runs, evaluate: Callable, prune: Callable | None = None) -> list:
    """Drive generator ``runs`` in lockstep; one result per run, in order.

    Each run yields points (k, n), is sent their values (k,) and returns its result.
    Every round, the requests of all pending runs go in one call ``evaluate(P, owner)``
    (``owner[r]``: index of the run that asked for row r of P); ``evaluate`` must treat
    rows independently. ``prune(values, owner)`` (optional), after each round, names the
    runs to abandon: their result stays None.
    """
    results: list = [None] * len(runs)
    pending = {i: next(run) for i, run in enumerate(runs)}
    while pending:
        order = list(pending)
        points = [pending[i] for i in order]
        sizes = [len(p) for p in points]
        owner = np.repeat(order, sizes)
        values = np.asarray(evaluate(np.concatenate(points), owner), dtype=float)
        offsets = np.cumsum([0] + sizes)
        for i, a, b in zip(order, offsets[:-1], offsets[1:], strict=True):
            try:
                pending[i] = runs[i].send(values[a:b].copy())
            except StopIteration as done:
                results[i] = done.value
                del pending[i]
        if prune is not None:
            for i in prune(values, owner):
                pending.pop(i, None)
    return results


def lockstep_nelder_mead(
    objective: Callable[[np.ndarray], np.ndarray], starts, lb, ub, **options
) -> list[NelderMeadResult]:
    """:func:`nelder_mead_steps` from every start, all requests evaluated together.

    ``objective(P (k, n)) -> (k,)`` values; it must treat rows independently (the value
    of a point may not depend on the other points of the batch). Returns one result per
    start, in order.
    """
    runs = [nelder_mead_steps(x0, lb, ub, **options) for x0 in starts]
    return lockstep(runs, lambda points, owner: objective(points))
