"""Staged identification of the semi-empirical model (paper Sec. 2.2, SPEC 5.4).

Stage 1, resistance (k5-k7): ``ln R = ln(k5 e^k7) + k6 / T`` is linear in 1/T, fitted by
OLS on ``hfr.csv``. Only the product ``k5 e^k7`` is identifiable: k7 is held at the
published value and k5 follows.

Stage 2, open circuit (k1-k4): ``V_oc - V_th = k4 + k1 T + k2 T ln C_M + k3 T ln F_A``,
OLS on the j = 0 points. Only ``V_th + k4`` is identifiable: V_th is held at config
``model.V_th_V``.

Stage 3, closed circuit (k8-k24) with stages 1-2 fixed, by nonlinear least squares on
the compensated I-V curves. In the printed form the two prefactors
``A = k9 T + k10 C^2 + k11 C + k12`` and ``B = k18 T + ...`` are about -187 and +187 V
and multiply brackets near -40, so the k-parametrisation is hopelessly conditioned.
Writing ``d = k13 - k23`` the loss becomes exactly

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
Predictions past the model's limiting current are NaN; during the fit a measured
point at or beyond it is penalised so the optimiser keeps every measured point inside.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np
import pandas as pd
import statsmodels.api as sm
from scipy.optimize import least_squares

from dmfcflow.errors import DmfcflowError
from dmfcflow.model.parameters import K_NAMES, ModelParameters
from dmfcflow.model.semi_empirical import (
    area_specific_resistance,
    cell_voltage,
    closed_circuit_loss,
    open_circuit_voltage,
    voltage_grid,
)

T_REF_K = 323.0
POINT_COLUMNS = ("run_id", "T_K", "C_M_mol_L", "F_M_ccm", "F_A_sccm", "j_A_cm2")
LINEAR_NAMES = ("a_T", "a_C2", "a_C", "a_0", "g_T", "g_C2", "g_C", "g_0", "k8", "k17", "k24")
NONLINEAR_NAMES = ("ln_jlim_ref", "k16", "mu", "nu", "k23")
# Bounds of the nonlinear parameters (ln j_lim at 323 K, 1 mol/L in ln(A/cm2); k16 in K).
NONLINEAR_BOUNDS = (
    np.array([np.log(1e-3), 0.0, -1.0, -1.0, -100.0]),
    np.array([np.log(1e3), 20000.0, 1.0, 1.0, 30.0]),
)
UNITS = {
    "V_th_V": "V",
    "k1": "V/K",
    "k2": "V/K",
    "k3": "V/K",
    "k4": "V",
    "k5": "ohm cm2",
    "k6": "K",
    "k7": "1",
    "k8": "V cm4/A2",
    "k9": "V/K",
    "k10": "V L2/mol2",
    "k11": "V L/mol",
    "k12": "V",
    "k13": "1",
    "k14": "1",
    "k15": "A L/(cm2 mol)",
    "k16": "K",
    "k17": "V cm2/A",
    "k18": "V/K",
    "k19": "V L2/mol2",
    "k20": "V L/mol",
    "k21": "V",
    "k22": "1",
    "k23": "1",
    "k24": "V cm4/A2",
}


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


# ----------------------------------------------------------------------------- stage 1
def fit_resistance(hfr: pd.DataFrame, k7_fixed: float) -> StageResult:
    """OLS of ``ln(asr)`` on ``1/T``; k7 held at ``k7_fixed``, k5 = exp(b0 - k7)."""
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


# ----------------------------------------------------------------------------- stage 2
def open_circuit_design(T_K, C_M_mol_L, F_A_sccm) -> np.ndarray:
    """Regressor matrix ``[1, T, T ln C_M, T ln F_A]`` (columns k4, k1, k2, k3)."""
    T = np.asarray(T_K, float)
    return np.column_stack([np.ones_like(T), T, T * np.log(C_M_mol_L), T * np.log(F_A_sccm)])


def fit_open_circuit(ocv: pd.DataFrame, V_th_V: float, voltage_column="V_comp_V") -> StageResult:
    """OLS of ``V_oc - V_th`` on ``[1, T, T ln C_M, T ln F_A]`` (statsmodels)."""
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


# ----------------------------------------------------------------------------- stage 3
@dataclass
class _Arrays:
    j: np.ndarray
    T: np.ndarray
    C: np.ndarray
    lnFM: np.ndarray
    lnFA: np.ndarray
    y: np.ndarray  # measured loss V_oc - R j - V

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


def _jlim(theta, T, C):
    """Limiting current density of the nonlinear parameters (A/cm2)."""
    return np.exp(theta[0] - theta[1] * (1.0 / T - 1.0 / T_REF_K)) * C * C


def _design(theta, d, X: _Arrays, margin=1e-3):
    """Regressors of the 11 linear coefficients, and the limit-violation fraction."""
    _, _, mu, nu, k23 = theta
    frac = X.j / _jlim(theta, X.T, X.C)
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
    return B, frac


def _solve_linear(B, y):
    """Least squares ``B beta ~ y`` (column-scaled SVD solve)."""
    scale = np.linalg.norm(B, axis=0)
    scale[scale == 0] = 1.0
    beta, *_ = np.linalg.lstsq(B / scale, y, rcond=None)
    return beta / scale


PENALTY_WEIGHT_V = 10.0
LIMIT_MARGIN = 1e-3


def _outer_residuals(theta, d, X: _Arrays, penalty_weight=PENALTY_WEIGHT_V, margin=LIMIT_MARGIN):
    B, frac = _design(theta, d, X, margin)
    beta = _solve_linear(B, X.y)
    r = B @ beta - X.y
    pen = penalty_weight * np.maximum(0.0, frac - (1.0 - 10 * margin))
    return np.concatenate([r, pen])


class _VarPro:
    """Residuals and Kaufman Jacobian of the variable-projection problem, cached.

    For fixed ``theta`` the linear coefficients solve the column-scaled normal equations
    (Cholesky, one step of iterative refinement); the Jacobian of the projected residual
    is ``P_perp (dB/dtheta) beta`` (Kaufman 1975), with dB/dtheta by forward differences
    of the design matrix alone (no extra linear solves).
    """

    def __init__(self, d, X: _Arrays, penalty_weight=PENALTY_WEIGHT_V, margin=LIMIT_MARGIN):
        self.d, self.X, self.w, self.margin = d, X, penalty_weight, margin
        self._key = None

    def _update(self, theta):
        key = tuple(np.asarray(theta, float))
        if key == self._key:
            return
        from scipy.linalg import LinAlgError, cho_factor, cho_solve

        X, d = self.X, self.d
        B, frac = _design(theta, d, X, self.margin)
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
            v = ((_design(t2, d, X, self.margin)[0] / scale) @ b - Bb) / h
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
    theta: np.ndarray
    beta: np.ndarray
    d: float
    values: dict[str, float]
    cost: float
    starts: list[dict]
    best_start: int
    n_points: int


def fit_closed_circuit_arrays(
    X: _Arrays,
    d: float,
    starts: list[np.ndarray],
    max_nfev: int = 400,
    stage_label="closed circuit",
) -> ClosedCircuitResult:
    """Variable-projection least squares from every start; the best valid one wins."""
    lo, hi = NONLINEAR_BOUNDS
    x_scale = np.array([1.0, 1000.0, 0.05, 0.05, 1.0])
    records, best, best_cost = [], None, np.inf
    for i, start in enumerate(starts):
        x0 = np.clip(np.asarray(start, float), lo + 1e-9 * (hi - lo), hi - 1e-9 * (hi - lo))
        try:
            problem = _VarPro(d, X)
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
        B, frac = _design(sol.x, d, X)
        valid = bool(np.all(frac < 1.0)) and np.isfinite(sol.cost)
        rec = {
            "start": i,
            "status": int(sol.status),
            "message": str(sol.message),
            "cost": float(sol.cost),
            "nfev": int(sol.nfev),
            "valid": valid,
            "success": bool(sol.success),
        }
        records.append(rec)
        if sol.success and valid and sol.cost < best_cost:
            best, best_cost = (i, sol.x), sol.cost
    if best is None:
        reasons = "; ".join(f"start {r['start']}: {r['message']}" for r in records[:5])
        raise ConvergenceError(
            f"{stage_label}: nonlinear least squares did not converge from any of "
            f"{len(starts)} starts (max_nfev={max_nfev}; config fit.max_nfev, fit.n_starts); "
            f"{reasons}"
        )
    i, theta = best
    B, _ = _design(theta, d, X)
    beta = _solve_linear(B, X.y)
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


def screened_starts(n: int, n_screen: int, seed: int, X: _Arrays, d: float) -> list[np.ndarray]:
    """The ``n`` of ``n_screen`` uniform candidates with the lowest variable-projection cost.

    Cheap (one linear solve per candidate); complements the uniform starts, which keep
    the search from collapsing into the basin the screening favours.
    """
    if n <= 0:
        return []
    cand = random_starts(max(n, n_screen), seed)
    problem = _VarPro(d, X)
    costs = [problem.cost(c) for c in cand]
    order = np.argsort(np.asarray(costs), kind="stable")[:n]
    return [cand[i] for i in order]


def _full_jacobian(theta, beta, d, X: _Arrays, eps=1e-6):
    """d(model loss)/d(beta, theta) at the solution (n x 16)."""
    B, _ = _design(theta, d, X)
    cols = [B]
    base = B @ beta
    for i in range(len(theta)):
        h = eps * max(1.0, abs(theta[i]))
        t2 = np.array(theta, float)
        t2[i] += h
        cols.append(((_design(t2, d, X)[0] @ beta - base) / h)[:, None])
    return np.hstack(cols)


def _k_jacobian(p: ModelParameters, frame: pd.DataFrame, names):
    """d(loss)/d(k) of the raw k-parametrisation, for the conditioning comparison."""
    args = [frame[c].to_numpy(float) for c in ("j_A_cm2", "T_K", "C_M_mol_L", "F_M_ccm")]
    args.append(frame["F_A_sccm"].to_numpy(float))
    base = closed_circuit_loss(*args, p)
    cols = []
    for n in names:
        h = 1e-6 * max(1.0, abs(p[n]))
        cols.append((closed_circuit_loss(*args, p.replace(**{n: p[n] + h})) - base) / h)
    return np.column_stack(cols)


def _scaled_condition(J):
    norms = np.linalg.norm(J, axis=0)
    norms[norms == 0] = 1.0
    s = np.linalg.svd(J / norms, compute_uv=False)
    return float(s[0] / s[-1]) if s[-1] > 0 else float("inf")


def _top_correlations(cov, names, n=5):
    sd = np.sqrt(np.diag(cov))
    with np.errstate(invalid="ignore", divide="ignore"):
        corr = cov / np.outer(sd, sd)
    pairs = []
    for i in range(len(names)):
        for j in range(i + 1, len(names)):
            if np.isfinite(corr[i, j]):
                pairs.append((abs(corr[i, j]), names[i], names[j], corr[i, j]))
    pairs.sort(key=lambda t: (-t[0], t[1], t[2]))
    return [{"a": a, "b": b, "correlation": float(c)} for _, a, b, c in pairs[:n]]


# ----------------------------------------------------------------------------- staged fit
@dataclass
class FitResult:
    """The identified parameter set and everything needed to report it."""

    params: ModelParameters
    stages: dict[str, StageResult]
    closed: ClosedCircuitResult
    coefficients: pd.DataFrame
    info: dict
    warnings: list[str]


def _check_points(frame: pd.DataFrame, voltage_column: str, what: str):
    missing = [c for c in (*POINT_COLUMNS, voltage_column) if c not in frame.columns]
    if missing:
        raise IdentificationError(f"{what}: missing column(s) {', '.join(missing)}")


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
    ``n_screened`` best of ``n_screen`` uniform candidates.
    """
    _check_points(points, voltage_column, "training points")
    t0 = time.perf_counter()
    res = fit_resistance(hfr, published["k7"])
    ocv = points[points["j_A_cm2"] == 0]
    oc = fit_open_circuit(ocv, V_th_V, voltage_column)
    cc_frame = points[points["j_A_cm2"] > 0]
    if len(cc_frame) < 3 * len(LINEAR_NAMES + NONLINEAR_NAMES):
        raise IdentificationError(
            f"closed circuit: {len(cc_frame)} points with j > 0 are too few for 16 coefficients"
        )
    partial = published.replace(**res.values, **oc.values)
    V_oc = open_circuit_voltage(
        cc_frame["T_K"], cc_frame["C_M_mol_L"], cc_frame["F_A_sccm"], partial
    )
    R = area_specific_resistance(cc_frame["T_K"], partial)
    X = _Arrays.from_frame(cc_frame, np.asarray(V_oc), np.asarray(R), voltage_column)
    theta0, _, d = from_k(published)
    starts = [theta0, *(extra_starts or []), *random_starts(n_starts, seed)]
    starts += screened_starts(n_screened, n_screen, seed + 7919, X, d)
    cc = fit_closed_circuit_arrays(X, d, starts, max_nfev=max_nfev)
    params = partial.replace(name="fitted", **cc.values)
    params = ModelParameters(
        params.k, params.V_th_V, "fitted", "identified by dmfcflow.identification.core.fit_staged"
    )
    r_cc = -(X.y - (_design(cc.theta, d, X)[0] @ cc.beta))
    n, p_eff = len(r_cc), len(LINEAR_NAMES) + len(NONLINEAR_NAMES)
    info: dict = {"fit_time_s": None, "n_closed_circuit_points": n}
    cc_se = {k: float("nan") for k in cc.values}
    warnings = res.warnings + oc.warnings
    warnings.append(
        "closed circuit: the anode prefactor scale (k9..k12 against k13 - k23, k14, k22) is "
        "practically unidentifiable; k13 - k23 is held at its published value "
        f"{d:.6g} (k13 follows from the fitted k23)"
    )
    if uncertainty:
        J = _full_jacobian(cc.theta, cc.beta, d, X)
        s2 = float(r_cc @ r_cc) / max(n - p_eff, 1)
        # column-scaled so that pinv's cut-off does not drop weakly scaled parameters
        norms = np.linalg.norm(J, axis=0)
        norms[norms == 0] = 1.0
        Js = J / norms
        cov_phi = s2 * np.linalg.pinv(Js.T @ Js) / np.outer(norms, norms)
        phi_names = list(LINEAR_NAMES + NONLINEAR_NAMES)
        # delta method to k-space
        phi0 = np.concatenate([cc.beta, cc.theta])
        k_names = list(cc.values)
        k0 = np.array([cc.values[k] for k in k_names])
        G = np.zeros((len(k_names), len(phi0)))
        for i in range(len(phi0)):
            h = 1e-7 * max(1.0, abs(phi0[i]))
            ph = phi0.copy()
            ph[i] += h
            kk = to_k(ph[11:], ph[:11], d)
            G[:, i] = (np.array([kk[k] for k in k_names]) - k0) / h
        cov_k = G @ cov_phi @ G.T
        cc_se = {k: float(np.sqrt(max(cov_k[i, i], 0.0))) for i, k in enumerate(k_names)}
        Jk = _k_jacobian(params, cc_frame, k_names)
        info |= {
            "condition_number_fitted_parametrisation": _scaled_condition(J),
            "condition_number_k_parametrisation": _scaled_condition(Jk),
            "strongest_correlations_fitted_parametrisation": _top_correlations(cov_phi, phi_names),
            "strongest_correlations_k": [
                c
                for c in _top_correlations(cov_k, k_names, 8)
                if {c["a"], c["b"]} != {"k13", "k23"}
            ][:5],
        }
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
    cc_stage = StageResult(
        name="closed_circuit",
        values=cc.values,
        std_errors=cc_se,
        status={k: "fitted" for k in cc.values},
        rmse=float(np.sqrt(np.mean(r_cc**2))),
        rmse_unit="V",
        n_points=n,
        info={
            "best_start": cc.best_start,
            "n_starts_at_best": n_best,
            "starts": cc.starts,
            "held_fixed": {"k13_minus_k23": d},
            "fitted_parametrisation": dict(
                zip(LINEAR_NAMES + NONLINEAR_NAMES, np.concatenate([cc.beta, cc.theta]))
            ),
        },
    )
    stages = {"resistance": res, "open_circuit": oc, "closed_circuit": cc_stage}
    info["fit_time_s"] = time.perf_counter() - t0
    return FitResult(
        params=params,
        stages=stages,
        closed=cc,
        coefficients=coefficient_table(params, stages),
        info=info,
        warnings=warnings,
    )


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
) -> tuple[np.ndarray, dict]:
    """Leave-runs-out CV: predictions of every point from a fit without its run's fold.

    Runs at the same operating point (e.g. the degradation repeats) always share a fold,
    so a held-out point is never predicted from a repeat of itself. The operating
    points are shuffled with ``seed`` and split into ``folds`` groups. Returns the
    out-of-fold predictions (aligned with ``points``) and a summary dict.
    """
    first = points.drop_duplicates("run_id").sort_values("run_id")
    op = first[["T_K", "C_M_mol_L", "F_M_ccm", "F_A_sccm"]].round(6).astype(str).agg("|".join, 1)
    op_runs: dict[str, list[str]] = {}
    for run_id, key in zip(first["run_id"], op):
        op_runs.setdefault(key, []).append(str(run_id))
    keys = np.array(sorted(op_runs))
    if folds > len(keys):
        raise IdentificationError(
            f"fit.cv_folds = {folds} exceeds the number of distinct training operating "
            f"points ({len(keys)})"
        )
    rng = np.random.default_rng(seed)
    groups = [
        np.array(sorted(r for k in part for r in op_runs[k]))
        for part in np.array_split(rng.permutation(keys), folds)
    ]
    pred = np.full(len(points), np.nan)
    fold_rmse = []
    extra = [warm_start] if warm_start is not None else None
    for i, held in enumerate(groups):
        test = points["run_id"].isin(held).to_numpy()
        fit = fit_staged(
            points[~test],
            hfr,
            published,
            V_th_V,
            n_starts=n_starts,
            seed=seed + 1 + i,
            max_nfev=max_nfev,
            extra_starts=extra,
            voltage_column=voltage_column,
            uncertainty=False,
            n_screened=n_screened,
            n_screen=n_screen,
        )
        pred[test] = predict(points[test], fit.params)
        fold_rmse.append(rmse(pred[test] - points.loc[test, voltage_column].to_numpy(float)))
    resid = pred - points[voltage_column].to_numpy(float)
    return pred, {
        "folds": folds,
        "grouping": "runs at the same operating point share a fold",
        "fold_runs": [sorted(str(r) for r in g) for g in groups],
        "fold_rmse_V": fold_rmse,
        "rmse_V": rmse(resid),
        "n_nonfinite_predictions": int(np.sum(~np.isfinite(pred))),
        "n_starts_per_fold": n_starts + n_screened + 1 + (1 if warm_start is not None else 0),
    }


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
    axes = [
        np.linspace(*bounds[name], n_per_axis)
        for name in ("T_K", "C_M_mol_L", "F_M_ccm", "F_A_sccm")
    ]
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


