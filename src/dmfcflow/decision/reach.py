"""What the cell can reach: the consumer side of ``results/reach/{scenario}.csv``.

The reach table (SPEC section 9, built by the engine work) gives per current density j
of the scenario's grid the highest and lowest voltage any operating point within the
decision bounds gives on the nominal model (``V_max_V``, ``V_min_V``, with the points
that give them) and the deviation floor of the best continuous schedule
(``floor_pct``). At fixed j the model's voltage is continuous on the (connected) box,
so every voltage between V_min and V_max is some operating point's: a band
[V_lo, V_hi] can be held at j by *some* schedule exactly when the two intervals meet.
With a margin the band shrinks to [V_lo + m_low, V_hi - m_high] (degradation lowers
the voltage, so the lower edge keeps room for the drift and the uncertainty, the upper
one for the uncertainty, :class:`dmfcflow.decision.rule.Margin`).

From that: where the band cannot be held (:func:`failing_intervals`), the sentence an
infeasible verdict names (:func:`reach_sentence`: "the cell cannot make V_set ... at
j > x") and the nearest requirements that can (:func:`nearest_feasible`: the largest
range from j_min, the V_set and the band that hold the whole range).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from dmfcflow.data.readers import read_csv
from dmfcflow.errors import DmfcflowError
from dmfcflow.strategy.engine.reach import false_runs
from dmfcflow.strategy.requirements import MarginBandRequirement

#: The columns of a reach table (dmfcflow.strategy.engine.REACH_COLUMNS) the decision
#: reads (the others are carried for the reader).
NEEDED: tuple[str, ...] = ("j_A_cm2", "V_max_V", "V_min_V", "floor_pct")


class ReachError(DmfcflowError):
    """A reach table that does not follow the contract (names the file and column)."""


def read_reach(path) -> pd.DataFrame:
    """The reach table at ``path``, checked: the needed columns numeric, j increasing,
    V_min <= V_max where both are defined (NaN: no operating point gives a voltage)."""
    path = Path(path)
    try:
        frame = read_csv(path)
    except (pd.errors.EmptyDataError, pd.errors.ParserError) as err:
        raise ReachError(f"{path}: not a reach table ({err})") from None
    missing = [c for c in NEEDED if c not in frame.columns]
    if missing:
        raise ReachError(f"{path}: missing column(s) {', '.join(missing)} (SPEC section 9)")
    for c in NEEDED:
        values = pd.to_numeric(frame[c], errors="coerce")
        bad = frame[c].notna() & values.isna()
        if bad.any():
            row = int(np.flatnonzero(bad.to_numpy())[0]) + 2
            raise ReachError(
                f"{path} row {row}, column {c}: not a number: {frame[c][bad].iloc[0]!r}"
            )
        frame[c] = values
    if frame.empty or frame["j_A_cm2"].isna().any() or not frame["j_A_cm2"].is_monotonic_increasing:
        raise ReachError(f"{path}: column j_A_cm2 must hold increasing current densities")
    both = frame["V_max_V"].notna() & frame["V_min_V"].notna()
    if (frame.loc[both, "V_min_V"] > frame.loc[both, "V_max_V"] + 1e-12).any():
        raise ReachError(f"{path}: V_min_V above V_max_V")
    return frame


@dataclass(frozen=True)
class Held:
    """Per j whether the band (with margins) can be held: ``ok`` (m,), and what limits
    where it cannot: ``too_low`` (the cell cannot make the lower edge: V_max below it)
    and ``too_high`` (it cannot get down to the upper edge: V_min above it)."""

    j: np.ndarray
    ok: np.ndarray
    too_low: np.ndarray
    too_high: np.ndarray


def held(
    reach: pd.DataFrame,
    V_set_V: float,
    band_pct: float,
    margin_low_V: float = 0.0,
    margin_high_V: float = 0.0,
) -> Held:
    """Where the band ``V_set (1 -+ band)`` narrowed by the margins can be held."""
    j = reach["j_A_cm2"].to_numpy(float)
    lo, hi = MarginBandRequirement(V_set_V, band_pct / 100, margin_low_V, margin_high_V).edges_V(j)
    V_max = reach["V_max_V"].to_numpy(float)
    V_min = reach["V_min_V"].to_numpy(float)
    defined = np.isfinite(V_max) & np.isfinite(V_min)
    too_low = ~defined | (V_max < lo)
    too_high = defined & (V_min > hi)
    ok = defined & ~too_low & ~too_high & (lo <= hi)
    return Held(j, ok, too_low & ~too_high, too_high)


def failing_intervals(h: Held) -> list[tuple[float, float]]:
    """Contiguous runs of grid current densities (first, last) where the band fails."""
    return [(float(h.j[a]), float(h.j[b])) for a, b in false_runs(h.ok)]


def _j(value: float) -> str:
    return f"{value:.4g} A/cm2"


def where_text(h: Held) -> str:
    """ "j > 0.0545 A/cm2", "j < 0.025 A/cm2" or "j in [a, b] A/cm2" for each failing run."""
    parts = []
    for a, b in failing_intervals(h):
        below = h.j[h.j < a]
        above = h.j[h.j > b]
        if not above.size and below.size:
            parts.append(f"j > {_j(below.max())}")
        elif not below.size and above.size:
            parts.append(f"j < {_j(above.min())}")
        elif not below.size and not above.size:
            parts.append("every j of the range")
        else:
            parts.append(f"j in [{a:.4g}, {b:.4g}] A/cm2")
    return ", ".join(parts)


def reach_sentence(
    reach: pd.DataFrame, V_set_V: float, band_pct: float, margin_low_V=0.0, margin_high_V=0.0
) -> str | None:
    """The reach verdict in words, or None where the band (with margins) holds at every
    j: "the cell cannot make V_set 0.3 V +-15 % at j > 0.0545 A/cm2 (highest voltage
    0.275 V at 0.06 A/cm2) once the 29.9 mV margin is kept"."""
    h = held(reach, V_set_V, band_pct, margin_low_V, margin_high_V)
    if h.ok.all():
        return None
    nominal = held(reach, V_set_V, band_pct)
    text = f"the cell cannot make V_set {V_set_V:g} V +-{band_pct:g} % at {where_text(h)}"
    V_max = reach["V_max_V"].to_numpy(float)
    V_min = reach["V_min_V"].to_numpy(float)
    # the grid point that misses the (narrowed) band by the most
    short = np.where(
        h.too_low,
        V_set_V * (1 - band_pct / 100) + margin_low_V - np.nan_to_num(V_max, nan=-np.inf),
        np.where(h.too_high, V_min - V_set_V * (1 + band_pct / 100) + margin_high_V, -np.inf),
    )
    i = int(np.argmax(short))
    if h.too_low[i] and np.isfinite(V_max[i]):
        text += f" (highest voltage {V_max[i]:.4g} V at {_j(h.j[i])})"
    elif h.too_low[i]:
        text += f" (no operating point gives a voltage at {_j(h.j[i])})"
    elif h.too_high[i]:
        text += f" (lowest voltage {V_min[i]:.4g} V at {_j(h.j[i])})"
    margin = margin_low_V + margin_high_V
    if margin > 0:
        text += (
            " even without a margin"
            if not nominal.ok.all()
            else f" once the margin ({1e3 * margin_low_V:.1f} mV at the lower edge, "
            f"{1e3 * margin_high_V:.1f} mV at the upper) is kept"
        )
    return text


