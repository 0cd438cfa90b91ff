"""The margin's price in adjustments (issue 22: "the margin costs k adjustments").

Where no strategy keeps the decision's margin (:class:`dmfcflow.decision.rule.Margin`)
but reach says some schedule could, the question is how many adjustments that takes.
:func:`margin_cost` answers it on the identified model with the engine's one cover
(:func:`dmfcflow.strategy.engine.cover.cover`): the fewest sections, each with one
operating point within the decision bounds, that hold V within the band narrowed by the
margin (:class:`~dmfcflow.strategy.requirements.MarginBandRequirement`) over the
scenario's j grid. The count is the engine's (its grid, polished), so it is a minimum
up to the polish; a schedule solved for it keeps the margin *on the model*, which the
margin's uncertainty part is there to carry to the plant.
"""

from __future__ import annotations

import numpy as np

from dmfcflow.model.quantities import OPERATING_POINT
from dmfcflow.strategy.engine.cover import cover
from dmfcflow.strategy.engine.grid import CandidateGrid
from dmfcflow.strategy.engine.problem import BandProblem
from dmfcflow.strategy.requirements import DecisionBounds, MarginBandRequirement, VoltageFn


def margin_cost(
    voltage_fn: VoltageFn,
    bounds: DecisionBounds,
    V_set_V: float,
    band_pct: float,
    j: np.ndarray,
    low_mV: float,
    high_mV: float,
    grid_points: int,
) -> dict:
    """The fewest adjustments that keep ``low_mV`` / ``high_mV`` (mV) inside the lower /
    upper edge of +-``band_pct`` % around ``V_set_V`` (V) at every j (A/cm2) on
    ``voltage_fn``, with the engine's grid of ``grid_points`` per axis. Keys:
    ``adjustments`` (None where no number does), ``sections`` (list of [j_start, j_end]
    A/cm2) and their operating ``points`` (rounded), ``held_to_A_cm2`` (the highest j
    the cover reaches: j_max when it holds), ``on`` ("the identified model") and ``sentence``."""
    j = np.asarray(j, dtype=float)
    req = MarginBandRequirement(V_set_V, band_pct / 100.0, 1e-3 * low_mV, 1e-3 * high_mV)
    out = {
        "adjustments": None,
        "sections": [],
        "points": [],
        "held_to_A_cm2": None,
        "on": "the identified model",
        "margin_mV": {"lower_edge": round(low_mV, 2), "upper_edge": round(high_mV, 2)},
    }
    if req.empty:
        out["sentence"] = (
            f"the margin ({low_mV:.1f} + {high_mV:.1f} mV) is wider than the band "
            f"(+-{band_pct:g} % of {V_set_V:g} V = {10 * band_pct * V_set_V:.1f} mV each side): "
            "no number of adjustments keeps it"
        )
    else:
        problem = BandProblem(req, voltage_fn, CandidateGrid.build(bounds, grid_points, j))
        cov = cover(problem)
        out["sections"] = [
            [round(float(j[a]), 6), round(float(j[b]), 6)] for _, a, b in cov.sections
        ]
        out["points"] = [
            {name: round(float(v), 4) for name, v in zip(OPERATING_POINT, x, strict=True)}
            for x, _, _ in cov.sections
        ]
        if cov.fail is None and cov.sections:
            k = cov.n_sections - 1
            out["adjustments"] = k
            out["held_to_A_cm2"] = round(float(j[-1]), 6)
            out["sentence"] = (
                f"the margin costs {k} adjustment(s) on the identified model: "
                f"{cov.n_sections} section(s) keep it over the whole range"
            )
        else:
            top = float(j[cov.fail - 1]) if cov.fail else None
            out["held_to_A_cm2"] = None if top is None else round(top, 6)
            out["sentence"] = (
                "no number of adjustments keeps the margin on the identified model "
                + ("even at j_min" if top is None else f"beyond j = {top:.4g} A/cm2")
            )
    return out
