"""The decision job of one scenario (rule ``decision``): the deployment table and the
decision card from the stage artifacts (paths; the layouts are in
docs/output_contract.md). Every optional input is None or "" when its stage did not
run, and the card says so.
"""

from __future__ import annotations

import json
from collections.abc import Mapping, Sequence
from pathlib import Path

import pandas as pd

from dmfcflow.analysis.deployment import deployment_table, simulated_settling, steady_from_curves
from dmfcflow.data.readers import read_csv
from dmfcflow.decision.card import decision_card
from dmfcflow.decision.margin_cost import margin_cost
from dmfcflow.decision.reach import read_reach
from dmfcflow.decision.rule import Rule, margin_from
from dmfcflow.paper import paper
from dmfcflow.strategy.deployment_job import FEEDBACK_LABEL
from dmfcflow.strategy.io import load_coefficients
from dmfcflow.strategy.problems import Scenario, model_voltage_fn
from dmfcflow.strategy.requirements import DecisionBounds
from dmfcflow.strategy.types import Strategy
from dmfcflow.workflow_support import write_csv, write_json


def _json(path) -> dict | None:
    return json.loads(Path(path).read_text()) if path else None


def _csv(path) -> pd.DataFrame:
    """A stage table; empty when the path is "" or the file has no rows (a scenario in
    which nothing switched writes only a header)."""
    if not path:
        return pd.DataFrame()
    try:
        return read_csv(path)
    except pd.errors.EmptyDataError:  # a file of a version that wrote no header
        return pd.DataFrame()


def _concat(paths: Sequence[str]) -> pd.DataFrame:
    frames = [f for f in (_csv(p) for p in paths) if len(f.columns)]
    return pd.concat(frames, ignore_index=True) if frames else pd.DataFrame()


def write_decision(
    name: str,
    scenario: Mapping,
    *,
    strategies: Sequence[str],
    schedules: Mapping[str, str],
    metrics: Sequence[str],
    switches: str,
    simulated: Sequence[str],
    steady: str,
    plant: str,
    feedback_schedule: str | None,
    feedback_check: str | None,
    lifetime: str | None,
    degradation: str | None,
    band: str | Mapping | None,
    reach: str | None,
    profiles: Sequence[str],
    residuals: str | None = None,
    confidence: float = 0.95,
    names: Mapping[str, Sequence[str | None]] | None = None,
    model: Mapping | None = None,
    profile: str,
    selection: Mapping,
    decision: Mapping,
    skipped: Sequence[str],
    outputs: Mapping[str, str],
) -> dict:
    """Write ``outputs["table"]`` (deployment.csv) and ``outputs["decision"]`` (the card).

    ``band``: the band facts (band.json's document, or its path; None: absent);
    ``schedules``: label -> schedule file; ``steady``: the plant check (``plant`` "bench")
    or the strategy curves (``plant`` "model-based"); ``decision``: config ``decision``
    (replan_interval_h, transient_limit_pct, uncertainty_mV); ``residuals`` the fit's
    residuals (the cross-validation fallback of the uncertainty, at ``confidence``);
    ``names`` label -> (strategy file, schedule file) as the card names them (the paths
    under config results_dir, without a module prefix; default the input paths);
    ``model``: ``coefficients`` (path), ``bounds`` (config bounds), ``j_grid_points`` and
    ``grid_points`` of the engine, for the margin's price in adjustments on the model
    (None: not computed, and the card says so)."""

    sc = Scenario.from_mapping(name, scenario)
    results = [Strategy.from_json(f) for f in strategies]
    steady_frame = _csv(steady)
    if plant == "model-based" and len(steady_frame):
        steady_frame = steady_from_curves(steady_frame, sc.V_set_V)
    fb_doc = _json(feedback_schedule)
    fb_check = _csv(feedback_check)
    if len(fb_check):
        steady_frame = pd.concat([steady_frame, fb_check], ignore_index=True)
    band_doc = band if isinstance(band, Mapping) else _json(band)
    margin = margin_from(
        _json(degradation),
        float(decision["replan_interval_h"]),
        decision.get("uncertainty_mV"),
        name,
        band_doc,
        _csv(residuals) if residuals else None,
        confidence,
    )
    table = deployment_table(
        results,
        _concat(metrics),
        steady_frame,
        _csv(switches),
        _csv(lifetime),
        list(profiles),
        sc,
        plant,
        margin.rate_mV_h,
        fb_doc if fb_doc and "controller" in fb_doc else None,
    )
    write_csv(table, outputs["table"])
    rule = Rule(
        profile,
        selection["metric"],
        selection["goal"],
        float(decision["transient_limit_pct"]),
        margin,
    )
    files = {label: (None, path) for label, path in schedules.items()}
    if fb_doc and "controller" in fb_doc:
        files[FEEDBACK_LABEL] = (None, str(feedback_schedule))
    for f in strategies:
        label = Path(f).stem
        files[label] = (str(f), files.get(label, (None, None))[1])
    if names:  # the files as the config names them (a host workflow's prefix left out)
        files.update({label: tuple(pair) for label, pair in names.items()})
    notes = list(skipped)
    cost = None
    if model is None:
        notes.append(
            "margin cost: no model given, the margin's price in adjustments is not computed"
        )
    else:
        cost = margin_cost(
            model_voltage_fn(load_coefficients(model["coefficients"])),
            DecisionBounds.from_mapping(model["bounds"]),
            sc.V_set_V,
            sc.band_pct,
            sc.j_grid(int(model["j_grid_points"])),
            margin.low_mV,
            margin.high_mV,
            int(model["grid_points"]),
        )
    if fb_doc and "skipped" in fb_doc:
        notes.append(f"feedback baseline: {fb_doc['skipped']}")
    card = decision_card(
        sc,
        table,
        rule,
        list(profiles),
        plant,
        files,
        reach=read_reach(reach) if reach else None,
        band=band_doc,
        skipped=notes,
        cost=cost,
    )
    claim = paper()["response"]
    card["paper_response"] = {
        "where": claim["where"],
        "paper_max_response_time_s": claim["max_response_time_s"],
        "note": "the paper's '< 5 s' was measured for flow steps only (Sec. 4.3, Fig. 10)",
        "analytic_switch_settling_s": {
            f"{r.strategy}_{r.algorithm}": round(float(r.slowest_switch_s), 1)
            for r in table.itertuples()
        },
        "simulated_switch_settling_s": simulated_settling(_concat(simulated))
        if len(_concat(simulated))
        else {},
    }
    write_json(card, outputs["decision"])
    return card
