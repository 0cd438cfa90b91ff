"""The whole identification stage in one call: staged fit, leave-runs-out CV, per-role
residuals and the decision-box check (paper Sec. 2.2 and 4.1).
"""

from __future__ import annotations

import time

import numpy as np
import pandas as pd

from dmfcflow.identification.binning import bin_curves
from dmfcflow.identification.box import box_check
from dmfcflow.identification.result import FitResult, IdentificationError, IdentificationResult
from dmfcflow.identification.stages import constant_factors, fit_staged
from dmfcflow.identification.validation import (
    cross_validate,
    operating_point_runs,
    per_run_rmse,
    residual_table,
    rmse,
)
from dmfcflow.model.parameters import ModelParameters

ROLES = ("train", "validation", "held_out")


def identify(
    comp: pd.DataFrame,
    hfr: pd.DataFrame | None,
    published: ModelParameters,
    *,
    train_purposes,
    validation_purposes,
    V_th_V: float,
    n_starts: int,
    seed: int,
    max_nfev: int,
    n_screened: int,
    n_screen: int,
    cv_folds: int,
    cv_n_starts: int,
    bounds: dict,
    box_j_A_cm2,
    box_grid_points: int,
    max_points_per_run: int = 100,
) -> IdentificationResult:
    """Staged fit on the training runs, CV, residuals of every run and the box check.

    ``comp`` is the compensated polarization table, ``hfr`` the resistance readings
    (None: the published k5-k7, :mod:`dmfcflow.identification.stages`),
    ``published`` the parameter set that supplies the held-fixed values and the first
    start; ``V_th_V`` in V, ``bounds`` the decision box, ``box_j_A_cm2`` in A/cm2. Runs of
    more than ``max_points_per_run`` points are binned onto a current grid first
    (:mod:`dmfcflow.identification.binning`).
    """
    comp, binning = bin_curves(comp, max_points_per_run)
    train = comp[comp["purpose"].isin(train_purposes)].reset_index(drop=True)
    if train.empty:
        raise IdentificationError(
            f"config fit.train_purposes = {list(train_purposes)}: no such runs in runs.csv"
        )
    fixed = constant_factors(train)  # held in every fold too, so CV fits the same model
    t0 = time.perf_counter()
    fit = fit_staged(
        train,
        hfr,
        published,
        V_th_V=V_th_V,
        n_starts=n_starts,
        seed=seed,
        max_nfev=max_nfev,
        n_screened=n_screened,
        n_screen=n_screen,
        fixed_factors=fixed,
    )
    t_fit = time.perf_counter() - t0
    folds, cv_note = capped_folds(train, cv_folds)
    if folds >= 2:
        cv_pred, cv = cross_validate(
            train,
            hfr,
            published,
            folds=folds,
            seed=seed,
            V_th_V=V_th_V,
            n_starts=cv_n_starts,
            max_nfev=max_nfev,
            warm_start=fit.closed.theta,
            fixed_factors=fixed,
        )
    else:
        cv_pred, cv = np.full(len(train), np.nan), skipped_cv()
    if cv_note:
        cv["note"] = cv_note
    t_total = time.perf_counter() - t0
    table = residual_table(comp, train, fit.params, cv_pred, train_purposes, validation_purposes)
    box = box_check(fit.params, bounds, box_j_A_cm2, box_grid_points)
    summary = fit_summary(fit, table, cv, box, published.name) | {"binning": binning}
    if cv_note:
        summary["warnings"].append(cv_note)
    summary |= identifiability(fit)
    return IdentificationResult(
        fit=fit,
        residuals=table,
        summary=summary,
        train=train,
        fit_seconds=t_fit,
        total_seconds=t_total,
    )


def capped_folds(train: pd.DataFrame, requested: int) -> tuple[int, str | None]:
    """The folds of the leave-runs-out CV (config ``fit.cv_folds``) capped at the distinct
    training operating points (runs at one point share a fold), and the sentence that says
    so; fewer than 2 points: 0 folds (no CV)."""
    n = len(operating_point_runs(train))
    if n < 2:
        return 0, (
            f"cross-validation skipped: the training runs hold {n} operating point(s), at "
            "least 2 are needed (runs at one operating point share a fold)"
        )
    if requested > n:
        return n, (
            f"cross-validation: fit.cv_folds = {requested} exceeds the {n} distinct training "
            f"operating points, so {n} folds are used (leave one operating point out)"
        )
    return requested, None


