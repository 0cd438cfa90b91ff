"""Solve a chunk of requirement scenarios at once over a shared candidate grid.

The model is evaluated once per current-density range on ``candidates x j grid``
(:class:`~dmfcflow.strategy.scan.GridScan`); every scenario of the chunk reuses it:

1. **Regular deviation**, vectorised over the chunk from the candidates' voltage range,
   then polished for all scenarios together by ``polish_rounds`` rounds of a shrinking
   local 5^4 grid around each scenario's best point (one model call per round).
2. **Minimal adjustments**: greedy covering, vectorised over the chunk (all scenarios step
   together); 0 when the polished regular point holds the band.
3. **Best efficiency** within the band for 1..max_adjustments + 1 sections: grid-exact
   dynamic programming (:meth:`GridScan.best_schedules`); the schedule of the fewest
   sections gives the switches and the variables that change there.
4. **Certification**: the greedy count and the dynamic programme (two independent
   algorithms) agree on the minimal count, and the chosen schedule, re-evaluated by a
   direct model call on a denser current-density grid (``certify_factor`` x), holds the
   band with valid efficiencies everywhere.
"""

from __future__ import annotations

import itertools

import numpy as np
import pandas as pd

from dmfcflow.model.quantities import OPERATING_POINT
from dmfcflow.strategy.fronts import changed_variables
from dmfcflow.strategy.objectives import EfficiencyFn
from dmfcflow.strategy.problems import DecisionBounds, VoltageFn, relative_deviation
from dmfcflow.strategy.reference import candidate_grid
from dmfcflow.strategy.scan import GridScan

MAP_COLUMNS = (
    "scenario",
    "V_set_V",
    "band_pct",
    "j_min_A_cm2",
    "j_max_A_cm2",
    "feasible",
    "min_adjustments",
    "regular_deviation_pct",
    "regular_grid_deviation_pct",
    "best_regular_eta_pct",
    "best_eta_pct",
    "best_eta_n_adjustments",
    "eta_min_adjustments_pct",
    "switch_j_A_cm2",
    "changed_variables",
    "certified",
)


def run_ends_nd(inband: np.ndarray) -> np.ndarray:
    """``end[..., c, i]``: last index of the in-band run starting at i (i - 1 if out)."""
    m = inband.shape[-1]
    end = np.empty(inband.shape, dtype=np.int32)
    after = np.full(inband.shape[:-1], m - 1, dtype=np.int32)
    for i in range(m - 1, -1, -1):
        end[..., i] = np.where(inband[..., i], np.maximum(after, i), i - 1)
        after = end[..., i]
    return end


def greedy_counts(inband: np.ndarray) -> np.ndarray:
    """Fewest sections covering the grid for each scenario, (S,); 0 = impossible.

    ``inband`` (S, N, m). All scenarios advance together, one greedy step per loop.
    """
    S, _, m = inband.shape
    end = run_ends_nd(inband)
    pos = np.zeros(S, dtype=int)
    count = np.zeros(S, dtype=int)
    alive = np.ones(S, dtype=bool)
    rows = np.arange(S)
    while np.any(alive & (pos < m - 1)):
        step = alive & (pos < m - 1)
        reach = end[rows, :, pos].max(axis=1)
        stuck = step & (reach <= pos)
        alive &= ~stuck
        move = step & ~stuck
        pos = np.where(move, reach, pos)
        count = np.where(move, count + 1, count)
    return np.where(alive, count, 0)


def polish_regular(voltage_fn, bounds: DecisionBounds, j, V_set, x0, dev0, step0, rounds: int):
    """Shrinking local grid search of max |dev| for all scenarios at once.

    ``x0`` (S, 4) start points with deviations ``dev0`` (S,); ``step0`` (4,) the first
    half-width. Returns the improved points and deviations (fractions).
    """
    offsets = np.array(list(itertools.product((-1.0, -0.5, 0.0, 0.5, 1.0), repeat=4)))
    x, dev = np.array(x0, dtype=float), np.array(dev0, dtype=float)
    S, P = x.shape[0], offsets.shape[0]
    for r in range(int(rounds)):
        step = np.asarray(step0) * 0.5**r
        X = bounds.clip((x[:, None, :] + offsets[None, :, :] * step).reshape(S * P, 4))
        V = np.asarray(voltage_fn(X, j), dtype=float).reshape(S, P, -1)
        with np.errstate(invalid="ignore"):
            d = np.abs(relative_deviation(V, V_set[:, None, None]))
        d = np.where(np.isfinite(d), d, np.inf).max(axis=2)
        best = np.argmin(d, axis=1)
        cand = d[np.arange(S), best]
        better = cand < dev
        x = np.where(better[:, None], X.reshape(S, P, 4)[np.arange(S), best], x)
        dev = np.where(better, cand, dev)
    return x, dev


def _certify(voltage_fn, efficiency_fn, scan, entry, V_set, band, factor) -> bool:
    """Re-evaluate a schedule directly on a denser grid: in band with valid eta throughout."""
    j = scan.j
    for c, a, b in entry["sections"]:
        jj = np.linspace(j[a], j[b], max(2, (b - a) * int(factor) + 1))
        x = scan.X[c][None, :]
        V = np.asarray(voltage_fn(x, jj), dtype=float)[0]
        eta = np.asarray(efficiency_fn(x, jj), dtype=float)[0]
        dev = np.abs(relative_deviation(V, V_set))
        if not (
            np.all(np.isfinite(eta)) and np.all(np.isfinite(dev)) and np.all(dev <= band + 1e-12)
        ):
            return False
    return True


