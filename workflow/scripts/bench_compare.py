"""Compare the regenerated campaign with the shipped data/raw/ byte for byte."""

import hashlib
import logging
from pathlib import Path

from dmfcflow.workflow_support import run, write_json


def _sha256(path):
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def main(snakemake):
    files = {}
    for shipped, regenerated in zip(
        snakemake.input.shipped, snakemake.input.regenerated, strict=True
    ):
        a, b = _sha256(shipped), _sha256(regenerated)
        files[Path(shipped).name] = {
            "sha256_shipped": a,
            "sha256_regenerated": b,
            "identical": a == b,
        }
    identical = all(f["identical"] for f in files.values())
    logging.getLogger("dmfcflow.bench").info(
        "regenerated campaign %s the shipped data/raw/", "matches" if identical else "DIFFERS FROM"
    )
    write_json({"identical": identical, "files": files}, snakemake.output[0])


run(snakemake, main)
