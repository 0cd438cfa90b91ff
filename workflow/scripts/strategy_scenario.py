"""Every strategy of one scenario (kind x algorithm) -> {kind}_{algorithm}.json, then its
curves and figures and, where a plant is configured, the bench check and the mechanism
(dmfcflow.strategy.scenario_job)."""

from dmfcflow.parallel import single_blas_thread

single_blas_thread()  # before numpy: the job's processes run BLAS as a one-thread job

from functools import partial  # noqa: E402
from itertools import product  # noqa: E402

from dmfcflow.parallel import map_processes  # noqa: E402
from dmfcflow.strategy.scenario_job import (  # noqa: E402
    SolveSettings,
    solve_scenario,
    write_curves,
    write_mechanism,
    write_plant_check,
)
from dmfcflow.workflow_support import run  # noqa: E402


def main(snakemake):
    p, inp, out = snakemake.params, snakemake.input, snakemake.output
    name = snakemake.wildcards.scenario
    settings = SolveSettings(
        scenario=p.scenario,
        bounds=p.bounds,
        optimisation=p.optimisation,
        weights=p.weights,
        adjustable=p.adjustable,
        objective=p.objective,
        confidence=p.robustness["confidence"],
    )
    pairs = list(product(p.kinds, p.algorithms))  # the order of output.strategies
    outputs = dict(zip(pairs, out.strategies, strict=True))
    uncertainty = {k: inp[k] for k in ("ensemble", "mismatch") if k in inp.keys()}
    crossover = inp.crossover[0] if inp.crossover else None
    solve_scenario(
        name, settings, inp.coefficients, outputs, uncertainty, crossover, snakemake.threads
    )
    grid = p.optimisation["j_grid_points"]
    figures = {k: out[k] for k in ("curves", "figure", "convergence", "power")}
    common = (name, p.scenario, p.bounds, inp.coefficients, out.strategies, p.reference_cases)
    tasks = [partial(write_curves, *common, grid, figures)]
    if "plant" in out.keys():
        tasks.append(
            partial(write_plant_check, *common, grid, inp.bench, p.degradation_h, out.plant)
        )
        tasks.append(
            partial(
                write_mechanism,
                name,
                [outputs["regular", a] for a in p.algorithms],
                [outputs["adaptive", a] for a in p.algorithms],
                p.algorithms,
                inp.bench,
                p.degradation_h,
                {
                    "table": out.mechanism,
                    "profiles": out.mechanism_profiles,
                    "figure": out.mechanism_figure,
                    "profiles_figure": out.profiles_figure,
                },
            )
        )
    map_processes(lambda task: task(), tasks, snakemake.threads)


run(snakemake, main)
