"""Closed-circuit terms held at the published values where a factor does not vary in the
data (docs/data_contract.md, "Required and optional"; paper eq. 1).

With C_M (or T) constant, the C_M (T) columns of the Tafel-slope and offset polynomials
are multiples of their constant columns, so only their sum at the constant value is
identified: the fit zeroes them, and :meth:`ClosedCircuitHold.restore` puts the
published values back while moving their contribution into a_0 and g_0, which leaves
every prediction at the constant value unchanged. The F_M term ``-k24 j^2 ln F_M`` is
fixed at the published k24 (taken out of the data), and nu (F_A) and k16 (T) are pinned
to their published values.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from dmfcflow.identification.varpro import (
    LINEAR_NAMES,
    NONLINEAR_BOUNDS,
    NONLINEAR_NAMES,
    ClosedCircuitData,
    ClosedCircuitResult,
    from_k,
    to_k,
)
from dmfcflow.model.parameters import ModelParameters
from dmfcflow.model.quantities import OPERATING_POINT

#: Closed-circuit terms a constant factor leaves unidentifiable: (linear columns of
#: LINEAR_NAMES, nonlinear NONLINEAR_NAMES, the k's they fix).
CLOSED_CIRCUIT_TERMS = {
    "T_K": (("a_T", "g_T"), ("k16",), ("k9", "k16", "k18")),
    "C_M_mol_L": (("a_C2", "a_C", "g_C2", "g_C"), (), ("k10", "k11", "k19", "k20")),
    "F_M_ccm": (("k24",), (), ("k24",)),
    "F_A_sccm": ((), ("nu",), ("k22",)),
}


@dataclass
class ClosedCircuitHold:
    """The closed-circuit terms held at the published values for constant factors.

    At the constant value ``at`` of each factor the held T and C_M terms are exactly
    absorbed by the fitted offsets a_0, g_0 (:meth:`restore` moves them back); the F_M
    term ``-k24 j^2 ln F_M`` is subtracted from the data; nu and k16 are pinned.
    """

    factors: tuple[str, ...]
    at: dict[str, float]
    beta_pub: np.ndarray
    theta_pub: np.ndarray

    @property
    def linear(self) -> list[str]:
        return [n for f in self.factors for n in CLOSED_CIRCUIT_TERMS[f][0]]

    @property
    def nonlinear(self) -> list[str]:
        return [n for f in self.factors for n in CLOSED_CIRCUIT_TERMS[f][1]]

    @property
    def k_names(self) -> list[str]:
        return [n for f in self.factors for n in CLOSED_CIRCUIT_TERMS[f][2]]

    def data(self, X: ClosedCircuitData) -> ClosedCircuitData:
        """``X`` with the held columns zeroed and the fixed F_M term taken out of y."""
        cols = tuple(LINEAR_NAMES.index(n) for n in self.linear)
        y = X.y
        if "F_M_ccm" in self.factors:
            y = y + X.j**2 * X.lnFM * self.beta_pub[LINEAR_NAMES.index("k24")]
        return dataclasses.replace(X, y=y, zero_columns=cols)

    def bounds(self):
        """NONLINEAR_BOUNDS with the held nonlinear parameters pinned."""
        lo, hi = (b.copy() for b in NONLINEAR_BOUNDS)
        for n in self.nonlinear:
            i = NONLINEAR_NAMES.index(n)
            eps = 1e-9 * max(1.0, abs(self.theta_pub[i]))
            lo[i], hi[i] = self.theta_pub[i] - eps, self.theta_pub[i] + eps
        return lo, hi

    def restore(self, cc: ClosedCircuitResult) -> ClosedCircuitResult:
        """``cc`` with the held coefficients at the published values (same predictions)."""
        beta, theta, pub = cc.beta.copy(), cc.theta.copy(), self.beta_pub
        for base in (0, 4):  # the Tafel-slope block a_*, then the offset block g_*
            if "C_M_mol_L" in self.factors:
                c = self.at["C_M_mol_L"]
                beta[base + 1], beta[base + 2] = pub[base + 1], pub[base + 2]
                beta[base + 3] -= pub[base + 1] * c * c + pub[base + 2] * c
            if "T_K" in self.factors:
                beta[base] = pub[base]
                beta[base + 3] -= pub[base] * self.at["T_K"]
        if "F_M_ccm" in self.factors:
            beta[10] = pub[10]
        for n in self.nonlinear:
            theta[NONLINEAR_NAMES.index(n)] = self.theta_pub[NONLINEAR_NAMES.index(n)]
        values = to_k(theta, beta, cc.d)
        return dataclasses.replace(cc, beta=beta, theta=theta, values=values)

    def info(self) -> dict:
        return {"held_constant_factors": {f: self.at[f] for f in self.factors}}


def closed_circuit_hold(points, published: ModelParameters, factors) -> ClosedCircuitHold | None:
    """The hold for the constant ``factors`` of ``points``, or None when all vary."""
    factors = tuple(f for f in OPERATING_POINT if f in factors)
    if not factors:
        return None
    theta, beta, _ = from_k(published)
    at = {f: float(points[f].iloc[0]) for f in factors}
    return ClosedCircuitHold(factors, at, beta, theta)


def stage_rank(J: np.ndarray) -> int:
    """Numerical rank of a Jacobian with unit-norm columns (zero columns excluded)."""
    norms = np.linalg.norm(J, axis=0)
    keep = norms > 0
    return int(np.linalg.matrix_rank(J[:, keep] / norms[keep])) if keep.any() else 0
