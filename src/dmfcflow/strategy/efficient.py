"""Efficiency-objective strategies: maximise mean eta subject to the band (hard constraint).

* Regular (one operating point): :class:`RegularEfficiencyProblem`, GA/PSO over x.
* Adaptive with K sections: :class:`ScheduleEfficiencyProblem`, GA/PSO over the K
  operating points all at once, each candidate scored with its exact best switch points
  (:mod:`dmfcflow.strategy.switching`; the efficiency of a section depends on where its
  neighbours switch, so sections cannot be solved one by one as in the paper's eq. 2).
  K is the fewest sections the reference scan needs (:func:`minimal_sections`) unless
  given.
* References: the scan's exact grid optimum (:mod:`dmfcflow.strategy.scan`), refined by
  the polish GA and PSO get too (:func:`~dmfcflow.strategy.switching.polish_schedule`);
  :func:`certify_efficiency` compares GA/PSO with them.

The band is held on the voltage function the kind is solved on (the robust band edge of
a robust kind); eta is always the efficiency model's own (the nominal model and the
crossover sub-model). Objective F (minimised): ``-100 mean_eta`` (percent); constraint G
(<= 0 feasible): the largest ``|V - V_set| / V_set - a`` over the grid under the best
switch points; an undefined voltage or an invalid efficiency (V <= 0, eta outside
[0, 1]) counts ``NAN_VIOLATION``.
"""

from __future__ import annotations

import numpy as np
from pymoo.core.problem import Problem

from dmfcflow.strategy.adaptive import adaptive_strategy
from dmfcflow.strategy.objectives import (
    EfficiencyFn,
    eta_of,
    schedule_efficiency,
    weight_normaliser,
)
from dmfcflow.strategy.problems import (
    BOUND_MARGIN,
    NAN_VIOLATION,
    DecisionBounds,
    Scenario,
    VoltageFn,
    relative_deviation,
)
from dmfcflow.strategy.reference import REFERENCE, certified_max_abs_pct
from dmfcflow.strategy.regular import regular_strategy, section_record
from dmfcflow.strategy.runner import solve
from dmfcflow.strategy.scan import GridScan
from dmfcflow.strategy.switching import (
    Switching,
    best_switches,
    polish_schedule,
    section_tables,
)
from dmfcflow.strategy.types import Provenance, Strategy


def _violation_and_eta(voltage_fn, efficiency_fn, X, j, scenario: Scenario):
    V = np.asarray(voltage_fn(X, j), dtype=float)
    eta = eta_of(efficiency_fn, V, X, j, voltage_fn)
    viol = np.abs(relative_deviation(V, scenario.V_set_V)) - scenario.band
    viol = np.where(np.isfinite(viol) & np.isfinite(eta), viol, NAN_VIOLATION)
    return viol, np.where(np.isfinite(eta), eta, 0.0)


class ScheduleEfficiencyProblem(Problem):
    """K sections (K = 1: the regular problem) maximising the load-weighted mean eta.

    Variables: the K operating points (4 each, search box ``BOUND_MARGIN`` wider, clipped
    onto the bounds), section k holding point k. The switch points are not variables:
    every candidate gets its exact best switch indices on the grid
    (:mod:`dmfcflow.strategy.switching`), so GA/PSO search the 4 K continuous variables
    and the switch points are optimised the same way as in the reference scan.
    """

    def __init__(self, scenario, voltage_fn, efficiency_fn, bounds, j_grid, weights, n_sections):
        self.scenario = scenario
        self.voltage_fn = voltage_fn
        self.efficiency_fn = efficiency_fn
        self.decision_bounds = bounds
        self.j_grid = np.asarray(j_grid, dtype=float)
        self.weights = np.asarray(weights, dtype=float)
        self.K = int(n_sections)
        self.Z = weight_normaliser(self.j_grid, self.weights)
        pad = BOUND_MARGIN * (bounds.xu - bounds.xl)
        xl = np.tile(bounds.xl - pad, self.K)
        xu = np.tile(bounds.xu + pad, self.K)
        super().__init__(n_var=xl.size, n_obj=1, n_ieq_constr=1, xl=xl, xu=xu)

    def points(self, Z) -> np.ndarray:
        """Operating points (n, K, 4) of decision vectors Z (n, 4 K), clipped onto the bounds."""
        Z = np.atleast_2d(np.asarray(Z, dtype=float))
        return self.decision_bounds.clip(Z.reshape(Z.shape[0], self.K, 4))

    def switching(self, X) -> Switching:
        """Best switch indices, worst violation and eta integral of points X (n, K, 4)."""
        n, m = X.shape[0], self.j_grid.size
        viol, eta = _violation_and_eta(
            self.voltage_fn,
            self.efficiency_fn,
            X.reshape(n * self.K, 4),
            self.j_grid,
            self.scenario,
        )
        W, S = section_tables(
            viol.reshape(n, self.K, m), eta.reshape(n, self.K, m), self.j_grid, self.weights
        )
        return best_switches(W, S)

    def decode(self, Z):
        """Operating points (n, K, 4) and their best switch indices (n, K + 1)."""
        X = self.points(Z)
        return X, self.switching(X).idx

    def evaluate_schedules(self, Z):
        """(100 mean eta, G) per candidate, each with its best switch points."""
        sw = self.switching(self.points(Z))
        return 100.0 * sw.total / self.Z, sw.G

    def _evaluate(self, X, out, *args, **kwargs):
        eta_pct, G = self.evaluate_schedules(X)
        out["F"] = -eta_pct[:, None]
        out["G"] = G[:, None]


