"""The SLURM profile (cluster tier, ``pytest -m cluster``).

Without a cluster: a dry run through ``profiles/slurm`` resolves, for every rule, the
runtime and memory the profile sets, with the account and partition set where the README
says; the profile's groups name existing rules and spread a sweep as one cluster job per
scenario.

With a real single-node SLURM (``tests/cluster/slurm_up.sh``; skipped with the script's
reason where it cannot start): the quick configuration (``.test/``, every stage of the
study with small budgets) runs through ``--profile profiles/slurm --directory .test`` in a
temporary copy of the repository, every job went through ``sbatch`` and COMPLETED in
``sacct``, and every CSV/JSON artifact equals a local run (``--profile profiles/quick``)
byte for byte.
"""

import importlib.util
import json
import os
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml
from conftest import SHARED_QUICK_RUN

# On the quick run's worker when the tiers run together on two workers (.ci/run): the
# SLURM run is compared with that run (DMFCFLOW_QUICK_RUN), built there by then.
pytestmark = [pytest.mark.cluster, pytest.mark.xdist_group("quick")]

ROOT = Path(__file__).resolve().parents[1]
QUICK = ".test"  # the quick configuration's working directory (profiles/quick)
PROFILE = Path("profiles/slurm/config.yaml")
CLUSTER = ROOT / "tests" / "cluster"
ACCOUNT, PARTITION = "dmfcflow", "debug"  # what slurm_up.sh registers
# The audit needs no input and runs next to the model; the strategy table next to the reports.
# every requirement-map chunk is its own cluster job; the map gathers them
UNGROUPED = {"all", "audit_printed_coefficients", "strategy_summary", "sweep_chunk", "sweep_map"}
# The quick configuration through SLURM may take at most this many times the local run
# (a target, checked only where DMFCFLOW_CLUSTER_MAX_OVERHEAD is set).
MAX_OVERHEAD = float(os.environ.get("DMFCFLOW_CLUSTER_MAX_OVERHEAD", "2.0"))

needs_plugin = pytest.mark.skipif(
    importlib.util.find_spec("snakemake_executor_plugin_slurm") is None,
    reason="snakemake-executor-plugin-slurm not installed (pip install -e '.[cluster]')",
)


def _copy_repo(dest: Path) -> Path:
    """The repository's files (tracked and new, never ignored ones such as results/)."""
    files = subprocess.run(
        ["git", "ls-files", "-z", "--cached", "--others", "--exclude-standard"],
        cwd=ROOT,
        capture_output=True,
        check=True,
    ).stdout.split(b"\0")
    for name in filter(None, files):
        src = ROOT / os.fsdecode(name)
        if src.is_file():
            (dest / os.fsdecode(name)).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src, dest / os.fsdecode(name))
    return dest


def _set_account(repo: Path, account: str = ACCOUNT, partition: str = PARTITION) -> None:
    """Set account and partition the way the README says: in the profile's default-resources."""
    path = repo / PROFILE
    profile = yaml.safe_load(path.read_text())
    profile["default-resources"].update(slurm_account=account, slurm_partition=partition)
    path.write_text(yaml.safe_dump(profile, sort_keys=False))


def _env(repo: Path) -> dict[str, str]:
    """Jobs import the copy's package (one node: the cluster jobs share this filesystem)."""
    return {**os.environ, "PYTHONPATH": str(repo / "src")}


def _snakemake(repo: Path, *args: str, timeout: float = 3600) -> subprocess.CompletedProcess:
    proc = subprocess.run(
        [sys.executable, "-m", "snakemake", *args],
        cwd=repo,
        env=_env(repo),
        capture_output=True,
        text=True,
        timeout=timeout,
    )
    assert proc.returncode == 0, f"snakemake {' '.join(args)}:\n{proc.stderr[-6000:]}"
    return proc


def _dry_run_jobs(output: str) -> list[dict]:
    """Jobs of a dry run's log: rule, group (None outside a group job) and resources."""
    jobs, group = [], None
    for line in output.splitlines():
        if m := re.search(r"\] Group job (\S+) ", line):
            group = m.group(1)
        elif m := re.match(r"(\s*)(?:local)?rule (\w+):$", line):
            if not m.group(1):
                group = None
            jobs.append({"rule": m.group(2), "group": group, "resources": {}})
        elif (m := re.match(r"\s*resources: (.*)$", line)) and jobs:
            pairs = (item.split("=", 1) for item in m.group(1).split(", "))
            jobs[-1]["resources"] = {k: v for k, v in pairs}
    return jobs


