"""Calibration of the bench's physical parameters toward the paper's reported behaviour.

Targets, all from Yang et al. (the paper):

* the open-circuit sub-model (printed k1-k4, V_th = 1.21 V) at the 45 design points;
* the resistance sub-model (printed k5-k7) over 298-343 K: the bench ASR has the same
  Arrhenius form, so its two parameters are fitted to it in closed form (log-linear LSQ);
* the four voltages of the two unoptimised cases of Table 2 (at 0.02 and 0.06 A/cm2).

The remaining physical parameters (mass transfer, kinetics, membrane diffusivity) are
found by bounded, weighted nonlinear least squares (``scipy.optimize.least_squares``,
trust-region reflective) from a fixed start, so the calibration is deterministic. The
bounds keep every parameter in a physically defensible range; the residual report says
how close the physics gets, instead of distorting the model to hit the numbers.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import least_squares

from dmfcflow import __version__
from dmfcflow.bench.campaign_tables import DESIGN_RUNS, REFERENCE_RUNS
from dmfcflow.bench.channel import solve
from dmfcflow.bench.parameters import T_REF_K, BenchParameters
from dmfcflow.model.parameters import published_parameters
from dmfcflow.model.semi_empirical import area_specific_resistance as paper_asr
from dmfcflow.model.semi_empirical import open_circuit_voltage as paper_ocv

#: Table 2 of the paper: (case, T_K, C_M, F_M, F_A, j_A_cm2, V_V reported).
TABLE2_TARGETS: tuple[tuple[str, float, float, float, float, float, float], ...] = (
    ("case_1", 323.0, 0.25, 4.0, 81.2, 0.02, 0.3556),
    ("case_1", 323.0, 0.25, 4.0, 81.2, 0.06, 0.0768),
    ("case_2", 323.0, 0.50, 5.0, 140.8, 0.02, 0.4638),
    ("case_2", 323.0, 0.50, 5.0, 140.8, 0.06, 0.2092),
)

#: Calibrated parameters: name -> (lower bound, upper bound, log-scaled?).
FREE_PARAMETERS: dict[str, tuple[float, float, bool]] = {
    "k_diffusion_layer_ref_cm_s": (1.0e-4, 5.0e-3, True),
    "k_channel_ref_cm_s": (3.0e-4, 2.0e-2, True),
    "j0_anode_ref_A_cm2": (1.0e-7, 1.0e-2, True),
    "alpha_anode": (0.25, 1.0, False),
    "order_anode": (0.2, 1.0, False),
    "j0_cathode_ref_A_cm2": (1.0e-8, 1.0e-2, True),
    "alpha_cathode": (0.25, 1.0, False),
    "E_cathode_K": (3000.0, 9000.0, False),
    "h_O2_mol_s_cm2": (5.0e-6, 1.0e-3, True),
    "h_O2_flow_exponent": (0.0, 1.0, False),
}

#: Weights: residual / scale (V); each group is normalised by its number of points.
OCV_SCALE_V = 0.03
TABLE2_SCALE_V = 0.03
#: Window the bench OCV must respect over the design points (V); a penalty outside it.
#: The paper's OCV sub-model dips to 0.47 V at 2 M; a DMFC bench should stay above 0.5 V.
OCV_WINDOW_V = (0.505, 0.795)
OCV_WINDOW_SCALE_V = 0.002


def design_points() -> np.ndarray:
    """The 45 design operating points (T_K, C_M_mol_L, F_M_ccm, F_A_sccm), (45, 4)."""
    return np.array([r[1:] for r in DESIGN_RUNS], dtype=float)


def fit_asr(p: BenchParameters, T_grid=None) -> BenchParameters:
    """ASR_ref and E_asr fitted to the paper's resistance sub-model on 298-343 K."""
    T = np.linspace(298.0, 343.0, 46) if T_grid is None else np.asarray(T_grid, float)
    y = np.log(paper_asr(T, published_parameters()))
    X = np.column_stack([np.ones_like(T), 1.0 / T - 1.0 / T_REF_K])
    coef, *_ = np.linalg.lstsq(X, y, rcond=None)
    return p.replace(asr_ref_ohm_cm2=float(np.exp(coef[0])), E_asr_K=float(coef[1]))


@dataclass
class CalibrationResult:
    """Calibrated parameters and every residual (V, bench minus target)."""

    params: BenchParameters
    ocv_residual_V: np.ndarray
    table2_residual_V: np.ndarray
    table2_bench_V: np.ndarray
    asr_residual_ohm_cm2: np.ndarray
    cost: float
    n_evaluations: int
    status: str

    def summary(self) -> dict:
        """The numbers of the calibration report (JSON-friendly)."""
        r2 = self.table2_residual_V
        ro = self.ocv_residual_V
        return {
            "table2": [
                {
                    "case": c[0],
                    "j_A_cm2": c[5],
                    "V_target_V": c[6],
                    "V_bench_V": float(v),
                    "residual_V": float(r),
                }
                for c, v, r in zip(TABLE2_TARGETS, self.table2_bench_V, r2, strict=True)
            ],
            "table2_rms_V": float(np.sqrt(np.mean(r2**2))),
            "table2_max_abs_V": float(np.max(np.abs(r2))),
            "ocv_mean_residual_V": float(np.mean(ro)),
            "ocv_mean_abs_residual_V": float(np.mean(np.abs(ro))),
            "ocv_rms_residual_V": float(np.sqrt(np.mean(ro**2))),
            "ocv_max_abs_residual_V": float(np.max(np.abs(ro))),
            "asr_max_abs_residual_ohm_cm2": float(np.max(np.abs(self.asr_residual_ohm_cm2))),
            "cost": float(self.cost),
            "n_evaluations": int(self.n_evaluations),
            "status": self.status,
        }