# ----------------------------------------------------------------------------- figures
def _model_line(row, params: ModelParameters, j_max: float, n: int = 120):
    j = np.linspace(0.0, j_max, n)
    V = cell_voltage(j, row["T_K"], row["C_M_mol_L"], row["F_M_ccm"], row["F_A_sccm"], params)
    return j, np.asarray(V, float)


def plot_parity(residuals: pd.DataFrame):
    """Measured (compensated) against modelled voltage, by role; CV predictions too."""
    from dmfcflow.report.plotting import COLORS, plt

    fig, axes = plt.subplots(1, 2, figsize=(8.0, 3.8), sharex=True, sharey=True)
    for ax, col, title in (
        (axes[0], "V_model_V", "fit (training runs) and held-out runs"),
        (axes[1], "V_cv_V", "leave-runs-out cross-validation"),
    ):
        for i, (role, g) in enumerate(residuals.groupby("role", sort=True)):
            if g[col].notna().any():
                ax.plot(g["V_comp_V"], g[col], "o", ms=2.5, alpha=0.6, color=COLORS[i], label=role)
        lims = [
            float(residuals["V_comp_V"].min()) - 0.02,
            float(residuals["V_comp_V"].max()) + 0.02,
        ]
        ax.plot(lims, lims, "-", color="0.3", lw=0.8)
        ax.set_xlabel("measured V_comp_V (V)")
        ax.set_title(title)
        ax.legend()
    axes[0].set_ylabel("model V (V)")
    fig.tight_layout()
    return fig


