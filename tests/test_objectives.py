"""Efficiency objective, trade-off fronts and requirement maps on toy models with known answers."""

from __future__ import annotations

import itertools

import numpy as np
import pandas as pd
import pytest

from dmfcflow.analysis.efficiency import (
    efficiency_along_curves,
    efficiency_summary,
    plot_efficiency,
)
from dmfcflow.strategy import DecisionBounds, Scenario, solve_strategy
from dmfcflow.strategy.efficient import ScheduleEfficiencyProblem, reference_efficiency
from dmfcflow.strategy.fronts import (
    RegularFrontProblem,
    adaptive_front,
    nondominated,
    regular_front_nsga2,
    regular_front_scan,
)
from dmfcflow.strategy.objectives import (
    efficiency_valid,
    eta_of,
    load_weights,
    mean_efficiency,
    model_efficiency_fn,
    schedule_efficiency,
)
from dmfcflow.strategy.scan import GridScan
from dmfcflow.strategy.switching import best_switches, polish_schedule, section_tables
from dmfcflow.strategy.types import OperatingPoint, Section
from dmfcflow.sweeps.grid import chunk_scenarios, n_chunks, sweep_scenarios
from dmfcflow.sweeps.solve import solve_chunk

BOUNDS = DecisionBounds(np.array([298.0, 0.25, 3.5, 81.2]), np.array([343.0, 2.0, 5.5, 140.8]))
SPAN = BOUNDS.xu - BOUNDS.xl
SCEN = Scenario("toy", V_set_V=0.30, j_min_A_cm2=0.02, j_max_A_cm2=0.06, band_pct=20.0)
FAST = dict(pop_size=40, n_gen=60, seed=3, j_grid_points=41, restarts=1)


def _u(X):
    return (np.atleast_2d(X) - BOUNDS.xl) / SPAN


def toy_voltage(X, j):
    """V = 0.2 + 0.2 u_T - 1.0 j (V), u_T = (T - 298) / 45."""
    u = _u(X)
    return 0.2 + 0.2 * u[:, :1] - 1.0 * np.asarray(j)[None, :]


def toy_efficiency(X, j):
    """eta = 0.05 + 0.1 (1 - u_T) + 0.05 u_C, independent of j."""
    u = _u(X)
    eta = 0.05 + 0.1 * (1.0 - u[:, :1]) + 0.05 * u[:, 1:2]
    return np.broadcast_to(eta, (u.shape[0], np.asarray(j).size)).copy()


def _mean_eta(strategy):
    return strategy.search["efficiency"]["mean_eta"]


# Regular, +-20 % around 0.30 V on [0.02, 0.06]: V(0.02) <= 0.36 gives u_T <= 0.9 and
# V(0.06) >= 0.24 gives u_T >= 0.5; eta falls with u_T and rises with u_C, so the optimum is
# u_T = 0.5 (T = 320.5 K), u_C = 1 (2 M): eta = 0.05 + 0.05 + 0.05 = 0.15.
REGULAR_OPTIMUM = 0.15
# Two sections switching at s: the first needs u_T >= 0.2 + 5 s (V(s) >= 0.24), the second
# u_T >= 0.5 (V(0.06) >= 0.24). With u_T = 0.2 + 5 s in the first, the gain over 0.15 is
# (s - 0.02)(0.03 - 0.5 s), largest at s = 0.04: mean = 0.15 + 0.02 x 0.01 / 0.04 = 0.155.
ADAPTIVE_OPTIMUM = 0.155


@pytest.mark.parametrize("algorithm", ["GA", "PSO"])
def test_regular_efficiency_finds_the_analytic_optimum(algorithm):
    w = load_weights("uniform", SCEN.j_grid(FAST["j_grid_points"]))
    s = solve_strategy(
        "regular",
        SCEN,
        toy_voltage,
        BOUNDS,
        algorithm,
        objective="efficiency",
        efficiency=dict(efficiency_fn=toy_efficiency, weights=w),
        **FAST,
    )
    assert s.objective == "efficiency" and s.within_band
    assert _mean_eta(s) == pytest.approx(REGULAR_OPTIMUM, rel=0.005)
    assert s.sections[0].point.T_K == pytest.approx(320.5, abs=0.5)


