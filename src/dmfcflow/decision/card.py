"""The decision card of a scenario (``results/decision/{scenario}.json``, SPEC section 9):
which schedule file to load and why, or ``recommended: null`` with the one cause and the
nearest requirement the cell can hold.

:func:`decision_card` assembles it from the deployment table
(:func:`dmfcflow.analysis.deployment.deployment_table`) and the rule
(:mod:`dmfcflow.decision.rule`); :func:`card_markdown` is how the scenario report opens,
:func:`card_line` the campaign report's line per scenario.
"""

from __future__ import annotations

import html
import math
from collections.abc import Mapping

import pandas as pd

from dmfcflow.decision.reach import nearest_feasible, reach_sentence
from dmfcflow.decision.rule import Rule, closest, qualify, rank, verdict_cause
from dmfcflow.report.tables import pretty_text

#: Keys every decision card has (workflow/schemas/summary.schema.yaml, `decision`).
CARD_KEYS: tuple[str, ...] = (
    "scenario",
    "requirement",
    "plant",
    "recommended",
    "reason",
    "verdict",
    "margin_mV",
    "margin_h",
    "slowest_switch",
    "worst_transient",
    "runner_up",
    "nearest_feasible",
    "band",
    "reach",
    "skipped",
    "rule",
    "candidates",
)
PLANT_NOTES = {
    "bench": "the virtual bench (the data set's plant)",
    "model-based": "no plant for this data set: the identified model with the configured "
    "actuators is the plant (model-based)",
}


def _num(value, digits: int = 4):
    """A finite number rounded to ``digits`` significant digits, else None."""
    if value is None:
        return None
    try:
        v = float(value)
    except (TypeError, ValueError):
        return None
    if not math.isfinite(v):
        return None
    return float(f"{v:.{digits}g}")


def _label(r) -> str:
    return f"{r['strategy']}_{r['algorithm']}"


def _transients(r, profiles, regular: pd.DataFrame) -> dict:
    """Worst transient per profile of row ``r`` beside the regular strategy's, and why
    it is worse where it is (the moment's load, section and the variables still moving)."""
    out = {}
    for p in profiles:
        worst = r.get(f"{p}_worst_deviation_pct")
        reg = regular[f"{p}_worst_deviation_pct"].abs() if len(regular) else pd.Series(dtype=float)
        reg_worst = float(reg.min()) if reg.notna().any() else None
        entry = {
            "worst_deviation_pct": _num(worst),
            "longest_excursion_s": _num(r.get(f"{p}_longest_excursion_s")),
            "time_in_band_frac": _num(r.get(f"{p}_time_in_band_frac")),
            "n_switches": _num(r.get(f"{p}_n_switches")),
            "steady_state_max_abs_pct": _num(r.get("plant_max_abs_pct")),
            "regular_worst_abs_pct": _num(reg_worst),
        }
        no_worse = (
            None
            if reg_worst is None or worst is None or pd.isna(worst)
            else bool(abs(float(worst)) <= reg_worst + 1e-9)
        )
        entry["no_worse_than_regular"] = no_worse
        if no_worse is False:
            lag = str(r.get(f"{p}_worst_lagging") or "").split()
            t, j = r.get(f"{p}_worst_t_s"), r.get(f"{p}_worst_j_A_cm2")
            sec, since = r.get(f"{p}_worst_section"), r.get(f"{p}_worst_since_switch_s")
            where = f"t = {t:.0f} s, j = {j:.4g} A/cm2, section {int(sec)}"
            if not pd.isna(since):
                where += f", {since:.0f} s after a switch"
            entry["why"] = (
                f"worse than the regular strategy's {reg_worst:.1f} %: at the worst moment "
                f"({where}) "
                + (
                    f"{', '.join(lag)} had not reached {'its' if len(lag) == 1 else 'their'} "
                    "set-point yet: the load moved faster than the actuators (sequencing cannot "
                    "anticipate a load step; the regular strategy never switches)"
                    if lag
                    else "every set-point had arrived: the section itself is off the band at that "
                    "load (the minimum dwell held the controller there)"
                )
            )
        out[p] = entry
    return out


