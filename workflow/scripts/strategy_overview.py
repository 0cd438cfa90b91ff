"""One-glance overview of a scenario: band, strategies, bench check, efficiency."""

import pandas as pd

from dmfcflow.report.plotting import savefig
from dmfcflow.strategy.figures import overview_figure
from dmfcflow.strategy.problems import Scenario
from dmfcflow.workflow_support import run


def main(snakemake):
    scenario = Scenario.from_mapping(snakemake.wildcards.scenario, snakemake.params.scenario)
    inp = snakemake.input
    curves, plant = pd.read_csv(inp.curves), pd.read_csv(inp.plant)
    efficiency = pd.read_csv(inp.efficiency)
    savefig(overview_figure(curves, plant, efficiency, scenario), snakemake.output[0])


run(snakemake, main)
