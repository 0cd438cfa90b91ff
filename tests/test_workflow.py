"""End to end: the whole workflow in a temporary copy of the repository.

The workflow runs twice from clean copies; every CSV and JSON artifact must be
byte-identical (notebooks and HTML carry timestamps and are exempt).
"""

import json
import shutil
import subprocess
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
COPY = ["Snakefile", "workflow", "config", "data"]

pytestmark = pytest.mark.slow


def _copy_repo(dest: Path) -> Path:
    dest.mkdir(parents=True, exist_ok=True)
    for name in COPY:
        src = ROOT / name
        if src.is_dir():
            shutil.copytree(src, dest / name, ignore=shutil.ignore_patterns("__pycache__"))
        else:
            shutil.copy2(src, dest / name)
    return dest


def _snakemake(cwd: Path, *args: str, check: bool = True) -> subprocess.CompletedProcess:
    proc = subprocess.run(
        [sys.executable, "-m", "snakemake", "-c2", *args],
        cwd=cwd,
        capture_output=True,
        text=True,
    )
    if check and proc.returncode != 0:
        raise AssertionError(f"snakemake {' '.join(args)} failed:\n{proc.stderr[-6000:]}")
    return proc


@pytest.fixture(scope="session")
def run_dirs(tmp_path_factory):
    """Two clean runs of the whole workflow; returns (first, second, seconds of first)."""
    dirs = []
    seconds = []
    for name in ("run1", "run2"):
        d = _copy_repo(tmp_path_factory.mktemp(name))
        t0 = time.perf_counter()
        _snakemake(d)
        seconds.append(time.perf_counter() - t0)
        dirs.append(d)
    return dirs[0], dirs[1], seconds[0]


def _artifacts(root: Path) -> dict[str, bytes]:
    out = {}
    for path in sorted((root / "results").rglob("*")):
        if path.suffix in (".csv", ".json") and path.is_file():
            out[str(path.relative_to(root))] = path.read_bytes()
    return out


def test_workflow_runs_and_is_reproducible(run_dirs):
    first, second, seconds = run_dirs
    a, b = _artifacts(first), _artifacts(second)
    assert a, "the workflow wrote no CSV/JSON artifacts"
    assert sorted(a) == sorted(b)
    differing = [k for k in a if a[k] != b[k]]
    assert not differing, f"artifacts differ between two clean runs: {differing}"
    print(f"whole workflow: {seconds:.1f} s")


def test_noop_rerun_does_nothing(run_dirs):
    first, _, _ = run_dirs
    t0 = time.perf_counter()
    proc = _snakemake(first, "-n")
    elapsed = time.perf_counter() - t0
    assert "Nothing to be done" in proc.stdout + proc.stderr
    print(f"no-op dry run: {elapsed:.1f} s")


def test_audit_outputs(run_dirs):
    first, _, _ = run_dirs
    reach = json.loads((first / "results/audit/reachability.json").read_text())
    assert reach["scenarios"]["paper_baseline"]["pointwise_reachable"] is False
    assert (first / "results/audit/paper_points.csv").read_text().startswith("point,source,T_K")
