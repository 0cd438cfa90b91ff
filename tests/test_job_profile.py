"""benchmarks/job_profile.py: the per-rule profile of a finished run from Snakemake's
metadata records (one per output; the outputs of one job share its hash and times)."""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _module():
    spec = importlib.util.spec_from_file_location("job_profile", ROOT / "benchmarks/job_profile.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_outputs_of_one_job_count_once_and_rules_sum(tmp_path):
    meta = tmp_path / ".snakemake" / "metadata"
    meta.mkdir(parents=True)
    records = [
        ("a1", {"rule": "solve", "job_hash": 1, "starttime": 10.0, "endtime": 14.0}),
        ("a2", {"rule": "solve", "job_hash": 1, "starttime": 10.0, "endtime": 14.0}),
        ("b", {"rule": "solve", "job_hash": 2, "starttime": 10.0, "endtime": 12.0}),
        ("c", {"rule": "report", "job_hash": 3, "starttime": 1.0, "endtime": 1.5}),
        ("d", {"rule": "report", "job_hash": 4, "starttime": None, "endtime": None}),
    ]
    for name, record in records:
        (meta / name).write_text(json.dumps(record))
    (meta / "broken").write_text("{")
    jp = _module()
    jobs = jp.job_times(tmp_path)
    assert jobs == {("solve", "1"): 4.0, ("solve", "2"): 2.0, ("report", "3"): 0.5}
    table = jp.profile_table(jobs).splitlines()
    assert table[0] == "3 jobs, 6 job-seconds"
    assert table[3] == "| solve | 2 | 6.0 | 3.0 | 4.0 |"
    assert table[4] == "| report | 1 | 0.5 | 0.5 | 0.5 |"
