"""Adaptive strategy (paper eq. 2, SPEC §5.7): consecutive sections of [j_min, j_max].

Encoding (sequential, as the paper's text describes it): starting at j0 = j_min, one
optimiser run per section solves :class:`~dmfcflow.strategy.problems.SectionProblem`
-- an operating point x and a section width, minimising
``w1 * (V(j0) - V(j0 + width)) + w2 / width`` subject to the +-a % band on every grid
point of the section -- then the next section starts where this one ends (the switch
point, at which both operating points are in the band). Section bounds lie on the dense
current-density grid. If no section from some j0 meets the band even one grid step
wide, the strategy is "infeasible" at the first current density it cannot reach.
"""

from __future__ import annotations

import numpy as np

from dmfcflow.strategy.problems import (
    DecisionBounds,
    Scenario,
    SectionProblem,
    VoltageFn,
    deviation_summary,
    operating_point_dict,
    operating_point_vector,
    relative_deviation,
)
from dmfcflow.strategy.regular import strategy_header
from dmfcflow.strategy.runner import solve


def section_record(x, j_grid, i_start: int, i_end: int, voltage_fn: VoltageFn) -> dict:
    """One schedule entry: bounds (A/cm2), operating point and voltages at the bounds (V)."""
    V = np.asarray(voltage_fn(np.atleast_2d(x), j_grid[[i_start, i_end]]))[0]
    return {
        "j_start_A_cm2": float(j_grid[i_start]),
        "j_end_A_cm2": float(j_grid[i_end]),
        "operating_point": operating_point_dict(x),
        "V_start_V": float(V[0]),
        "V_end_V": float(V[1]),
    }


def schedule_deviation(sections: list[dict], scenario: Scenario, voltage_fn: VoltageFn, j_grid):
    """Deviation range (%) of a schedule on the grid points of every section."""
    devs = []
    for sec in sections:
        mask = (j_grid >= sec["j_start_A_cm2"] - 1e-12) & (j_grid <= sec["j_end_A_cm2"] + 1e-12)
        x = operating_point_vector(sec["operating_point"])
        V = np.asarray(voltage_fn(x[None, :], j_grid[mask]))[0]
        devs.append(relative_deviation(V, scenario.V_set_V))
    return deviation_summary(np.concatenate(devs) if devs else np.array([]))


def assemble_adaptive(
    out: dict,
    sections: list[dict],
    scenario: Scenario,
    voltage_fn: VoltageFn,
    j_grid,
    infeasible_at: float | None,
) -> dict:
    """Fill the adaptive strategy keys (interface #5) of ``out`` from a schedule."""
    out.update(
        sections=sections,
        n_adjustments=max(len(sections) - 1, 0),
        deviation_pct=schedule_deviation(sections, scenario, voltage_fn, j_grid),
        infeasible_at_j_A_cm2=infeasible_at,
        j_grid_points=int(j_grid.size),
    )
    if infeasible_at is None:
        out["status"] = "ok"
        out["message"] = (
            f"{len(sections)} section(s), {out['n_adjustments']} adjustment(s), within the "
            f"+-{scenario.band_pct:g} % band on all {j_grid.size} grid points"
        )
    else:
        covered = sections[-1]["j_end_A_cm2"] if sections else None
        out["status"] = "infeasible"
        out["message"] = (
            f"the +-{scenario.band_pct:g} % band around {scenario.V_set_V:g} V cannot be met at "
            f"j = {infeasible_at:.6g} A/cm2"
            + (f" (the schedule covers up to {covered:.6g} A/cm2)" if covered else "")
        )
    return out


def solve_adaptive(
    scenario: Scenario,
    voltage_fn: VoltageFn,
    bounds: DecisionBounds,
    algorithm: str,
    *,
    pop_size: int,
    n_gen: int,
    seed: int,
    j_grid_points: int,
    w1: float,
    w2: float,
    restarts: int = 0,
) -> dict:
    """Solve the adaptive problem section by section with ``algorithm``; the JSON dict.

    A section whose run finds nothing feasible is restarted up to ``restarts`` times
    (new seeds) before the schedule is declared infeasible there.
    """
    j = scenario.j_grid(j_grid_points)
    m = j.size
    sections: list[dict] = []
    history: list[dict] = []
    n_eval = 0
    i0 = 0
    infeasible_at = None
    while i0 < m - 1:
        problem = SectionProblem(scenario, voltage_fn, bounds, j, i0, w1, w2)
        # a distinct, reproducible seed per section
        res = solve(problem, algorithm, pop_size, n_gen, seed + len(sections), restarts)
        n_eval += res.n_evaluations
        history.extend({"section": len(sections), **row} for row in res.history)
        z = problem.decision(res.x)[0]
        if not res.feasible:
            # the first grid point this start cannot reach within the band
            infeasible_at = float(j[_first_unreachable(problem, z, i0)])
            break
        i_end = int(problem.end_index(z[4]))
        sections.append(section_record(z[:4], j, i0, i_end, voltage_fn))
        i0 = i_end
    out = strategy_header(scenario, algorithm, "adaptive", seed)
    out.update(n_evaluations=n_eval, history=history)
    return assemble_adaptive(out, sections, scenario, voltage_fn, j, infeasible_at)


def _first_unreachable(problem: SectionProblem, z, i0: int) -> int:
    """Grid index reported as infeasible when no section from ``i0`` meets the band.

    From j_min itself (i0 = 0), j_min when even the least infeasible candidate is out of
    the band there; otherwise the next grid point, the first one no section reaches.
    """
    if i0 == 0:
        V = np.asarray(problem.voltage_fn(np.atleast_2d(z[:4]), problem.j_grid[:1]))[0, 0]
        dev = abs((V - problem.scenario.V_set_V) / problem.scenario.V_set_V)
        if not (np.isfinite(dev) and dev <= problem.scenario.band):
            return 0
    return i0 + 1