def _scenario_rows(group, scan, voltage_fn, efficiency_fn, bounds, settings) -> list[dict]:
    V_set = np.array([s["V_set_V"] for s in group])
    band = np.array([s["band_pct"] for s in group]) / 100.0
    regdev = scan.regular_deviation(V_set)  # (S, N)
    best_c = np.argmin(regdev, axis=1)
    grid_dev = regdev[np.arange(len(group)), best_c]
    step0 = (bounds.xu - bounds.xl) / (settings["grid_points"] - 1)
    _, pol_dev = polish_regular(
        voltage_fn,
        bounds,
        scan.j,
        V_set,
        scan.X[best_c],
        grid_dev,
        step0,
        settings["polish_rounds"],
    )
    lo = (V_set * (1.0 - band))[:, None, None]
    hi = (V_set * (1.0 + band))[:, None, None]
    Vv = np.where(scan.valid, scan.V, np.nan)[None]
    with np.errstate(invalid="ignore"):
        inband = (Vv >= lo) & (Vv <= hi)
    counts = greedy_counts(inband[:, (inband[:, :, :-1] & inband[:, :, 1:]).any(axis=(0, 2))])
    eta_reg = np.where(regdev <= band[:, None], scan.mean_eta[None, :], -np.inf).max(axis=1)
    rows = []
    n_max = int(settings["max_adjustments"]) + 1
    for s, spec in enumerate(group):
        # greedy 0: no schedule at all, so the dynamic programme is skipped
        entries = scan.best_schedules(V_set[s], band[s], n_max) if counts[s] > 0 else []
        feasible_K = [e for e in entries if e["mean_eta"] is not None]
        first = feasible_K[0] if feasible_K else None
        best = max(feasible_K, key=lambda e: e["mean_eta"]) if feasible_K else None
        regular_ok = bool(pol_dev[s] <= band[s])
        # greedy beyond n_max sections: feasible with more adjustments than the map resolves
        greedy = int(counts[s])
        if regular_ok:
            min_adj = 0
        elif first is not None:
            min_adj = first["n_sections"] - 1
        else:
            min_adj = greedy - 1 if greedy > 0 else None
        agree = greedy == first["n_sections"] if first else (greedy == 0 or greedy > n_max)
        holds = first is None or _certify(
            voltage_fn, efficiency_fn, scan, first, V_set[s], band[s], settings["certify_factor"]
        )
        certified = bool(agree and holds)
        eta_first = first["mean_eta"] if first and (first["n_sections"] - 1 == min_adj) else None
        points = [scan.X[c] for c, _, _ in first["sections"]] if first else []
        rows.append(
            {
                "scenario": spec["id"],
                "V_set_V": spec["V_set_V"],
                "band_pct": spec["band_pct"],
                "j_min_A_cm2": spec["j_min_A_cm2"],
                "j_max_A_cm2": spec["j_max_A_cm2"],
                "feasible": bool(regular_ok or greedy > 0),
                "min_adjustments": min_adj,
                "regular_deviation_pct": 100.0 * float(pol_dev[s]),
                "regular_grid_deviation_pct": 100.0 * float(grid_dev[s]),
                "best_regular_eta_pct": 100.0 * eta_reg[s] if np.isfinite(eta_reg[s]) else None,
                "best_eta_pct": 100.0 * best["mean_eta"] if best else None,
                "best_eta_n_adjustments": best["n_sections"] - 1 if best else None,
                "eta_min_adjustments_pct": 100.0 * eta_first if eta_first is not None else None,
                "switch_j_A_cm2": ";".join(
                    f"{scan.j[a]:.6g}" for _, a, _ in (first["sections"][1:] if first else [])
                ),
                "changed_variables": changed_variables(points, span=bounds.xu - bounds.xl)
                if len(points) > 1
                else "",
                "certified": certified,
            }
        )
    return rows


def solve_chunk(
    scenarios: list[dict],
    voltage_fn: VoltageFn,
    efficiency_fn: EfficiencyFn,
    bounds: DecisionBounds,
    settings: dict,
) -> pd.DataFrame:
    """One row per scenario (columns :data:`MAP_COLUMNS`); see the module docstring.

    ``settings``: grid_points, j_grid_points, max_adjustments, polish_rounds, certify_factor.
    """
    X = candidate_grid(bounds, settings["grid_points"])
    rows = []
    keyed = {}
    for spec in scenarios:
        keyed.setdefault((spec["j_min_A_cm2"], spec["j_max_A_cm2"]), []).append(spec)
    for (j0, j1), group in keyed.items():
        j = np.linspace(j0, j1, int(settings["j_grid_points"]))
        scan = GridScan.of_points(voltage_fn, efficiency_fn, X, j)
        rows.extend(_scenario_rows(group, scan, voltage_fn, efficiency_fn, bounds, settings))
    order = {s["id"]: k for k, s in enumerate(scenarios)}
    out = pd.DataFrame(rows).reindex(columns=list(MAP_COLUMNS))
    return out.sort_values("scenario", key=lambda c: c.map(order), kind="stable").reset_index(
        drop=True
    )


__all__ = ["MAP_COLUMNS", "OPERATING_POINT", "greedy_counts", "solve_chunk"]