@pytest.fixture(scope="module")
def dry_run(tmp_path_factory):
    """Every job of the study and of the bench targets, as the profile resolves them."""
    repo = _copy_repo(tmp_path_factory.mktemp("dry"))
    _set_account(repo)
    proc = _snakemake(repo, "-n", "--forceall", "--profile", str(PROFILE.parent), "all", "bench")
    return repo, _dry_run_jobs(proc.stdout + proc.stderr)


@needs_plugin
def test_every_rule_resolves_the_profile_resources(dry_run):
    repo, jobs = dry_run
    profile = yaml.safe_load((repo / PROFILE).read_text())
    default, per_rule = profile["default-resources"], profile["set-resources"]
    assert {job["rule"] for job in jobs} >= set(per_rule), "a set-resources rule never ran"
    for job in jobs:
        if job["rule"] == "all":
            continue
        want = {**default, **per_rule.get(job["rule"], {})}
        got = job["resources"]
        for key in ("runtime", "mem_mb", "cpus_per_task", "slurm_account", "slurm_partition"):
            assert got.get(key) == str(want[key]), (job["rule"], key, got)


@needs_plugin
def test_groups_spread_one_cluster_job_per_scenario(dry_run):
    repo, jobs = dry_run
    profile = yaml.safe_load((repo / PROFILE).read_text())
    rules = {job["rule"] for job in jobs}
    assert set(profile["groups"]) <= rules, set(profile["groups"]) - rules
    study = [job for job in jobs if not job["rule"].startswith("bench")]
    ungrouped = {job["rule"] for job in study if job["group"] is None}
    assert ungrouped == UNGROUPED, f"rules without a group (renamed?): {ungrouped - UNGROUPED}"
    scenarios = yaml.safe_load((repo / "config/config.yaml").read_text())["scenarios"]
    output = _snakemake(repo, "-n", "--forceall", "--profile", str(PROFILE.parent)).stdout
    assert output.count("Group job scenario ") == len(scenarios)
    assert output.count("Group job report ") == len(scenarios)
    assert output.count("Group job model ") == 1


def test_readme_does_not_replace_the_profile_resources():
    """Issue 14: --default-resources on the command line replaced the profile's defaults."""
    readme = (ROOT / "README.md").read_text()
    commands = [line for line in readme.splitlines() if "--profile profiles/slurm" in line]
    assert commands
    for line in commands:
        assert "--default-resources" not in line and "--set-resources" not in line, line


# --- a real single-node SLURM ----------------------------------------------------------


