"""The paper's qualitative sensitivity findings (Sec. 2.2, Fig. 2) next to the observed
ones of the design data and of the model sweeps.
"""

from __future__ import annotations

import pandas as pd

from dmfcflow.data.design import FACTORS
from dmfcflow.paper import effect_directions

#: The paper's qualitative findings (Sec. 2.2, Fig. 2): voltage falls with C_M, rises
#: with T, F_A and F_M; F_M has the weakest effect (from :mod:`dmfcflow.paper`).
_EFFECTS = effect_directions()
PAPER_DIRECTIONS: dict[str, str] = {f: _EFFECTS["directions"][f] for f in FACTORS}
PAPER_WEAKEST: str = _EFFECTS["weakest"]
PAPER_CITATION: str = _EFFECTS["citation"]


def paper_comparison(
    design_table: pd.DataFrame | None = None, model_summary: pd.DataFrame | None = None
) -> pd.DataFrame:
    """Set the paper's qualitative findings next to the observed ones.

    ``design_table``: ``response_table`` output (source ``design_data``);
    ``model_summary``: ``sweep_summary`` output (source ``model_sweep``). Columns
    ``source, j_A_cm2, factor, paper_direction, observed_direction, direction_agrees,
    paper_weakest, observed_rank, observed_weakest, weakest_agrees, delta_V, trend_V``.
    """
    frames = []
    for source, table, jcol in (
        ("design_data", design_table, "j_ref_A_cm2"),
        ("model_sweep", model_summary, "j_A_cm2"),
    ):
        if table is None or table.empty:
            continue
        for jj, grp in table.groupby(jcol, sort=True):
            max_rank = grp["rank"].max()
            for _, r in grp.iterrows():
                f = r["factor"]
                weakest = bool(pd.notna(r["rank"]) and r["rank"] == max_rank)
                frames.append(
                    {
                        "source": source,
                        "j_A_cm2": float(jj),
                        "factor": f,
                        "paper_direction": PAPER_DIRECTIONS[f],
                        "observed_direction": r["direction"],
                        "direction_agrees": r["direction"] == PAPER_DIRECTIONS[f],
                        "paper_weakest": f == PAPER_WEAKEST,
                        "observed_rank": r["rank"],
                        "observed_weakest": weakest,
                        "weakest_agrees": weakest == (f == PAPER_WEAKEST),
                        "delta_V": r["delta_V"],
                        "trend_V": r["trend_V"],
                    }
                )
    return pd.DataFrame(frames)
