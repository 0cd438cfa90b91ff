"""Definitions shared by the two sensitivity views: the error, factor units and plot
labels, and the trend/direction of a voltage along a factor.
"""

from __future__ import annotations

import numpy as np

from dmfcflow.errors import DmfcflowError
from dmfcflow.model.quantities import OPERATING_POINT, label, unit

FACTOR_UNITS: dict[str, str] = {f: unit(f) for f in OPERATING_POINT}
FACTOR_LABELS: dict[str, str] = {f: label(f) for f in OPERATING_POINT}


class SensitivityError(DmfcflowError):
    """Input the sensitivity study cannot use; the message names run/column/key."""


def level_trend(x: np.ndarray, y: np.ndarray) -> float:
    """Least-squares slope of y on x times the span of x (V over the range); NaN if < 2."""
    ok = np.isfinite(x) & np.isfinite(y)
    if ok.sum() < 2:
        return np.nan
    slope = np.polyfit(x[ok], y[ok], 1)[0]
    return float(slope * (x[ok].max() - x[ok].min()))


def trend_direction(trend: float) -> str:
    """``rises``/``falls``/``flat`` by the sign of ``trend`` (``undetermined`` if NaN)."""
    if not np.isfinite(trend):
        return "undetermined"
    return "rises" if trend > 0 else ("falls" if trend < 0 else "flat")