class RegularEfficiencyProblem(ScheduleEfficiencyProblem):
    """One operating point maximising the mean eta under the band (K = 1)."""

    def __init__(self, scenario, voltage_fn, efficiency_fn, bounds, j_grid, weights):
        super().__init__(scenario, voltage_fn, efficiency_fn, bounds, j_grid, weights, 1)


def _efficiency_fields(sections, efficiency_fn, j, weights, load_weighting, extra=None) -> dict:
    eff = schedule_efficiency(sections, efficiency_fn, j, weights)
    return {"efficiency": {**eff, "load_weighting": load_weighting or "uniform", **(extra or {})}}


def minimal_sections(scan: GridScan, scenario: Scenario, max_sections: int) -> int | None:
    """Fewest sections (<= max_sections) with which the grid scan holds the band, or None."""
    for entry in scan.best_schedules(scenario.V_set_V, scenario.band, max_sections):
        if entry["mean_eta"] is not None:
            return entry["n_sections"]
    return None


def solve_efficiency(
    kind: str,
    scenario: Scenario,
    voltage_fn: VoltageFn,
    efficiency_fn: EfficiencyFn,
    bounds: DecisionBounds,
    algorithm: str,
    *,
    weights,
    n_sections: int = 1,
    load_weighting=None,
    polish: bool = True,
    pop_size: int,
    n_gen: int,
    seed: int,
    j_grid_points: int,
    restarts: int = 0,
    coefficients_sha256: str | None = None,
) -> Strategy:
    """GA/PSO strategy of ``kind`` maximising mean eta in the band (adaptive: K sections).

    Every candidate is scored with its exact best switch points
    (:class:`ScheduleEfficiencyProblem`). With ``polish`` (default) the schedule found is
    refined by :func:`~dmfcflow.strategy.switching.polish_schedule` (SLSQP per section,
    then single switch-point moves), the same polish as the reference's: a memetic finish,
    since the optimum sits on the band constraint where GA/PSO converge slowly.
    """
    j = scenario.j_grid(j_grid_points)
    K = 1 if kind == "regular" else int(n_sections)
    problem = ScheduleEfficiencyProblem(scenario, voltage_fn, efficiency_fn, bounds, j, weights, K)
    res = solve(problem, algorithm, pop_size, n_gen, seed, restarts)
    X, idx = problem.decode(res.x)
    points = [X[0, k] for k in range(K)]
    if polish and res.feasible:
        sections = polished_sections(
            scenario, voltage_fn, efficiency_fn, bounds, j, weights, points, idx[0]
        )
    else:
        sections = [
            section_record(points[k], j, idx[0, k], idx[0, k + 1], voltage_fn) for k in range(K)
        ]
    sections = [s for s in sections if s.j_end_A_cm2 > s.j_start_A_cm2]
    fields = dict(
        objective="efficiency",
        provenance=Provenance(coefficients_sha256, seed),
        n_evaluations=res.n_evaluations,
        history=res.history,
        search=_efficiency_fields(
            sections,
            efficiency_fn,
            j,
            weights,
            load_weighting,
            # what the algorithm itself found, before the shared polish
            {
                "n_sections_target": K,
                "unpolished_mean_eta": -res.f / 100.0 if res.feasible else None,
            },
        ),
    )
    return _as_strategy(kind, scenario, algorithm, sections, voltage_fn, j, res.feasible, fields)


def polished_sections(scenario, voltage_fn, efficiency_fn, bounds, j, weights, points, idx):
    """Section records of K points and switch indices after :func:`polish_schedule`
    (the polish every algorithm and the reference share)."""
    pts, idx, _ = polish_schedule(
        voltage_fn,
        efficiency_fn,
        bounds,
        j,
        weights,
        scenario.V_set_V,
        scenario.band,
        points,
        idx,
    )
    return [section_record(pts[k], j, idx[k], idx[k + 1], voltage_fn) for k in range(len(pts))]


