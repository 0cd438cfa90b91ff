"""Audit of the paper's printed coefficient set (thin wrapper around dmfcflow.audit)."""

import logging

from dmfcflow import audit
from dmfcflow.model.parameters import load_parameter_set
from dmfcflow.report.plotting import savefig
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
    savefig(
        audit.plot_audit(points, ranges, next(iter(reach.values())), summary),
        snakemake.output.figure,
    )


run(snakemake, main)
