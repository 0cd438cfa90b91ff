"""The uncertainty band of the identified model, calibrated on out-of-sample error
(docs/uncertainty.md).

1. **Refits** (:func:`cross_fit`): leave-operating-points-out K-fold cross-validation of
   the staged fit (Barber et al. 2021's CV+ folds; runs at one operating point, e.g. the
   degradation repeats, share a fold). Every fold is refitted from two starts, the full
   fit's optimum and the published set (plus ``n_starts`` seeded random ones), with the
   factors held that the full fit holds; the best valid start wins. A fold whose refit
   fails or does not converge, or whose coefficients grow by more than ``max_decades``
   beyond both the fit's and the published magnitude, is left out and reported.
2. **Out-of-sample residuals** (:func:`calibration_table`): every training point
   predicted by the fold model that never saw its operating point, and every point of
   the validation and other never-fitted runs by the full fit (``residual_V`` = model -
   measured, V).
3. **Scale** (:func:`scale_model`): the width follows the operating point as
   ``s(x, j)^2 = sigma0^2 + kappa^2 spread(x, j)^2`` (the form of a nonlinear
   least-squares prediction variance, Seber & Wild 1989: a residual part and an
   estimation part), with ``spread`` the RMS deviation of the fold models from the fit
   and ``sigma0``, ``kappa`` from a non-negative least-squares fit of the squared
   residuals in the window.
4. **Conformal quantile** (:func:`calibrate`): the ``confidence`` quantile of the
   normalised scores ``|r| / s`` in the scenario's operating window (locally weighted
   conformal, Lei et al. 2018), each operating point's points together weighted as one
   (CDF pooling, Dunn, Wasserman & Ramdas 2023). The band is ``V_nom +- q_hat s(x, j)``.

Estimation error is counted once: the fold residuals contain it (and the noise and
the model-form error); the spread only shapes how the width varies with x and j.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np
import pandas as pd
from scipy.optimize import nnls
from scipy.spatial import cKDTree
from scipy.stats import norm

from dmfcflow.data.readers import read_csv
from dmfcflow.identification.result import ConvergenceError, IdentificationError
from dmfcflow.identification.stages import constant_factors
from dmfcflow.identification.validation import fold_fits, operating_point_folds, predict
from dmfcflow.identification.varpro import from_k
from dmfcflow.model.parameters import PARAMETER_NAMES, ModelParameters
from dmfcflow.model.quantities import OPERATING_POINT

#: Columns of the calibration table (one row per out-of-sample point).
CALIBRATION_COLUMNS = (
    "run_id",
    "purpose",
    "source",
    "fold",
    *OPERATING_POINT,
    "j_A_cm2",
    "V_V",
    "V_pred_V",
    "residual_V",
    "weight",
    "spread_V",
)
#: Fewest distinct operating points that leave-operating-points-out CV can use.
MIN_OPERATING_POINTS = 3


def operating_point_key(points: pd.DataFrame) -> pd.Series:
    """One string per row naming its operating point (as floats rounded to 1e-6)."""
    return points[list(OPERATING_POINT)].astype(float).round(6).astype(str).agg("|".join, axis=1)


def operating_point_weights(
    points: pd.DataFrame, bounds: dict | None = None, seed: int = 0, n_mc: int = 20000
) -> np.ndarray:
    """Per row the weight of its point in the uniform distribution over ``bounds``
    (docs/uncertainty.md, "Weights"): the share of the decision box nearest to its
    operating point (a Monte-Carlo Voronoi volume in bound-normalised coordinates,
    ``n_mc`` seeded points; equal shares without ``bounds``), split over the runs at
    that point (repeats count as one run) and over each run's points by their current
    spacing (A/cm2). Normalised to mean 1."""

    key = operating_point_key(points)
    codes, uniques = pd.factorize(key)
    share = np.full(len(uniques), 1.0 / max(len(uniques), 1))
    if bounds is not None and len(uniques):
        lo = np.array([float(bounds[f][0]) for f in OPERATING_POINT])
        span = np.array([float(bounds[f][1]) for f in OPERATING_POINT]) - lo
        span = np.where(span > 0, span, 1.0)
        first = points.groupby(codes, sort=True)[list(OPERATING_POINT)].first()
        ops = (first.to_numpy(float) - lo) / span
        rng = np.random.default_rng(int(seed))
        _, nearest = cKDTree(ops).query(rng.random((int(n_mc), len(OPERATING_POINT))))
        share = np.bincount(np.asarray(nearest), minlength=len(uniques)) / float(n_mc)
    runs = points.groupby(codes)["run_id"].transform("nunique").to_numpy(float)
    dj = np.empty(len(points))
    for _, idx in points.groupby("run_id", sort=False).indices.items():
        j = points["j_A_cm2"].to_numpy(float)[idx]
        order = np.argsort(j, kind="stable")
        step = np.gradient(j[order]) if len(j) > 1 else np.ones(1)
        dj[idx[order]] = np.abs(step)
    w = share[codes] / runs * dj
    mean = w.mean() if len(w) else 1.0
    return w / mean if mean > 0 else np.ones(len(points))


def coefficient_growth(
    member: ModelParameters, fitted: ModelParameters, published: ModelParameters
) -> tuple[float, str]:
    """Largest growth (decades) of a coefficient of ``member`` beyond the larger of its
    fitted and published magnitudes, and its name (0 when none grew)."""
    if not np.isfinite(member.k).all():
        return float("inf"), f"k{1 + int(np.argmax(~np.isfinite(member.k)))}"
    ref = np.maximum(np.abs(fitted.k), np.abs(published.k))
    with np.errstate(divide="ignore", invalid="ignore"):
        decades = np.log10(np.abs(member.k) / ref)
    decades = np.where(np.isfinite(decades), decades, 0.0)
    i = int(np.argmax(decades))
    return float(max(decades[i], 0.0)), f"k{i + 1}"


@dataclass
class CrossFit:
    """The fold refits: valid ``members``, one record per fold and the out-of-fold
    predictions (V, NaN where the fold failed) aligned with ``points``."""

    fitted: ModelParameters
    members: list[ModelParameters]
    folds: list[dict]
    points: pd.DataFrame
    prediction_V: np.ndarray
    seconds: float
    warnings: list[str] = field(default_factory=list)

    @property
    def n_failed(self) -> int:
        return sum(f["status"] != "ok" for f in self.folds)

    @property
    def out_of_fold_rmse_V(self) -> float:
        """RMS (V) of the out-of-fold residuals at j > 0 (NaN where no fold is valid)."""
        j = self.points["j_A_cm2"].to_numpy(float)
        r = self.prediction_V - self.points["V_comp_V"].to_numpy(float)
        r = r[(j > 0) & np.isfinite(r)]
        return float(np.sqrt(np.mean(r * r))) if r.size else float("nan")

    def facts(self) -> dict:
        """The refits' summary (band_refits.json ``refits``; no timings: two runs write
        the same bytes)."""
        return {
            "n_folds": len(self.folds),
            "n_members": len(self.members),
            "n_failed": self.n_failed,
            "out_of_fold_rmse_V": self.out_of_fold_rmse_V,
            "folds": self.folds,
        }


def cross_fit(
    train: pd.DataFrame,
    hfr: pd.DataFrame | None,
    published: ModelParameters,
    fitted: ModelParameters,
    *,
    folds: int,
    seed: int,
    V_th_V: float,
    max_nfev: int = 400,
    n_starts: int = 0,
    max_decades: float = 3.0,
    fixed_factors=None,
    voltage_column: str = "V_comp_V",
) -> CrossFit:
    """Leave-operating-points-out refits of the staged fit (``min(folds, points)`` folds).

    ``train`` are the fit's training points (binned as in the fit), ``fitted`` the full
    fit (its optimum is every fold's first start), ``published`` the held values, the
    second start and the magnitude reference of the divergence check. Raises
    IdentificationError when fewer than MIN_OPERATING_POINTS operating points exist.
    """

    n_points = int(operating_point_key(train).nunique())
    if n_points < MIN_OPERATING_POINTS:
        raise IdentificationError(
            f"band refits: {n_points} distinct training operating point(s); leave-operating-"
            f"points-out cross-validation needs at least {MIN_OPERATING_POINTS}"
        )
    k = min(int(folds), n_points)
    fixed = constant_factors(train) if fixed_factors is None else list(fixed_factors)
    groups = operating_point_folds(train, k, seed)
    theta_fit = from_k(fitted)[0]
    t0 = time.perf_counter()
    pred = np.full(len(train), np.nan)
    members, records = [], []
    folds_ = fold_fits(
        train,
        groups,
        hfr,
        published,
        seed=seed,
        catch=(ConvergenceError, IdentificationError, ValueError, np.linalg.LinAlgError),
        V_th_V=V_th_V,
        n_starts=n_starts,
        max_nfev=max_nfev,
        extra_starts=[theta_fit],
        voltage_column=voltage_column,
        fixed_factors=fixed,
    )
    for i, held, test, fit in folds_:
        record = {"fold": i, "runs": [str(r) for r in held], "n_points": int(test.sum())}
        if isinstance(fit, Exception):
            records.append(record | {"status": "failed", "message": str(fit)})
            continue
        if not fit.closed.converged:  # stalled in a flat valley: not a member either
            message = fit.stages["closed_circuit"].info["fallback"]
            records.append(record | {"status": "not converged", "message": message})
            continue
        decades, name = coefficient_growth(fit.params, fitted, published)
        record |= {"growth_decades": decades, "growth_coefficient": name}
        if decades > max_decades:
            records.append(
                record
                | {
                    "status": "diverged",
                    "message": f"{name} = {fit.params[name]:.3g} grew {decades:.1f} decades "
                    f"beyond the fit's {fitted[name]:.3g}",
                }
            )
            continue
        pred[test] = predict(train[test], fit.params)
        members.append(fit.params.replace(name=f"f{i:03d}"))
        records.append(record | {"status": "ok", "message": ""})
    warnings = [
        f"band refits: fold {r['fold']} ({', '.join(r['runs'][:4])}"
        f"{', ...' if len(r['runs']) > 4 else ''}) {r['status']}: {r['message']}"
        for r in records
        if r["status"] != "ok"
    ]
    return CrossFit(
        fitted=fitted,
        members=members,
        folds=records,
        points=train,
        prediction_V=pred,
        seconds=time.perf_counter() - t0,
        warnings=warnings,
    )


def member_spread(points: pd.DataFrame, fitted: ModelParameters, members) -> np.ndarray:
    """RMS deviation (V) of the members' voltages from the fit's at every row of ``points``
    (NaN where any is past its limiting current; NaN without members)."""

    if not members:
        return np.full(len(points), np.nan)
    base = predict(points, fitted)
    dev = np.stack([predict(points, m) for m in members]) - base
    return np.sqrt(np.mean(dev * dev, axis=0))


def calibration_table(
    crossfit: CrossFit,
    others: pd.DataFrame | None = None,
    bounds: dict | None = None,
    seed: int = 0,
    voltage_column: str = "V_comp_V",
) -> pd.DataFrame:
    """The out-of-sample points (j > 0): CV rows (``source`` cv, ``fold``) and the rows of
    never-fitted runs ``others`` predicted by the full fit (``source`` held_out, fold -1),
    with their weights (:func:`operating_point_weights` over the decision ``bounds``) and
    member spreads (CALIBRATION_COLUMNS)."""

    train = crossfit.points
    fold_of = {r: f["fold"] for f in crossfit.folds for r in f["runs"]}
    cv = train.assign(
        source="cv",
        fold=train["run_id"].astype(str).map(fold_of).astype(int),
        V_pred_V=crossfit.prediction_V,
    )
    parts = [cv]
    if others is not None and len(others):
        parts.append(
            others.assign(source="held_out", fold=-1, V_pred_V=predict(others, crossfit.fitted))
        )
    table = pd.concat(parts, ignore_index=True)
    table = table[table["j_A_cm2"] > 0].reset_index(drop=True)
    if "purpose" not in table.columns:
        table["purpose"] = ""
    table["V_V"] = table[voltage_column].to_numpy(float)
    table["residual_V"] = table["V_pred_V"] - table["V_V"]
    table["weight"] = operating_point_weights(table, bounds, seed)
    table["spread_V"] = member_spread(table, crossfit.fitted, crossfit.members)
    return table[list(CALIBRATION_COLUMNS)]


@dataclass(frozen=True)
class OperatingWindow:
    """Where a scenario operates: j in [j_min, j_max] (A/cm2) and voltages within
    ``factor`` x the requirement band of V_set (V)."""

    V_set_V: float
    band_pct: float
    j_min_A_cm2: float
    j_max_A_cm2: float
    factor: float = 2.0

    @property
    def V_low_V(self) -> float:
        return self.V_set_V * (1.0 - self.factor * self.band_pct / 100.0)

    @property
    def V_high_V(self) -> float:
        return self.V_set_V * (1.0 + self.factor * self.band_pct / 100.0)

    @property
    def requirement_half_width_V(self) -> float:
        """Half-width of the requirement band itself (V)."""
        return self.V_set_V * self.band_pct / 100.0

    def contains(self, V, j) -> np.ndarray:
        """Whether (V, j) lie in the window (False where V is NaN)."""
        V, j = np.asarray(V, float), np.asarray(j, float)
        with np.errstate(invalid="ignore"):
            return (
                (j >= self.j_min_A_cm2 - 1e-12)
                & (j <= self.j_max_A_cm2 + 1e-12)
                & (V >= self.V_low_V)
                & (V <= self.V_high_V)
            )

    def to_json(self) -> dict:
        return {
            "j_min_A_cm2": self.j_min_A_cm2,
            "j_max_A_cm2": self.j_max_A_cm2,
            "V_low_V": self.V_low_V,
            "V_high_V": self.V_high_V,
            "factor": self.factor,
            "definition": (
                f"j in [{self.j_min_A_cm2:g}, {self.j_max_A_cm2:g}] A/cm2 and V within "
                f"{self.factor:g} x the +-{self.band_pct:g} % band of V_set = "
                f"{self.V_set_V:g} V"
            ),
        }


def scale_model(residual_V, spread_V, weight) -> tuple[float, float]:
    """``(sigma0_V, kappa)`` of ``s^2 = sigma0^2 + kappa^2 spread^2`` from the weighted
    non-negative least squares of the squared residuals (scipy.optimize.nnls)."""

    r2 = np.asarray(residual_V, float) ** 2
    sp2 = np.asarray(spread_V, float) ** 2
    sw = np.sqrt(np.asarray(weight, float))
    A = np.column_stack([np.ones_like(r2), sp2]) * sw[:, None]
    # columns scaled to unit norm so that nnls treats both alike
    norms = np.linalg.norm(A, axis=0)
    norms[norms == 0] = 1.0
    coef, _ = nnls(A / norms, r2 * sw)
    coef = coef / norms
    sigma0, kappa = float(np.sqrt(coef[0])), float(np.sqrt(coef[1]))
    if sigma0 == 0.0 and kappa == 0.0:  # all residuals zero: a degenerate but valid scale
        sigma0 = float(np.sqrt(np.average(r2, weights=weight))) or 1e-12
    return sigma0, kappa


def scale(spread_V, sigma0_V: float, kappa: float) -> np.ndarray:
    """The band's local scale ``s`` (V) at the given member spreads (V)."""
    spread = np.asarray(spread_V, float)
    return np.sqrt(sigma0_V**2 + (kappa * spread) ** 2)


def conformal_quantile(scores, weights, confidence: float) -> float:
    """The ``confidence`` quantile of the weighted scores (the inverse of the weighted
    empirical CDF; ``np.quantile`` with ``weights``)."""
    return float(
        np.quantile(np.asarray(scores, float), confidence, weights=weights, method="inverted_cdf")
    )


class CalibrationError(IdentificationError):
    """The window holds too few out-of-sample points for a calibrated band."""


def calibrate(
    table: pd.DataFrame,
    window: OperatingWindow,
    confidence: float,
    min_operating_points: int = 8,
) -> dict:
    """The calibrated band of ``window`` at level ``confidence`` from a
    :func:`calibration_table`: scale model, conformal quantile and the facts.

    Raises CalibrationError when the window holds fewer than ``min_operating_points``
    distinct operating points with a finite residual and spread.
    """
    inside = window.contains(table["V_V"], table["j_A_cm2"])
    ok = np.isfinite(table["residual_V"].to_numpy(float)) & np.isfinite(
        table["spread_V"].to_numpy(float)
    )
    sub = table[inside & ok]
    n_ops = int(operating_point_key(sub).nunique()) if len(sub) else 0
    if n_ops < min_operating_points:
        raise CalibrationError(
            f"the operating window ({window.to_json()['definition']}) holds out-of-sample "
            f"points of {n_ops} operating point(s); a calibrated band needs at least "
            f"{min_operating_points} (config robustness.min_operating_points)"
        )
    r = sub["residual_V"].to_numpy(float)
    spread = sub["spread_V"].to_numpy(float)
    w = sub["weight"].to_numpy(float)
    sigma0, kappa = scale_model(r, spread, w)
    s = scale(spread, sigma0, kappa)
    q_hat = conformal_quantile(np.abs(r) / s, w, confidence)
    half = q_hat * s
    return {
        "confidence": float(confidence),
        "q_hat": q_hat,
        "sigma0_V": sigma0,
        "kappa": kappa,
        "n_points": int(len(sub)),
        "n_operating_points": n_ops,
        "n_runs": int(sub["run_id"].nunique()),
        "sources": {k: int(v) for k, v in sub["source"].value_counts().sort_index().items()},
        "mean_half_width_V": float(np.average(half, weights=w)),
        "max_half_width_V": float(half.max()),
        "rms_residual_V": float(np.sqrt(np.average(r * r, weights=w))),
    }


def ensemble_table(fitted: ModelParameters, members: list[ModelParameters]) -> pd.DataFrame:
    """One row per member (``fitted`` first, then the fold models), one column per coefficient."""
    rows = [{"member": "fitted", **fitted.as_dict()}]
    rows += [{"member": m.name, **m.as_dict()} for m in members]
    return pd.DataFrame(rows, columns=["member", *PARAMETER_NAMES])


def read_ensemble(path) -> tuple[ModelParameters, list[ModelParameters]]:
    """The fitted set and the fold members of an ``ensemble.csv``."""
    return ensemble_sets(read_csv(path), str(path))


def ensemble_sets(table: pd.DataFrame, where: str = "ensemble") -> tuple[ModelParameters, list]:
    """The fitted set and the members of an :func:`ensemble_table`."""
    if "member" not in table.columns or "fitted" not in set(table["member"]):
        raise IdentificationError(f"{where}: needs a member column with a 'fitted' row")
    missing = [c for c in PARAMETER_NAMES if c not in table.columns]
    if missing:
        raise IdentificationError(f"{where}: missing coefficient column(s) {', '.join(missing)}")

    def params(row) -> ModelParameters:
        k = [float(row[f"k{i}"]) for i in range(1, 25)]
        return ModelParameters(np.array(k), float(row["V_th_V"]), str(row["member"]))

    sets = [params(row) for _, row in table.iterrows()]
    fitted = next(s for s in sets if s.name == "fitted")
    return fitted, [s for s in sets if s.name != "fitted"]


def coefficient_intervals(
    fitted: ModelParameters, members: list[ModelParameters], confidence: float
) -> pd.DataFrame:
    """Grouped-jackknife standard errors and normal intervals (level ``confidence``) of
    every coefficient from K fold refits: ``se^2 = (K - 1)/K sum (k_i - mean)^2``."""

    values = np.array([[m[n] for n in PARAMETER_NAMES] for m in members], dtype=float)
    K = len(members)
    if K >= 2:
        mean = values.mean(axis=0)
        se = np.sqrt((K - 1) / K * np.sum((values - mean) ** 2, axis=0))
    else:
        mean = values.mean(axis=0) if K else np.full(len(PARAMETER_NAMES), np.nan)
        se = np.full(len(PARAMETER_NAMES), np.nan)
    z = float(norm.ppf(0.5 + confidence / 2.0))
    value = np.array([fitted[n] for n in PARAMETER_NAMES])
    return pd.DataFrame(
        {
            "name": PARAMETER_NAMES,
            "value": value,
            "jackknife_mean": mean,
            "jackknife_se": se,
            "ci_low": value - z * se,
            "ci_high": value + z * se,
            "confidence": confidence,
            "n_folds": K,
        }
    )
