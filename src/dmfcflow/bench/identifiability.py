"""Identifiability of the bench calibration: Jacobian correlations and profile intervals.

Both work in the calibration's scaled coordinates (log for log-scaled parameters) on the
weighted residual vector of :func:`dmfcflow.bench.calibration.residuals`, whose cost
``C = |r|^2 / 2`` counts each target group at its stated scale and weight. The residuals
are not measurement errors, so the intervals are *tolerance* intervals: the range of one
parameter over which the weighted misfit, re-optimised over all the others, rises by at
most ``delta_cost`` (1.92 = chi2(1, 0.95)/2, the likelihood-ratio 95 % threshold if the
scales were standard deviations).
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import least_squares

from dmfcflow.bench.calibration import (
    FREE_PARAMETERS,
    CalibrationResult,
    pack,
    residuals,
    scaled_bounds,
    unpack,
)

DELTA_COST_95 = 1.92


def jacobian_correlation(result: CalibrationResult) -> dict:
    """Correlation matrix and linearised standard errors from the Jacobian at the optimum.

    ``cov = (J^T J)^+`` in scaled coordinates; a log-scaled parameter's standard error is
    relative (d ln p). Also the singular values of J (a near-zero one is an unidentified
    combination).
    """
    J = np.asarray(result.jacobian, dtype=float)
    cov = np.linalg.pinv(J.T @ J)
    sd = np.sqrt(np.maximum(np.diag(cov), 0.0))
    corr = cov / np.outer(np.where(sd > 0, sd, 1.0), np.where(sd > 0, sd, 1.0))
    sv = np.linalg.svd(J, compute_uv=False)
    names = list(result.names)
    return {
        "names": names,
        "scaled_coordinates": ["ln" if FREE_PARAMETERS[n][2] else "linear" for n in result.names],
        "standard_error_scaled": [float(v) for v in sd],
        "correlation": [[float(round(v, 6)) for v in row] for row in corr],
        "singular_values": [float(v) for v in sv],
        "condition_number": float(sv[0] / sv[-1]) if sv[-1] > 0 else float("inf"),
        "strongest_correlations": _strongest(names, corr),
    }


def _strongest(names, corr, n=6) -> list[dict]:
    pairs = [(abs(corr[i, k]), i, k) for i in range(len(names)) for k in range(i + 1, len(names))]
    pairs.sort(reverse=True)
    return [
        {"a": names[i], "b": names[k], "correlation": float(round(corr[i, k], 4))}
        for _, i, k in pairs[:n]
    ]


def _profile_cost(k, value, theta0, result: CalibrationResult, inner_nfev: int):
    """Cost with parameter k fixed at ``value`` (scaled), the others re-optimised."""
    names = result.names
    others = [i for i in range(len(names)) if i != k]
    lo, hi = scaled_bounds(names)
    base = result.params

    def fun(sub):
        theta = theta0.copy()
        theta[others] = sub
        theta[k] = value
        return residuals(unpack(theta, names, base))

    start = np.clip(theta0[others], lo[others] + 1e-9, hi[others] - 1e-9)
    sol = least_squares(
        fun, start, bounds=(lo[others], hi[others]), x_scale=1.0, max_nfev=inner_nfev
    )
    return float(sol.cost)


def _profile_side(k, sign, theta0, cost0, step0, result, delta, max_points, inner_nfev):
    """Edge of the profile interval on one side (scaled) and whether a bound stopped it."""
    lo, hi = scaled_bounds(result.names)
    bound = hi[k] if sign > 0 else lo[k]
    inside, step = theta0[k], step0
    for _ in range(max_points):
        trial = theta0[k] + sign * step
        if (trial - bound) * sign >= 0:
            if _profile_cost(k, bound, theta0, result, inner_nfev) - cost0 <= delta:
                return float(bound), True
            trial = 0.5 * (inside + bound)
        if _profile_cost(k, trial, theta0, result, inner_nfev) - cost0 > delta:
            return float(0.5 * (inside + trial)), False
        inside, step = trial, 2.0 * step
    return float(inside), False


def profile_intervals(
    result: CalibrationResult,
    delta_cost: float = DELTA_COST_95,
    max_points: int = 4,
    inner_nfev: int = 20,
) -> list[dict]:
    """Profile interval of every calibrated parameter (natural units), bounded budget.

    Per side the step starts at twice the linearised standard error (clipped to 1-25 %
    of the bound range) and doubles while the re-optimised cost stays within
    ``delta_cost``; the edge is the midpoint of the
    last inside and the first outside trial (or the bound, flagged ``reaches_bound``).
    """
    theta0 = pack(result.params, result.names)
    cost0 = 0.5 * float(np.sum(residuals(result.params) ** 2))
    sd = jacobian_correlation(result)["standard_error_scaled"]
    lo, hi = scaled_bounds(result.names)
    out = []
    for k, name in enumerate(result.names):
        width = hi[k] - lo[k]
        step0 = float(np.clip(2.0 * sd[k], 0.01 * width, 0.25 * width))
        edges = [
            _profile_side(k, s, theta0, cost0, step0, result, delta_cost, max_points, inner_nfev)
            for s in (-1, 1)
        ]
        log = FREE_PARAMETERS[name][2]
        lo_v, hi_v = (float(np.exp(e[0])) if log else e[0] for e in edges)
        out.append(
            {
                "name": name,
                "value": float(getattr(result.params, name)),
                "lower": lo_v,
                "upper": hi_v,
                "lower_reaches_bound": edges[0][1],
                "upper_reaches_bound": edges[1][1],
            }
        )
    return out


def bound_check(params, names, rel_tol: float = 1e-3, bounds: dict | None = None) -> list[dict]:
    """Every calibrated parameter with its bounds and whether it sits on one.

    On a bound means within ``rel_tol`` of the bound's range (in scaled coordinates);
    ``bounds`` defaults to :data:`FREE_PARAMETERS`.
    """
    bounds = FREE_PARAMETERS if bounds is None else bounds
    rows = []
    lo, hi = scaled_bounds(names, bounds)
    theta = pack(params, names, bounds)
    for n, t, a, b in zip(names, theta, lo, hi, strict=True):
        pos = (t - a) / (b - a)
        rows.append(
            {
                "name": n,
                "value": float(getattr(params, n)),
                "lower_bound": bounds[n][0],
                "upper_bound": bounds[n][1],
                "position_in_range": float(pos),
                "on_bound": bool(pos < rel_tol or pos > 1.0 - rel_tol),
            }
        )
    return rows
