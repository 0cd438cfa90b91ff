"""I-V curves of strategies and comparison cases on the dense current-density grid."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import pandas as pd

from dmfcflow.model.semi_empirical import OPERATING_POINT_COLUMNS
from dmfcflow.strategy.problems import (
    Scenario,
    VoltageFn,
    operating_point_vector,
    relative_deviation,
)

CURVE_COLUMNS: tuple[str, ...] = (
    "strategy",
    "algorithm",
    "j_A_cm2",
    "V_V",
    "section",
    *OPERATING_POINT_COLUMNS,
    "deviation_pct",
)


def strategy_pieces(strategy: Mapping, j_grid) -> list[tuple[int, np.ndarray, np.ndarray]]:
    """``(section, x (4,), j (k,))`` for each piece of a strategy dict on ``j_grid``.

    A regular strategy is one piece over the whole grid; an adaptive one has a piece per
    section, over the grid points between its bounds (a switch point belongs to both
    neighbouring sections).
    """
    j_grid = np.asarray(j_grid, dtype=float)
    if strategy["strategy"] == "regular":
        return [(0, operating_point_vector(strategy["operating_point"]), j_grid)]
    pieces = []
    for k, sec in enumerate(strategy["sections"]):
        tol = 1e-9 * max(1.0, abs(sec["j_end_A_cm2"]))
        mask = (j_grid >= sec["j_start_A_cm2"] - tol) & (j_grid <= sec["j_end_A_cm2"] + tol)
        pieces.append((k, operating_point_vector(sec["operating_point"]), j_grid[mask]))
    return pieces


def _rows(label, algorithm, pieces, voltage_fn, V_set_V) -> pd.DataFrame:
    frames = []
    for section, x, j in pieces:
        V = np.asarray(voltage_fn(x[None, :], j))[0]
        frame = pd.DataFrame({"strategy": label, "algorithm": algorithm, "j_A_cm2": j, "V_V": V})
        frame["section"] = int(section)
        for name, value in zip(OPERATING_POINT_COLUMNS, x, strict=True):
            frame[name] = float(value)
        frame["deviation_pct"] = relative_deviation(V, V_set_V) * 100.0
        frames.append(frame)
    return pd.concat(frames, ignore_index=True) if frames else pd.DataFrame(columns=CURVE_COLUMNS)


def strategy_curves(
    strategies: list[Mapping],
    cases: Mapping[str, Mapping],
    scenario: Scenario,
    voltage_fn: VoltageFn,
    j_grid_points: int,
) -> pd.DataFrame:
    """Curves of every strategy and unoptimised case (interface #5 ``curves.csv``).

    Columns: strategy (regular|adaptive|<case name>), algorithm (GA|PSO|none), j_A_cm2,
    V_V, section, T_K, C_M_mol_L, F_M_ccm, F_A_sccm, deviation_pct.
    """
    j = scenario.j_grid(j_grid_points)
    frames = []
    for name in sorted(cases):
        x = operating_point_vector(cases[name])
        frames.append(_rows(name, "none", [(0, x, j)], voltage_fn, scenario.V_set_V))
    order = {"regular": 0, "adaptive": 1}
    for strat in sorted(strategies, key=lambda s: (order[s["strategy"]], s["algorithm"])):
        pieces = strategy_pieces(strat, j)
        frames.append(
            _rows(strat["strategy"], strat["algorithm"], pieces, voltage_fn, scenario.V_set_V)
        )
    out = pd.concat(frames, ignore_index=True)
    return out[list(CURVE_COLUMNS)]
