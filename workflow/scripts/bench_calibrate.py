"""Calibrate the virtual bench (rule bench_calibrate): parameter YAML + residual report.

The report holds every residual, the weights, each parameter's origin, the Jacobian
correlation matrix, the profile intervals of the calibrated parameters and the trade-off
studies (weight front, target subsets, freed parameters, multi-start; report only, not
in the parameter file).
"""

from dmfcflow.bench.calibration import calibrate
from dmfcflow.bench.identifiability import jacobian_correlation, profile_intervals
from dmfcflow.bench.parameters import write_bench_parameters
from dmfcflow.bench.tradeoff import tradeoff_report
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
    t = dict(snakemake.params.tradeoff)
    summary["tradeoff"] = tradeoff_report(
        result.params,
        point_factors=tuple(float(f) for f in t["point_factors"]),
        groups=tuple(t["groups"]),
        n_starts=int(t["n_starts"]),
        seed=int(t["seed"]),
        max_nfev=int(t["max_nfev"]),
    )
    write_json(summary, snakemake.output.report)


run(snakemake, main)