@pytest.mark.parametrize("algorithm", ["GA", "PSO"])
def test_adaptive_efficiency_and_reference_find_the_analytic_optimum(algorithm):
    j = SCEN.j_grid(FAST["j_grid_points"])
    w = load_weights(None, j)
    ref = reference_efficiency(
        "adaptive",
        SCEN,
        toy_voltage,
        toy_efficiency,
        BOUNDS,
        weights=w,
        j_grid_points=j.size,
        grid_points=11,
        n_sections=2,
    )
    assert _mean_eta(ref) == pytest.approx(ADAPTIVE_OPTIMUM, rel=0.005)
    assert ref.switch_points_A_cm2 == [pytest.approx(0.04)]
    s = solve_strategy(
        "adaptive",
        SCEN,
        toy_voltage,
        BOUNDS,
        algorithm,
        objective="efficiency",
        efficiency=dict(efficiency_fn=toy_efficiency, weights=w, n_sections=2),
        **FAST,
    )
    assert s.status == "ok" and s.n_adjustments == 1
    assert _mean_eta(s) == pytest.approx(ADAPTIVE_OPTIMUM, rel=0.005)
    assert s.switch_points_A_cm2 == [pytest.approx(0.04, abs=1.5e-3)]
    unpolished = s.search["efficiency"]["unpolished_mean_eta"]
    assert unpolished <= _mean_eta(s) + 1e-12  # the shared polish never loses


def _brute_force_switches(viol, eta, j):
    """Best (mean-free) eta integral and minimax violation over every switch placement."""
    K, m = viol.shape
    best, least = -np.inf, np.inf
    for inner in itertools.combinations(range(1, m - 1), K - 1):
        idx = (0, *inner, m - 1)
        worst = max(viol[k, a : b + 1].max() for k, (a, b) in enumerate(zip(idx, idx[1:])))
        total = sum(
            np.trapezoid(eta[k, a : b + 1], j[a : b + 1])
            for k, (a, b) in enumerate(zip(idx, idx[1:]))
        )
        least = min(least, worst)
        if worst <= 0:
            best = max(best, total)
    return best, least


def test_switch_points_are_the_exact_optimum_of_a_brute_force_search():
    rng = np.random.default_rng(7)
    n, K, m = 40, 3, 8
    j = np.linspace(0.02, 0.06, m)
    viol = rng.normal(-0.05, 0.1, size=(n, K, m))
    eta = rng.uniform(0.0, 0.3, size=(n, K, m))
    sw = best_switches(*section_tables(viol, eta, j, np.ones(m)))
    n_feasible = 0
    for i in range(n):
        best, least = _brute_force_switches(viol[i], eta[i], j)
        assert sw.G[i] == pytest.approx(least)
        idx = sw.idx[i]
        assert idx[0] == 0 and idx[-1] == m - 1 and np.all(np.diff(idx) > 0)
        if least <= 0:
            n_feasible += 1
            assert sw.total[i] == pytest.approx(best)
    assert 5 <= n_feasible < n  # both kinds of candidates occur


def _polish_switch_at_003():
    """The grid and polish_schedule of the two-section schedule switching at 0.03."""
    j = SCEN.j_grid(41)
    w = np.ones_like(j)
    first = BOUNDS.xl + np.array([0.35, 1.0, 0.5, 0.5]) * SPAN
    second = BOUNDS.xl + np.array([0.5, 1.0, 0.5, 0.5]) * SPAN
    schedule = polish_schedule(
        toy_voltage, toy_efficiency, BOUNDS, j, w, 0.3, 0.2, [first, second], [0, 10, 40]
    )
    return j, schedule


def test_shared_polish_moves_a_switch_point_to_the_analytic_optimum():
    # start from the schedule that switches at 0.03 (first point just holds V(0.03) = 0.24):
    # mean 0.15 + 0.01 x 0.0075 / 0.04 = 0.1519; the optimum switches at 0.04 (0.155)
    j, (pts, idx, vals) = _polish_switch_at_003()
    assert idx == [0, 20, 40] and j[idx[1]] == pytest.approx(0.04)
    assert sum(vals) / 0.04 == pytest.approx(ADAPTIVE_OPTIMUM, rel=1e-4)


def test_shared_polish_polishes_each_section_once(monkeypatch):
    """A switch moved back re-polishes a section from a point it was polished from: the
    polish is kept, not redone. Each section polish is deterministic (a fresh one gives
    the same numbers), so the schedule is the one that re-polishes."""
    from dmfcflow.strategy import scan

    polish, calls = scan.polish_efficiency, []

    def counted(*args):
        calls.append((args, polish(*args)))
        return calls[-1][1]

    monkeypatch.setattr(scan, "polish_efficiency", counted)
    j, (pts, idx, _) = _polish_switch_at_003()
    assert idx == [0, 20, 40]
    keys = [(a[3].tobytes(), a[7].tobytes()) for a, _ in calls]  # section grid, start
    assert len(keys) == len(set(keys))
    for args, (x, value) in calls:
        x_again, value_again = polish(*args)
        assert np.array_equal(x, x_again) and value == value_again


