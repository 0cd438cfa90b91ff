"""The three stages of the identification (paper Sec. 2.2, eq. 1), fitted in turn.

Stage 1, resistance (k5-k7): ``ln R = ln(k5 e^k7) + k6 / T`` is linear in 1/T, fitted by
OLS on ``hfr.csv``. Only the product ``k5 e^k7`` is identifiable: k7 is held at the
published value and k5 follows.

Stage 2, open circuit (k1-k4): ``V_oc - V_th = k4 + k1 T + k2 T ln C_M + k3 T ln F_A``,
OLS on the j = 0 points. Only ``V_th + k4`` is identifiable: V_th is held at config
``model.V_th_V``.

Stage 3, closed circuit (k8-k24) with stages 1-2 fixed, by nonlinear least squares on
the compensated I-V curves in the identifiable parametrisation of
:mod:`dmfcflow.identification.varpro`.
"""

from __future__ import annotations

import time

import numpy as np
import pandas as pd

from dmfcflow.identification.result import (
    FitResult,
    IdentificationError,
    StageResult,
    coefficient_table,
)
from dmfcflow.identification.uncertainty import closed_circuit_uncertainty
from dmfcflow.identification.varpro import (
    LINEAR_NAMES,
    NONLINEAR_BOUNDS,
    NONLINEAR_NAMES,
    ClosedCircuitData,
    ClosedCircuitResult,
    design_matrix,
    fit_closed_circuit_arrays,
    from_k,
    random_starts,
    screened_starts,
)
from dmfcflow.model.parameters import ModelParameters
from dmfcflow.model.quantities import OPERATING_POINT
from dmfcflow.model.semi_empirical import area_specific_resistance, open_circuit_voltage

POINT_COLUMNS = ("run_id", *OPERATING_POINT, "j_A_cm2")


def fit_resistance(hfr: pd.DataFrame, k7_fixed: float) -> StageResult:
    """OLS of ``ln(asr)`` on ``1/T``; k7 held at ``k7_fixed``, k5 = exp(b0 - k7)."""
    import statsmodels.api as sm  # lazy: 1.7 s of import for jobs that only plot

    for col in ("T_K", "asr_ohm_cm2"):
        if col not in hfr.columns:
            raise IdentificationError(f"hfr: missing column {col!r}")
    T = hfr["T_K"].to_numpy(float)
    R = hfr["asr_ohm_cm2"].to_numpy(float)
    if len(T) < 3 or np.ptp(T) <= 0:
        raise IdentificationError(
            f"hfr: the resistance stage needs >= 3 readings at >= 2 temperatures, got {len(T)}"
        )
    if np.any(R <= 0):
        raise IdentificationError("hfr: asr_ohm_cm2 must be > 0 for the log-linear fit")
    res = sm.OLS(np.log(R), sm.add_constant(1.0 / T, has_constant="add")).fit()
    b0, k6 = float(res.params[0]), float(res.params[1])
    k5 = float(np.exp(b0 - k7_fixed))
    pred = k5 * np.exp(k6 / T + k7_fixed)
    return StageResult(
        name="resistance",
        values={"k5": k5, "k6": k6, "k7": float(k7_fixed)},
        std_errors={"k5": k5 * float(res.bse[0]), "k6": float(res.bse[1]), "k7": float("nan")},
        status={"k5": "fitted", "k6": "fitted", "k7": "fixed"},
        rmse=float(np.sqrt(np.mean((pred - R) ** 2))),
        rmse_unit="ohm cm2",
        n_points=len(T),
        info={
            "k5_exp_k7_ohm_cm2": float(np.exp(b0)),
            "ln_k5_plus_k7": b0,
            "ln_k5_plus_k7_se": float(res.bse[0]),
            "r_squared_log": float(res.rsquared),
        },
        warnings=[
            "resistance: k5 and k7 enter only as k5*exp(k7); k7 is held at its published "
            f"value {k7_fixed:g} and k5 = exp(b0 - k7)"
        ],
    )