def plot_runs(points: pd.DataFrame, params: ModelParameters, voltage_column="V_comp_V"):
    """Small multiples: every run's compensated curve (dots) and the model (line)."""
    from dmfcflow.report.plotting import COLORS, plt

    order = {"design": 0, "degradation": 1, "validation": 2, "reference": 3}
    runs = points.drop_duplicates("run_id")
    runs = runs.assign(_order=runs["purpose"].map(order).fillna(9)).sort_values(
        ["_order", "seq"], kind="mergesort"
    )
    n = len(runs)
    ncol = int(np.ceil(np.sqrt(n * 1.3)))
    nrow = int(np.ceil(n / ncol))
    fig, axes = plt.subplots(
        nrow, ncol, figsize=(1.45 * ncol, 1.2 * nrow), sharex=True, sharey=True, squeeze=False
    )
    for ax in axes.flat[n:]:
        ax.set_visible(False)
    for ax, (_, run) in zip(axes.flat, runs.iterrows()):
        pts = points[points["run_id"] == run["run_id"]]
        j, V = _model_line(run, params, float(pts["j_A_cm2"].max()) * 1.05)
        ax.plot(pts["j_A_cm2"], pts[voltage_column], "o", ms=1.8, color=COLORS[1])
        ax.plot(j, V, "-", lw=0.9, color=COLORS[0])
        ax.set_title(str(run["run_id"]), fontsize=6, pad=2)
        ax.tick_params(labelsize=5)
        ax.grid(False)
    fig.supxlabel("j_A_cm2 (A/cm2)", fontsize=8)
    fig.supylabel("V_comp_V (V)", fontsize=8)
    fig.tight_layout(pad=0.3)
    return fig