def _as_strategy(kind, scenario, algorithm, sections, voltage_fn, j, feasible, fields):
    if kind == "regular":
        strat = regular_strategy(
            sections[0].point.vector(), scenario, voltage_fn, j, algorithm, **fields
        )
        return strat
    infeasible_at = None
    if not feasible or not sections or sections[-1].j_end_A_cm2 < j[-1]:
        infeasible_at = _first_out_of_band(sections, scenario, voltage_fn, j)
    return adaptive_strategy(scenario, algorithm, sections, voltage_fn, j, infeasible_at, **fields)


def _first_out_of_band(sections, scenario, voltage_fn, j) -> float:
    from dmfcflow.strategy.types import section_pieces

    for _, x, jj in section_pieces(sections, j):
        V = np.asarray(voltage_fn(x[None, :], jj))[0]
        dev = np.abs(relative_deviation(V, scenario.V_set_V))
        bad = ~(np.isfinite(dev) & (dev <= scenario.band + 1e-12))
        if bad.any():
            return float(jj[np.argmax(bad)])
    return float(j[-1])


def reference_efficiency(
    kind: str,
    scenario: Scenario,
    voltage_fn: VoltageFn,
    efficiency_fn: EfficiencyFn,
    bounds: DecisionBounds,
    *,
    weights,
    j_grid_points: int,
    grid_points: int,
    max_sections: int = 4,
    n_sections: int | None = None,
    load_weighting=None,
    scan: GridScan | None = None,
    coefficients_sha256: str | None = None,
) -> Strategy:
    """Deterministic reference of the efficiency objective: the grid-exact DP schedule
    refined by the polish the algorithms share (:func:`polished_sections`).

    Regular: K = 1. Adaptive: ``n_sections`` or the fewest sections that hold the band
    (<= ``max_sections``). ``search.grid_exact`` holds the grid optimum before polishing.
    """
    j = scenario.j_grid(j_grid_points)
    if scan is None:
        scan = GridScan.build(voltage_fn, efficiency_fn, bounds, grid_points, j, weights)
    if kind == "regular":
        K = 1
    else:
        K = n_sections or minimal_sections(scan, scenario, max_sections)
    provenance = Provenance(coefficients_sha256, None)
    entry = (
        scan.best_schedules(scenario.V_set_V, scenario.band, K or max_sections)[-1] if K else None
    )
    grid_exact = {"n_sections": K, "mean_eta": entry and entry["mean_eta"]}
    if not entry or entry["mean_eta"] is None:
        return _infeasible_reference(kind, scenario, j, provenance, grid_exact)
    cands, starts = zip(*((c, a) for c, a, _ in entry["sections"]), strict=True)
    sections = polished_sections(
        scenario,
        voltage_fn,
        efficiency_fn,
        bounds,
        j,
        weights,
        [scan.X[c] for c in cands],
        [*starts, j.size - 1],
    )
    fields = dict(
        objective="efficiency",
        provenance=provenance,
        search={
            "grid_points_per_axis": int(grid_points),
            "n_candidates": int(len(scan.X)),
            "grid_exact": grid_exact,
            **_efficiency_fields(sections, efficiency_fn, j, weights, load_weighting),
        },
    )
    return _as_strategy(kind, scenario, REFERENCE, sections, voltage_fn, j, True, fields)


def _infeasible_reference(kind, scenario, j, provenance, grid_exact) -> Strategy:
    from dmfcflow.strategy.types import Deviation

    return Strategy(
        scenario=scenario,
        kind=kind,
        algorithm=REFERENCE,
        sections=(),
        status="infeasible",
        deviation_pct=Deviation.of([]),
        objective="efficiency",
        message="no schedule on the candidate grid holds the band",
        provenance=provenance,
        infeasible_at_j_A_cm2=None if kind == "regular" else float(j[0]),
        j_grid_points=int(j.size),
        search={"grid_exact": grid_exact, "efficiency": {"mean_eta": None}},
    )