def _pack(p: BenchParameters, names) -> np.ndarray:
    out = []
    for n in names:
        lo, hi, log = FREE_PARAMETERS[n]
        v = float(np.clip(getattr(p, n), lo, hi))
        out.append(np.log(v) if log else v)
    return np.array(out)


def _unpack(theta, names, base: BenchParameters) -> BenchParameters:
    values = {}
    for n, t in zip(names, theta, strict=True):
        values[n] = float(np.exp(t)) if FREE_PARAMETERS[n][2] else float(t)
    return base.replace(**values)


def _ocv(p: BenchParameters, X: np.ndarray) -> np.ndarray:
    return solve(X[:, 0], X[:, 1], X[:, 2], X[:, 3], 0.0, p).V_V


def _residual_parts(p: BenchParameters, X_design: np.ndarray):
    ocv_target = paper_ocv(X_design[:, 0], X_design[:, 1], X_design[:, 3], published_parameters())
    ocv = _ocv(p, X_design)
    t2 = np.array([c[1:6] for c in TABLE2_TARGETS])
    v2 = solve(t2[:, 0], t2[:, 1], t2[:, 2], t2[:, 3], t2[:, 4], p).V_V
    target2 = np.array([c[6] for c in TABLE2_TARGETS])
    return ocv - ocv_target, v2 - target2, v2


def residuals(p: BenchParameters, X_design: np.ndarray | None = None) -> np.ndarray:
    """Weighted residual vector of the calibration (dimensionless)."""
    X = design_points() if X_design is None else X_design
    r_ocv, r2, _ = _residual_parts(p, X)
    r_ocv = np.where(np.isfinite(r_ocv), r_ocv, 1.0) / OCV_SCALE_V / np.sqrt(r_ocv.size)
    # a limited Table 2 point (NaN) is a large residual, not a crash
    r2 = np.where(np.isfinite(r2), r2, 1.0) / TABLE2_SCALE_V / np.sqrt(r2.size)
    # the bench's open-circuit voltage must stay inside OCV_WINDOW_V over the design
    ocv = _ocv(p, X)
    low, high = OCV_WINDOW_V
    ocv = np.where(np.isfinite(ocv), ocv, 0.0)
    r_win = (np.maximum(low - ocv, 0.0) + np.maximum(ocv - high, 0.0)) / OCV_WINDOW_SCALE_V
    return np.concatenate([r_ocv, r2, r_win])


def calibrate(
    start: BenchParameters | None = None,
    names: tuple[str, ...] | None = None,
    max_nfev: int = 600,
) -> CalibrationResult:
    """Calibrate ``names`` (default: all of :data:`FREE_PARAMETERS`) from ``start``."""
    base = fit_asr(start if start is not None else BenchParameters())
    names = tuple(FREE_PARAMETERS) if names is None else tuple(names)
    X = design_points()
    lo = np.array(
        [
            np.log(FREE_PARAMETERS[n][0]) if FREE_PARAMETERS[n][2] else FREE_PARAMETERS[n][0]
            for n in names
        ]
    )
    hi = np.array(
        [
            np.log(FREE_PARAMETERS[n][1]) if FREE_PARAMETERS[n][2] else FREE_PARAMETERS[n][1]
            for n in names
        ]
    )

    def fun(theta):
        return residuals(_unpack(theta, names, base), X)

    sol = least_squares(
        fun, _pack(base, names), bounds=(lo, hi), method="trf", x_scale="jac", max_nfev=max_nfev
    )
    p = _unpack(sol.x, names, base)
    r_ocv, r2, v2 = _residual_parts(p, X)
    T = np.linspace(298.0, 343.0, 46)
    from dmfcflow.bench.cell import area_specific_resistance

    asr_res = area_specific_resistance(T, p) - paper_asr(T, published_parameters())
    p = p.replace(
        name="bench_calibrated",
        provenance={
            "calibrated_by": "dmfcflow.bench.calibration.calibrate",
            "dmfcflow_version": __version__,
            "free_parameters": list(names),
            "targets": "paper open-circuit sub-model at the 45 design points; resistance "
            "sub-model on 298-343 K; Table 2 voltages at 0.02 and 0.06 A/cm2",
        },
    )
    return CalibrationResult(
        p, r_ocv, r2, v2, asr_res, float(sol.cost), int(sol.nfev), str(sol.message)
    )


__all__ = [
    "FREE_PARAMETERS",
    "REFERENCE_RUNS",
    "TABLE2_TARGETS",
    "CalibrationResult",
    "calibrate",
    "design_points",
    "fit_asr",
    "residuals",
]
