"""Lifetime of a strategy under degradation: operating hours until it leaves its band.

The degradation stage measures a voltage loss rate r (V/h, with standard error) and the
model is compensated to the reference age (config degradation.reference_time_h). With
the common-slope model every voltage at age t is ``V(t_ref) - r (t - t_ref)``, so the
band edges of a strategy (the prediction band with an uncertainty, else the nominal
curve) move down at r and the strategy leaves the band when its lowest edge reaches
``V_set (1 - band)``:

    t_leave = t_ref + min_j (V_lo(j) - V_set (1 - band)) / r          (0 if already out)

The interval uses ``r -+ z se`` (normal, level ``confidence``). A robust strategy sits on
the band edge at the confidence, so its band lifetime is short; ``lifetime_nominal_h`` is
when the expected (nominal) voltage leaves the band. The re-planned strategy is the robust
adaptive kind solved again on the model shifted by ``-r t`` at that expected lifetime.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from scipy.special import ndtri

from dmfcflow.strategy.problems import VoltageFn
from dmfcflow.strategy.types import Strategy


def degradation_rate(summary: dict, confidence: float) -> tuple[float, float, float]:
    """(rate, low, high) in V/h (voltage loss per hour > 0) from degradation_summary.json."""
    rate = abs(float(summary["degradation_rate_V_h"]))
    se = float(summary.get("common_slope_se_V_h") or 0.0)
    # the standard normal quantile (scipy.stats.norm.ppf is ndtri; scipy.stats would add
    # about 0.5 s of imports to the job)
    z = float(ndtri(0.5 + confidence / 2.0))
    return rate, max(rate - z * se, 0.0), rate + z * se


def strategy_edges(strategy: Strategy, band_fn) -> tuple[float, float]:
    """Lowest and highest band edge (V) of a strategy over its sections' grid points."""
    j_grid = strategy.scenario.j_grid(strategy.j_grid_points or 81)
    lows, highs = [], []
    for _, x, j in strategy.pieces(j_grid):
        if j.size:
            lo, hi = band_fn(x[None, :], j)
            lows.append(np.min(lo))
            highs.append(np.max(hi))
    if not lows:
        return float("nan"), float("nan")
    return float(np.min(lows)), float(np.max(highs))


def hours_to_leave(V_low_V: float, V_set_V: float, band_pct: float, rate_V_h: float, max_h):
    """Hours (from the reference age) until the lowest edge leaves the band, capped at max_h."""
    headroom = V_low_V - V_set_V * (1.0 - band_pct / 100.0)
    if not np.isfinite(headroom) or headroom <= 0:
        return 0.0
    if rate_V_h <= 0:
        return float(max_h)
    return float(min(headroom / rate_V_h, max_h))


def lifetime_rows(
    strategies: list[Strategy],
    band_fn,
    nominal: VoltageFn,
    rates: tuple[float, float, float],
    max_h: float,
) -> list[dict]:
    """One row per strategy: edges (V), hours to leave the band at the rate and its interval.

    ``band_fn(X, j) -> (V_lo, V_hi)`` is the prediction band; ``lifetime_nominal_h`` is
    when the nominal model's curve (the expected voltage) leaves the band.
    """
    rate, low, high = rates
    rows = []
    for s in strategies:
        sc = s.scenario
        V_lo, V_hi = strategy_edges(s, band_fn)
        V_nom_lo, _ = strategy_edges(s, lambda X, j: (nominal(X, j), nominal(X, j)))
        rows.append(
            {
                "strategy": s.kind,
                "algorithm": s.algorithm,
                "status": s.status,
                "within_band": bool(s.within_band),
                "V_low_V": V_lo,
                "V_high_V": V_hi,
                "rate_V_h": rate,
                "lifetime_h": hours_to_leave(V_lo, sc.V_set_V, sc.band_pct, rate, max_h),
                # the faster rate gives the shorter life
                "lifetime_low_h": hours_to_leave(V_lo, sc.V_set_V, sc.band_pct, high, max_h),
                "lifetime_high_h": hours_to_leave(V_lo, sc.V_set_V, sc.band_pct, low, max_h),
                "V_low_nominal_V": V_nom_lo,
                "lifetime_nominal_h": hours_to_leave(
                    V_nom_lo, sc.V_set_V, sc.band_pct, rate, max_h
                ),
            }
        )
    return rows


def edge_history(rows: list[dict], max_h: float, n: int = 101) -> pd.DataFrame:
    """Band edges (V) of every strategy against operating hours (from the reference age)."""
    t = np.linspace(0.0, max_h, n)
    frames = [
        pd.DataFrame(
            {
                "label": f"{r['strategy']}_{r['algorithm']}",
                "t_h": t,
                "V_low_V": r["V_low_V"] - r["rate_V_h"] * t,
                "V_high_V": r["V_high_V"] - r["rate_V_h"] * t,
            }
        )
        for r in rows
    ]
    return pd.concat(frames, ignore_index=True)


def shifted(voltage_fn: VoltageFn, dV: float) -> VoltageFn:
    """``voltage_fn`` lowered by ``dV`` (V): the model at a later cell age."""

    def fn(X, j_A_cm2):
        return np.asarray(voltage_fn(X, j_A_cm2), dtype=float) - dV

    fn.__name__ = f"{getattr(voltage_fn, '__name__', 'model')}-{dV:.4g}V"
    return fn
