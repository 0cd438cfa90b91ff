"""Figures of the identification stage: parity, every run against the model, and the
validation runs (paper Sec. 4.1, Fig. 8). Each returns a matplotlib Figure; the caller
saves it with :func:`dmfcflow.report.plotting.savefig`.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from dmfcflow.model.parameters import ModelParameters
from dmfcflow.model.quantities import label
from dmfcflow.model.semi_empirical import cell_voltage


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
        ax.set_xlabel("measured " + label("V_comp_V"))
        ax.set_title(title)
        ax.legend()
    axes[0].set_ylabel("model " + label("V_V"))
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
    fig.supxlabel(label("j_A_cm2"), fontsize=8)
    fig.supylabel(label("V_comp_V"), fontsize=8)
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
        run_label = (
            f"{run['run_id']}: {run['T_K']:g} K, {run['C_M_mol_L']:g} M, "
            f"{run['F_M_ccm']:g} ccm, {run['F_A_sccm']:g} sccm"
        )
        ax.plot(j, V, "-", color=color, label=run_label)
        ax.plot(pts["j_A_cm2"], pts[voltage_column], "o", ms=3.5, color=color)
    ax.set_xlabel(label("j_A_cm2"))
    ax.set_ylabel(label("V_V"))
    ax.set_ylim(bottom=min(0.0, float(points[voltage_column].min()) - 0.02))
    ax.set_title("validation runs (line: model, dot: measured)")
    ax.legend(fontsize=6)
    fig.tight_layout()
    return fig