def plot_validation(points: pd.DataFrame, params: ModelParameters, voltage_column="V_comp_V"):
    """Paper Fig. 8: model lines and measured dots of the validation cases."""
    from dmfcflow.report.plotting import COLORS, plt

    fig, ax = plt.subplots(figsize=(4.8, 3.8))
    runs = points.drop_duplicates("run_id").sort_values("run_id")
    for i, (_, run) in enumerate(runs.iterrows()):
        pts = points[points["run_id"] == run["run_id"]]
        color = COLORS[i % len(COLORS)]
        j, V = _model_line(run, params, float(pts["j_A_cm2"].max()) * 1.05)
        label = (
            f"{run['run_id']}: {run['T_K']:g} K, {run['C_M_mol_L']:g} M, "
            f"{run['F_M_ccm']:g} ccm, {run['F_A_sccm']:g} sccm"
        )
        ax.plot(j, V, "-", color=color, label=label)
        ax.plot(pts["j_A_cm2"], pts[voltage_column], "o", ms=3.5, color=color)
    ax.set_xlabel("j_A_cm2 (A/cm2)")
    ax.set_ylabel("V (V)")
    ax.set_ylim(bottom=min(0.0, float(points[voltage_column].min()) - 0.02))
    ax.set_title("validation runs (line: model, dot: measured)")
    ax.legend(fontsize=6)
    fig.tight_layout()
    return fig


