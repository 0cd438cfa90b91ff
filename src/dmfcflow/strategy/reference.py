"""Deterministic reference solutions that certify the GA/PSO strategies.

* Regular: the best points of a dense grid over the bounds (``n`` points per axis), each
  polished with scipy (bounded Nelder-Mead on the minimax deviation, then SLSQP on its
  smooth epigraph form ``min t s.t. -t <= dev_i <= t``); the best result is the reference.
* Adaptive: greedy interval covering on the current-density grid, which is optimal for
  the number of sections whenever "a section [j_i, j_k] can be held in the band" is
  monotone in k (it is). ``grid_exact`` is the exact minimum over the candidate grid;
  the reference schedule lets each greedy step reach further with the regular
  reference's grid + polish on the section (``min_x max |dev| <= a``, bisection on k).

The polish evaluates many operating points per call of the voltage function: the
Nelder-Mead runs of all starts go in lockstep (:mod:`dmfcflow.strategy.lockstep`) and the
finite differences of SLSQP are batched (:mod:`dmfcflow.strategy.batched`); each run
takes the path scipy takes from its start alone, so the references are unchanged.
"""

from __future__ import annotations

import dataclasses

import numpy as np
from scipy.optimize import minimize

from dmfcflow.strategy.adaptive import adaptive_strategy
from dmfcflow.strategy.batched import PointCache, batched_jacobian
from dmfcflow.strategy.lockstep import lockstep, lockstep_nelder_mead, nelder_mead_steps
from dmfcflow.strategy.problems import (
    DecisionBounds,
    RegularProblem,
    Scenario,
    VoltageFn,
    relative_deviation,
)
from dmfcflow.strategy.regular import regular_strategy, section_record
from dmfcflow.strategy.types import Deviation, Provenance, Strategy

#: The ``algorithm`` of the reference strategies.
REFERENCE = "reference"


def candidate_grid(bounds: DecisionBounds, n_points: int) -> np.ndarray:
    """All ``n_points**4`` operating points of an even grid over the bounds, (N, 4)."""
    if n_points < 2:
        raise ValueError(f"optimisation.reference_grid_points: need >= 2, got {n_points}")
    axes = [np.linspace(lo, hi, int(n_points)) for lo, hi in zip(bounds.xl, bounds.xu, strict=True)]
    mesh = np.meshgrid(*axes, indexing="ij")
    return np.stack([g.ravel() for g in mesh], axis=1)


#: Values (coefficient sets x candidates x j) of one model temporary on the grid. Larger
#: temporaries are mapped and unmapped by the allocator at every operation, and their
#: page faults cost more than the arithmetic (the 11^4 grid of the robust band, 18 sets
#: at 81 j: 1.8 s CPU in blocks of 256 candidates, 0.6 s in blocks of 14).
GRID_BLOCK_VALUES = 256 * 81

_GRID_MEMO: dict = {}