def test_band_voltage_decides_the_band_and_the_model_voltage_the_efficiency():
    """Robust kinds hold the band on the prediction band edge; their efficiency is the
    nominal model's, so the optimised mean eta is the reported one."""

    class Crossover:
        def flux_mol_s_cm2(self, j, T, C):
            return 1e-8 * np.asarray(C) * np.ones_like(np.asarray(j, dtype=float))

    eff = model_efficiency_fn(toy_voltage, Crossover())

    def band_edge(X, j):  # a pessimistic band edge, 10 mV further from V_set
        V = toy_voltage(X, j)
        return V + np.where(V >= 0.3, 0.01, -0.01)

    j = SCEN.j_grid(41)
    X = BOUNDS.xl + np.array([[0.6, 0.5, 0.5, 0.5]]) * SPAN
    own = eta_of(eff, toy_voltage(X, j), X, j, toy_voltage)
    assert np.array_equal(eta_of(eff, band_edge(X, j), X, j, band_edge), own)
    assert not np.allclose(eff.from_voltage(band_edge(X, j), X, j), own)
    w = np.ones_like(j)
    problem = ScheduleEfficiencyProblem(SCEN, band_edge, eff, BOUNDS, j, w, 2)
    Z = np.array([[*X[0], *X[0]]])
    eta_pct, G = problem.evaluate_schedules(Z)
    assert G[0] <= 0
    assert eta_pct[0] / 100 == pytest.approx(mean_efficiency(own, j, w)[0])


def test_load_weights_shift_the_mean():
    j = np.linspace(0.02, 0.06, 5)
    eta = np.array([[0.1, 0.1, 0.2, 0.2, 0.2]])
    uniform = mean_efficiency(eta, j, load_weights("uniform", j))[0]
    heavy_low = load_weights({"kind": "weights", "j_A_cm2": [0.02, 0.06], "weight": [1.0, 0.0]}, j)
    assert heavy_low[0] == 1 and heavy_low[-1] == 0
    assert mean_efficiency(eta, j, heavy_low)[0] < uniform


def test_fronts_are_non_dominated():
    j = SCEN.j_grid(21)
    w = load_weights(None, j)
    scan = GridScan.build(toy_voltage, toy_efficiency, BOUNDS, 5, j, w)
    problem = RegularFrontProblem(SCEN, toy_voltage, toy_efficiency, BOUNDS, j, w)
    for front in (regular_front_scan(scan, 0.3), regular_front_nsga2(problem, 20, 15, 1)):
        d = front["max_abs_deviation_pct"].to_numpy()
        e = front["mean_eta_pct"].to_numpy()
        assert len(front) >= 2
        for a, b in itertools.permutations(range(len(front)), 2):
            dominates = d[a] <= d[b] and e[a] >= e[b] and (d[a] < d[b] or e[a] > e[b])
            assert not dominates, (front.iloc[a], front.iloc[b])
    mask = nondominated([1.0, 2.0, 2.0, np.nan], [1.0, 0.5, 3.0, 9.0])
    assert mask.tolist() == [True, False, True, False]


def test_adaptive_front_gives_the_analytic_best_per_adjustment_count():
    j = SCEN.j_grid(41)
    scan = GridScan.build(toy_voltage, toy_efficiency, BOUNDS, 5, j, np.ones_like(j))
    front = adaptive_front(
        scan, SCEN, toy_voltage, toy_efficiency, BOUNDS, max_adjustments=2, grid_points=5
    )
    assert front["n_adjustments"].tolist() == [0, 1, 2]
    assert (front["status"] == "ok").all()
    eta = front["mean_eta_pct"].to_numpy()
    assert eta[0] == pytest.approx(100 * REGULAR_OPTIMUM, rel=1e-4)
    assert eta[1] == pytest.approx(100 * ADAPTIVE_OPTIMUM, rel=1e-4)
    assert np.all(np.diff(eta) >= -1e-9)  # an extra adjustment never costs efficiency
    assert (front["max_abs_deviation_pct"] <= SCEN.band_pct + 1e-6).all()