def open_circuit_design(T_K, C_M_mol_L, F_A_sccm) -> np.ndarray:
    """Regressor matrix ``[1, T, T ln C_M, T ln F_A]`` (columns k4, k1, k2, k3)."""
    T = np.asarray(T_K, float)
    return np.column_stack([np.ones_like(T), T, T * np.log(C_M_mol_L), T * np.log(F_A_sccm)])


def fit_open_circuit(ocv: pd.DataFrame, V_th_V: float, voltage_column="V_comp_V") -> StageResult:
    """OLS of ``V_oc - V_th`` on ``[1, T, T ln C_M, T ln F_A]`` (statsmodels)."""
    import statsmodels.api as sm  # lazy: 1.7 s of import for jobs that only plot

    for col in ("T_K", "C_M_mol_L", "F_A_sccm", voltage_column):
        if col not in ocv.columns:
            raise IdentificationError(f"open-circuit points: missing column {col!r}")
    X = open_circuit_design(ocv["T_K"], ocv["C_M_mol_L"], ocv["F_A_sccm"])
    if len(X) < 5 or np.linalg.matrix_rank(X) < 4:
        raise IdentificationError(
            f"open circuit: need >= 5 j = 0 points spanning T, C_M and F_A, got {len(X)} "
            f"(rank {np.linalg.matrix_rank(X) if len(X) else 0} of 4)"
        )
    y = ocv[voltage_column].to_numpy(float) - V_th_V
    res = sm.OLS(y, X).fit()
    names = ("k4", "k1", "k2", "k3")
    values = {n: float(v) for n, v in zip(names, res.params)}
    ses = {n: float(v) for n, v in zip(names, res.bse)}
    values["V_th_V"], ses["V_th_V"] = float(V_th_V), float("nan")
    status = {n: "fitted" for n in names} | {"V_th_V": "fixed"}
    return StageResult(
        name="open_circuit",
        values=values,
        std_errors=ses,
        status=status,
        rmse=float(np.sqrt(np.mean(res.resid**2))),
        rmse_unit="V",
        n_points=len(y),
        info={"r_squared": float(res.rsquared), "V_th_plus_k4_V": float(V_th_V + values["k4"])},
        warnings=[
            "open circuit: V_th and k4 enter only as V_th + k4; V_th is held at "
            f"model.V_th_V = {V_th_V:g} V"
        ],
    )


def check_points(frame: pd.DataFrame, voltage_column: str, what: str) -> None:
    """Raise IdentificationError naming the columns of POINT_COLUMNS that ``frame`` lacks."""
    missing = [c for c in (*POINT_COLUMNS, voltage_column) if c not in frame.columns]
    if missing:
        raise IdentificationError(f"{what}: missing column(s) {', '.join(missing)}")


def closed_circuit_data(
    points: pd.DataFrame, partial: ModelParameters, voltage_column: str
) -> tuple[pd.DataFrame, ClosedCircuitData]:
    """The j > 0 points and their arrays, with V_oc and R of the stages 1-2 set ``partial``."""
    frame = points[points["j_A_cm2"] > 0]
    if len(frame) < 3 * len(LINEAR_NAMES + NONLINEAR_NAMES):
        raise IdentificationError(
            f"closed circuit: {len(frame)} points with j > 0 are too few for 16 coefficients"
        )
    V_oc = open_circuit_voltage(frame["T_K"], frame["C_M_mol_L"], frame["F_A_sccm"], partial)
    R = area_specific_resistance(frame["T_K"], partial)
    return frame, ClosedCircuitData.from_frame(
        frame, np.asarray(V_oc), np.asarray(R), voltage_column
    )


def closed_circuit_warnings(cc: ClosedCircuitResult) -> list[str]:
    """Warnings on the best solution: parameters on a bound, too few starts reaching it."""
    warnings = []
    span = NONLINEAR_BOUNDS[1] - NONLINEAR_BOUNDS[0]
    on_bound = [
        name
        for name, value, low, high in zip(NONLINEAR_NAMES, cc.theta, *NONLINEAR_BOUNDS)
        if min(value - low, high - value) < 1e-6 * span[NONLINEAR_NAMES.index(name)]
    ]
    if on_bound:
        warnings.append(
            f"closed circuit: the best solution sits on the bound of {', '.join(on_bound)} "
            "(identification.NONLINEAR_BOUNDS); the data do not pin it down"
        )
    n_best = sum(r.get("at_best", False) for r in cc.starts)
    if n_best < 2:
        warnings.append(
            f"closed circuit: only {n_best} of {len(cc.starts)} starts reached the best "
            "solution; consider more starts (config fit.n_starts)"
        )
    return warnings


