"""Headline numbers of the strategy stage, one row per scenario, strategy and algorithm."""

from __future__ import annotations

from collections.abc import Iterable, Mapping

import pandas as pd

from dmfcflow.strategy.plant import plant_summary
from dmfcflow.strategy.problems import Scenario
from dmfcflow.strategy.types import Strategy

SUMMARY_COLUMNS: tuple[str, ...] = (
    "scenario",
    "strategy",
    "algorithm",
    "status",
    "n_adjustments",
    "deviation_min_pct",
    "deviation_max_pct",
    "deviation_max_abs_pct",
    "reference_max_abs_pct",
    "gap_rel",
    "reference_n_adjustments",
    "minimal_adjustments",
    "plant_min_pct",
    "plant_max_pct",
    "plant_max_abs_pct",
    "plant_within_band",
    "rms_mismatch_V",
    "infeasible_at_j_A_cm2",
)


def scenario_summary(
    scenario: Scenario,
    strategies: Iterable[Strategy],
    certification: Mapping,
    plant: pd.DataFrame,
) -> pd.DataFrame:
    """Rows for one scenario: strategies (with certification gaps, plant check) and cases."""
    # an empty plant table: no plant configured for the data set (no plant columns)
    plant_rows = (
        plant_summary(plant, scenario.band_pct, scenario.j_max_A_cm2)
        if len(plant)
        else pd.DataFrame(columns=["strategy", "algorithm"])
    ).set_index(["strategy", "algorithm"])
    algos = certification["algorithms"]
    rows = []
    for s in sorted(strategies, key=lambda s: s.sort_key):
        cert = algos.get(s.algorithm, {}).get(s.kind, {})
        row = {
            "scenario": scenario.name,
            "strategy": s.kind,
            "algorithm": s.algorithm,
            "status": s.status,
            "n_adjustments": s.n_adjustments,
            "deviation_min_pct": s.deviation_pct.min,
            "deviation_max_pct": s.deviation_pct.max,
            "deviation_max_abs_pct": s.deviation_pct.max_abs,
            "reference_max_abs_pct": cert.get("reference_max_abs_pct"),
            "gap_rel": cert.get("gap_rel"),
            "reference_n_adjustments": cert.get("reference_n_adjustments"),
            "minimal_adjustments": cert.get("minimal"),
            "infeasible_at_j_A_cm2": s.infeasible_at_j_A_cm2,
        }
        rows.append(_with_plant(row, plant_rows, s.kind, s.algorithm))
    for (strategy, algorithm), _ in plant_rows.iterrows():
        if algorithm == "none":
            row = {"scenario": scenario.name, "strategy": strategy, "algorithm": algorithm}
            row["status"] = "case"
            row["n_adjustments"] = 0
            row["deviation_min_pct"] = plant_rows.loc[(strategy, algorithm), "model_min_pct"]
            row["deviation_max_pct"] = plant_rows.loc[(strategy, algorithm), "model_max_pct"]
            row["deviation_max_abs_pct"] = plant_rows.loc[
                (strategy, algorithm), "model_max_abs_pct"
            ]
            rows.append(_with_plant(row, plant_rows, strategy, algorithm))
    return pd.DataFrame(rows).reindex(columns=list(SUMMARY_COLUMNS))


def _with_plant(row: dict, plant_rows: pd.DataFrame, strategy: str, algorithm: str) -> dict:
    if (strategy, algorithm) in plant_rows.index:
        pr = plant_rows.loc[(strategy, algorithm)]
        for key in (
            "plant_min_pct",
            "plant_max_pct",
            "plant_max_abs_pct",
            "plant_within_band",
            "rms_mismatch_V",
        ):
            row[key] = pr[key]
    return row