def bench_comparison(params, bounds, j_A_cm2=0.06, n=4):
    """Model against the virtual bench on a coarse grid of the box (None if no bench)."""
    try:
        from dmfcflow.bench import load_bench_parameters, simulate
    except ImportError:
        return None
    bp = load_bench_parameters()
    axes = [np.linspace(*bounds[k], n) for k in ("T_K", "C_M_mol_L", "F_M_ccm", "F_A_sccm")]
    X = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 4)
    V_model = voltage_grid(X, np.array([j_A_cm2]), params)[:, 0]
    V_bench = np.array([simulate(*x, j_A_cm2, params=bp).V_V for x in X], dtype=float)
    both = np.isfinite(V_model) & np.isfinite(V_bench)
    return {
        "j_A_cm2": j_A_cm2,
        "grid_points_per_axis": n,
        "n_points": int(len(X)),
        "fraction_bench_finite": float(np.isfinite(V_bench).mean()),
        "fraction_model_finite": float(np.isfinite(V_model).mean()),
        "fraction_both_finite": float(both.mean()),
        "fraction_model_finite_where_bench_finite": float(
            both.sum() / max(np.isfinite(V_bench).sum(), 1)
        ),
        "fraction_model_finite_where_bench_limited": float(
            (np.isfinite(V_model) & ~np.isfinite(V_bench)).mean()
        ),
        "max_model_V_where_bench_limited": float(np.nanmax(V_model[~np.isfinite(V_bench)]))
        if (np.isfinite(V_model) & ~np.isfinite(V_bench)).any()
        else None,
        "rmse_model_minus_bench_V": rmse(V_model[both] - V_bench[both]),
        "max_abs_model_minus_bench_V": float(np.max(np.abs(V_model[both] - V_bench[both])))
        if both.any()
        else None,
    }


