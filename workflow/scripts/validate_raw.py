"""Validate the raw-data folder and write the summary marker (rule validate_raw_data)."""

import logging

from dmfcflow.data.rawdata import format_summary, load_raw, summarize
from dmfcflow.workflow_support import run, write_json


def main(snakemake):
    raw_dir = snakemake.params.raw_dir
    raw = load_raw(raw_dir)
    summary = summarize(raw)
    logging.getLogger("dmfcflow.validate").info("%s", format_summary(summary))
    write_json(summary, snakemake.output[0])


run(snakemake, main)
