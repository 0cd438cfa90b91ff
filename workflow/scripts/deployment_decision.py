"""The deployment table and the decision card of one scenario (dmfcflow.decision.job)."""

from pathlib import Path

from dmfcflow.decision.job import write_decision
from dmfcflow.identification.band_jobs import band_facts
from dmfcflow.workflow_support import run


def main(snakemake):
    p, inp, out = snakemake.params, snakemake.input, snakemake.output
    name = snakemake.wildcards.scenario
    # what band.json says of this scenario, from its own files (coverage: with a plant)
    coverage = {name: inp.band_coverage} if "band_coverage" in inp.keys() else None
    band, _, _ = band_facts({name: inp.band}, coverage, inp.band_refits, p.coverage_tolerance)
    write_decision(
        name,
        p.scenario,
        strategies=list(inp.strategies),
        schedules={Path(f).parent.name: f for f in inp.schedules},
        metrics=list(inp.metrics),
        switches=inp.switches,
        simulated=list(inp.simulated),
        steady=inp.steady,
        plant=p.plant,
        feedback_schedule=inp.feedback_schedule,
        feedback_check=inp.feedback_check,
        # absent when their stage is skipped or no rule of this workflow builds them
        lifetime=inp.get("lifetime"),
        degradation=inp.degradation,
        band=band,
        reach=inp.get("reach"),
        residuals=inp.residuals,
        names=p.names,
        model={
            "coefficients": inp.coefficients,
            "bounds": p.bounds,
            "j_grid_points": p.j_grid_points,
            "grid_points": p.grid_points,
        },
        confidence=p.confidence,
        profiles=p.profiles,
        profile=p.profile,
        selection=p.selection,
        decision=p.decision,
        skipped=p.skipped,
        outputs={"decision": out.decision, "table": out.table},
    )


run(snakemake, main)