def identify(
    comp: pd.DataFrame,
    hfr: pd.DataFrame,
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
    compare_bench: bool = False,
):
    """The whole identification stage: staged fit, leave-runs-out CV, per-role residuals,
    the decision-box check and (bench data) the comparison with the bench.

    ``comp`` is the compensated polarization table (interface #3). Returns
    ``(fit, table, summary, train, seconds)``: the FitResult, every point with its model
    and CV prediction and role (train | validation | held_out), the fit_summary.json
    content, the training points, and (fit, fit + CV) wall times in s.
    """
    train = comp[comp["purpose"].isin(train_purposes)].reset_index(drop=True)
    if train.empty:
        raise IdentificationError(
            f"config fit.train_purposes = {list(train_purposes)}: no such runs in runs.csv"
        )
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
    )
    t_fit = time.perf_counter() - t0
    cv_pred, cv = cross_validate(
        train,
        hfr,
        published,
        folds=cv_folds,
        seed=seed,
        V_th_V=V_th_V,
        n_starts=cv_n_starts,
        max_nfev=max_nfev,
        warm_start=fit.closed.theta,
    )
    t_total = time.perf_counter() - t0
    params = fit.params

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

    def role_rmse(role):
        return rmse(table.loc[table["role"] == role, "residual_V"])

    warnings = list(fit.warnings)
    n_nan = {role: int(g["V_model_V"].isna().sum()) for role, g in table.groupby("role", sort=True)}
    for role, count in n_nan.items():
        if count:
            warnings.append(
                f"{count} {role} point(s) lie at/after the fitted model's limiting current "
                "(model NaN); they are left out of that RMSE"
            )
    if cv["n_nonfinite_predictions"]:
        warnings.append(
            f"cross-validation: {cv['n_nonfinite_predictions']} held-out point(s) beyond the "
            "fold model's limiting current (left out of the CV RMSE)"
        )
    box = box_check(params, bounds, box_j_A_cm2, box_grid_points)
    bench = None
    if compare_bench:  # data from the virtual bench
        try:
            bench = bench_comparison(params, bounds)
        except Exception as err:  # a comparison only; never fail the fit on it
            bench = {"error": str(err)}
    stages = fit.stages
    summary = {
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
            name: {
                "n_points": s.n_points,
                "rmse": s.rmse,
                "rmse_unit": s.rmse_unit,
                "info": s.info,
            }
            for name, s in stages.items()
        },
        "cross_validation": cv,
        "n_points": {
            role: int((table["role"] == role).sum()) for role in ("train", "validation", "held_out")
        },
        "n_model_nan": n_nan,
        "runs": {
            role: sorted(table.loc[table["role"] == role, "run_id"].unique().tolist())
            for role in ("train", "validation", "held_out")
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
        "bench_comparison": bench,
        "published_set": published.name,
        "warnings": warnings,
    }
    return fit, table, summary, train, (t_fit, t_total)
