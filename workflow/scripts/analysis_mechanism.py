"""Interface methanol of the regular vs adaptive strategy from the virtual bench."""

import json
import logging

from dmfcflow.analysis import mechanism
from dmfcflow.bench import BenchInputError, load_bench_parameters, simulate
from dmfcflow.workflow_support import DmfcflowError, run, write_csv

log = logging.getLogger("dmfcflow.analysis")


def _load(path):
    with open(path) as fh:
        return json.load(fh)


def main(snakemake):
    prm = snakemake.params
    pairs = [
        (_load(reg), _load(ada))
        for reg, ada in zip(snakemake.input.regular, snakemake.input.adaptive, strict=True)
    ]
    for (reg, ada), algorithm in zip(pairs, prm.algorithms, strict=True):
        log.info(
            "%s: regular %s, adaptive %s with %d section(s)",
            algorithm,
            reg.get("status"),
            ada.get("status"),
            len(ada.get("sections") or []),
        )
    params = load_bench_parameters(snakemake.input.bench)
    try:
        table, profiles = mechanism.mechanism_analysis(
            pairs, simulate, params=params, degradation_h=prm.degradation_h
        )
    except mechanism.StrategyFormatError as err:
        raise DmfcflowError(f"results/strategy/{prm.scenario}/{err}") from err
    except BenchInputError as err:
        raise DmfcflowError(f"virtual bench cannot evaluate a strategy point: {err}") from err
    if table.empty:
        log.warning("no strategy of %s has a usable operating point", prm.scenario)
    write_csv(table, snakemake.output.table)
    write_csv(profiles, snakemake.output.profiles)
    mechanism.plot_mechanism(table, snakemake.output.figure, title=prm.scenario)
    mechanism.plot_profiles(profiles, snakemake.output.profiles_figure, title=prm.scenario)


run(snakemake, main)
