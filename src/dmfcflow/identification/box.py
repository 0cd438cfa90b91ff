"""How the identified model behaves over the decision box of the optimisation (config
``bounds``): where it is finite, positive and falling with current density.
"""

from __future__ import annotations

import numpy as np

from dmfcflow.model.parameters import ModelParameters
from dmfcflow.model.quantities import OPERATING_POINT
from dmfcflow.model.semi_empirical import voltage_grid


def box_check(
    params: ModelParameters,
    bounds: dict,
    j_A_cm2=(0.02, 0.04, 0.06, 0.08, 0.1),
    n_per_axis: int = 7,
) -> dict:
    """How the model behaves over the decision box (a full grid, ``n_per_axis``^4 points).

    Per j: fraction of the box where the voltage is finite, and where it is finite,
    positive and falls with j (checked between neighbouring grid j down to 0.005 A/cm2).
    """
    axes = [np.linspace(*bounds[name], n_per_axis) for name in OPERATING_POINT]
    X = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 4)
    j_fine = np.linspace(0.005, max(j_A_cm2), 40)
    V = voltage_grid(X, j_fine, params)
    with np.errstate(invalid="ignore"):
        falls = np.diff(V, axis=-1) < 0
    out = {"n_points": int(len(X)), "per_j": []}
    for jj in j_A_cm2:
        Vj = voltage_grid(X, np.array([jj]), params)[:, 0]
        upto = j_fine <= jj + 1e-12
        mono = np.all(falls[:, : max(int(upto.sum()) - 1, 1)], axis=1)
        finite = np.isfinite(Vj)
        out["per_j"].append(
            {
                "j_A_cm2": float(jj),
                "fraction_finite": float(finite.mean()),
                "fraction_finite_positive": float((finite & (Vj > 0)).mean()),
                "fraction_monotone_falling": float((finite & mono).mean()),
                "V_min_V": float(np.nanmin(Vj)) if finite.any() else None,
                "V_max_V": float(np.nanmax(Vj)) if finite.any() else None,
            }
        )
    return out
