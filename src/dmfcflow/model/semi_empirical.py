"""The simplified semi-empirical I-V model of an active DMFC (paper eq. 1).

Units (:mod:`dmfcflow.model.quantities`): T in K, C_M in mol/L, F_M in cm3/min, F_A in
sccm, j in A/cm2, V in V.
Every function broadcasts over its arguments with numpy rules, so operating points of
shape ``(n, 1)`` and current densities of shape ``(m,)`` give ``(n, m)`` voltages; the
terms that depend only on the operating point are evaluated on the ``(n, 1)`` shape.

Sub-models (callable on their own for the staged fit):

* open circuit  ``V_oc = V_th + k1 T + k2 T ln C_M + k3 T ln F_A + k4``
* resistance    ``R = k5 exp(k6/T + k7)``  (ohm cm2; only k5*e^k7 is identifiable)
* closed circuit: the activation/mass-transport terms k8..k24.

The mass-transport log argument ``C_M - j / (k15 exp(-k16/T) C_M)`` vanishes at the
limiting current ``j_lim = k15 exp(-k16/T) C_M^2``; at and beyond it the voltage is NaN
(never a clipped number an optimiser could exploit). At ``j == 0`` the voltage is the
open-circuit sub-model; negative ``j`` is NaN.
"""

from __future__ import annotations

import numpy as np

from dmfcflow.model.parameters import ModelParameters
from dmfcflow.model.quantities import OPERATING_POINT


def open_circuit_voltage(T_K, C_M_mol_L, F_A_sccm, p: ModelParameters):
    """Open-circuit sub-model (k1-k4), V."""
    k = p.k
    T = np.asarray(T_K, dtype=float)
    return p.V_th_V + k[3] + T * (k[0] + k[1] * np.log(C_M_mol_L) + k[2] * np.log(F_A_sccm))


def area_specific_resistance(T_K, p: ModelParameters):
    """Resistance sub-model (k5-k7), ohm cm2."""
    k = p.k
    return k[4] * np.exp(k[5] / np.asarray(T_K, dtype=float) + k[6])


def limiting_current_density(T_K, C_M_mol_L, p: ModelParameters):
    """Current density where the mass-transport log argument reaches zero, A/cm2."""
    k = p.k
    C = np.asarray(C_M_mol_L, dtype=float)
    return k[14] * np.exp(-k[15] / np.asarray(T_K, dtype=float)) * C * C


def closed_circuit_loss(j_A_cm2, T_K, C_M_mol_L, F_M_ccm, F_A_sccm, p: ModelParameters):
    """The closed-circuit terms (k8-k24) as a loss in V (V = V_oc - R j - loss).

    Defined for 0 < j < j_lim; NaN elsewhere (j <= 0 included).
    """
    k = p.k
    j = np.asarray(j_A_cm2, dtype=float)
    T = np.asarray(T_K, dtype=float)
    C = np.asarray(C_M_mol_L, dtype=float)
    # operating-point terms: evaluated on the operating-point shape only
    inv_D = 1.0 / (k[14] * np.exp(-k[15] / T) * C)
    anode_0 = k[8] * T + k[9] * C * C + k[10] * C + k[11]
    cathode_0 = k[17] * T + k[18] * C * C + k[19] * C + k[20]
    cathode_b0 = k[21] * np.log(F_A_sccm) + k[22]
    feed = k[23] * np.log(F_M_ccm)
    # current-density terms
    with np.errstate(divide="ignore", invalid="ignore"):
        ln_j = np.log(np.where(j > 0, j, np.nan))
        j2 = j * j
        arg = C - j * inv_D
        ln_arg = np.log(np.where(arg > 0, arg, np.nan))
        loss = (k[7] * j2 + anode_0) * (ln_j + k[12] - k[13] * ln_arg)
        loss = loss + (k[16] * j + cathode_0) * (ln_j + cathode_b0)
        loss = loss - j2 * feed
    return loss


def cell_voltage(j_A_cm2, T_K, C_M_mol_L, F_M_ccm, F_A_sccm, p: ModelParameters):
    """Cell voltage V of eq. 1, broadcast over all arguments.

    NaN past the limiting current and for j < 0; the open-circuit voltage at j == 0.
    """
    j = np.asarray(j_A_cm2, dtype=float)
    V_oc = open_circuit_voltage(T_K, C_M_mol_L, F_A_sccm, p)
    R = area_specific_resistance(T_K, p)
    V = V_oc - R * j - closed_circuit_loss(j, T_K, C_M_mol_L, F_M_ccm, F_A_sccm, p)
    if np.any(j == 0):
        V = np.where(j == 0, V_oc, V)
    return V


def voltage_grid(X, j_A_cm2, p: ModelParameters):
    """Voltages for operating points ``X`` (..., 4) at current densities ``j`` (m,).

    Columns of X are (T_K, C_M_mol_L, F_M_ccm, F_A_sccm); the result has shape
    ``X.shape[:-1] + (m,)``. This is the form the optimisers use.
    """
    X = np.asarray(X, dtype=float)
    if X.shape[-1] != 4:
        raise ValueError(f"operating points need 4 columns {OPERATING_POINT}")
    cols = [X[..., i, None] for i in range(4)]
    return cell_voltage(np.asarray(j_A_cm2, dtype=float), *cols, p)
