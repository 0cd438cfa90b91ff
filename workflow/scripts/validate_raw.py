"""Validate the raw-data folder and write the summary marker (rule validate_raw_data)."""

import logging

from dmfcflow.config import check_config_against_data
from dmfcflow.data.raw_summary import format_summary, summarize
from dmfcflow.data.rawdata import load_raw
from dmfcflow.workflow_support import run, write_json


def main(snakemake):
    raw_dir = snakemake.params.raw_dir
    raw = load_raw(raw_dir)
    summary = summarize(raw)
    checks = getattr(snakemake.params, "config_checks", None)
    if checks is not None:  # config values only the data can bound (and flags)
        summary["config_checks"] = check_config_against_data(raw, **checks)
        summary["warnings"] += summary["config_checks"]["warnings"]
    logging.getLogger("dmfcflow.validate").info("%s", format_summary(summary))
    write_json(summary, snakemake.output[0])


run(snakemake, main)