def _compared(best, other, rule: Rule) -> str:
    """The runner-up's value of the ranking metric against the recommendation's."""
    metric = f"{rule.profile}_{rule.metric}"
    b, o = best.get(metric), other.get(metric)
    if pd.isna(b) or pd.isna(o):
        return f"no {rule.metric} on {rule.profile}"
    return f"{rule.metric} on {rule.profile} {o:.4g} against the recommendation's {b:.4g}"


def _gives_up(best, other, rule: Rule, profiles) -> str:
    """What choosing ``best`` over ``other`` gives up (where ``other`` is better)."""
    parts = []
    if other["margin_mV"] > best["margin_mV"] + 0.05:
        parts.append(
            f"{other['margin_mV'] - best['margin_mV']:.1f} mV more margin "
            f"({other['margin_mV']:.1f} against {best['margin_mV']:.1f} mV)"
        )
    for p in profiles:
        w_b, w_o = abs(best[f"{p}_worst_deviation_pct"]), abs(other[f"{p}_worst_deviation_pct"])
        if w_o + 0.1 < w_b:  # by more than the 0.1 % the card prints
            parts.append(f"a smaller worst transient on {p} ({w_o:.1f} against {w_b:.1f} %)")
    if other["n_adjustments"] < best["n_adjustments"]:
        parts.append(
            f"fewer adjustments ({other['n_adjustments']} against {best['n_adjustments']})"
        )
    if other["slowest_switch_s"] + 0.5 < best["slowest_switch_s"]:
        parts.append(
            f"a faster slowest switch ({other['slowest_switch_s']:.0f} against "
            f"{best['slowest_switch_s']:.0f} s)"
        )
    return (
        "; ".join(parts) if parts else "nothing: the runner-up is better in nothing measured here"
    )


def _candidate(r, rule: Rule, profiles) -> dict:
    return {
        "label": _label(r),
        "qualifies": bool(r["qualifies"]),
        "why_not": r["why_not"] or None,
        "status": r["status"],
        "n_adjustments": int(r["n_adjustments"]),
        "steady_state_max_abs_pct": _num(r["plant_max_abs_pct"]),
        "margin_mV": _num(r["margin_mV"]),
        "margin_h": _num(r["margin_h"]),
        "headroom_low_mV": _num(r["headroom_low_mV"]),
        "headroom_high_mV": _num(r["headroom_high_mV"]),
        "slowest_switch_s": _num(r["slowest_switch_s"]),
        "worst_deviation_pct": {p: _num(r[f"{p}_worst_deviation_pct"]) for p in profiles},
        "time_in_band_frac": {p: _num(r[f"{p}_time_in_band_frac"]) for p in profiles},
        # the value the rule ranks by (its metric on the scenario's profile)
        "ranked_by": {"metric": rule.metric, "profile": rule.profile},
        "ranked_value": _num(r.get(f"{rule.profile}_{rule.metric}")),
    }


def _band_facts(band: Mapping | None, scenario: str) -> dict:
    """The band facts of ``band.json`` (common_interfaces item 4) for ``scenario``: the
    run's label, modes and fallback, the identification verdict, and this scenario's
    measured coverage on the plant (null without one)."""
    if band is None:
        return {
            "available": False,
            "note": "results/fit/band.json absent: the band's label, coverage and the "
            "identification verdict of the uncertainty work are not part of this decision",
        }
    keys = ("label", "mode_requested", "mode_used", "fallback_reason", "confidence")
    own = (band.get("scenarios") or {}).get(scenario) or {}
    cov = (band.get("coverage") or {}).get(scenario)
    cov_keys = ("coverage", "mean_half_width_mV", "true_error_quantile_mV", "verified")
    return {
        "available": True,
        **{k: band.get(k) for k in keys},
        # a scenario with its own margin_pct, or a fallback of its own, says so here
        "scenario_mode_used": own.get("mode_used"),
        "identification_ok": band.get("identification_ok"),
        "coverage": {k: cov.get(k) for k in cov_keys} if isinstance(cov, Mapping) else None,
        "warnings": band.get("warnings", []),
    }


