"""Interface methanol of the regular vs adaptive strategy from the virtual bench."""

import logging

from dmfcflow.analysis import mechanism
from dmfcflow.bench import BenchInputError, load_bench_parameters, simulate
from dmfcflow.report.plotting import savefig
from dmfcflow.strategy import Strategy
from dmfcflow.workflow_support import DmfcflowError, run, write_csv

log = logging.getLogger("dmfcflow.analysis")


def main(snakemake):
    prm = snakemake.params
    pairs = [
        (Strategy.from_json(reg), Strategy.from_json(ada))
        for reg, ada in zip(snakemake.input.regular, snakemake.input.adaptive, strict=True)
    ]
    for (reg, ada), algorithm in zip(pairs, prm.algorithms, strict=True):
        log.info(
            "%s: regular %s, adaptive %s with %d section(s)",
            algorithm,
            reg.status,
            ada.status,
            len(ada.sections),
        )
    params = load_bench_parameters(snakemake.input.bench)
    try:
        table, profiles = mechanism.mechanism_analysis(
            pairs, simulate, params=params, degradation_h=prm.degradation_h
        )
    except BenchInputError as err:
        raise DmfcflowError(f"virtual bench cannot evaluate a strategy point: {err}") from err
    if table.empty:
        log.warning("no strategy of %s has a usable operating point", prm.scenario)
    write_csv(table, snakemake.output.table)
    write_csv(profiles, snakemake.output.profiles)
    savefig(mechanism.plot_mechanism(table, title=prm.scenario), snakemake.output.figure)
    savefig(mechanism.plot_profiles(profiles, title=prm.scenario), snakemake.output.profiles_figure)


run(snakemake, main)
