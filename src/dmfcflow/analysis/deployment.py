"""The deployment table of a scenario and the rule that recommends one strategy.

One row per compared strategy (kind, algorithm): status and band claims, the nominal
model's and the prediction band's steady-state deviation, the bench's (plant check), the
robust margin, the price of robustness, the slowest switch, the load-cycle metrics of
every profile and the lifetime under degradation.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from dmfcflow.strategy.plant import holds_band_on_plant
from dmfcflow.strategy.types import Strategy


def _settling(switches: pd.DataFrame, kind: str, algorithm: str) -> tuple[float, str]:
    """Slowest switch settling (s) of a strategy and the variables that move."""
    if switches.empty:
        return 0.0, ""
    col = next(c for c in switches.columns if c.startswith("settling_"))
    own = switches[(switches["strategy"] == kind) & (switches["algorithm"] == algorithm)]
    moving = own[own["moves"].astype(bool)]
    if moving.empty:
        return 0.0, ""
    return float(moving[col].max()), " ".join(sorted(moving["variable"].unique()))


def _plant(plant: pd.DataFrame, s: Strategy) -> tuple[float, float, bool]:
    """Largest |deviation| (%) on the bench (NaN if a point is past its limiting
    current), the largest checked j (A/cm2), and whether the band holds up to j_max."""
    grp = plant[(plant["strategy"] == s.kind) & (plant["algorithm"] == s.algorithm)]
    dev = grp["deviation_plant_pct"].to_numpy(float)
    if dev.size == 0:
        return float("nan"), float("nan"), False
    held = holds_band_on_plant(dev, grp["j_A_cm2"], s.scenario.band_pct, s.scenario.j_max_A_cm2)
    worst = float(np.abs(dev).max()) if np.all(np.isfinite(dev)) else float("nan")
    return worst, float(grp["j_A_cm2"].max()), held


def deployment_table(
    strategies: list[Strategy],
    metrics: pd.DataFrame,
    plant: pd.DataFrame,
    switches: pd.DataFrame,
    lifetime: pd.DataFrame,
    profiles: list[str],
) -> pd.DataFrame:
    """The deployment table (module docstring); one row per strategy."""
    rows = []
    for s in sorted(strategies, key=lambda s: s.sort_key):
        band = s.robustness.get("band_deviation_pct") or {}
        plant_abs, plant_to, plant_held = _plant(plant, s)
        settle, moving = _settling(switches, s.kind, s.algorithm)
        row = {
            "strategy": s.kind,
            "algorithm": s.algorithm,
            "status": s.status,
            "within_band": bool(s.within_band),
            "n_adjustments": s.n_adjustments,
            # an infeasible strategy's deviations are over its sections only
            "covered_to_A_cm2": s.covered_to_j_A_cm2,
            "model_max_abs_pct": s.deviation_pct.max_abs,
            "band_max_abs_pct": band.get("max_abs", float("nan")),
            # how far inside the band the nominal model is held (percentage points)
            "robust_margin_pct": s.scenario.band_pct - s.deviation_pct.max_abs,
            "plant_max_abs_pct": plant_abs,
            # in band on the bench over the whole load range (not only the covered part)
            "plant_checked_to_A_cm2": plant_to,
            "plant_within_band": plant_held,
            "max_switch_settling_s": settle,
            "moving_variables": moving,
        }
        for profile in profiles:
            m = metrics[
                (metrics["strategy"] == s.kind)
                & (metrics["algorithm"] == s.algorithm)
                & (metrics["profile"] == profile)
            ]
            for key in ("time_in_band_frac", "longest_excursion_s", "worst_deviation_pct"):
                row[f"{profile}_{key}"] = float(m[key].iloc[0]) if len(m) else float("nan")
            for key in ("n_switches", "mean_efficiency", "energy_Wh", "methanol_mol"):
                row[f"{profile}_{key}"] = float(m[key].iloc[0]) if len(m) else float("nan")
        life = lifetime[(lifetime["strategy"] == s.kind) & (lifetime["algorithm"] == s.algorithm)]
        for key in ("lifetime_h", "lifetime_low_h", "lifetime_high_h", "lifetime_nominal_h"):
            row[key] = float(life[key].iloc[0]) if len(life) else float("nan")
        rows.append(row)
    return pd.DataFrame(rows)


def _eligible(table: pd.DataFrame, require_plant_within_band: bool) -> tuple[pd.DataFrame, str]:
    """The strategies the selection ranks, and a sentence saying which and why."""
    if not require_plant_within_band:
        return table, "every compared strategy is ranked"
    held = table[table["plant_within_band"].fillna(False).astype(bool)]
    if len(held):
        return held, (
            f"{len(held)} of {len(table)} compared strategies hold their band in the "
            "steady-state bench check over the whole load range; only those are ranked"
        )
    if table["plant_max_abs_pct"].notna().any():
        return table, (
            "no compared strategy holds its band in the steady-state bench check over the "
            "whole load range; all are ranked"
        )
    return table, "no plant check ran for this data set; all compared strategies are ranked"


def select_strategy(
    table: pd.DataFrame,
    profile: str,
    metric: str,
    goal: str,
    require_plant_within_band: bool = True,
) -> dict:
    """The recommended strategy: best ``metric`` on ``profile`` (ties: fewer switches,
    then the longer lifetime) among the strategies that hold their band in the
    steady-state bench check (all, where none does or with the requirement off), with
    the reason in words."""
    col = f"{profile}_{metric}"
    if col not in table.columns:
        raise ValueError(f"deployment.selection: no metric {metric!r} for profile {profile!r}")
    candidates, eligibility = _eligible(table, require_plant_within_band)
    sign = -1.0 if goal == "max" else 1.0
    ranked = candidates.assign(
        _key=sign * candidates[col],
        _sw=candidates[f"{profile}_n_switches"],
        _life=-candidates["lifetime_h"],
    ).sort_values(["_key", "_sw", "_life"], kind="mergesort")
    best = ranked.iloc[0]
    runner = ranked.iloc[1] if len(ranked) > 1 else None
    reason = (
        f"{eligibility}; {best['strategy']}_{best['algorithm']} has the {goal} {metric} on "
        f"profile {profile} ({best[col]:.4g}"
        + (
            f" against {runner[col]:.4g} of the next, {runner['strategy']}_{runner['algorithm']}"
            if runner is not None
            else ""
        )
        + f"); steady-state bench deviation {best['plant_max_abs_pct']:.2f} %, "
        f"{int(best['n_adjustments'])} adjustment(s), slowest switch settles in "
        f"{best['max_switch_settling_s']:.0f} s; it leaves its band after "
        f"{best['lifetime_h']:.2g} h of degradation at the confidence "
        f"({best['lifetime_nominal_h']:.0f} h on the nominal model)"
    )
    return {
        "recommended": {"strategy": best["strategy"], "algorithm": best["algorithm"]},
        "rule": {
            "profile": profile,
            "metric": metric,
            "goal": goal,
            "require_plant_within_band": require_plant_within_band,
        },
        "value": float(best[col]),
        "reason": reason,
        "ranking": [
            {"strategy": r["strategy"], "algorithm": r["algorithm"], metric: float(r[col])}
            for _, r in ranked.iterrows()
        ],
    }


def simulated_settling(switches: pd.DataFrame) -> dict:
    """Per strategy: median and largest simulated switch settling and return to band (s)."""
    out = {}
    for (kind, algorithm), grp in switches.groupby(["strategy", "algorithm"], sort=True):
        entry = {"n_switches": int(len(grp))}
        for col in ("settling_s", "back_in_band_s"):
            v = grp[col].dropna()
            entry[f"median_{col}"] = float(v.median()) if len(v) else None
            entry[f"max_{col}"] = float(v.max()) if len(v) else None
        out[f"{kind}_{algorithm}"] = entry
    return out
