"""results/summary.json and results/paper_comparison.csv (wraps dmfcflow.report.summary)."""

import json
from pathlib import Path

from dmfcflow.report.summary import build_summary, check_summary
from dmfcflow.workflow_support import run, write_csv, write_json


def main(snakemake):
    truth_files = list(snakemake.input.truth)
    truth = json.loads(Path(truth_files[0]).read_text()) if truth_files else None
    summary, comparison = build_summary(snakemake.input, snakemake.params, truth)
    check_summary(json.loads(json.dumps(summary, default=float)), snakemake.input.schema)
    write_json(summary, snakemake.output.summary)
    write_csv(comparison, snakemake.output.comparison)


run(snakemake, main)