def test_scan_keeps_the_band_table_of_the_last_band(monkeypatch):
    """Schedules of one band for several section counts build its section table once;
    the kept table is the one a fresh scan builds, so the schedules are too."""
    j = SCEN.j_grid(21)
    scan = GridScan.build(toy_voltage, toy_efficiency, BOUNDS, 5, j, np.ones_like(j))
    fresh = GridScan.build(toy_voltage, toy_efficiency, BOUNDS, 5, j, np.ones_like(j))
    built = []
    table = GridScan.section_table
    monkeypatch.setattr(
        GridScan, "section_table", lambda self, inband: built.append(1) or table(self, inband)
    )
    runs = [scan.best_schedules(0.3, band, K) for band, K in ((0.2, 1), (0.2, 3), (0.1, 2))]
    runs.append(scan.best_schedules(0.3, 0.2, 2))
    assert len(built) == 3  # 0.2, 0.1, then 0.2 again
    for (band, K), run in zip(((0.2, 1), (0.2, 3), (0.1, 2), (0.2, 2)), runs, strict=True):
        assert run == fresh.best_schedules(0.3, band, K)
    assert not scan.band_table(0.3, 0.2)[0].flags.writeable


def steep_voltage(X, j):
    """V = 0.15 + 0.2 u_T + 0.1 u_C - 3 j: regular strategies fail narrow bands."""
    u = _u(X)
    return 0.15 + 0.2 * u[:, :1] + 0.1 * u[:, 1:2] - 3.0 * np.asarray(j)[None, :]


def _brute_force_min_adjustments(V, V_set, band):
    """Fewest sections over all switch positions on the grid (each section must be in band
    on every grid point for one candidate); None if no schedule exists."""
    inband = np.abs(V - V_set) / V_set <= band
    m = V.shape[1]
    for K in range(1, m):
        for inner in itertools.combinations(range(1, m - 1), K - 1):
            idx = (0, *inner, m - 1)
            if all(inband[:, a : b + 1].all(axis=1).any() for a, b in zip(idx[:-1], idx[1:])):
                return K - 1
    return None


def test_map_minimal_adjustments_equal_a_brute_force_count():
    spec = {
        "V_set_V": [0.22, 0.26, 0.3],
        "band_pct": [3.0, 8.0, 15.0, 40.0],
        "j_min_A_cm2": 0.02,
        "j_max_A_cm2": 0.06,
        "chunk_size": 5,
    }
    scenarios = sweep_scenarios("toy", spec)
    assert n_chunks("toy", spec) == 3 and len(chunk_scenarios("toy", spec, 2)) == 2
    settings = dict(
        grid_points=3, j_grid_points=7, max_adjustments=6, polish_rounds=0, certify_factor=3
    )
    table = solve_chunk(scenarios, steep_voltage, toy_efficiency, BOUNDS, settings)
    from dmfcflow.strategy.reference import candidate_grid

    X = candidate_grid(BOUNDS, 3)
    V = steep_voltage(X, np.linspace(0.02, 0.06, 7))
    counts = []
    for spec_s, row in zip(scenarios, table.itertuples(), strict=True):
        expected = _brute_force_min_adjustments(V, spec_s["V_set_V"], spec_s["band_pct"] / 100)
        got = None if pd.isna(row.min_adjustments) else int(row.min_adjustments)
        assert got == expected, spec_s
        assert row.feasible == (expected is not None) and row.certified
        counts.append(expected)
    assert len(set(counts)) >= 3  # the grid exercises several answers


