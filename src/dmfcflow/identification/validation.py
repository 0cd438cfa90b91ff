"""Predictions, error measures, leave-runs-out cross-validation and the residual table
of the training, validation and held-out runs (paper Sec. 4.1, Fig. 8).
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from dmfcflow.identification.result import ConvergenceError, IdentificationError
from dmfcflow.identification.stages import fit_staged
from dmfcflow.model.parameters import ModelParameters
from dmfcflow.model.quantities import OPERATING_POINT
from dmfcflow.model.semi_empirical import cell_voltage


def predict(points: pd.DataFrame, params: ModelParameters) -> np.ndarray:
    """Model voltage (V) at every row of ``points`` (NaN past the limiting current)."""
    return np.asarray(
        cell_voltage(
            points["j_A_cm2"].to_numpy(float),
            points["T_K"].to_numpy(float),
            points["C_M_mol_L"].to_numpy(float),
            points["F_M_ccm"].to_numpy(float),
            points["F_A_sccm"].to_numpy(float),
            params,
        ),
        dtype=float,
    )


def rmse(residuals) -> float:
    """Root mean square of the finite residuals (NaN if none)."""
    r = np.asarray(residuals, float)
    r = r[np.isfinite(r)]
    return float(np.sqrt(np.mean(r**2))) if r.size else float("nan")


def per_run_rmse(points: pd.DataFrame, residual: np.ndarray) -> dict[str, float]:
    """RMSE (V) per run_id."""
    frame = pd.DataFrame({"run_id": points["run_id"].to_numpy(), "r": residual})
    return {str(k): rmse(g["r"]) for k, g in frame.groupby("run_id", sort=True)}


def operating_point_runs(points: pd.DataFrame) -> dict[str, list[str]]:
    """The run ids at each distinct operating point of ``points`` (key: the point)."""
    first = points.drop_duplicates("run_id").sort_values("run_id")
    op = first[list(OPERATING_POINT)].round(6).astype(str).agg("|".join, 1)
    op_runs: dict[str, list[str]] = {}
    for run_id, key in zip(first["run_id"], op, strict=True):
        op_runs.setdefault(key, []).append(str(run_id))
    return op_runs


def operating_point_folds(points: pd.DataFrame, folds: int, seed: int) -> list[np.ndarray]:
    """Run ids of each of ``folds`` groups; runs at one operating point share a group.

    The distinct operating points are shuffled with ``seed`` and split evenly.
    """
    op_runs = operating_point_runs(points)
    keys = np.array(sorted(op_runs))
    if folds > len(keys):
        raise IdentificationError(
            f"fit.cv_folds = {folds} exceeds the number of distinct training operating "
            f"points ({len(keys)})"
        )
    rng = np.random.default_rng(seed)
    return [
        np.array(sorted(r for k in part for r in op_runs[k]))
        for part in np.array_split(rng.permutation(keys), folds)
    ]


def fold_fits(points, groups, hfr, published, *, seed: int, catch=(), **fit_kwargs):
    """Per fold of ``groups`` (run ids held out): ``(i, held, test mask, fit)``, the staged
    fit of the other points (:func:`fit_staged` with ``fit_kwargs``, seed ``seed + 1 + i``,
    no uncertainty), or the error of a type in ``catch`` it raised instead."""
    for i, held in enumerate(groups):
        test = points["run_id"].isin(held).to_numpy()
        try:
            fit = fit_staged(
                points[~test], hfr, published, seed=seed + 1 + i, uncertainty=False, **fit_kwargs
            )
        except catch as err:
            fit = err
        yield i, held, test, fit


def cross_validate(
    points: pd.DataFrame,
    hfr: pd.DataFrame,
    published: ModelParameters,
    folds: int,
    seed: int,
    V_th_V: float = 1.21,
    n_starts: int = 2,
    max_nfev: int = 400,
    warm_start: np.ndarray | None = None,
    voltage_column: str = "V_comp_V",
    n_screened: int = 0,
    n_screen: int = 0,
    fixed_factors=None,
) -> tuple[np.ndarray, dict]:
    """Leave-runs-out CV: predictions of every point from a fit without its run's fold.

    Runs at the same operating point (e.g. the degradation repeats) always share a fold,
    so a held-out point is never predicted from a repeat of itself. The operating
    points are shuffled with ``seed`` and split into ``folds`` groups. Returns the
    out-of-fold predictions (V, aligned with ``points``) and a summary dict.
    """
    groups = operating_point_folds(points, folds, seed)
    pred = np.full(len(points), np.nan)
    fold_rmse, failed, unconverged = [], [], []
    no_fit = np.zeros(len(points), bool)
    extra = [warm_start] if warm_start is not None else None
    for i, _, test, fit in fold_fits(
        points,
        groups,
        hfr,
        published,
        seed=seed,
        catch=(ConvergenceError,),
        V_th_V=V_th_V,
        n_starts=n_starts,
        max_nfev=max_nfev,
        extra_starts=extra,
        voltage_column=voltage_column,
        n_screened=n_screened,
        n_screen=n_screen,
        fixed_factors=fixed_factors,
    ):
        if isinstance(fit, ConvergenceError):  # its points stay NaN, counted and said
            failed.append({"fold": i, "message": str(fit)})
            no_fit |= test
            fold_rmse.append(float("nan"))
            continue
        if not fit.closed.converged:
            message = fit.stages["closed_circuit"].info["fallback"]
            unconverged.append({"fold": i, "message": message})
        pred[test] = predict(points[test], fit.params)
        fold_rmse.append(rmse(pred[test] - points.loc[test, voltage_column].to_numpy(float)))
    resid = pred - points[voltage_column].to_numpy(float)
    return pred, {
        "folds": folds,
        "grouping": "runs at the same operating point share a fold",
        "fold_runs": [sorted(str(r) for r in g) for g in groups],
        "fold_rmse_V": fold_rmse,
        "rmse_V": rmse(resid),
        "n_nonfinite_predictions": int(np.sum(~np.isfinite(pred) & ~no_fit)),
        "n_starts_per_fold": n_starts + n_screened + 1 + (1 if warm_start is not None else 0),
        # folds whose refit did not converge at all (no prediction) or stalled (its best
        # point predicts): docs/uncertainty.md, "Small data"
        "failed_folds": failed,
        "unconverged_folds": unconverged,
    }


def residual_table(
    comp: pd.DataFrame,
    train: pd.DataFrame,
    params: ModelParameters,
    cv_pred: np.ndarray,
    train_purposes,
    validation_purposes,
) -> pd.DataFrame:
    """Every compensated point with its role, model voltage, CV prediction and residuals (V).

    Role: ``train`` (purpose in ``train_purposes``), ``validation`` or ``held_out``;
    ``cv_pred`` are the out-of-fold predictions aligned with ``train``.
    """
    table = comp.copy()
    table["role"] = np.where(
        table["purpose"].isin(train_purposes),
        "train",
        np.where(table["purpose"].isin(validation_purposes), "validation", "held_out"),
    )
    table["V_model_V"] = predict(table, params)
    table["residual_V"] = table["V_model_V"] - table["V_comp_V"]
    cv_col = pd.Series(cv_pred, index=train.index)
    key = ["run_id", "j_A_cm2", "t_h"]
    cv_frame = train[key].assign(V_cv_V=cv_col.to_numpy())
    table = table.merge(cv_frame, on=key, how="left", validate="one_to_one")
    table["cv_residual_V"] = table["V_cv_V"] - table["V_comp_V"]
    return table
