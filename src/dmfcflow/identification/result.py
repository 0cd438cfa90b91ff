"""What the identification stage hands on: errors, stage results, the coefficient table and
the typed result of :func:`dmfcflow.identification.identify`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import pandas as pd

from dmfcflow.errors import DmfcflowError
from dmfcflow.model.parameters import K_NAMES, ModelParameters
from dmfcflow.model.quantities import unit

if TYPE_CHECKING:
    from dmfcflow.identification.varpro import ClosedCircuitResult

#: Unit of every coefficient, from the table of quantities.
UNITS = {name: unit(name) for name in ("V_th_V", *K_NAMES)}


class IdentificationError(DmfcflowError):
    """The data cannot support a stage of the fit (message names stage and data)."""


class ConvergenceError(IdentificationError):
    """No start of the closed-circuit least squares converged to a valid solution."""


@dataclass
class StageResult:
    """One stage: fitted/fixed values, standard errors and goodness of fit."""

    name: str
    values: dict[str, float]
    std_errors: dict[str, float]
    status: dict[str, str]
    rmse: float
    rmse_unit: str
    n_points: int
    info: dict = field(default_factory=dict)
    warnings: list[str] = field(default_factory=list)


@dataclass
class FitResult:
    """The identified parameter set and everything needed to report it."""

    params: ModelParameters
    stages: dict[str, StageResult]
    closed: ClosedCircuitResult
    coefficients: pd.DataFrame
    info: dict
    warnings: list[str]


@dataclass
class IdentificationResult:
    """Result of the whole identification stage (:func:`identify`).

    ``residuals`` holds every compensated point with its model and CV prediction (V) and
    its role (train | validation | held_out); ``summary`` is the fit_summary.json
    content; ``train`` the training points; times in s.
    """

    fit: FitResult
    residuals: pd.DataFrame
    summary: dict
    train: pd.DataFrame
    fit_seconds: float
    total_seconds: float

    @property
    def params(self) -> ModelParameters:
        """The identified parameter set."""
        return self.fit.params

    @property
    def coefficients(self) -> pd.DataFrame:
        """``name, value, std_error, unit, stage, status`` (see :func:`coefficient_table`)."""
        return self.fit.coefficients

    @property
    def validation(self) -> pd.DataFrame:
        """The points of the validation runs (paper Sec. 4.1, Fig. 8)."""
        return self.residuals[self.residuals["role"] == "validation"]


def coefficient_table(params: ModelParameters, stages: dict[str, StageResult]) -> pd.DataFrame:
    """``name, value, std_error, unit, stage, status`` for V_th_V and k1..k24."""
    rows = []
    for name in ("V_th_V", *K_NAMES):
        stage = next(s for s in stages.values() if name in s.values)
        rows.append(
            {
                "name": name,
                "value": params[name],
                "std_error": stage.std_errors.get(name, float("nan")),
                "unit": UNITS[name],
                "stage": stage.name,
                "status": stage.status[name],
            }
        )
    return pd.DataFrame(rows)
