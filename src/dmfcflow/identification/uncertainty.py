"""Uncertainty of the closed-circuit stage: Gauss-Newton covariance in the fitted
parametrisation, the delta method to k8..k24, conditioning and the strongest correlations.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from dmfcflow.identification.varpro import (
    LINEAR_NAMES,
    NONLINEAR_NAMES,
    ClosedCircuitData,
    ClosedCircuitResult,
    design_matrix,
    to_k,
)
from dmfcflow.model.parameters import ModelParameters
from dmfcflow.model.semi_empirical import closed_circuit_loss


def full_jacobian(theta, beta, d, X: ClosedCircuitData, eps=1e-6):
    """d(model loss)/d(beta, theta) at the solution (n x 16)."""
    B, _ = design_matrix(theta, d, X)
    cols = [B]
    base = B @ beta
    for i in range(len(theta)):
        h = eps * max(1.0, abs(theta[i]))
        t2 = np.array(theta, float)
        t2[i] += h
        cols.append(((design_matrix(t2, d, X)[0] @ beta - base) / h)[:, None])
    return np.hstack(cols)


def k_jacobian(p: ModelParameters, frame: pd.DataFrame, names):
    """d(loss)/d(k) of the raw k-parametrisation, for the conditioning comparison."""
    args = [frame[c].to_numpy(float) for c in ("j_A_cm2", "T_K", "C_M_mol_L", "F_M_ccm")]
    args.append(frame["F_A_sccm"].to_numpy(float))
    base = closed_circuit_loss(*args, p)
    cols = []
    for n in names:
        h = 1e-6 * max(1.0, abs(p[n]))
        cols.append((closed_circuit_loss(*args, p.replace(**{n: p[n] + h})) - base) / h)
    return np.column_stack(cols)


def scaled_condition(J):
    """Condition number of ``J`` with unit-norm columns (scale-free)."""
    norms = np.linalg.norm(J, axis=0)
    norms[norms == 0] = 1.0
    s = np.linalg.svd(J / norms, compute_uv=False)
    return float(s[0] / s[-1]) if s[-1] > 0 else float("inf")


def top_correlations(cov, names, n=5):
    """The ``n`` parameter pairs of ``cov`` with the largest absolute correlation."""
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


def closed_circuit_uncertainty(
    cc: ClosedCircuitResult,
    X: ClosedCircuitData,
    residuals: np.ndarray,
    params: ModelParameters,
    frame: pd.DataFrame,
) -> tuple[dict[str, float], dict]:
    """Standard errors of k8..k24 and the conditioning/correlation report.

    ``residuals`` (V) are the closed-circuit residuals at the solution, ``frame`` the
    closed-circuit points. The covariance ``s^2 (J^T J)^+`` of the fitted
    parametrisation is carried to k-space by the delta method.
    """
    d = cc.d
    J = full_jacobian(cc.theta, cc.beta, d, X)
    n, p_eff = len(residuals), len(LINEAR_NAMES) + len(NONLINEAR_NAMES)
    s2 = float(residuals @ residuals) / max(n - p_eff, 1)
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
    se = {k: float(np.sqrt(max(cov_k[i, i], 0.0))) for i, k in enumerate(k_names)}
    Jk = k_jacobian(params, frame, k_names)
    info = {
        "condition_number_fitted_parametrisation": scaled_condition(J),
        "condition_number_k_parametrisation": scaled_condition(Jk),
        "strongest_correlations_fitted_parametrisation": top_correlations(cov_phi, phi_names),
        "strongest_correlations_k": [
            c for c in top_correlations(cov_k, k_names, 8) if {c["a"], c["b"]} != {"k13", "k23"}
        ][:5],
    }
    return se, info
