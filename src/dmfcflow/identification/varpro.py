"""Closed-circuit stage by variable projection (paper Sec. 2.2, eq. 1).

In the printed form the two prefactors ``A = k9 T + k10 C^2 + k11 C + k12`` and
``B = k18 T + ...`` are about -187 and +187 V and multiply brackets near -40, so the
k-parametrisation is hopelessly conditioned. Writing ``d = k13 - k23`` the loss becomes
exactly

    loss = a(T,C) (ln j + k23 + k22 ln F_A) + g(T,C) (1 + mu M - nu ln F_A)
           + k8 j^2 (ln j + k13 + k14 M) + k17 j (ln j + k22 ln F_A + k23)
           - k24 j^2 ln F_M

with ``a = A + B`` (the Tafel-slope polynomial), ``g = d A`` (a voltage offset),
``mu = k14 / d``, ``nu = k22 / d`` and ``M = -ln(C_M - j / (k15 e^(-k16/T) C_M))``. The
scale of ``A`` against ``d`` (and k14, k22) is then practically unidentifiable: ``d``
only enters through terms below 1 mV. We hold ``d`` at its published value and fit

* 11 linear coefficients (a_T, a_C2, a_C, a_0, g_T, g_C2, g_C, g_0, k8, k17, k24) by
  linear least squares for every value of
* 5 nonlinear ones (ln j_lim at 323 K and 1 M, k16, mu, nu, k23), bounded, by
  ``scipy.optimize.least_squares`` (variable projection), multi-start from the
  published set and seeded random starts.

The map back to k8..k24 is exact, so the result is an ordinary parameter set.
During the fit a measured point at or beyond the limiting current is penalised so the
optimiser keeps every measured point inside.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.linalg import LinAlgError, cho_factor, cho_solve
from scipy.optimize import least_squares

from dmfcflow.identification.result import ConvergenceError
from dmfcflow.model.parameters import ModelParameters

T_REF_K = 323.0
LINEAR_NAMES = ("a_T", "a_C2", "a_C", "a_0", "g_T", "g_C2", "g_C", "g_0", "k8", "k17", "k24")
NONLINEAR_NAMES = ("ln_jlim_ref", "k16", "mu", "nu", "k23")
# Bounds of the nonlinear parameters (ln j_lim at 323 K, 1 mol/L in ln(A/cm2); k16 in K).
NONLINEAR_BOUNDS = (
    np.array([np.log(1e-3), 0.0, -1.0, -1.0, -100.0]),
    np.array([np.log(1e3), 20000.0, 1.0, 1.0, 30.0]),
)

PENALTY_WEIGHT_V = 10.0
LIMIT_MARGIN = 1e-3
#: A start that ran out of evaluations (``fit.max_nfev``) is taken as stalled in a flat
#: valley, not as failed, when a full Gauss-Newton step from its end point would lower its
#: cost by less than this fraction (:func:`gauss_newton_gain`): the cost is then within
#: about this fraction of a local minimum, but the parameters along the valley are not.
STALL_TOLERANCE = 0.01
#: Share of the bound span within which a nonlinear parameter counts as on its bound.
ON_BOUND = 1e-6


@dataclass
class ClosedCircuitData:
    """Closed-circuit points as arrays: j (A/cm2), T (K), C_M (mol/L), ln F_M (ln ccm),
    ln F_A (ln sccm) and the measured loss ``y = V_oc - R j - V`` (V)."""

    j: np.ndarray
    T: np.ndarray
    C: np.ndarray
    lnFM: np.ndarray
    lnFA: np.ndarray
    y: np.ndarray  # measured loss V_oc - R j - V
    # columns of LINEAR_NAMES held out of the fit (a factor constant in the data)
    zero_columns: tuple[int, ...] = field(default=())

    @classmethod
    def from_frame(cls, frame, V_oc, R, voltage_column):
        j = frame["j_A_cm2"].to_numpy(float)
        return cls(
            j=j,
            T=frame["T_K"].to_numpy(float),
            C=frame["C_M_mol_L"].to_numpy(float),
            lnFM=np.log(frame["F_M_ccm"].to_numpy(float)),
            lnFA=np.log(frame["F_A_sccm"].to_numpy(float)),
            y=V_oc - R * j - frame[voltage_column].to_numpy(float),
        )


def limiting_current(theta, T, C):
    """Limiting current density of the nonlinear parameters (A/cm2)."""
    return np.exp(theta[0] - theta[1] * (1.0 / T - 1.0 / T_REF_K)) * C * C


def design_matrix(theta, d, X: ClosedCircuitData, margin=LIMIT_MARGIN):
    """Regressors of the 11 linear coefficients, and the limit-violation fraction."""
    _, _, mu, nu, k23 = theta
    frac = X.j / limiting_current(theta, X.T, X.C)
    M = -np.log(X.C * np.maximum(1.0 - frac, margin))
    L = np.log(X.j)
    k22, k13, k14 = nu * d, k23 + d, mu * d
    phi = np.column_stack([X.T, X.C**2, X.C, np.ones_like(X.T)])
    tafel = (L + k23 + k22 * X.lnFA)[:, None] * phi
    offset = (1.0 + mu * M - nu * X.lnFA)[:, None] * phi
    j2 = X.j**2
    B = np.column_stack(
        [
            tafel,
            offset,
            j2 * (L + k13 + k14 * M),
            X.j * (L + k22 * X.lnFA + k23),
            -j2 * X.lnFM,
        ]
    )
    if X.zero_columns:
        B[:, list(X.zero_columns)] = 0.0
    return B, frac


def solve_linear(B, y):
    """Least squares ``B beta ~ y`` (column-scaled SVD solve)."""
    scale = np.linalg.norm(B, axis=0)
    scale[scale == 0] = 1.0
    beta, *_ = np.linalg.lstsq(B / scale, y, rcond=None)
    return beta / scale


class VarProProblem:
    """Residuals and Kaufman Jacobian of the variable-projection problem, cached.

    For fixed ``theta`` the linear coefficients solve the column-scaled normal equations
    (Cholesky, one step of iterative refinement); the Jacobian of the projected residual
    is ``P_perp (dB/dtheta) beta`` (Kaufman 1975), with dB/dtheta by forward differences
    of the design matrix alone (no extra linear solves).
    """

    def __init__(
        self, d, X: ClosedCircuitData, penalty_weight=PENALTY_WEIGHT_V, margin=LIMIT_MARGIN
    ):
        self.d, self.X, self.w, self.margin = d, X, penalty_weight, margin
        self._key = None

    def _update(self, theta):
        key = tuple(np.asarray(theta, float))
        if key == self._key:
            return

        X, d = self.X, self.d
        B, frac = design_matrix(theta, d, X, self.margin)
        scale = np.linalg.norm(B, axis=0)
        scale[scale == 0] = 1.0
        Bs = B / scale
        try:
            cf = cho_factor(Bs.T @ Bs)

            def solve(v):
                return cho_solve(cf, Bs.T @ v)

            b = solve(X.y)
            b = b + solve(X.y - Bs @ b)
        except (LinAlgError, ValueError):
            pinv = np.linalg.pinv(np.nan_to_num(Bs))

            def solve(v):
                return pinv @ v

            b = solve(X.y)
        r = Bs @ b - X.y
        thr = 1.0 - 10 * self.margin
        self._key, self._jac_key = key, None
        self._state = (np.array(theta, float), B, Bs, scale, b, solve, frac)
        self.res = np.concatenate([r, self.w * np.maximum(0.0, frac - thr)])

    def cost(self, theta) -> float:
        """Sum of squared residuals (inf if not finite)."""
        self._update(theta)
        c = float(self.res @ self.res)
        return c if np.isfinite(c) else np.inf

    def fun(self, theta):
        self._update(theta)
        return self.res

    def jacobian(self, theta):
        self._update(theta)
        if self._jac_key == self._key:
            return self.jac
        theta, B, Bs, scale, b, solve, frac = self._state
        X, d = self.X, self.d
        Bb = Bs @ b
        J = np.empty((len(X.y), len(theta)))
        for k in range(len(theta)):
            h = 1e-7 * max(1.0, abs(theta[k]))
            t2 = np.array(theta, float)
            t2[k] += h
            v = ((design_matrix(t2, d, X, self.margin)[0] / scale) @ b - Bb) / h
            J[:, k] = v - Bs @ solve(v)
        active = frac > 1.0 - 10 * self.margin
        Jp = np.zeros((len(frac), len(theta)))
        Jp[active, 0] = -self.w * frac[active]
        Jp[active, 1] = self.w * frac[active] * (1.0 / X.T[active] - 1.0 / T_REF_K)
        self.jac, self._jac_key = np.vstack([J, Jp]), self._key
        return self.jac


def to_k(theta, beta, d) -> dict[str, float]:
    """k8..k24 of nonlinear ``theta`` and linear ``beta`` coefficients (d = k13 - k23)."""
    ln_jref, k16, mu, nu, k23 = (float(v) for v in theta)
    a = np.asarray(beta[0:4], float)
    A = np.asarray(beta[4:8], float) / d
    Bc = a - A
    return {
        "k8": float(beta[8]),
        "k9": A[0],
        "k10": A[1],
        "k11": A[2],
        "k12": A[3],
        "k13": k23 + d,
        "k14": mu * d,
        "k15": float(np.exp(ln_jref + k16 / T_REF_K)),
        "k16": k16,
        "k17": float(beta[9]),
        "k18": Bc[0],
        "k19": Bc[1],
        "k20": Bc[2],
        "k21": Bc[3],
        "k22": nu * d,
        "k23": k23,
        "k24": float(beta[10]),
    }


def from_k(p: ModelParameters, d: float | None = None):
    """(theta, beta, d) of a parameter set; ``d`` defaults to its own k13 - k23."""
    d = p["k13"] - p["k23"] if d is None else d
    A = np.array([p["k9"], p["k10"], p["k11"], p["k12"]])
    Bc = np.array([p["k18"], p["k19"], p["k20"], p["k21"]])
    theta = np.array(
        [
            np.log(p["k15"]) - p["k16"] / T_REF_K,
            p["k16"],
            p["k14"] / d,
            p["k22"] / d,
            p["k23"],
        ]
    )
    beta = np.concatenate([A + Bc, d * A, [p["k8"], p["k17"], p["k24"]]])
    return theta, beta, d


@dataclass
class ClosedCircuitResult:
    """Best start of the variable projection: nonlinear ``theta``, linear ``beta``, the
    fixed ``d = k13 - k23``, the k8..k24 ``values``, the cost (V2) and every start's record."""

    theta: np.ndarray
    beta: np.ndarray
    d: float
    values: dict[str, float]
    cost: float
    starts: list[dict]
    best_start: int
    n_points: int
    #: False: no start converged and the best stalled one is returned (``flat``: where)
    converged: bool = True
    flat: dict | None = None