def _largest_range(h: Held, j_min: float) -> float | None:
    """The highest j up to which the band holds at every grid j from j_min (None if it
    fails already at j_min)."""
    if not h.ok[0]:
        return None
    first_bad = np.flatnonzero(~h.ok)
    return float(h.j[first_bad[0] - 1]) if first_bad.size else float(h.j[-1])


def nearest_feasible(
    reach: pd.DataFrame,
    V_set_V: float,
    band_pct: float,
    margin_low_V: float = 0.0,
    margin_high_V: float = 0.0,
) -> list[dict]:
    """The nearest requirements that the cell can hold with the margins, each changing
    one thing (dicts of ``requirement``, ``value``, ``unit`` and ``sentence``): the
    largest range from j_min at the band, the V_set nearest the requested one and the
    smallest band that hold the whole range. These are the reach of the best continuous
    schedule: a real schedule needs enough adjustments to follow it."""
    h = held(reach, V_set_V, band_pct, margin_low_V, margin_high_V)
    V_max = reach["V_max_V"].to_numpy(float)
    V_min = reach["V_min_V"].to_numpy(float)
    j = h.j
    b = band_pct / 100
    out = []
    top = _largest_range(h, float(j[0]))
    if top is not None and top < j[-1]:
        out.append(
            {
                "requirement": "j_max_A_cm2",
                "value": round(top, 6),
                "unit": "A/cm2",
                "sentence": f"+-{band_pct:g} % around {V_set_V:g} V holds up to j = {top:.4g} "
                "A/cm2",
            }
        )
    if np.all(np.isfinite(V_max)) and np.all(np.isfinite(V_min)):
        # V_set (1 - b) + m_low <= V_max(j) and V_set (1 + b) - m_high >= V_min(j), all j
        high = float(np.min((V_max - margin_low_V) / (1 - b)))
        low = float(np.max((V_min + margin_high_V) / (1 + b)))
        width_ok = V_set_V * 2 * b >= margin_low_V + margin_high_V
        if low <= high and width_ok:
            value = float(np.clip(V_set_V, low, high))
            if not np.isclose(value, V_set_V):
                # rounded into the interval (to the mV)
                rounded = (
                    np.floor(value * 1e3) / 1e3 if value == high else np.ceil(value * 1e3) / 1e3
                )
                value = rounded if low <= rounded <= high else value
                out.append(
                    {
                        "requirement": "V_set_V",
                        "value": round(value, 4),
                        "unit": "V",
                        "sentence": f"V_set {value:.3g} V holds the whole range at "
                        f"+-{band_pct:g} %",
                    }
                )
        # the smallest band: V_set (1 - b) <= V_max - m_low and V_set (1 + b) >= V_min + m_high
        need = max(
            float(np.max((V_set_V - (V_max - margin_low_V)) / V_set_V)),
            float(np.max((V_min + margin_high_V - V_set_V) / V_set_V)),
            (margin_low_V + margin_high_V) / (2 * V_set_V),
            0.0,
        )
        band = float(np.ceil(100 * need * 10) / 10)  # up to the next 0.1 %
        if band > band_pct and band < 100:
            out.append(
                {
                    "requirement": "band_pct",
                    "value": band,
                    "unit": "%",
                    "sentence": f"+-{band:g} % holds the whole range at {V_set_V:g} V",
                }
            )
    return out
