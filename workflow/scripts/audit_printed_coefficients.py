"""Audit of the paper's printed coefficient set (thin wrapper around dmfcflow.audit)."""

import logging

import matplotlib.pyplot as plt
import numpy as np

from dmfcflow import audit
from dmfcflow.parameters import load_parameter_set
from dmfcflow.plotting import savefig
from dmfcflow.workflow_support import run, write_csv, write_json

log = logging.getLogger("dmfcflow.audit")


def main(snakemake):
    prm = snakemake.params
    p = load_parameter_set(prm.published_set)
    points = audit.paper_points_table(p)
    write_csv(points, snakemake.output.paper_points)
    log.info("paper points: %d, none reproduced: %s", len(points), not points.within_reported.any())

    log.info("voltage range over the decision bounds (%d^4 grid)", prm.grid_points)
    ranges = audit.voltage_range(p, prm.bounds, prm.j_A_cm2, prm.grid_points)
    reach = {
        name: audit.band_reachability(
            p,
            prm.bounds,
            s["V_set_V"],
            s["band_pct"],
            s["j_min_A_cm2"],
            s["j_max_A_cm2"],
            prm.grid_points,
        )
        for name, s in prm.scenarios.items()
    }
    sens = audit.rounding_sensitivity(p, points)
    summary = audit.rounding_summary(sens)
    write_csv(summary, snakemake.output.rounding)
    repair = audit.rounding_consistent_fit(p, points)
    write_json(
        {
            "parameter_set": p.name,
            "citation": p.citation,
            "bounds": prm.bounds,
            "voltage_range": ranges,
            "scenarios": reach,
            "rounding_consistent_fit": repair,
            "largest_rounding_effect": summary.iloc[0][
                ["coefficient", "max_abs_delta_V_V"]
            ].to_dict(),
        },
        snakemake.output.reachability,
    )
    for name, r in reach.items():
        log.info("%s: V_set reachable pointwise: %s", name, r["pointwise_reachable"])
    _figure(points, ranges, next(iter(reach.values())), summary, snakemake.output.figure)


def _figure(points, ranges, reach, summary, path):
    fig, axes = plt.subplots(1, 3, figsize=(12, 3.8))
    ax = axes[0]
    stated = points[points.reported_V_V.notna()]
    ax.plot(stated.reported_V_V, stated.predicted_V_V, "o", label="stated values")
    band = points[points.reported_V_V.isna()]
    mid = 0.5 * (band.reported_min_V + band.reported_max_V)
    ax.errorbar(
        mid,
        band.predicted_V_V,
        xerr=0.5 * (band.reported_max_V - band.reported_min_V),
        fmt="s",
        ms=3,
        alpha=0.7,
        label="adaptive section ends (band)",
    )
    lim = [min(-0.8, points.predicted_V_V.min()), 0.6]
    ax.plot(lim, lim, "k--", lw=0.8)
    ax.set(
        xlabel="paper voltage (V)",
        ylabel="printed-set prediction (V)",
        title="Printed coefficients vs the paper's voltages",
    )
    ax.legend(loc="upper left")
    ax = axes[1]
    j = np.array([r["j_A_cm2"] for r in ranges])
    ax.fill_between(
        j,
        [r["V_min_V"] for r in ranges],
        [r["V_max_V"] for r in ranges],
        alpha=0.3,
        label="reachable over the bounds",
    )
    lo = reach["V_set_V"] * (1 - reach["band_pct"] / 100)
    hi = reach["V_set_V"] * (1 + reach["band_pct"] / 100)
    ax.axhspan(lo, hi, color="C2", alpha=0.25, label=f"V_set ± {reach['band_pct']:g} %")
    ax.set(xlabel="j (A/cm²)", ylabel="V (V)", title="Reachable voltage, printed set")
    ax.legend(loc="lower left")
    ax = axes[2]
    top = summary[summary.half_unit.notna()].head(12)
    ax.barh(top.coefficient[::-1], top.max_abs_delta_V_V[::-1] * 1000)
    ax.set_xscale("log")
    ax.set(xlabel="largest |ΔV| (mV)", title="Half a unit of the last printed digit")
    fig.tight_layout()
    savefig(fig, path)


run(snakemake, main)