def decision_card(
    scenario,
    table: pd.DataFrame,
    rule: Rule,
    profiles: list[str],
    plant: str,
    files: Mapping[str, tuple[str, str]],
    reach: pd.DataFrame | None = None,
    band: Mapping | None = None,
    skipped: list[str] | None = None,
    cost: Mapping | None = None,
) -> dict:
    """The decision card (module docstring). ``files``: label -> (strategy file,
    schedule file) of every candidate; ``reach`` the reach table (None: not computed);
    ``band`` the band facts (None: absent); ``skipped``: sentences of what did not run;
    ``cost`` the margin's price in adjustments on the model
    (:func:`dmfcflow.decision.margin_cost.margin_cost`; None: not computed)."""
    checked = qualify(table, rule) if len(table) else table.assign(qualifies=[], why_not=[])
    ranked = rank(checked, rule) if len(checked) else checked
    margin = rule.margin
    req = {
        "V_set_V": scenario.V_set_V,
        "band_pct": scenario.band_pct,
        "j_min_A_cm2": scenario.j_min_A_cm2,
        "j_max_A_cm2": scenario.j_max_A_cm2,
        "profile": rule.profile,
    }
    skipped = list(skipped or [])
    reach_text = None
    if reach is None:
        reach_info = {
            "available": False,
            "sentence": "results/reach/{scenario}.csv not available: no reach verdict",
        }
        skipped.append(
            "reach: no reach table for this scenario (results/reach/); causes are named from "
            "the strategies only"
        )
    else:
        reach_text = reach_sentence(
            reach, scenario.V_set_V, scenario.band_pct, 1e-3 * margin.low_mV, 1e-3 * margin.high_mV
        )
        nominal_text = reach_sentence(reach, scenario.V_set_V, scenario.band_pct)
        reach_info = {
            "available": True,
            "holds_with_margin": reach_text is None,
            "holds_nominally": nominal_text is None,
            "sentence": reach_text
            or "some schedule can hold the band with the margin at every j of the range",
        }
    regular = checked[checked["strategy"] == "regular"] if len(checked) else checked
    card = {
        "scenario": scenario.name,
        "requirement": req,
        "plant": plant,
        "plant_note": PLANT_NOTES.get(plant, plant),
        "rule": rule.to_json(),
        "band": _band_facts(band, scenario.name),
        "reach": reach_info,
        "candidates": [_candidate(r, rule, profiles) for _, r in checked.iterrows()],
    }
    # an unidentified model checked on itself (plant model-based) proves nothing: the
    # verdict is identification, whatever the model-based check says
    unproven = plant == "model-based" and (band or {}).get("identification_ok") is False
    if len(ranked) and not unproven:
        best = ranked.iloc[0]
        label = _label(best)
        strategy_file, schedule_file = files.get(label, (None, None))
        card["recommended"] = {
            "strategy": best["strategy"],
            "algorithm": best["algorithm"],
            "label": label,
            "strategy_file": strategy_file,
            "schedule_file": schedule_file,
        }
        others = len(checked) - len(ranked)
        metric_value = best.get(f"{rule.profile}_{rule.metric}")
        card["reason"] = (
            f"{len(ranked)} of {len(checked)} strategies qualify ({rule.to_json()['statement']}); "
            f"{label} has the {rule.goal} {rule.metric} on {rule.profile} ({metric_value:.4g}), "
            f"keeps {best['margin_mV']:.1f} mV to the nearer band edge on the {plant} "
            f"(steady state within {best['plant_max_abs_pct']:.1f} % of V_set) and needs "
            f"{int(best['n_adjustments'])} adjustment(s)"
            + (f"; {others} do not qualify (candidates)" if others else "")
        )
        card["verdict"] = {"feasible": True, "cause": None, "sentence": card["reason"]}
        subject = best
        runner = ranked.iloc[1] if len(ranked) > 1 else None
        card["runner_up"] = (
            None
            if runner is None
            else {
                "label": _label(runner),
                "compared": _compared(best, runner, rule),
                "gives_up": _gives_up(best, runner, rule, profiles),
            }
        )
        card["nearest_feasible"] = None
        card["closest"] = None
    else:
        cause, sentence = verdict_cause(checked, rule, reach_text, band, reach is not None, cost)
        near = closest(checked)
        card["recommended"] = None
        card["verdict"] = {"feasible": False, "cause": cause, "sentence": sentence}
        card["reason"] = f"no strategy qualifies ({cause}): {sentence}"
        card["runner_up"] = None
        card["closest"] = (
            None if near is None else {"label": _label(near), "why_not": near["why_not"]}
        )
        subject = near
        suggestions = []
        if reach is not None:
            suggestions = nearest_feasible(
                reach,
                scenario.V_set_V,
                scenario.band_pct,
                1e-3 * margin.low_mV,
                1e-3 * margin.high_mV,
            )
        suggestions += _rule_suggestions(checked, rule, scenario)
        card["nearest_feasible"] = suggestions
    card["margin_mV"] = None if subject is None else _num(subject["margin_mV"])
    card["margin_h"] = None if subject is None else _num(subject["margin_h"])
    card["replan_by_h"] = (
        None
        if subject is None or margin.rate_mV_h is None or pd.isna(subject["headroom_low_mV"])
        else _num(max(subject["headroom_low_mV"] - margin.uncertainty_mV, 0.0) / margin.rate_mV_h)
    )
    card["steady_state_max_abs_pct"] = (
        None if subject is None else _num(subject["plant_max_abs_pct"])
    )
    card["slowest_switch"] = (
        None
        if subject is None or not subject["slowest_switch_variable"]
        else {
            "variable": subject["slowest_switch_variable"],
            "settling_s": _num(subject["slowest_switch_s"]),
            "plan": subject["switch_plan"],
        }
    )
    card["worst_transient"] = {} if subject is None else _transients(subject, profiles, regular)
    card["about"] = (
        None
        if subject is None
        else ("recommended" if card["recommended"] else "closest") + f": {_label(subject)}"
    )
    card["price_of_margin"] = _price_of_margin(checked, subject)
    card["margin_cost"] = None if cost is None else dict(cost)
    card["feedback_baseline"] = _feedback(checked, rule, profiles)
    card["skipped"] = skipped
    return card