def skipped_cv() -> dict:
    """The cross-validation record when there is none (fewer than 2 operating points)."""
    return {
        "folds": 0,
        "grouping": "runs at the same operating point share a fold",
        "fold_runs": [],
        "fold_rmse_V": [],
        "rmse_V": float("nan"),
        "n_nonfinite_predictions": 0,
        "n_starts_per_fold": 0,
        "failed_folds": [],
        "unconverged_folds": [],
    }


def identifiability(fit: FitResult) -> dict:
    """Per stage its rank and parameter count, the constant factors held, the nonlinear
    parameters on a bound, and the fallbacks used (``fallbacks`` only when one is, e.g. a
    closed circuit that stalled unconverged; docs/data_contract.md)."""
    ranks = {
        name: {"rank": s.info.get("rank"), "n_parameters": s.info.get("n_parameters")}
        for name, s in fit.stages.items()
    }
    out = {"stage_ranks": ranks, "constant_factors": list(fit.info.get("constant_factors", []))}
    # nonlinear closed-circuit parameters the fit left on a bound (the data do not pin them)
    out["parameters_on_bound"] = list(fit.stages["closed_circuit"].info.get("on_bound", []))
    fallbacks = {n: s.info["fallback"] for n, s in fit.stages.items() if "fallback" in s.info}
    if fallbacks:
        out["fallbacks"] = fallbacks
    return out


def _warnings(fit: FitResult, n_nan: dict[str, int], cv: dict) -> list[str]:
    warnings = list(fit.warnings)
    for role, count in n_nan.items():
        if count:
            warnings.append(
                f"{count} {role} point(s) lie at/after the fitted model's limiting current "
                "(model NaN); they are left out of that RMSE"
            )
    for kind, what in (
        ("failed_folds", "no start converged (its points have no prediction)"),
        ("unconverged_folds", "the refit stalled in a flat valley (its best point predicts)"),
    ):
        if cv.get(kind):
            folds = ", ".join(str(f["fold"]) for f in cv[kind])
            warnings.append(
                f"cross-validation: in {len(cv[kind])} of {cv['folds']} folds ({folds}) {what}: "
                f"{cv[kind][0]['message']}"
            )
    if cv["n_nonfinite_predictions"]:
        warnings.append(
            f"cross-validation: {cv['n_nonfinite_predictions']} held-out point(s) beyond the "
            "fold model's limiting current (left out of the CV RMSE)"
        )
    return warnings


def fit_summary(
    fit: FitResult, table: pd.DataFrame, cv: dict, box: dict, published_set: str
) -> dict:
    """The fit_summary.json content: RMSEs (V) per role and stage, CV, conditioning,
    the non-identifiable combinations, the decision-box check and the warnings."""

    def role_rmse(role):
        return rmse(table.loc[table["role"] == role, "residual_V"])

    n_nan = {role: int(g["V_model_V"].isna().sum()) for role, g in table.groupby("role", sort=True)}
    stages = fit.stages
    return {
        "rmse_V": {
            "training": role_rmse("train"),
            "training_closed_circuit": stages["closed_circuit"].rmse,
            "training_open_circuit": stages["open_circuit"].rmse,
            "cross_validation": cv["rmse_V"],
            "validation": role_rmse("validation"),
            "held_out": role_rmse("held_out"),
        },
        "rmse_resistance_ohm_cm2": stages["resistance"].rmse,
        "rmse_per_run_V": per_run_rmse(table, table["residual_V"].to_numpy()),
        "stages": {
            name: {"n_points": s.n_points, "rmse": s.rmse, "rmse_unit": s.rmse_unit, "info": s.info}
            for name, s in stages.items()
        },
        "cross_validation": cv,
        "n_points": {role: int((table["role"] == role).sum()) for role in ROLES},
        "n_model_nan": n_nan,
        "runs": {
            role: sorted(table.loc[table["role"] == role, "run_id"].unique().tolist())
            for role in ROLES
        },
        "condition_number_fitted_parametrisation": fit.info.get(
            "condition_number_fitted_parametrisation"
        ),
        "condition_number_k_parametrisation": fit.info.get("condition_number_k_parametrisation"),
        "strongest_correlations": fit.info.get("strongest_correlations_k"),
        "strongest_correlations_fitted_parametrisation": fit.info.get(
            "strongest_correlations_fitted_parametrisation"
        ),
        "non_identifiable": {
            "k5*exp(k7)": "k7 fixed at the published value",
            "V_th_V + k4": "V_th_V fixed at config model.V_th_V",
            "k13 - k23 (scale of k9..k12, k14, k22)": "fixed at the published difference",
        },
        "decision_box": box,
        "published_set": published_set,
        "warnings": _warnings(fit, n_nan, cv),
    }
