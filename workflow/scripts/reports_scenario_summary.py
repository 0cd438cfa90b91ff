"""One scenario's headline numbers -> results/summary/{scenario}.json."""

from dmfcflow.report.summary import scenario_summary_from_files
from dmfcflow.workflow_support import run, write_json


def main(snakemake):
    name = snakemake.wildcards.scenario
    block = scenario_summary_from_files(name, snakemake.params.scenario, snakemake.input)
    block["model_coefficients"] = snakemake.params.coefficients
    write_json(block, snakemake.output[0])


run(snakemake, main)
