"""The selection rule an engineer would sign, and the cause of a verdict without one.

A strategy **qualifies** when, on the plant (the virtual bench; for data without one the
identified model with the configured actuators, labelled ``model-based``):

1. its schedule covers the whole range [j_min, j_max] (status ``ok``) and its
   steady-state check reaches j_max with every point defined;
2. it holds its band in steady state **with margin**: the lowest steady-state voltage
   keeps at least ``drift + uncertainty`` to the lower band edge (degradation lowers
   the voltage: ``drift`` = the measured degradation rate times the re-plan interval
   ``decision.replan_interval_h``), the highest keeps at least ``uncertainty`` to the
   upper edge (:class:`Margin`, the model uncertainty in mV);
3. its worst deviation on the scenario's own load profile stays within
   ``decision.transient_limit_pct`` (% of V_set).

Among the qualifying strategies the configured metric on the scenario's profile ranks
(``deployment.selection``: ``metric``, ``goal``), ties broken by fewer switches, then
the larger margin. Where none qualifies the verdict is ``recommended: null`` with
**one** cause (:func:`verdict_cause`), checked in this order:

* ``identification``: the uncertainty work says the data do not identify the model
  (``results/fit/band.json``: ``identification_ok: false``);
* ``reach``: the reach table says no schedule can hold the band (narrowed by the
  margin) at some j: "the cell cannot make V_set at j > x";
* ``actuators``: some strategy holds the band with margin in steady state, but none
  within the transient limit on the load profile (the actuators cannot follow);
* ``margin``: the band can be held (reach) but no solved strategy keeps the margin on
  the plant: the margin costs k adjustments (the fewest that keep it on the identified
  model, :func:`dmfcflow.decision.margin_cost.margin_cost`) or a better solve that no
  strategy has.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
import pandas as pd

#: Causes of an infeasible verdict (SPEC section 9), in the order they are checked.
CAUSES: tuple[str, ...] = ("identification", "reach", "actuators", "margin")


@dataclass(frozen=True)
class Margin:
    """What the steady state must keep to the band edges (mV): ``drift_mV`` (degradation
    over the re-plan interval) plus ``uncertainty_mV`` at the lower edge, the
    uncertainty at the upper one. ``rate_mV_h`` None: no degradation rate measured."""

    rate_mV_h: float | None
    replan_interval_h: float
    uncertainty_mV: float
    uncertainty_source: str

    @property
    def drift_mV(self) -> float:
        return 0.0 if self.rate_mV_h is None else self.rate_mV_h * self.replan_interval_h

    @property
    def low_mV(self) -> float:
        return self.drift_mV + self.uncertainty_mV

    @property
    def high_mV(self) -> float:
        return self.uncertainty_mV

    def to_json(self) -> dict:
        return {
            "drift_mV": round(self.drift_mV, 2),
            "uncertainty_mV": round(self.uncertainty_mV, 2),
            "lower_edge_mV": round(self.low_mV, 2),
            "upper_edge_mV": round(self.high_mV, 2),
            "degradation_rate_mV_h": None if self.rate_mV_h is None else round(self.rate_mV_h, 4),
            "replan_interval_h": self.replan_interval_h,
            "uncertainty_source": self.uncertainty_source,
            "drift_source": "no degradation rate measured (no degradation runs): drift 0 mV"
            if self.rate_mV_h is None
            else f"{self.rate_mV_h:.3g} mV/h (results/preprocess/degradation_summary.json) "
            f"x {self.replan_interval_h:g} h (decision.replan_interval_h)",
        }


def band_half_width_mV(band: Mapping | None, scenario: str) -> tuple[float | None, str]:
    """The half-width (mV) of ``scenario``'s band in ``band.json`` and where it comes
    from: the calibrated band's mean half-width in the scenario's window (an out-of-sample
    conformal quantile, docs/uncertainty.md), or the stated margin; (None, "") without a
    band (mode none, a scenario with its own margin_pct, or no band.json)."""
    doc = ((band or {}).get("scenarios") or {}).get(scenario) or {}
    mode, conf = doc.get("mode_used"), doc.get("confidence")
    at = f" at {conf:g}" if isinstance(conf, int | float) else ""
    where = f"(results/fit/band.json, scenario {scenario})"
    cal = doc.get("calibration") or {}
    if mode == "calibrated" and cal.get("mean_half_width_V") is not None:
        value = 1e3 * float(cal["mean_half_width_V"])
        if np.isfinite(value):
            return value, f"the calibrated band's mean half-width{at} in the window {where}"
    if mode == "margin" and doc.get("margin_V") is not None:
        value = 1e3 * float(doc["margin_V"])
        if np.isfinite(value):
            return value, f"the band's stated margin {where}"
    return None, ""


def margin_from(
    degradation: Mapping | None,
    replan_interval_h: float,
    uncertainty_mV: float | None,
    scenario: str,
    band: Mapping | None = None,
    residuals: pd.DataFrame | None = None,
    confidence: float = 0.95,
) -> Margin:
    """The margin of a scenario: the degradation rate (V/h) of the degradation summary;
    the uncertainty in mV from ``decision.uncertainty_mV`` when given, else the model's
    true error quantile on the plant in this scenario's window (``band.json``
    coverage), else the half-width of the scenario's band (``band.json`` scenarios: the
    calibrated band's mean half-width in the window, an out-of-sample error quantile, or
    the stated margin), else the ``confidence`` quantile of the leave-runs-out
    cross-validation residuals of the training runs (``residuals.csv``), else 0."""
    rate = None
    if degradation and degradation.get("degradation_rate_V_h") is not None:
        rate = 1e3 * abs(float(degradation["degradation_rate_V_h"]))
    if uncertainty_mV is not None:
        return Margin(rate, replan_interval_h, float(uncertainty_mV), "decision.uncertainty_mV")
    cov = ((band or {}).get("coverage") or {}).get(scenario) or {}
    q = cov.get("true_error_quantile_mV") if isinstance(cov, Mapping) else None
    if q is not None and np.isfinite(float(q)):
        conf = (band or {}).get("confidence")
        return Margin(
            rate,
            replan_interval_h,
            float(q),
            f"the model's true error quantile on the plant in this scenario's window"
            f"{f' at {conf:g}' if conf is not None else ''} (results/fit/band.json coverage)",
        )
    half, source = band_half_width_mV(band, scenario)
    if half is not None:
        return Margin(rate, replan_interval_h, half, source)
    if residuals is not None and "cv_residual_V" in residuals:
        train = residuals[residuals.get("role", "train") == "train"]
        cv = pd.to_numeric(train["cv_residual_V"], errors="coerce").abs().dropna()
        if len(cv):
            return Margin(
                rate,
                replan_interval_h,
                1e3 * float(np.quantile(cv, confidence)),
                f"the {confidence:g} quantile of |model - measured| in leave-runs-out "
                f"cross-validation over {len(cv)} training points (results/fit/residuals.csv; "
                "no validation runs)",
            )
    return Margin(
        rate,
        replan_interval_h,
        0.0,
        "no estimate of the model uncertainty (no band, no cross-validation residuals): 0 mV",
    )


@dataclass(frozen=True)
class Rule:
    """The configured rule: the profile that decides, the metric and goal, the transient
    limit (% of V_set) and the margin."""

    profile: str
    metric: str
    goal: str
    transient_limit_pct: float
    margin: Margin

    def to_json(self) -> dict:
        return {
            "profile": self.profile,
            "metric": self.metric,
            "goal": self.goal,
            "transient_limit_pct": self.transient_limit_pct,
            "margin": self.margin.to_json(),
            "statement": (
                "a strategy qualifies when it covers [j_min, j_max], holds its band on the "
                f"plant in steady state with {self.margin.low_mV:.1f} mV to the lower edge "
                f"(drift {self.margin.drift_mV:.1f} mV + uncertainty "
                f"{self.margin.uncertainty_mV:.1f} mV) and {self.margin.high_mV:.1f} mV to the "
                f"upper edge, and its worst deviation on profile {self.profile} stays within "
                f"+-{self.transient_limit_pct:g} %; among those the {self.goal} {self.metric} "
                "on that profile wins (ties: fewer switches, then the larger margin)"
            ),
        }


def qualify(table: pd.DataFrame, rule: Rule) -> pd.DataFrame:
    """``table`` (:func:`dmfcflow.analysis.deployment.deployment_table`) with the checks:
    ``covers``, ``holds_band``, ``keeps_margin``, ``within_transient_limit``,
    ``qualifies`` and ``why_not`` (the first failed check in words, "" if it qualifies)."""
    out = table.copy()
    worst = out[f"{rule.profile}_worst_deviation_pct"].abs()
    out["covers"] = (out["status"] == "ok") & out["plant_checked_to_A_cm2"].notna()
    out["covers"] &= out["plant_covers_range"].fillna(False).astype(bool)
    out["holds_band"] = out["plant_within_band"].fillna(False).astype(bool)
    out["keeps_margin"] = (out["headroom_low_mV"] >= rule.margin.low_mV - 1e-9) & (
        out["headroom_high_mV"] >= rule.margin.high_mV - 1e-9
    )
    out["within_transient_limit"] = worst <= rule.transient_limit_pct
    out["qualifies"] = (
        out["covers"] & out["holds_band"] & out["keeps_margin"] & out["within_transient_limit"]
    )

    def why(r) -> str:
        if not r.covers:
            if r.status != "ok":
                end = r.covered_to_A_cm2
                where = (
                    f"its sections end at j = {end:.4g} A/cm2"
                    if end is not None and not pd.isna(end)
                    else "it has no section"
                )
                return f"status {r.status}: {where}"
            return "its steady-state check does not reach j_max with every point defined"
        if not r.holds_band:
            return (
                f"leaves its band on the {r.plant} in steady state ({r.plant_max_abs_pct:.1f} % "
                "of V_set at worst)"
            )
        if not r.keeps_margin:
            return (
                f"keeps {r.headroom_low_mV:.1f} mV to the lower and {r.headroom_high_mV:.1f} mV "
                f"to the upper band edge on the {r.plant}; the margin needs "
                f"{rule.margin.low_mV:.1f} and {rule.margin.high_mV:.1f} mV"
            )
        if not r.within_transient_limit:
            return (
                f"worst deviation {r[f'{rule.profile}_worst_deviation_pct']:+.1f} % on profile "
                f"{rule.profile}, beyond the +-{rule.transient_limit_pct:g} % limit"
            )
        return ""

    out["why_not"] = out.apply(why, axis=1) if len(out) else pd.Series(dtype=str)
    return out


def rank(checked: pd.DataFrame, rule: Rule) -> pd.DataFrame:
    """The qualifying strategies, best first (module docstring)."""
    col = f"{rule.profile}_{rule.metric}"
    q = checked[checked["qualifies"]]
    sign = -1.0 if rule.goal == "max" else 1.0
    return q.assign(
        _key=sign * q[col].fillna(-sign * np.inf),
        _sw=q[f"{rule.profile}_n_switches"],
        _margin=-q["margin_mV"],
    ).sort_values(["_key", "_sw", "_margin", "strategy", "algorithm"], kind="mergesort")


def closest(checked: pd.DataFrame) -> pd.Series | None:
    """The non-qualifying strategy that comes nearest: most checks passed, then the
    largest margin (None when there is no strategy)."""
    if checked.empty:
        return None
    checks = ["covers", "holds_band", "keeps_margin", "within_transient_limit"]
    passed = checked[checks].sum(axis=1)
    order = checked.assign(_p=-passed, _m=-checked["margin_mV"].fillna(-np.inf))
    return order.sort_values(["_p", "_m", "strategy", "algorithm"], kind="mergesort").iloc[0]


def verdict_cause(
    checked: pd.DataFrame,
    rule: Rule,
    reach_text: str | None,
    band: Mapping | None,
    reach_known: bool = True,
    cost: Mapping | None = None,
) -> tuple[str, str]:
    """(cause, sentence) of a verdict without a qualifying strategy (module docstring).

    ``reach_known`` False (no reach table): the sentences do not claim that some
    schedule could hold the band, and say that it is not known. ``cost``: the margin's
    price in adjustments (:func:`~dmfcflow.decision.margin_cost.margin_cost`; None: not
    computed), named by a ``margin`` verdict."""
    if band is not None and band.get("identification_ok") is False:
        notes = "; ".join(band.get("warnings") or [])
        return "identification", "the data do not identify the model" + (
            f" ({notes})" if notes else " (results/fit/band.json: identification_ok false)"
        )
    if reach_text:
        return "reach", reach_text
    held_by_reach = (
        "the band can be held (reach)"
        if reach_known
        else "whether any schedule can hold the band is not known (no reach table)"
    )
    steady = checked[checked["covers"] & checked["holds_band"] & checked["keeps_margin"]]
    if len(steady):
        best = steady.assign(_w=steady[f"{rule.profile}_worst_deviation_pct"].abs()).sort_values(
            ["_w", "strategy", "algorithm"], kind="mergesort"
        )
        r = best.iloc[0]
        return "actuators", (
            f"{len(steady)} strateg{'y holds' if len(steady) == 1 else 'ies hold'} the band "
            f"with margin in steady state, but the actuators cannot follow the load: the best, "
            f"{r.strategy}_{r.algorithm}, reaches "
            f"{r[f'{rule.profile}_worst_deviation_pct']:+.1f} % "
            f"on profile {rule.profile} (limit +-{rule.transient_limit_pct:g} %; slowest switch "
            f"{r.slowest_switch_variable or 'none'} {r.slowest_switch_s:.0f} s)"
        )
    held = checked[checked["covers"] & checked["holds_band"]]
    if len(held):
        r = held.sort_values(["margin_mV"], ascending=False, kind="mergesort").iloc[0]
        cost = f"; {held_by_reach}" if not reach_known else _cost_text(cost, r)
        return "margin", (
            f"no strategy keeps the margin on the {r.plant}: the best, "
            f"{r.strategy}_{r.algorithm}, keeps {r.headroom_low_mV:.1f} mV to the lower and "
            f"{r.headroom_high_mV:.1f} mV to the upper edge where {rule.margin.low_mV:.1f} and "
            f"{rule.margin.high_mV:.1f} mV are needed" + cost
        )
    robust = checked[checked["status"] == "infeasible_at_confidence"]
    nominal = checked[(checked["strategy"] == "adaptive_nominal") & (checked["status"] == "ok")]
    if len(robust) and len(nominal):
        n = int(nominal["n_adjustments"].min())
        return "margin", (
            f"{held_by_reach}; nominally {n} adjustment(s) hold it, but the robust solves "
            "cannot cover the range with the uncertainty (status infeasible_at_confidence)"
            + _cost_text(cost, None)
        )
    return "margin", (
        f"{held_by_reach}; no solved strategy holds it on the plant over the whole range"
        + _cost_text(cost, None)
    )


def _cost_text(cost: Mapping | None, subject) -> str:
    """The margin's price as the tail of a ``margin`` sentence (``subject``: the
    strategy the sentence is about, whose adjustments are set beside it)."""
    if cost is None:
        return "; the margin costs adjustments this solve did not make"
    text = f"; {cost['sentence']}"
    if subject is not None and cost.get("adjustments") is not None:
        text += f" ({subject.strategy}_{subject.algorithm} makes {int(subject.n_adjustments)})"
    return text