def _rule_suggestions(checked: pd.DataFrame, rule: Rule, scenario) -> list[dict]:
    """What the rule itself would need for the closest strategy to qualify: a wider
    transient limit, or a smaller margin (shorter re-plan interval)."""
    out = []
    near = closest(checked)
    if near is None or not (near["covers"] and near["holds_band"]):
        return out
    if near["keeps_margin"] and not near["within_transient_limit"]:
        w = abs(near[f"{rule.profile}_worst_deviation_pct"])
        limit = math.ceil(w)
        out.append(
            {
                "requirement": "decision.transient_limit_pct",
                "value": float(limit),
                "unit": "%",
                "sentence": f"a transient limit of +-{limit:g} % admits {_label(near)}",
            }
        )
    if not near["keeps_margin"]:
        # the band around V_set at which the closest strategy, as solved, keeps the margin:
        # each edge moves out by V_set x (the band's increase)
        short_mV = max(
            rule.margin.low_mV - near["headroom_low_mV"],
            rule.margin.high_mV - near["headroom_high_mV"],
        )
        band = math.ceil(10 * (scenario.band_pct + 0.1 * short_mV / scenario.V_set_V)) / 10
        if math.isfinite(band) and scenario.band_pct < band < 100:
            out.append(
                {
                    "requirement": "band_pct",
                    "value": band,
                    "unit": "%",
                    "sentence": f"+-{band:g} % around {scenario.V_set_V:g} V admits "
                    f"{_label(near)} as solved (it is {short_mV:.1f} mV short of the margin)",
                }
            )
    if not near["keeps_margin"] and rule.margin.rate_mV_h:
        room = near["headroom_low_mV"] - rule.margin.uncertainty_mV
        high_ok = near["headroom_high_mV"] >= rule.margin.high_mV
        if room > 0 and high_ok:
            hours = math.floor(10 * room / rule.margin.rate_mV_h) / 10
            out.append(
                {
                    "requirement": "decision.replan_interval_h",
                    "value": hours,
                    "unit": "h",
                    "sentence": f"re-planning every {hours:g} h admits {_label(near)}",
                }
            )
    return out