def closed_circuit_stage(
    cc: ClosedCircuitResult, residuals: np.ndarray, std_errors: dict[str, float]
) -> StageResult:
    """The closed-circuit StageResult (residuals in V) with its start records."""
    return StageResult(
        name="closed_circuit",
        values=cc.values,
        std_errors=std_errors,
        status={k: "fitted" for k in cc.values},
        rmse=float(np.sqrt(np.mean(residuals**2))),
        rmse_unit="V",
        n_points=len(residuals),
        info={
            "best_start": cc.best_start,
            "n_starts_at_best": sum(r.get("at_best", False) for r in cc.starts),
            "starts": cc.starts,
            "held_fixed": {"k13_minus_k23": cc.d},
            "fitted_parametrisation": dict(
                zip(LINEAR_NAMES + NONLINEAR_NAMES, np.concatenate([cc.beta, cc.theta]))
            ),
        },
    )


def fit_staged(
    points: pd.DataFrame,
    hfr: pd.DataFrame,
    published: ModelParameters,
    V_th_V: float = 1.21,
    n_starts: int = 8,
    seed: int = 0,
    max_nfev: int = 400,
    extra_starts: list[np.ndarray] | None = None,
    voltage_column: str = "V_comp_V",
    uncertainty: bool = True,
    n_screened: int = 0,
    n_screen: int = 0,
) -> FitResult:
    """The three stages on training ``points`` (j = 0 rows are the OCV points).

    ``published`` supplies k7 and k13 - k23 (held fixed) and the published start; the
    other starts are ``extra_starts``, ``n_starts`` seeded uniform ones and the
    ``n_screened`` best of ``n_screen`` uniform candidates. ``V_th_V`` in V.
    """
    check_points(points, voltage_column, "training points")
    t0 = time.perf_counter()
    res = fit_resistance(hfr, published["k7"])
    oc = fit_open_circuit(points[points["j_A_cm2"] == 0], V_th_V, voltage_column)
    partial = published.replace(**res.values, **oc.values)
    cc_frame, X = closed_circuit_data(points, partial, voltage_column)
    theta0, _, d = from_k(published)
    starts = [theta0, *(extra_starts or []), *random_starts(n_starts, seed)]
    starts += screened_starts(n_screened, n_screen, seed + 7919, X, d)
    cc = fit_closed_circuit_arrays(X, d, starts, max_nfev=max_nfev)
    params = partial.replace(name="fitted", **cc.values)
    params = ModelParameters(
        params.k, params.V_th_V, "fitted", "identified by dmfcflow.identification.fit_staged"
    )
    r_cc = -(X.y - (design_matrix(cc.theta, d, X)[0] @ cc.beta))
    info: dict = {"fit_time_s": None, "n_closed_circuit_points": len(r_cc)}
    cc_se = {k: float("nan") for k in cc.values}
    if uncertainty:
        cc_se, more = closed_circuit_uncertainty(cc, X, r_cc, params, cc_frame)
        info |= more
    warnings = res.warnings + oc.warnings
    warnings.append(
        "closed circuit: the anode prefactor scale (k9..k12 against k13 - k23, k14, k22) is "
        "practically unidentifiable; k13 - k23 is held at its published value "
        f"{d:.6g} (k13 follows from the fitted k23)"
    )
    warnings += closed_circuit_warnings(cc)
    stages = {
        "resistance": res,
        "open_circuit": oc,
        "closed_circuit": closed_circuit_stage(cc, r_cc, cc_se),
    }
    info["fit_time_s"] = time.perf_counter() - t0
    return FitResult(
        params=params,
        stages=stages,
        closed=cc,
        coefficients=coefficient_table(params, stages),
        info=info,
        warnings=warnings,
    )
