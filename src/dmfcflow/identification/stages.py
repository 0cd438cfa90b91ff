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

Data that cannot support a stage (docs/data_contract.md, "Required and optional"):

* no ``hfr.csv``: k5-k7 are the published values (status ``published``). Fitting R(T)
  jointly with the closed circuit was rejected: at j > 0 the ohmic term ``R j`` is
  nearly collinear with the ``k17 j ln j`` and ``k8 j^2`` terms, so a polarization-only
  fit cannot tell membrane resistance from activation losses; the high-frequency
  resistance is the only direct measurement of it.
* no j = 0 point: k1-k4 are the published values (a reduced model). At j > 0 the
  closed-circuit offset ``g(T, C_M)`` is as flexible in T as ``k4 + k1 T``, so it
  absorbs the difference to the cell's own open-circuit voltage; only the predicted
  V at j = 0 itself rests on the published terms.
* a factor constant in the training data (:func:`constant_factors`): its terms cannot
  be identified; they are held at the published values (at the constant value the
  fitted offsets absorb them exactly), and every stage reports its rank.
"""

from __future__ import annotations

import time

import numpy as np
import pandas as pd
from statsmodels.regression.linear_model import OLS
from statsmodels.tools.tools import add_constant

from dmfcflow.identification.hold import ClosedCircuitHold, closed_circuit_hold, stage_rank
from dmfcflow.identification.result import (
    FitResult,
    IdentificationError,
    StageResult,
    coefficient_table,
)
from dmfcflow.identification.uncertainty import (
    closed_circuit_uncertainty,
    full_jacobian,
    k_jacobian,
    scaled_condition,
)
from dmfcflow.identification.varpro import (
    LINEAR_NAMES,
    NONLINEAR_BOUNDS,
    NONLINEAR_NAMES,
    ClosedCircuitData,
    ClosedCircuitResult,
    design_matrix,
    fit_closed_circuit_arrays,
    free_columns,
    from_k,
    random_starts,
    screened_starts,
    solve_linear,
)
from dmfcflow.model.parameters import ModelParameters
from dmfcflow.model.quantities import OPERATING_POINT
from dmfcflow.model.semi_empirical import area_specific_resistance, open_circuit_voltage

POINT_COLUMNS = ("run_id", *OPERATING_POINT, "j_A_cm2")
#: Open-circuit terms per factor (regressor column of open_circuit_design) that a
#: constant factor makes collinear with the intercept k4.
OPEN_CIRCUIT_TERMS = {"T_K": "k1", "C_M_mol_L": "k2", "F_A_sccm": "k3"}
OPEN_CIRCUIT_NAMES = ("k4", "k1", "k2", "k3")


def constant_factors(points: pd.DataFrame) -> list[str]:
    """The factors of OPERATING_POINT that take one value in ``points`` (rel. 1e-9)."""
    out = []
    for f in OPERATING_POINT:
        v = points[f].to_numpy(float)
        if len(v) and np.ptp(v) <= 1e-9 * max(np.abs(v).max(), 1.0):
            out.append(f)
    return out


def published_stage(name: str, published: ModelParameters, names, reason: str, **extra):
    """A stage the data cannot support: ``names`` at their published values, marked."""
    return StageResult(
        name=name,
        values={n: float(published[n]) for n in names} | extra,
        std_errors={n: float("nan") for n in (*names, *extra)},
        status={n: "published" for n in names} | {n: "fixed" for n in extra},
        rmse=float("nan"),
        rmse_unit="V" if name == "open_circuit" else "ohm cm2",
        n_points=0,
        info={"fallback": reason, "rank": 0, "n_parameters": 0},
        warnings=[f"{name.replace('_', ' ')}: {reason}"],
    )


def fit_resistance(hfr: pd.DataFrame, k7_fixed: float) -> StageResult:
    """OLS of ``ln(asr)`` on ``1/T``; k7 held at ``k7_fixed``, k5 = exp(b0 - k7)."""
    # lazy, and the module rather than statsmodels.api (which imports all of statsmodels)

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
    res = OLS(np.log(R), add_constant(1.0 / T, has_constant="add")).fit()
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
            "rank": int(np.linalg.matrix_rank(np.column_stack([np.ones_like(T), 1.0 / T]))),
            "n_parameters": 2,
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


def fit_open_circuit(
    ocv: pd.DataFrame,
    V_th_V: float,
    voltage_column="V_comp_V",
    published: ModelParameters | None = None,
    fixed_factors=(),
) -> StageResult:
    """OLS of ``V_oc - V_th`` on ``[1, T, T ln C_M, T ln F_A]`` (statsmodels).

    The term of each factor in ``fixed_factors`` (constant in the data) is held at its
    ``published`` value and dropped from the regression.
    """

    for col in ("T_K", "C_M_mol_L", "F_A_sccm", voltage_column):
        if col not in ocv.columns:
            raise IdentificationError(f"open-circuit points: missing column {col!r}")
    X = open_circuit_design(ocv["T_K"], ocv["C_M_mol_L"], ocv["F_A_sccm"])
    y = ocv[voltage_column].to_numpy(float) - V_th_V
    fixed = [OPEN_CIRCUIT_TERMS[f] for f in OPEN_CIRCUIT_TERMS if f in fixed_factors]
    free = [i for i, n in enumerate(OPEN_CIRCUIT_NAMES) if n not in fixed]
    for n in fixed:
        y = y - X[:, OPEN_CIRCUIT_NAMES.index(n)] * published[n]
    if fixed:
        X = X[:, free]
    rank = int(np.linalg.matrix_rank(X)) if len(X) else 0
    if len(X) < len(free) + 1 or rank < len(free):
        raise IdentificationError(
            f"open circuit: need >= {len(free) + 1} j = 0 points spanning the varying "
            f"factors, got {len(X)} point(s) of rank {rank} of {len(free)}"
        )
    res = OLS(y, X).fit()
    names = [OPEN_CIRCUIT_NAMES[i] for i in free]
    values = {n: float(v) for n, v in zip(names, res.params)}
    ses = {n: float(v) for n, v in zip(names, res.bse)}
    values |= {n: float(published[n]) for n in fixed}
    ses |= {n: float("nan") for n in fixed}
    values["V_th_V"], ses["V_th_V"] = float(V_th_V), float("nan")
    status = {n: "fitted" for n in names} | {n: "fixed" for n in fixed} | {"V_th_V": "fixed"}
    warnings = [
        "open circuit: V_th and k4 enter only as V_th + k4; V_th is held at "
        f"model.V_th_V = {V_th_V:g} V"
    ]
    if fixed:
        warnings.append(
            f"open circuit: {', '.join(fixed)} held at the published values (their factors "
            f"{', '.join(f for f in OPEN_CIRCUIT_TERMS if f in fixed_factors)} are constant "
            "in the data)"
        )
    return StageResult(
        name="open_circuit",
        values={n: values[n] for n in (*OPEN_CIRCUIT_NAMES, "V_th_V")},
        std_errors={n: ses[n] for n in (*OPEN_CIRCUIT_NAMES, "V_th_V")},
        status={n: status[n] for n in (*OPEN_CIRCUIT_NAMES, "V_th_V")},
        rmse=float(np.sqrt(np.mean(res.resid**2))),
        rmse_unit="V",
        n_points=len(y),
        info={
            "r_squared": float(res.rsquared),
            "V_th_plus_k4_V": float(V_th_V + values["k4"]),
            "rank": rank,
            "n_parameters": len(free),
            "fixed": fixed,
        },
        warnings=warnings,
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


#: The next-best local minimum matters when its predictions differ from the best's by
#: more than this fraction of the training RMS error (a warning; else a note).
MULTISTART_TOLERANCE = 0.5


def multistart_check(cc: ClosedCircuitResult, X: ClosedCircuitData) -> dict:
    """How far the next-best local minimum of the starts lies from the best one: its
    relative cost and the RMS and largest difference of its predictions at the fitted
    points (V), against the training RMS error (``matters`` above MULTISTART_TOLERANCE)."""
    n_best = sum(r.get("at_best", False) for r in cc.starts)
    rest = [
        r
        for r in cc.starts
        if r.get("valid") and r.get("success") and not r.get("at_best") and r.get("theta")
    ]
    B, _ = design_matrix(cc.theta, cc.d, X)
    best = B @ cc.beta
    train_rmse = float(np.sqrt(np.mean((X.y - best) ** 2)))
    out = {"n_starts": len(cc.starts), "n_at_best": n_best, "training_rmse_V": train_rmse}
    if not rest:
        return out | {"runner_up": None, "matters": n_best < 2}
    runner = min(rest, key=lambda r: r["cost"])
    Br, _ = design_matrix(np.asarray(runner["theta"]), cc.d, X)
    diff = Br @ solve_linear(Br, X.y) - best
    same = sum(
        r.get("valid", False) and abs(r["cost"] - runner["cost"]) <= 1e-6 * runner["cost"]
        for r in cc.starts
    )
    rms = float(np.sqrt(np.mean(diff**2)))
    return out | {
        "runner_up": {
            "cost_rel": float(runner["cost"] / cc.cost - 1.0),
            "n_starts": int(same),
            "rms_difference_V": rms,
            "max_difference_V": float(np.max(np.abs(diff))),
        },
        "matters": bool(rms > MULTISTART_TOLERANCE * train_rmse),
    }


def parameters_on_bound(theta, held=()) -> list[str]:
    """The nonlinear parameters of ``theta`` on a bound of NONLINEAR_BOUNDS (but ``held``)."""
    free = free_columns(theta, NONLINEAR_BOUNDS)
    return [n for n, f in zip(NONLINEAR_NAMES, free, strict=True) if not f and n not in held]


def closed_circuit_warnings(cc: ClosedCircuitResult, held=(), multistart=None) -> list[str]:
    """Warnings on the best solution: parameters on a bound (but the ``held`` ones),
    too few starts reaching it where that matters (``multistart``: :func:`multistart_check`)."""
    warnings = []
    on_bound = parameters_on_bound(cc.theta, held)
    if on_bound:
        warnings.append(
            f"closed circuit: the best solution sits on the bound of {', '.join(on_bound)} "
            "(identification.NONLINEAR_BOUNDS); the data do not pin it down"
        )
    n_best = sum(r.get("at_best", False) for r in cc.starts)
    if n_best < 2 and (multistart is None or multistart["matters"]):
        runner = (multistart or {}).get("runner_up")
        meaning = ""
        if runner:
            meaning = (
                f"; the next-best minimum found (cost +{100 * runner['cost_rel']:.1f} %) "
                f"predicts the fitted points {1e3 * runner['rms_difference_V']:.1f} mV RMS "
                f"(at most {1e3 * runner['max_difference_V']:.1f} mV) away from it, more than "
                f"{MULTISTART_TOLERANCE:g} x the training RMS error "
                f"({1e3 * multistart['training_rmse_V']:.1f} mV): a better minimum could "
                "move the model as much"
            )
        warnings.append(
            f"closed circuit: only {n_best} of {len(cc.starts)} starts reached the best "
            f"solution{meaning}; consider more starts (config fit.n_starts)"
        )
    return warnings


def not_converged_sentence(flat: dict) -> str:
    """What a closed circuit returned unconverged (``ClosedCircuitResult.flat``) means."""
    pair = flat.get("strongest_correlation")
    corr = f", correlation {pair['correlation']:.3f} of {pair['a']} and {pair['b']}" if pair else ""
    ranges = ", ".join(
        f"{n} {lo:.3g} to {hi:.3g}"
        for n, (lo, hi) in flat["stalled_theta_range"].items()
        if hi - lo > 1e-3 * max(abs(lo), abs(hi), 1.0)
    )
    bound = f"; on a bound: {', '.join(flat['on_bound'])}" if flat.get("on_bound") else ""
    return (
        f"no start converged within fit.max_nfev = {flat['max_nfev']} evaluations: the cost is "
        f"flat along {' and '.join(flat['parameters']) or 'the nonlinear parameters'} "
        f"(smallest/largest singular value {flat['singular_value_ratio']:.2g}{corr}{bound}); "
        + (
            f"{flat['n_stalled_starts']} stalled starts end within "
            f"{100 * flat['stalled_cost_spread_rel']:.2g} % of the best cost"
            + (f" at {ranges}" if ranges else "")
            + ", and "
            if flat["n_stalled_starts"] > 1
            else ""
        )
        + f"a full Gauss-Newton step would lower the best cost by "
        f"{100 * flat['gauss_newton_gain']:.2g} %: the best point found is used, but the data "
        "do not identify these parameters"
    )


def multistart_note(multistart: dict) -> str:
    """The sentence of a :func:`multistart_check` that does not warrant a warning."""
    runner = multistart.get("runner_up")
    head = f"{multistart['n_at_best']} of {multistart['n_starts']} starts reached the best solution"
    if runner is None:
        return head
    return (
        f"{head}; the next-best minimum found (cost +{100 * runner['cost_rel']:.1f} %, "
        f"{runner['n_starts']} starts) predicts within {1e3 * runner['rms_difference_V']:.1f} "
        f"mV RMS of it, against a training RMS error of "
        f"{1e3 * multistart['training_rmse_V']:.1f} mV: the choice of minimum moves the "
        "model by less than its fit error"
    )


def closed_circuit_stage(
    cc: ClosedCircuitResult,
    residuals: np.ndarray,
    std_errors: dict[str, float],
    hold: ClosedCircuitHold | None = None,
) -> StageResult:
    """The closed-circuit StageResult (residuals in V) with its start records."""
    held = set(hold.k_names) if hold else set()
    return StageResult(
        name="closed_circuit",
        values=cc.values,
        std_errors={k: float("nan") if k in held else v for k, v in std_errors.items()},
        status={k: "fixed" if k in held else "fitted" for k in cc.values},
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
        }
        | (hold.info() if hold else {}),
    )


def fit_staged(
    points: pd.DataFrame,
    hfr: pd.DataFrame | None,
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
    fixed_factors=None,
) -> FitResult:
    """The three stages on training ``points`` (j = 0 rows are the OCV points).

    ``published`` supplies k7 and k13 - k23 (held fixed), the published start and the
    fallbacks (no ``hfr``: k5-k7; no j = 0 point: k1-k4; the terms of the
    ``fixed_factors``, default :func:`constant_factors` of ``points``); the other starts
    are ``extra_starts``, ``n_starts`` seeded uniform ones and the ``n_screened`` best of
    ``n_screen`` uniform candidates. ``V_th_V`` in V.
    """
    check_points(points, voltage_column, "training points")
    t0 = time.perf_counter()
    fixed = constant_factors(points) if fixed_factors is None else list(fixed_factors)
    res, oc = _linear_stages(points, hfr, published, V_th_V, voltage_column, fixed)
    partial = published.replace(**res.values, **oc.values)
    cc_frame, X = closed_circuit_data(points, partial, voltage_column)
    hold = closed_circuit_hold(cc_frame, published, fixed)
    Xf = hold.data(X) if hold else X
    theta0, _, d = from_k(published)
    starts = [theta0, *(extra_starts or []), *random_starts(n_starts, seed)]
    starts += screened_starts(n_screened, n_screen, seed + 7919, Xf, d)
    bounds = hold.bounds() if hold else None
    cc = fit_closed_circuit_arrays(Xf, d, starts, max_nfev=max_nfev, bounds=bounds)
    r_cc = -(Xf.y - (design_matrix(cc.theta, d, Xf)[0] @ cc.beta))
    fitted = cc
    if hold:
        cc = hold.restore(cc)
    params = partial.replace(name="fitted", **cc.values)
    params = ModelParameters(
        params.k, params.V_th_V, "fitted", "identified by dmfcflow.identification.fit_staged"
    )
    info: dict = {"fit_time_s": None, "n_closed_circuit_points": len(r_cc)}
    cc_se = {k: float("nan") for k in cc.values}
    cc_rank = {}
    if uncertainty:
        cc_se, more, cc_rank = _closed_circuit_report(fitted, cc, Xf, r_cc, params, cc_frame, hold)
        info |= more
    warnings = res.warnings + oc.warnings
    warnings.append(
        "closed circuit: the anode prefactor scale (k9..k12 against k13 - k23, k14, k22) is "
        "practically unidentifiable; k13 - k23 is held at its published value "
        f"{d:.6g} (k13 follows from the fitted k23)"
    )
    if hold:
        warnings.append(
            f"closed circuit: {', '.join(hold.k_names)} held at the published values (the "
            f"data do not vary {', '.join(hold.factors)})"
        )
    multistart = multistart_check(fitted, Xf)
    held = hold.nonlinear if hold else ()
    warnings += closed_circuit_warnings(cc, held, multistart)
    cc_stage = closed_circuit_stage(cc, r_cc, cc_se, hold)
    cc_stage.info |= cc_rank
    if not cc.converged:
        sentence = not_converged_sentence(cc.flat)
        warnings.append(f"closed circuit: {sentence}")
        cc_stage.info |= {"converged": False, "flat": cc.flat, "fallback": sentence}
    cc_stage.info["multistart"] = multistart | {"note": multistart_note(multistart)}
    cc_stage.info["on_bound"] = parameters_on_bound(cc.theta, held)
    stages = {"resistance": res, "open_circuit": oc, "closed_circuit": cc_stage}
    info["fit_time_s"] = time.perf_counter() - t0
    info["constant_factors"] = fixed
    return FitResult(
        params=params,
        stages=stages,
        closed=cc,
        coefficients=coefficient_table(params, stages),
        info=info,
        warnings=warnings,
    )


def _closed_circuit_report(fitted, cc, Xf, r_cc, params, cc_frame, hold):
    """Standard errors, conditioning and rank of the closed circuit over the fitted
    columns (``fitted``: the solution with held columns zero, ``cc``: restored)."""
    cc_se, info = closed_circuit_uncertainty(fitted, Xf, r_cc, params, cc_frame)
    held = (hold.linear + hold.nonlinear) if hold else []
    free = [i for i, n in enumerate(LINEAR_NAMES + NONLINEAR_NAMES) if n not in held]
    J = full_jacobian(fitted.theta, fitted.beta, fitted.d, Xf)[:, free]
    if hold:  # conditioning of what is fitted (the held columns are zero)
        k_free = [k for k in cc.values if k not in hold.k_names]
        info["condition_number_fitted_parametrisation"] = scaled_condition(J)
        info["condition_number_k_parametrisation"] = scaled_condition(
            k_jacobian(params, cc_frame, k_free)
        )
    return cc_se, info, {"rank": stage_rank(J), "n_parameters": len(free)}


def _linear_stages(points, hfr, published, V_th_V, voltage_column, fixed):
    """Stages 1-2, or their published fallbacks where the data cannot support them."""
    if hfr is None or not len(hfr):
        res = published_stage(
            "resistance",
            published,
            ("k5", "k6", "k7"),
            "no hfr.csv: k5-k7 are the published values (a polarization-only fit cannot "
            "separate R j from the activation terms k17 j ln j and k8 j^2)",
        )
    else:
        try:
            res = fit_resistance(hfr, published["k7"])
        except IdentificationError as err:  # e.g. readings at one temperature only
            res = published_stage(
                "resistance",
                published,
                ("k5", "k6", "k7"),
                f"{err}; k5-k7 are the published values",
            )
    ocv = points[points["j_A_cm2"] == 0]
    if ocv.empty:
        oc = published_stage(
            "open_circuit",
            published,
            OPEN_CIRCUIT_NAMES,
            "no j = 0 points: k1-k4 are the published values (reduced model; at j > 0 the "
            "closed-circuit offset g(T, C_M) absorbs the difference)",
            V_th_V=float(V_th_V),
        )
    else:
        try:
            oc = fit_open_circuit(ocv, V_th_V, voltage_column, published, fixed)
        except IdentificationError as err:  # too few j = 0 points for the varying factors
            oc = published_stage(
                "open_circuit",
                published,
                OPEN_CIRCUIT_NAMES,
                f"{err}; k1-k4 are the published values (reduced model)",
                V_th_V=float(V_th_V),
            )
    return res, oc