def free_columns(theta, bounds) -> np.ndarray:
    """Mask of the nonlinear parameters not on a bound of ``bounds`` (pinned ones included)."""
    lo, hi = bounds
    span = hi - lo
    theta = np.asarray(theta, float)
    return (theta - lo > ON_BOUND * span) & (hi - theta > ON_BOUND * span)


def gauss_newton_gain(problem: VarProProblem, theta, bounds) -> float:
    """Fraction of the cost a full Gauss-Newton step of the free parameters (those not on
    a bound) would remove at ``theta``: ``|J dx|^2 / |r|^2`` with ``J dx ~ -r``."""
    r = problem.fun(theta)
    J = problem.jacobian(theta)[:, free_columns(theta, bounds)]
    rr = float(r @ r)
    if not J.shape[1] or not np.isfinite(J).all() or rr == 0.0:
        return 0.0
    step, *_ = np.linalg.lstsq(J, -r, rcond=None)
    return float(np.sum((J @ step) ** 2) / rr)


def flat_direction(problem: VarProProblem, theta, bounds) -> dict:
    """The direction the data pin down least at ``theta``: the right singular vector of
    the smallest singular value of the projected Jacobian of the free nonlinear
    parameters (unit-norm columns), the parameters that make it up (|component| >= 0.3),
    the singular-value ratio and the strongest correlation of the free parameters."""
    free = free_columns(theta, bounds)
    names = [n for n, f in zip(NONLINEAR_NAMES, free) if f]
    J = problem.jacobian(theta)[: len(problem.X.y), free]
    norms = np.linalg.norm(J, axis=0)
    norms[norms == 0] = 1.0
    if not names or not np.isfinite(J).all():
        return {"parameters": [], "singular_value_ratio": None, "strongest_correlation": None}
    _, sv, vt = np.linalg.svd(J / norms, full_matrices=False)
    weak = vt[-1] * np.sign(vt[-1][np.argmax(np.abs(vt[-1]))])
    cov = np.linalg.pinv((J / norms).T @ (J / norms))
    sd = np.sqrt(np.clip(np.diag(cov), 1e-300, None))
    corr = cov / np.outer(sd, sd)
    pair = None
    if len(names) > 1:
        iu = np.triu_indices(len(names), 1)
        k = int(np.argmax(np.abs(corr[iu])))
        a, b = iu[0][k], iu[1][k]
        pair = {"a": names[a], "b": names[b], "correlation": float(corr[a, b])}
    return {
        "parameters": [n for n, v in zip(names, weak) if abs(v) >= 0.3],
        "direction": {n: float(v) for n, v in zip(names, weak)},
        "singular_value_ratio": float(sv[-1] / sv[0]) if sv[0] > 0 else None,
        "strongest_correlation": pair,
        "on_bound": [n for n, f in zip(NONLINEAR_NAMES, free) if not f],
    }