def certify_efficiency(
    strategies: dict[str, Strategy], reference: Strategy, tolerance_rel: float
) -> dict:
    """Gap of each GA/PSO efficiency strategy to the reference (relative, in mean eta).

    ``within_tolerance``: in band and mean eta at least ``(1 - tolerance_rel)`` of the
    reference's; ``n_sections`` equal to the reference's for adaptive strategies.
    """
    ref_eta = reference.search.get("efficiency", {}).get("mean_eta")
    out = {}
    for name, s in sorted(strategies.items()):
        eta = s.search.get("efficiency", {}).get("mean_eta")
        ok = s.status == "ok" and bool(s.within_band) and eta is not None
        gap = (ref_eta - eta) / ref_eta if (ok and ref_eta) else None
        out[name] = {
            "mean_eta": eta,
            "unpolished_mean_eta": s.search.get("efficiency", {}).get("unpolished_mean_eta"),
            "reference_mean_eta": ref_eta,
            "gap_rel": gap,
            "within_band": bool(s.within_band),
            "n_adjustments": s.n_adjustments,
            "reference_n_adjustments": reference.n_adjustments,
            "within_tolerance": bool(gap is not None and gap <= tolerance_rel)
            or (ref_eta is None and not ok),
        }
    return out


def efficiency_setup(
    kind: str,
    scenario: Scenario,
    voltage_fn: VoltageFn,
    bounds: DecisionBounds,
    crossover_path,
    settings: dict,
    j_grid_points: int,
    band_voltage_fn: VoltageFn | None = None,
) -> dict:
    """Keyword arguments of :func:`~dmfcflow.strategy.kinds.solve_strategy` for
    ``objective: efficiency``, from the crossover model file and the objective settings
    ``{LHV_kJ_mol, load_weighting, reference_grid_points, max_sections}``.

    The efficiency comes from ``voltage_fn`` (the nominal model); the band is held on
    ``band_voltage_fn`` (the voltage function the kind is solved on, default
    ``voltage_fn``). Adaptive kinds get the fewest sections with which the reference scan
    holds that band (``max_sections`` if none does), so solve and certification agree."""
    from dmfcflow.model.crossover import CrossoverModel
    from dmfcflow.strategy.kinds import kind_spec
    from dmfcflow.strategy.objectives import load_weights, model_efficiency_fn

    efficiency_fn = model_efficiency_fn(
        voltage_fn, CrossoverModel.from_json(crossover_path), settings["LHV_kJ_mol"]
    )
    j = scenario.j_grid(j_grid_points)
    weights = load_weights(settings.get("load_weighting"), j)
    spec = dict(efficiency_fn=efficiency_fn, weights=weights)
    spec["load_weighting"] = settings.get("load_weighting") or "uniform"
    if kind_spec(kind).base == "adaptive":
        scan = GridScan.build(
            band_voltage_fn or voltage_fn,
            efficiency_fn,
            bounds,
            settings["reference_grid_points"],
            j,
            weights,
        )
        K = minimal_sections(scan, scenario, settings["max_sections"])
        spec["n_sections"] = K or settings["max_sections"]
    return {"objective": "efficiency", "efficiency": spec}


def certify_efficiency_documents(
    scenario, voltage_fn, bounds, setup, regular, adaptive, grid, settings, tolerance_rel
) -> dict:
    """certification.json of an efficiency scenario (same layout as the deviation one).

    Per algorithm and kind: the mean-efficiency gap to the reference (``gap_rel``), its
    deviation and adjustments; ``minimal`` as for the deviation objective.
    """
    efficiency_fn, weights = setup["efficiency_fn"], setup["weights"]
    j = scenario.j_grid(grid["j_grid_points"])
    scan = GridScan.build(voltage_fn, efficiency_fn, bounds, grid["grid_points"], j, weights)
    refs = {
        kind: reference_efficiency(
            kind,
            scenario,
            voltage_fn,
            efficiency_fn,
            bounds,
            weights=weights,
            max_sections=settings["max_sections"],
            load_weighting=setup["load_weighting"],
            scan=scan,
            **grid,
        )
        for kind in ("regular", "adaptive")
    }
    algos: dict = {}
    for kind, found in (("regular", regular), ("adaptive", adaptive)):
        for name, gap in certify_efficiency(found, refs[kind], tolerance_rel).items():
            s, ref = found[name], refs[kind]
            gap.update(
                max_abs_pct=certified_max_abs_pct(s),
                nominal_max_abs_pct=s.deviation_pct.max_abs,
                reference_max_abs_pct=ref.deviation_pct.max_abs,
                status=s.status,
                reference_status=ref.status,
                minimal=(s.n_adjustments <= ref.n_adjustments) if ref.status == "ok" else None,
            )
            algos.setdefault(name, {})[kind] = gap
    return {
        "scenario": scenario.name,
        "objective": "efficiency",
        "tolerance_rel": tolerance_rel,
        "reference": {k: r.to_json() for k, r in refs.items()},
        "algorithms": algos,
        "all_targets_met": bool(
            all(g["within_tolerance"] for e in algos.values() for g in e.values())
        ),
    }