def _price_of_margin(checked: pd.DataFrame, subject) -> str | None:
    """The adjustments the margin costs: the subject (a robust kind, or the feedback
    baseline on its feed-forward schedule) against the paper's nominal kind."""
    if subject is None:
        return None
    kind = subject["strategy"]
    if kind == "feedback":  # the formulation of the schedule the PI trims around
        kind = str(subject.get("feedforward") or "").rsplit("_", 1)[0]
    if kind not in ("adaptive", "regular"):
        return None
    nominal = checked[(checked["strategy"] == "adaptive_nominal") & (checked["status"] == "ok")]
    if nominal.empty or subject["status"] != "ok":
        return None
    n_nom = int(nominal["n_adjustments"].min())
    k = int(subject["n_adjustments"]) - n_nom
    return (
        f"the margin costs {k} adjustment(s): {int(subject['n_adjustments'])} against {n_nom} of "
        "the paper's nominal formulation (adaptive_nominal)"
        if k > 0
        else f"the margin costs no adjustment ({n_nom} nominally)"
    )


def _feedback(checked: pd.DataFrame, rule: Rule, profiles) -> dict | None:
    rows = checked[checked["strategy"] == "feedback"]
    if rows.empty:
        return None
    r = rows.iloc[0]
    return _candidate(r, rule, profiles)


# --- text -------------------------------------------------------------------------------


def _e(text) -> str:
    """Text of the card for Markdown: units and signs for reading (±, A/cm², minus),
    HTML-escaped."""

    return html.escape(pretty_text(str(text)), quote=False)


def card_line(card: Mapping) -> str:
    """One line (Markdown) per scenario for the campaign report."""
    name = _e(card["scenario"])
    rec = card.get("recommended")
    if rec:
        extra = []
        if card.get("margin_mV") is not None:
            extra.append(f"margin {card['margin_mV']:.1f} mV")
        if card.get("margin_h") is not None:
            extra.append(f"{card['margin_h']:.0f} h of degradation")
        return f"**{name}**: load `{_e(rec['label'])}` ({', '.join(extra)}; {_e(card['plant'])})"
    v = card["verdict"]
    near = card.get("nearest_feasible") or []
    tail = f"; nearest: {_e(near[0]['sentence'])}" if near else ""
    return f"**{name}**: no recommendation ({_e(v['cause'])}: {_e(v['sentence'])}){tail}"


def _fmt(value, unit="", digits=1) -> str:
    if value is None:
        return "—"
    return f"{value:.{digits}f}{(' ' + unit) if unit else ''}"