def test_slurm_up_says_why_it_cannot_start(tmp_path):
    """Without the packages (and without leave to install them) the script exits 77 with
    the reason, which the cluster test turns into a skip, never a pass."""
    bin_dir = tmp_path / "bin"
    bin_dir.mkdir()
    for tool in ("hostname", "dirname", "uname", "mkdir", "chmod", "cat", "id"):
        (bin_dir / tool).symlink_to(shutil.which(tool))
    env = {"PATH": str(bin_dir), "DMFCFLOW_SLURM_DIR": str(tmp_path / "state")}
    proc = subprocess.run(
        [shutil.which("bash"), str(CLUSTER / "slurm_up.sh")],
        env=env,
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 77, proc.stderr
    assert re.search(r"^cannot start: .*missing munged .*sinfo", proc.stderr, re.M), proc.stderr
    assert not list((tmp_path / "state").glob("run/*.pid"))  # no daemon was started


@pytest.fixture(scope="session")
def slurm_cluster(tmp_path_factory):
    """Start the cluster (idempotent); stop it afterwards if this session started it."""
    state = Path(os.environ.get("DMFCFLOW_SLURM_DIR", "/tmp/dmfcflow-slurm"))
    pid = state / "run" / "slurmctld.pid"
    was_up = pid.is_file() and Path(f"/proc/{pid.read_text().strip()}").exists()
    proc = subprocess.run(
        ["bash", str(CLUSTER / "slurm_up.sh")], capture_output=True, text=True, timeout=900
    )
    if proc.returncode == 77:
        reason = [line for line in proc.stderr.splitlines() if line.startswith("cannot start")]
        pytest.skip(f"SLURM: {reason[-1] if reason else proc.stderr[-500:]}")
    assert proc.returncode == 0, f"slurm_up.sh failed:\n{proc.stderr[-3000:]}"
    yield state  # clients find the configuration through /etc/slurm/slurm.conf
    if not was_up:
        subprocess.run(["bash", str(CLUSTER / "slurm_down.sh")], capture_output=True, timeout=300)


def _timed(repo: Path, *args: str) -> tuple[float, str]:
    start = time.monotonic()
    proc = _snakemake(repo, *args)
    return time.monotonic() - start, proc.stdout + proc.stderr


@pytest.fixture(scope="module")
def runs(slurm_cluster, tmp_path_factory):
    """The quick configuration run locally (its profile, -c2) and through SLURM, each in
    its own copy: (local workdir, cluster workdir, SLURM log, timing)."""
    shared = Path(os.environ.get(SHARED_QUICK_RUN, "/nonexistent"))
    if (shared / QUICK / "results" / "summary.json").is_file():
        local, local_s = shared, None  # the workflow tier's run of the same code (.ci/run)
    else:
        local = _copy_repo(tmp_path_factory.mktemp("local"))
        local_s, _ = _timed(local, "--profile", "profiles/quick")
    cluster = _copy_repo(tmp_path_factory.mktemp("slurm"))
    _set_account(cluster)
    slurm_s, log = _timed(cluster, "--profile", str(PROFILE.parent), "--directory", QUICK)
    timing = {"local_c2_s": local_s and round(local_s, 1), "slurm_s": round(slurm_s, 1)}
    (cluster / QUICK / "results" / "cluster_timing.txt").write_text(json.dumps(timing) + "\n")
    print(f"\ncluster timing (quick configuration): {timing}")
    return local / QUICK, cluster / QUICK, log, timing


def _sacct(run_id: str) -> list[dict[str, str]]:
    fields = ["JobID", "JobName", "State", "Account", "Partition", "WorkDir", "Comment"]
    out = subprocess.run(
        ["sacct", "-X", "-n", "-P", "--name", run_id, "--format", ",".join(fields)],
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    return [dict(zip(fields, line.split("|"))) for line in out.splitlines() if line]


def test_jobs_went_through_sbatch_and_completed(runs):
    _, cluster, log, _ = runs
    run_id = re.search(r"SLURM run ID: (\S+)", log).group(1)
    submitted = set(re.findall(r"has been submitted with SLURM jobid (\d+)", log))
    deadline = time.monotonic() + 60  # slurmdbd records the last end a little later
    while True:
        jobs = _sacct(run_id)
        if {j["State"] for j in jobs} == {"COMPLETED"} or time.monotonic() > deadline:
            break
        time.sleep(2)
    assert submitted and {j["JobID"] for j in jobs} == submitted
    assert {j["State"] for j in jobs} == {"COMPLETED"}, jobs
    assert {(j["Account"], j["Partition"], j["WorkDir"]) for j in jobs} == {
        (ACCOUNT, PARTITION, str(cluster))
    }
    scenarios = yaml.safe_load((cluster / "config/config.yaml").read_text())["scenarios"]
    per_scenario = [j for j in jobs if j["Comment"].startswith("rule_scenario_")]
    assert len(per_scenario) == len(scenarios), "one cluster job per scenario"


def test_artifacts_match_the_local_run_byte_for_byte(runs):
    local, cluster, _, _ = runs

    def artifacts(repo: Path) -> dict[str, bytes]:
        found = [*repo.glob("results/**/*.csv"), *repo.glob("results/**/*.json")]
        return {str(p.relative_to(repo)): p.read_bytes() for p in found}

    here, there = artifacts(local), artifacts(cluster)
    assert "results/summary.json" in here
    assert sorted(there) == sorted(here)
    assert [name for name in here if here[name] != there[name]] == []


def test_cluster_overhead_is_measured(runs):
    """The overhead of the cluster path is a measurement (target: <= 2x the local run),
    reported, not a timed assertion: wall times depend on the machine's load. Set
    DMFCFLOW_CLUSTER_MAX_OVERHEAD to turn the target into a check on a quiet machine.
    (Where the local run is the workflow tier's, only the SLURM time is measured here.)"""
    timing = runs[3]
    assert timing["slurm_s"] > 0
    if timing["local_c2_s"] is None:
        print(f"cluster: SLURM {timing['slurm_s']:.0f} s (local run: the workflow tier's)")
        return
    ratio = timing["slurm_s"] / timing["local_c2_s"]
    print(
        f"cluster overhead: SLURM {timing['slurm_s']:.0f} s, local "
        f"{timing['local_c2_s']:.0f} s, ratio {ratio:.2f} (target <= 2)"
    )
    assert timing["local_c2_s"] > 0
    if "DMFCFLOW_CLUSTER_MAX_OVERHEAD" in os.environ:
        assert ratio <= MAX_OVERHEAD, timing