def fit_closed_circuit_arrays(
    X: ClosedCircuitData,
    d: float,
    starts: list[np.ndarray],
    max_nfev: int = 400,
    stage_label="closed circuit",
    bounds: tuple[np.ndarray, np.ndarray] | None = None,
) -> ClosedCircuitResult:
    """Variable-projection least squares from every start; the best valid one wins.

    ``bounds`` (default NONLINEAR_BOUNDS) may pin a parameter to a tiny interval (held
    fixed where the data do not vary its factor). When no start converges within
    ``max_nfev`` but one stalled in a flat valley (:data:`STALL_TOLERANCE`), the best
    stalled start is returned with ``converged=False`` and its :func:`flat_direction`;
    otherwise ConvergenceError.
    """
    lo, hi = NONLINEAR_BOUNDS if bounds is None else bounds
    x_scale = np.array([1.0, 1000.0, 0.05, 0.05, 1.0])
    records, best, best_cost = [], None, np.inf
    for i, start in enumerate(starts):
        x0 = np.clip(np.asarray(start, float), lo + 1e-9 * (hi - lo), hi - 1e-9 * (hi - lo))
        try:
            problem = VarProProblem(d, X)
            sol = least_squares(
                problem.fun,
                x0,
                jac=problem.jacobian,
                bounds=(lo, hi),
                x_scale=x_scale,
                method="trf",
                max_nfev=max_nfev,
            )
        except (ValueError, np.linalg.LinAlgError) as err:
            records.append({"start": i, "status": -99, "message": str(err), "cost": None})
            continue
        B, frac = design_matrix(sol.x, d, X)
        valid = bool(np.all(frac < 1.0)) and np.isfinite(sol.cost)
        rec = {
            "start": i,
            "status": int(sol.status),
            "message": str(sol.message),
            "cost": float(sol.cost),
            "nfev": int(sol.nfev),
            "valid": valid,
            "success": bool(sol.success),
            "theta": [float(v) for v in sol.x],
        }
        if valid and sol.status == 0:  # out of evaluations: stalled, or just short?
            rec["gauss_newton_gain"] = gauss_newton_gain(problem, sol.x, (lo, hi))
        records.append(rec)
        if sol.success and valid and sol.cost < best_cost:
            best, best_cost = (i, sol.x), sol.cost
    converged, flat = True, None
    if best is None:
        stalled = [r for r in records if r.get("gauss_newton_gain", 1.0) < STALL_TOLERANCE]
        if not stalled:
            reasons = "; ".join(f"start {r['start']}: {r['message']}" for r in records[:5])
            raise ConvergenceError(
                f"{stage_label}: nonlinear least squares did not converge from any of "
                f"{len(starts)} starts (max_nfev={max_nfev}; config fit.max_nfev, "
                f"fit.n_starts); {reasons}"
            )
        rec = min(stalled, key=lambda r: r["cost"])
        best, best_cost, converged = (rec["start"], np.asarray(rec["theta"])), rec["cost"], False
        flat = flat_direction(VarProProblem(d, X), best[1], (lo, hi))
        flat |= {
            "n_stalled_starts": len(stalled),
            "gauss_newton_gain": rec["gauss_newton_gain"],
            "max_nfev": int(max_nfev),
            "stalled_cost_spread_rel": float(max(r["cost"] for r in stalled) / best_cost - 1),
            "stalled_theta_range": {
                n: [min(r["theta"][k] for r in stalled), max(r["theta"][k] for r in stalled)]
                for k, n in enumerate(NONLINEAR_NAMES)
            },
        }
    i, theta = best
    B, _ = design_matrix(theta, d, X)
    beta = solve_linear(B, X.y)
    for rec in records:
        rec["at_best"] = bool(
            rec.get("valid") and rec["cost"] is not None and rec["cost"] <= best_cost * (1 + 1e-6)
        )
    return ClosedCircuitResult(
        theta=theta,
        beta=beta,
        d=d,
        values=to_k(theta, beta, d),
        cost=float(best_cost),
        starts=records,
        best_start=i,
        n_points=len(X.y),
        converged=converged,
        flat=flat,
    )


#: Box the random starts are drawn from (ln j_lim,ref, k16, mu, nu, k23).
START_BOX = (
    np.array([np.log(0.02), 500.0, -0.2, -0.3, -45.0]),
    np.array([np.log(10.0), 8000.0, 1.0, 0.3, 15.0]),
)


def random_starts(n: int, seed: int) -> list[np.ndarray]:
    """``n`` seeded starts of the nonlinear parameters drawn uniformly from START_BOX."""
    rng = np.random.default_rng(seed)
    lo, hi = START_BOX
    return [lo + (hi - lo) * rng.random(5) for _ in range(n)]


def screened_starts(
    n: int, n_screen: int, seed: int, X: ClosedCircuitData, d: float
) -> list[np.ndarray]:
    """The ``n`` of ``n_screen`` uniform candidates with the lowest variable-projection cost.

    Cheap (one linear solve per candidate); complements the uniform starts, which keep
    the search from collapsing into the basin the screening favours.
    """
    if n <= 0:
        return []
    cand = random_starts(max(n, n_screen), seed)
    problem = VarProProblem(d, X)
    costs = [problem.cost(c) for c in cand]
    order = np.argsort(np.asarray(costs), kind="stable")[:n]
    return [cand[i] for i in order]