def test_invalid_efficiency_never_reaches_a_figure_or_a_mean():
    j = np.linspace(0.02, 0.06, 9)
    V = np.array([0.4, 0.3, 0.2, 0.1, 0.0, -0.1, -0.2, -0.3, -0.45])
    curves = pd.DataFrame(
        {
            "strategy": "case_1",
            "algorithm": "none",
            "j_A_cm2": j,
            "V_V": V,
            "T_K": 323.0,
            "C_M_mol_L": 0.5,
        }
    )
    table = efficiency_along_curves(curves, lambda j, T, C: np.full(np.shape(j), 1e-7))
    assert table["valid"].tolist() == [True] * 4 + [False] * 5
    (row,) = efficiency_summary(table)
    assert row["n_invalid"] == 5 and not row["complete"]
    assert row["min_eta"] > 0
    ok = table[table["valid"]]
    assert row["mean_eta"] == pytest.approx(np.trapezoid(ok["eta"], ok["j_A_cm2"]) / 0.015)
    fig = plot_efficiency(table, [row])
    line = fig.axes[0].lines[0].get_ydata()
    assert np.all(np.isnan(line[4:])) and np.all(line[:4] > 0)
    # schedules and scans: a single invalid point voids the mean, never averaged
    section = Section(0.02, 0.06, OperatingPoint(323.0, 0.5, 4.0, 100.0))

    def eff(X, jj):
        return np.where(np.asarray(jj)[None, :] > 0.05, np.nan, 0.1)

    assert schedule_efficiency([section], eff, j, np.ones_like(j)) == {
        "mean_eta": None,
        "n_points": 9,
        "n_invalid": 2,
    }
    assert not efficiency_valid(-0.1, 0.2) and not efficiency_valid(0.3, 1.2)
    assert efficiency_valid(0.3, 0.2)
    # the scan behind the fronts, the maps and the references: a candidate with an invalid
    # point has no mean, is never in band there and never on the regular front
    jj = SCEN.j_grid(21)

    def half_invalid(X, j_):
        eta = toy_efficiency(X, j_)
        return np.where((_u(X)[:, :1] > 0.5) & (np.asarray(j_)[None, :] > 0.05), np.nan, eta)

    scan = GridScan.build(toy_voltage, half_invalid, BOUNDS, 5, jj)
    bad = _u(scan.X)[:, 0] > 0.5
    assert np.all(np.isnan(scan.mean_eta[bad])) and np.all(np.isfinite(scan.mean_eta[~bad]))
    assert not scan.in_band(0.3, 1.0)[bad][:, jj > 0.05].any()
    front = regular_front_scan(scan, 0.3)
    assert len(front) and np.all((front["T_K"] - BOUNDS.xl[0]) / SPAN[0] <= 0.5)


def test_editing_one_set_point_changes_only_its_chunks():
    spec = {
        "V_set_V": [0.2, 0.25, 0.3, 0.35],
        "band_pct": [10.0, 20.0],
        "j_min_A_cm2": 0.02,
        "j_max_A_cm2": 0.06,
        "chunk_size": 2,
    }
    edited = {**spec, "V_set_V": [0.2, 0.25, 0.31, 0.35]}
    changed = [
        i
        for i in range(n_chunks("m", spec))
        if chunk_scenarios("m", spec, i) != chunk_scenarios("m", edited, i)
    ]
    assert changed == [2]  # the chunk params of every other job are unchanged
    ids = [
        s["id"]
        for s in sweep_scenarios("m", {**spec, "V_set_V": {"start": 0.2, "stop": 0.35, "num": 4}})
    ]
    assert ids == [s["id"] for s in sweep_scenarios("m", spec)]


def test_claims_compare_objectives_and_band_costs():
    from dmfcflow.analysis.objectives import band_cost_claims, objective_table, scenario_claims

    def marks(eta_reg, eta_ada, dev_ada):
        return pd.DataFrame(
            {
                "objective": ["deviation", "deviation", "none"],
                "kind": ["regular", "adaptive", "case"],
                "algorithm": ["GA", "GA", "none"],
                "n_adjustments": [0, 1, 0],
                "max_abs_deviation_pct": [25.0, dev_ada, 40.0],
                "mean_eta_pct": [eta_reg, eta_ada, 15.0],
            }
        )

    def front(etas):
        return pd.DataFrame(
            {
                "n_adjustments": [0, 1, 2],
                "status": ["infeasible", "ok", "ok"],
                "mean_eta_pct": [np.nan, *etas],
                "max_abs_deviation_pct": [np.nan, 1.0, 1.0],
            }
        )

    req = {"V_set_V": 0.3, "j_min_A_cm2": 0.02, "j_max_A_cm2": 0.06}
    wide = objective_table(
        "wide", {**req, "band_pct": 20.0}, marks(6.3, 6.4, 20.0), front([17.7, 19.4])
    )
    tight = objective_table(
        "tight", {**req, "band_pct": 15.0}, marks(6.3, 7.8, 15.0), front([10.1, 19.0])
    )
    twin = objective_table(
        "twin", {**req, "band_pct": 20.0}, marks(6.3, 6.4, 20.0), front([17.7, 19.4])
    )
    claims = {c["claim"]: c for c in scenario_claims(wide)}
    assert claims["adaptive raises mean efficiency over regular (deviation, GA)"]["holds"]
    assert not claims["holding the band without sacrificing efficiency (deviation objective)"][
        "holds"
    ]
    assert claims["holding the band without sacrificing efficiency (efficiency objective)"]["holds"]
    costs = band_cost_claims({"wide": wide, "tight": tight, "twin": twin})
    assert len(costs) == 3  # the twin requirement is not compared again
    assert "cost 7.60 points" in costs[1]["ours"] and "cost 0.40 points" in costs[2]["ours"]
