"""Calibrate the virtual bench (rule bench_calibrate): parameter YAML + residual report."""

from dmfcflow.bench.calibration import calibrate
from dmfcflow.bench.parameters import write_bench_parameters
from dmfcflow.workflow_support import run, write_json


def main(snakemake):
    result = calibrate(max_nfev=int(snakemake.params.max_nfev))
    summary = result.summary()
    write_bench_parameters(result.params, snakemake.output.parameters, summary)
    write_json(summary, snakemake.output.report)


run(snakemake, main)
