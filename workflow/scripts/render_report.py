"""A report notebook -> executed notebook + self-contained HTML (dmfcflow.report.render).

Its papermill parameters are the rule's named inputs (papermill_parameters in
common.smk), "" for an input whose stage is skipped, and the scenario wildcard.
"""

from dmfcflow.report.render import render_report
from dmfcflow.workflow_support import run


def main(snakemake):
    render_report(
        snakemake.input.notebook,
        snakemake.output.notebook,
        snakemake.output.html,
        snakemake.params.parameters,
        snakemake.params.kernel,
        snakemake.input.template,
    )


run(snakemake, main)
