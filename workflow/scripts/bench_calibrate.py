"""Calibrate the virtual bench (rule bench_calibrate): parameter YAML + residual report.

The report holds every residual, the weights, each parameter's origin, the Jacobian
correlation matrix and the profile intervals of the calibrated parameters.
"""

from dmfcflow.bench.calibration import calibrate
from dmfcflow.bench.identifiability import jacobian_correlation, profile_intervals
from dmfcflow.bench.parameters import write_bench_parameters
from dmfcflow.workflow_support import run, write_json


def main(snakemake):
    result = calibrate(max_nfev=int(snakemake.params.max_nfev))
    summary = result.summary()
    summary["identifiability"] = {
        "jacobian": jacobian_correlation(result),
        "profile_intervals": profile_intervals(
            result,
            max_points=int(snakemake.params.profile_points),
            inner_nfev=int(snakemake.params.profile_nfev),
        ),
    }
    write_bench_parameters(result.params, snakemake.output.parameters, summary)
    write_json(summary, snakemake.output.report)


run(snakemake, main)