def card_markdown(card: Mapping) -> str:
    """The decision card as the scenario report's opening (Markdown)."""
    req = card["requirement"]
    rec = card.get("recommended")
    lines = [
        f"**Requirement**: V<sub>set</sub> = {req['V_set_V']:g} V ± {req['band_pct']:g} % over "
        f"j = {req['j_min_A_cm2']:g} – {req['j_max_A_cm2']:g} A/cm², load profile "
        f"`{_e(req['profile'])}`; plant: {_e(card.get('plant_note', card['plant']))}.",
        "",
    ]
    if rec:
        lines += [
            f"**Load this schedule**: `{_e(rec['schedule_file'])}` "
            f"(strategy `{_e(rec['label'])}`, file `{_e(rec['strategy_file'])}`).",
            "",
            f"- **why**: {_e(card['reason'])}",
        ]
    else:
        v = card["verdict"]
        lines += [
            f"**No schedule qualifies** — cause: **{_e(v['cause'])}**. {_e(v['sentence'])}.",
            "",
        ]
        for s in card.get("nearest_feasible") or []:
            lines.append(f"- **nearest feasible**: {_e(s['sentence'])}")
        if card.get("closest"):
            c = card["closest"]
            lines.append(f"- **closest**: `{_e(c['label'])}` — {_e(c['why_not'])}")
    req_m = card["rule"]["margin"]
    lines.append(
        f"- **margin**: {_fmt(card.get('margin_mV'), 'mV')} to the nearer band edge on the plant, "
        f"{_fmt(card.get('margin_h'), 'h', 0)} of degradation until the lowest voltage reaches "
        f"the lower edge (re-plan within {_fmt(card.get('replan_by_h'), 'h', 0)}); required "
        f"{req_m['lower_edge_mV']:.1f} mV at the lower edge (drift {req_m['drift_mV']:.1f} mV + "
        f"uncertainty {req_m['uncertainty_mV']:.1f} mV: {_e(req_m['uncertainty_source'])})"
    )
    sw = card.get("slowest_switch")
    if sw:
        lines.append(
            f"- **slowest switch**: {_e(sw['variable'])} settles in {sw['settling_s']:.0f} s "
            f"({_e(sw['plan'])})"
        )
    for profile, w in (card.get("worst_transient") or {}).items():
        text = (
            f"- **worst transient on `{_e(profile)}`**: {_fmt(w['worst_deviation_pct'], '%')} "
            f"(steady state {_fmt(w['steady_state_max_abs_pct'], '%')}; regular "
            f"{_fmt(w['regular_worst_abs_pct'], '%')}), time in band "
            f"{_fmt(w['time_in_band_frac'], '', 3)}"
        )
        if w.get("why"):
            text += f" — {_e(w['why'])}"
        lines.append(text)
    if card.get("runner_up"):
        r = card["runner_up"]
        lines.append(
            f"- **runner-up**: `{_e(r['label'])}` ({_e(r['compared'])}); choosing the "
            f"recommendation gives up {_e(r['gives_up'])}"
        )
    if card.get("price_of_margin"):
        lines.append(f"- **price of the margin**: {_e(card['price_of_margin'])}")
    if card.get("margin_cost"):
        c = card["margin_cost"]
        spans = ", ".join(f"{a:g}–{b:g}" for a, b in c["sections"])
        lines.append(
            f"- **margin on the model**: {_e(c['sentence'])}"
            + (f" (sections over j = {spans} A/cm²)" if spans else "")
        )
    fb = card.get("feedback_baseline")
    if fb:
        state = "qualifies" if fb["qualifies"] else f"does not qualify ({_e(fb['why_not'])})"
        tib = fb["time_in_band_frac"].get(req["profile"])
        lines.append(
            f"- **feedback baseline** `{_e(fb['label'])}`: {state}; time in band "
            f"{_fmt(tib, '', 3)}, worst {_fmt(fb['worst_deviation_pct'].get(req['profile']), '%')} "
            f"on `{_e(req['profile'])}`"
        )
    band = card.get("band") or {}
    cov = band.get("coverage") or {}
    coverage = (
        f"; coverage on the plant {_fmt(cov.get('coverage'), '', 3)}, mean half-width "
        f"{_fmt(cov.get('mean_half_width_mV'), 'mV')}"
        if cov.get("coverage") is not None
        else ""
    )
    lines.append(
        f"- **band**: {_e(band.get('label'))} ({_e(band.get('mode_used'))}"
        + (f"; fallback: {_e(band['fallback_reason'])}" if band.get("fallback_reason") else "")
        + coverage
        + ")"
        if band.get("available")
        else f"- **band**: {_e(band.get('note'))}"
    )
    reach = card.get("reach") or {}
    lines.append(f"- **reach**: {_e(reach.get('sentence'))}")
    for s in card.get("skipped") or []:
        lines.append(f"- **skipped**: {_e(s)}")
    return "\n".join(lines)
