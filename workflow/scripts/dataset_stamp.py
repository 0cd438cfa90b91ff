"""The data-set stamp of the results folder (rule dataset_stamp, dmfcflow.workspace)."""

import json
from pathlib import Path

from dmfcflow.workflow_support import run, write_json
from dmfcflow.workspace import stamp_record


def main(snakemake):
    validated = json.loads(Path(snakemake.input.validated).read_text())
    write_json(stamp_record(validated), snakemake.output[0])


run(snakemake, main)
