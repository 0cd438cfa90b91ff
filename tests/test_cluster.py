"""The SLURM profile (cluster tier, ``pytest -m cluster``): its rule names exist, and
Snakemake accepts it in a dry run. Both run in a temporary copy of the repository, never
in the repository itself (whose results/ may be up to date or half written)."""

import importlib.util

import pytest
import yaml
from conftest import copy_repo, snakemake

pytestmark = pytest.mark.cluster


@pytest.fixture(scope="module")
def repo(tmp_path_factory):
    return copy_repo(tmp_path_factory.mktemp("cluster"))


def _rules(repo) -> set[str]:
    proc = snakemake(repo, "--list-rules", cores=False)
    return {line.strip() for line in proc.stdout.splitlines() if line.strip()}


def test_profile_names_existing_rules(repo):
    profile = yaml.safe_load((repo / "profiles/slurm/config.yaml").read_text())
    assert profile["executor"] == "slurm"
    unknown = set(profile["set-resources"]) - _rules(repo)
    assert not unknown, f"profiles/slurm/config.yaml names rules that do not exist: {unknown}"
    for rule, resources in profile["set-resources"].items():
        assert resources.get("runtime", 1) > 0 and resources.get("mem_mb", 1) > 0, rule


@pytest.mark.skipif(
    importlib.util.find_spec("snakemake_executor_plugin_slurm") is None,
    reason="snakemake-executor-plugin-slurm not installed (pip install -e '.[cluster]')",
)
def test_profile_accepted_in_a_dry_run(repo):
    proc = snakemake(repo, "-n", "--profile", "profiles/slurm", cores=False, check=False)
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert "This was a dry-run" in proc.stdout + proc.stderr
    assert not (repo / "results").exists()  # a dry run writes nothing
