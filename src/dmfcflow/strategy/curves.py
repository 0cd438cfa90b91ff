"""I-V curves of strategies and comparison cases on the dense current-density grid."""

from __future__ import annotations

from collections.abc import Iterable, Mapping

import numpy as np
import pandas as pd

from dmfcflow.model.quantities import OPERATING_POINT
from dmfcflow.strategy.problems import (
    Scenario,
    VoltageFn,
    relative_deviation,
)
from dmfcflow.strategy.types import OperatingPoint, Strategy

CURVE_COLUMNS: tuple[str, ...] = (
    "strategy",
    "algorithm",
    "j_A_cm2",
    "V_V",
    "section",
    *OPERATING_POINT,
    "deviation_pct",
)


def _rows(label, algorithm, pieces, voltage_fn, V_set_V) -> pd.DataFrame:
    frames = []
    for section, x, j in pieces:
        V = np.asarray(voltage_fn(x[None, :], j))[0]
        frame = pd.DataFrame({"strategy": label, "algorithm": algorithm, "j_A_cm2": j, "V_V": V})
        frame["section"] = int(section)
        for name, value in zip(OPERATING_POINT, x, strict=True):
            frame[name] = float(value)
        frame["deviation_pct"] = relative_deviation(V, V_set_V) * 100.0
        frames.append(frame)
    return pd.concat(frames, ignore_index=True) if frames else pd.DataFrame(columns=CURVE_COLUMNS)


def strategy_curves(
    strategies: Iterable[Strategy],
    cases: Mapping[str, OperatingPoint],
    scenario: Scenario,
    voltage_fn: VoltageFn,
    j_grid_points: int,
) -> pd.DataFrame:
    """Curves of every strategy and unoptimised case (``results/strategy/{scenario}/curves.csv``).

    Columns: strategy (regular|adaptive|<case name>), algorithm (GA|PSO|none), j_A_cm2,
    V_V, section, T_K, C_M_mol_L, F_M_ccm, F_A_sccm, deviation_pct.
    """
    j = scenario.j_grid(j_grid_points)
    frames = []
    for name in sorted(cases):
        x = cases[name].vector()
        frames.append(_rows(name, "none", [(0, x, j)], voltage_fn, scenario.V_set_V))
    for strat in sorted(strategies, key=lambda s: s.sort_key):
        pieces = strat.pieces(j)
        frames.append(_rows(strat.kind, strat.algorithm, pieces, voltage_fn, scenario.V_set_V))
    out = pd.concat(frames, ignore_index=True)
    return out[list(CURVE_COLUMNS)]