def grid_block(voltage_fn: VoltageFn, m: int) -> int:
    """Candidates per call of ``voltage_fn`` on ``m`` current densities (A/cm2) when a
    whole grid is evaluated: :data:`GRID_BLOCK_VALUES` over the coefficient sets it
    evaluates per point (``voltage_fn.coefficient_sets``, 1 without)."""
    sets = int(getattr(voltage_fn, "coefficient_sets", 1))
    return max(1, GRID_BLOCK_VALUES // (max(int(m), 1) * sets))


def blocked_voltage(voltage_fn: VoltageFn, X, j):
    """``voltage_fn(X, j)`` (N, m), evaluated in blocks of :func:`grid_block` candidates."""
    j = np.asarray(j, dtype=float)
    batch = grid_block(voltage_fn, j.size)
    return np.concatenate(
        [np.asarray(voltage_fn(X[i : i + batch], j)) for i in range(0, len(X), batch)]
    )


def grid_voltages(voltage_fn: VoltageFn, bounds: DecisionBounds, grid_points: int, j):
    """The candidate grid X (N, 4) and its voltages V (N, m) on ``j`` (read-only).

    The regular and the adaptive reference of a job search the same grid on the same
    voltage function: the last grid is kept, so the second reference reuses it.
    """
    j = np.asarray(j, dtype=float)
    key = (bounds.xl.tobytes(), bounds.xu.tobytes(), int(grid_points), j.tobytes())
    last = _GRID_MEMO.get("last")
    if last is not None and last[0] is voltage_fn and last[1] == key:
        return last[2], last[3]
    X = candidate_grid(bounds, grid_points)
    V = blocked_voltage(voltage_fn, X, j)
    V.setflags(write=False)
    _GRID_MEMO["last"] = (voltage_fn, key, X, V)
    return X, V


def reference_regular(
    scenario: Scenario,
    voltage_fn: VoltageFn,
    bounds: DecisionBounds,
    *,
    j_grid_points: int,
    grid_points: int,
    n_polish: int = 5,
    coefficients_sha256: str | None = None,
) -> Strategy:
    """Grid search + scipy polishing of the regular problem; the reference strategy.

    ``search`` holds the grid size and the best grid candidate's deviation (%). With no
    grid candidate defined over the whole range it is infeasible without a section.
    """
    j = scenario.j_grid(j_grid_points)
    problem = RegularProblem(scenario, voltage_fn, bounds, j)
    X, V = grid_voltages(voltage_fn, bounds, grid_points, j)
    worst, n_nan = problem.score_voltages(V)  # the grid lies within the bounds
    feasible = n_nan == 0
    search = {"grid_points_per_axis": int(grid_points), "n_candidates": int(len(X))}
    provenance = Provenance(coefficients_sha256, None)
    if not np.any(feasible):
        return Strategy(
            scenario=scenario,
            kind="regular",
            algorithm=REFERENCE,
            sections=(),
            status="infeasible",
            deviation_pct=Deviation.of([]),
            message="no grid candidate keeps the voltage defined over the whole range",
            provenance=provenance,
            j_grid_points=int(j.size),
            search=search,
        )
    order = np.lexsort((np.arange(len(X)), worst))  # stable: ties by grid index
    starts = [X[i] for i in order[: int(n_polish)] if feasible[i]]
    grid_best = float(worst[order[0]])
    best_x, _ = polish_minimax(problem, bounds, starts)
    strategy = regular_strategy(
        best_x,
        scenario,
        voltage_fn,
        j,
        REFERENCE,
        provenance=provenance,
        search={**search, "grid_best_max_abs_pct": grid_best},
    )
    message = f"grid best {grid_best:.4f} %, polished {strategy.deviation_pct.max_abs:.4f} %"
    return dataclasses.replace(strategy, message=message)


#: Nelder-Mead options of the minimax polish (scipy's names).
NM_OPTIONS = {"xatol": 1e-9, "fatol": 1e-9, "maxiter": 4000}


def polish_minimax(problem: RegularProblem, bounds: DecisionBounds, starts, slsqp: bool = True):
    """Local polishing of ``max |V - V_set| / V_set`` (%) on ``problem``'s grid.

    From each start (operating points, (4,)): bounded Nelder-Mead, then SLSQP on the
    epigraph form. Returns the best ``(x, max_abs_pct)``; deterministic. The Nelder-Mead
    runs of all starts go in lockstep (:mod:`dmfcflow.strategy.lockstep`), each request
    of all of them evaluated in one call of the voltage function; every run takes the
    path scipy's ``minimize(method="Nelder-Mead")`` takes from its start alone.
    """
    span = bounds.xu - bounds.xl

    def to_x(u):
        return bounds.xl + np.clip(u, 0.0, 1.0) * span

    def objectives(U):
        w, n = problem.evaluate_points(to_x(U))
        return np.where(n == 0, w, 1e6)

    def objective(u):
        return float(objectives(np.asarray(u)[None, :])[0])

    U0 = [(np.asarray(x0, dtype=float) - bounds.xl) / span for x0 in starts]
    if not U0:
        return None, np.inf
    F0 = objectives(np.array(U0))
    runs = lockstep_nelder_mead(objectives, U0, np.zeros(4), np.ones(4), **NM_OPTIONS)

    def candidates():
        for u0, f0, nm in zip(U0, F0, runs, strict=True):
            yield f0, u0
            u1 = np.clip(nm.x, 0.0, 1.0)
            if slsqp:
                u1 = _slsqp_epigraph(problem, to_x, u1, objective(u1))
            yield objective(u1), u1

    return _lowest(candidates(), to_x)


def _lowest(candidates, to_x):
    """``(to_x(u), f)`` of the first lowest ``f`` of the ``(f, u)`` candidates (each start,
    then its polish); ``(None, inf)`` when none is finite."""
    best_x, best_f = None, np.inf
    for f, u in candidates:
        if f < best_f:
            best_f, best_x = float(f), to_x(u)
    return best_x, best_f


def _slsqp_epigraph(problem: RegularProblem, to_x, u0, f0):
    """SLSQP on ``min t s.t. t - |dev_i| >= 0`` (two smooth sets); returns the better u.

    Both constraint sets are the same deviations (%): they are computed once per point,
    the finite differences of a Jacobian in one call (:mod:`dmfcflow.strategy.batched`).
    """
    V_set = problem.scenario.V_set_V

    def deviations(U):
        V = problem.voltage_fn(to_x(U), problem.j_grid)
        d = relative_deviation(V, V_set) * 100.0
        return list(np.where(np.isfinite(d), d, 1e6))

    dev = PointCache(deviations, project=lambda z: z[:4])
    bounds = [(0.0, 1.0)] * 4 + [(0.0, None)]

    def upper(z):
        return z[4] - dev(z)

    def lower(z):
        return z[4] + dev(z)

    z0 = np.append(u0, f0)
    res = minimize(
        lambda z: z[4],
        z0,
        method="SLSQP",
        bounds=bounds,
        constraints=[
            {"type": "ineq", "fun": fn, "jac": batched_jacobian(fn, dev, bounds)}
            for fn in (upper, lower)
        ],
        options={"maxiter": 200, "ftol": 1e-12},
    )
    u1 = np.clip(res.x[:4], 0.0, 1.0)
    w1, n1 = problem.evaluate_points(to_x(u1)[None, :])
    return u1 if n1[0] == 0 and w1[0] < f0 else u0


def in_band_matrix(scenario: Scenario, V) -> np.ndarray:
    """Boolean (N, m): candidate within the band (and defined) at each grid point."""
    dev = np.abs(relative_deviation(V, scenario.V_set_V))
    with np.errstate(invalid="ignore"):
        return np.isfinite(dev) & (dev <= scenario.band)


def run_ends(inband: np.ndarray) -> np.ndarray:
    """``end[c, i]``: last index of the in-band run of candidate c starting at i (i - 1 if out)."""
    N, m = inband.shape
    end = np.empty((N, m), dtype=int)
    after = np.full(N, m - 1)  # end of the run starting at i + 1 (m - 1 past the grid)
    for i in range(m - 1, -1, -1):
        end[:, i] = np.where(inband[:, i], np.maximum(after, i), i - 1)
        after = end[:, i]
    return end


def greedy_cover(inband: np.ndarray, tie_score=None):
    """Fewest sections covering grid indices 0..m-1 (shared switch points).

    Returns ``(sections, fail_index)`` where sections are ``(candidate, i_start, i_end)``
    and ``fail_index`` is the first grid index that cannot be reached (None if covered).
    ``tie_score(c, i_start, i_end)`` (vectorised over c) breaks ties in reach.
    """
    N, m = inband.shape
    end = run_ends(inband)
    sections = []
    i = 0
    while i < m - 1:
        reach = end[:, i]
        best = int(reach.max())
        if best <= i:
            fail = 0 if (i == 0 and not inband[:, 0].any()) else i + 1
            return sections, fail
        cands = np.flatnonzero(reach == best)
        if tie_score is not None and cands.size > 1:
            score = tie_score(cands, i, best)
            cands = cands[np.lexsort((cands, score))]
        sections.append((int(cands[0]), i, best))
        i = best
    return sections, None


def reference_adaptive(
    scenario: Scenario,
    voltage_fn: VoltageFn,
    bounds: DecisionBounds,
    *,
    j_grid_points: int,
    grid_points: int,
    w1: float,
    w2: float,
    polish: bool = True,
    n_polish: int = 3,
    coefficients_sha256: str | None = None,
) -> Strategy:
    """Smallest number of sections: greedy covering on the current-density grid.

    ``grid_exact``: the exact minimum over the candidate grid (``grid_points**4``
    operating points), ties broken by the eq.-2 objective. With ``polish`` (default) the
    reach of each greedy step is extended beyond the grid candidates: the largest end k
    (bisection) for which some operating point keeps every grid point of [j_i, j_k] in
    the band, found as ``min_x max |dev|`` over the section (grid start + scipy polish,
    :func:`polish_minimax`). Feasibility of a section is monotone in its end, so greedy
    stays optimal for the count; this schedule is the reference.
    """
    j = scenario.j_grid(j_grid_points)
    X, V = grid_voltages(voltage_fn, bounds, grid_points, j)
    inband = in_band_matrix(scenario, V)

    def tie_score(c, i0, i1):
        return w1 * (V[c, i0] - V[c, i1]) + w2 / (j[i1] - j[i0])

    cover, grid_fail = greedy_cover(inband, tie_score)
    grid_sections = [section_record(X[c], j, a, b, voltage_fn) for c, a, b in cover]
    grid_exact = {
        "status": "ok" if grid_fail is None else "infeasible",
        "n_sections": len(grid_sections),
        "n_adjustments": max(len(grid_sections) - 1, 0),
        "infeasible_at_j_A_cm2": None if grid_fail is None else float(j[grid_fail]),
        "covered_to_j_A_cm2": grid_sections[-1].j_end_A_cm2 if grid_sections else None,
    }
    if polish:
        sections, fail = _polished_cover(scenario, voltage_fn, bounds, X, V, j, n_polish)
    else:
        sections, fail = grid_sections, grid_fail
    infeasible_at = None if fail is None else float(j[fail])
    search = {
        "grid_points_per_axis": int(grid_points),
        "n_candidates": int(len(X)),
        "polished": bool(polish),
        "grid_exact": grid_exact,
    }
    return adaptive_strategy(
        scenario,
        REFERENCE,
        sections,
        voltage_fn,
        j,
        infeasible_at,
        provenance=Provenance(coefficients_sha256, None),
        search=search,
    )


def _polished_cover(scenario, voltage_fn, bounds, X, V, j, n_polish):
    """Greedy covering whose steps reach as far as grid start + polishing allows.

    Each step bisects on the section end k. The probes the bisection makes while every
    probe fails (most do) are polished together (:func:`polish_sections`); the walk
    through them is the sequential bisection's, so the schedule is the same.
    """
    m = j.size
    band_pct = scenario.design_band_pct
    with np.errstate(invalid="ignore"):
        dev = np.abs(relative_deviation(V, scenario.V_set_V)) * 100.0
    dev = np.where(np.isfinite(dev), dev, np.inf)
    sections = []
    i = 0
    while i < m - 1:
        run = np.maximum.accumulate(dev[:, i:], axis=1)  # run[c, t]: worst over i..i+t
        grid_min = run.min(axis=0)  # non-decreasing in t

        def probe(ends, run=run, grid_min=grid_min, i=i):
            """An operating point keeping [j_i, j_k] in the band, or None, for each end k
            of ``ends`` up to the first that has one (the rest are not needed: None)."""
            found: list = [None] * len(ends)
            polish: list = []  # (position, starts) of the ends a polish decides
            for pos, k in enumerate(ends):
                t = k - i
                order = np.lexsort((np.arange(len(X)), run[:, t]))
                if grid_min[t] <= band_pct:
                    found[pos] = X[int(order[0])]
                    break
                starts = [X[c] for c in order[: int(n_polish)] if np.isfinite(run[c, t])]
                if starts:
                    polish.append((pos, starts))
            polished = polish_sections(
                scenario,
                voltage_fn,
                bounds,
                j[i:],
                [(ends[pos] - i + 1, starts) for pos, starts in polish],
                stop_below=band_pct,
            )
            for (pos, _), result in zip(polish, polished, strict=True):
                if result is not None and result[1] <= band_pct:
                    found[pos] = result[0]
            return found

        lo = i + int(np.sum(grid_min <= band_pct)) - 1  # furthest end the grid reaches
        lo = max(lo, i)
        best_x = probe([lo])[0] if lo > i else None
        hi = m - 1
        while lo < hi:
            chain = _bisection_chain(lo, hi)  # the probes while each one fails
            for k, x in zip(chain, probe(chain), strict=True):
                if x is not None:
                    lo, best_x = k, x
                    break
                hi = k - 1
        if lo <= i or best_x is None:
            fail = 0 if (i == 0 and probe([0])[0] is None) else i + 1
            return sections, fail
        sections.append(section_record(best_x, j, i, lo, voltage_fn))
        i = lo
    return sections, None


def _bisection_chain(lo: int, hi: int) -> list[int]:
    """The ends ``(lo + hi + 1) // 2`` a bisection for the largest feasible end in
    [lo, hi] probes as long as every probe fails (hi moves to the probe - 1)."""
    chain = []
    while lo < hi:
        mid = (lo + hi + 1) // 2
        chain.append(mid)
        hi = mid - 1
    return chain


def polish_sections(
    scenario: Scenario,
    voltage_fn: VoltageFn,
    bounds: DecisionBounds,
    j,
    probes,
    stop_below: float | None = None,
) -> list:
    """:func:`polish_minimax` without SLSQP of several sections in one lockstep.

    ``probes``: ``(n_points, starts)`` per section, the section being the first
    ``n_points`` of the grid ``j`` (A/cm2). Every point is scored on its own section; one
    call of the voltage function evaluates the requests of all runs (on the longest
    section). Returns ``(x, max_abs_pct)`` per probe, the numbers of
    ``polish_minimax(RegularProblem(scenario, voltage_fn, bounds, j[:n_points]), bounds,
    starts, slsqp=False)``.

    With ``stop_below``, a probe is abandoned (None) once an earlier probe of the list has
    evaluated a point at or below it: Nelder-Mead keeps every point better than its best
    vertex, so that earlier probe ends at or below ``stop_below`` too.
    """
    j = np.asarray(j, dtype=float)
    span = bounds.xu - bounds.xl
    n_points = np.array([n for n, _ in probes], dtype=int)
    V_set = scenario.V_set_V

    def objectives(U, section):
        """max |dev| (%) of each row on its section (1e6 where undefined)."""
        X = bounds.clip(np.atleast_2d(bounds.xl + np.clip(U, 0.0, 1.0) * span))
        n = n_points[section]
        Vx = np.asarray(voltage_fn(X, j[: n.max()]), dtype=float)
        dev = np.abs(relative_deviation(Vx, V_set)) * 100.0
        inside = np.arange(dev.shape[1])[None, :] < n[:, None]
        undefined = np.any(inside & ~np.isfinite(dev), axis=1)
        return np.where(undefined, 1e6, np.max(np.where(inside, dev, -1.0), axis=1))

    def to_x(u):
        return bounds.xl + np.clip(u, 0.0, 1.0) * span

    U0 = [(np.asarray(x0, dtype=float) - bounds.xl) / span for _, st in probes for x0 in st]
    section = np.array([p for p, (_, st) in enumerate(probes) for _ in st], dtype=int)
    if section.size == 0:
        return [(None, np.inf) for _ in probes]
    F0 = objectives(np.array(U0), section)
    runs = [nelder_mead_steps(u0, np.zeros(4), np.ones(4), **NM_OPTIONS) for u0 in U0]
    abandoned = np.zeros(len(probes), dtype=bool)

    def prune(values, owner):
        held = section[owner][values <= stop_below]
        if held.size:
            abandoned[held.min() + 1 :] = True
        return [r for r in range(len(runs)) if abandoned[section[r]]]

    results = lockstep(
        runs,
        lambda points, owner: objectives(points, section[owner]),
        None if stop_below is None else prune,
    )
    done = np.array([r for r in range(len(runs)) if not abandoned[section[r]]], dtype=int)
    U1 = np.clip(np.array([results[r].x for r in done]), 0.0, 1.0) if done.size else None
    F1 = dict(zip(done, objectives(U1, section[done]), strict=True)) if done.size else {}
    out: list = []
    for p in range(len(probes)):
        if abandoned[p]:
            out.append(None)
            continue
        starts = np.flatnonzero(section == p)
        pairs = [[(F0[r], U0[r]), (F1[r], np.clip(results[r].x, 0.0, 1.0))] for r in starts]
        out.append(_lowest((pair for both in pairs for pair in both), to_x))
    return out


def certify(
    regular: dict[str, Strategy],
    adaptive: dict[str, Strategy],
    ref_regular: Strategy,
    ref_adaptive: Strategy,
    tolerance_rel: float = 0.01,
) -> dict:
    """Gaps of each algorithm's strategies to the references, and whether targets are met.

    ``regular`` / ``adaptive`` map algorithm name to its strategy. Regular target:
    ``max_abs`` deviation within ``tolerance_rel`` (relative) of the reference. Adaptive
    target: no more adjustments than the reference's minimal count (when both are
    feasible), and feasible whenever the reference is.
    """
    algos = {}
    for name in sorted(set(regular) | set(adaptive)):
        entry: dict = {}
        if name in regular:
            entry["regular"] = _regular_gap(regular[name], ref_regular, tolerance_rel)
        if name in adaptive:
            entry["adaptive"] = _adaptive_gap(adaptive[name], ref_adaptive)
        algos[name] = entry
    return {
        "scenario": ref_adaptive.scenario.name,
        "tolerance_rel": tolerance_rel,
        "reference": {"regular": ref_regular.to_json(), "adaptive": ref_adaptive.to_json()},
        "algorithms": algos,
        "all_targets_met": targets_met(algos),
    }


def targets_met(algorithms: dict) -> bool | None:
    """False when any algorithm misses a target; None (not applicable) when none misses
    one but an adaptive strategy and its reference are both infeasible, so there is no
    adjustment count to certify (their coverage is compared instead); else True."""
    verdicts = [
        verdict
        for entry in algorithms.values()
        for verdict in (
            entry["regular"]["within_tolerance"] if "regular" in entry else True,
            entry["adaptive"]["minimal"] if "adaptive" in entry else True,
        )
    ]
    if False in verdicts:
        return False
    return None if None in verdicts else True


def certified_max_abs_pct(strategy: Strategy) -> float:
    """Largest deviation (%) on the voltage function the strategy was solved on.

    A robust strategy (``robust_details.mode == "ensemble"``) holds the band for the
    prediction band, and the reference is searched on that band too, so its band
    deviation is compared; ``deviation_pct`` is always the nominal model's.
    """
    details = strategy.robust_details or {}
    if details.get("mode") == "ensemble" and not details.get("nominal_model", False):
        band = details.get("band_deviation_pct") or {}
        value = band.get("max_abs")
        return float("nan") if value is None else float(value)
    return strategy.deviation_pct.max_abs


def _regular_gap(reg: Strategy, ref: Strategy, tolerance_rel: float) -> dict:
    """Largest deviation of a regular strategy against the reference's (relative gap),
    both on the voltage function the reference searched (:func:`certified_max_abs_pct`)."""
    dev, ref_dev = certified_max_abs_pct(reg), ref.deviation_pct.max_abs
    finite = bool(ref_dev and np.isfinite(ref_dev) and np.isfinite(dev))
    gap = (dev - ref_dev) / ref_dev if finite else float("nan")
    return {
        "max_abs_pct": dev,
        "nominal_max_abs_pct": reg.deviation_pct.max_abs,
        "reference_max_abs_pct": ref_dev,
        "gap_rel": gap,
        "gap_pct_points": dev - ref_dev if np.isfinite(gap) else float("nan"),
        "within_tolerance": bool(np.isfinite(gap) and gap <= tolerance_rel),
    }


def _adaptive_gap(ada: Strategy, ref: Strategy) -> dict:
    """Adjustment count and coverage of one adaptive strategy against the reference.

    ``minimal`` is True when the strategy needs no more adjustments than the reference
    (or is feasible where the grid reference is not), False when it needs more or fails
    where the reference succeeds, and None when both are infeasible (no count to match;
    compare ``covered_to_j_A_cm2``).
    """
    ok, ref_ok = ada.status == "ok", ref.status == "ok"
    if ok and ref_ok:
        minimal = bool(ada.n_adjustments <= ref.n_adjustments)
        extra = int(ada.n_adjustments - ref.n_adjustments)
    else:
        minimal = True if ok else (False if ref_ok else None)
        extra = None
    return {
        "status": ada.status,
        "n_adjustments": ada.n_adjustments,
        "reference_status": ref.status,
        "reference_n_adjustments": ref.n_adjustments,
        "extra_adjustments": extra,
        "minimal": minimal,
        "max_abs_pct": certified_max_abs_pct(ada),
        "nominal_max_abs_pct": ada.deviation_pct.max_abs,
        "reference_max_abs_pct": ref.deviation_pct.max_abs,
        "covered_to_j_A_cm2": ada.covered_to_j_A_cm2,
        "reference_covered_to_j_A_cm2": ref.covered_to_j_A_cm2,
        "grid_exact_n_adjustments": ref.search.get("grid_exact", {}).get("n_adjustments"),
    }
