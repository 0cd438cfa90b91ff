"""The paper's stated voltages and strategies on bench parameter sets (rule
bench_paper_comparison): comparison table and figure, and the paper's strategies played."""

import pandas as pd

from dmfcflow.bench.comparison import paper_comparison_figure, paper_strategies_on_bench
from dmfcflow.bench.parameters import load_bench_parameters
from dmfcflow.report.plotting import savefig
from dmfcflow.workflow_support import run, write_csv


def main(snakemake):
    sets = {label: load_bench_parameters(spec) for label, spec in snakemake.params.sets.items()}
    fig, table = paper_comparison_figure(sets)
    write_csv(table, snakemake.output.table)
    savefig(fig, snakemake.output.figure)
    played = [paper_strategies_on_bench(p).assign(bench=label) for label, p in sets.items()]
    write_csv(pd.concat(played, ignore_index=True), snakemake.output.strategies)


run(snakemake, main)
