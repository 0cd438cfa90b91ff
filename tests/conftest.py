"""Shared pytest fixtures: a copy of the minimal raw-data folder and a helper to break it;
helpers that run Snakemake in a temporary copy of the repository (``copy_repo``,
``snakemake``) for the workflow and cluster tiers.

``raw_dir`` is a fresh copy of ``tests/fixtures/raw_minimal`` in ``tmp_path``;
``raw_edit`` edits that copy cell by cell, with lines counted as an editor shows them
(header = line 1), e.g. ``raw_edit.set("runs.csv", 3, "T_K", "3230")``.
"""

from __future__ import annotations

import logging
import os
import re
import shutil
import subprocess
import sys
import time
from collections import defaultdict
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

import pytest

FIXTURES = Path(__file__).parent / "fixtures"
RAW_MINIMAL = FIXTURES / "raw_minimal"


class RawEditor:
    """Edit the CSV/YAML files of one raw-data folder (simple comma-separated text)."""

    def __init__(self, folder: Path):
        self.folder = Path(folder)

    def path(self, name: str) -> Path:
        return self.folder / name

    def lines(self, name: str) -> list[str]:
        return self.path(name).read_text().splitlines()

    def _write_lines(self, name: str, lines: list[str]) -> None:
        self.path(name).write_text("\n".join(lines) + "\n")

    def header(self, name: str) -> list[str]:
        return self.lines(name)[0].split(",")

    def get(self, name: str, line: int, column: str) -> str:
        """The cell of editor line ``line`` (header = 1) in ``column``."""
        return self.lines(name)[line - 1].split(",")[self.header(name).index(column)]

    def set(self, name: str, line: int, column: str, value) -> None:
        """Replace one cell (editor line ``line``, header = 1)."""
        lines = self.lines(name)
        cells = lines[line - 1].split(",")
        cells[self.header(name).index(column)] = str(value)
        lines[line - 1] = ",".join(cells)
        self._write_lines(name, lines)

    def drop_column(self, name: str, column: str) -> None:
        lines = self.lines(name)
        i = self.header(name).index(column)
        self._write_lines(
            name, [",".join(c for k, c in enumerate(x.split(",")) if k != i) for x in lines]
        )

    def add_column(self, name: str, column: str, value="1") -> None:
        lines = self.lines(name)
        self._write_lines(name, [lines[0] + "," + column] + [x + f",{value}" for x in lines[1:]])

    def delete_lines(self, name: str, *numbers: int) -> None:
        drop = set(numbers)
        self._write_lines(name, [x for k, x in enumerate(self.lines(name), 1) if k not in drop])

    def insert_line(self, name: str, before: int, text: str) -> None:
        lines = self.lines(name)
        lines.insert(before - 1, text)
        self._write_lines(name, lines)

    def append_line(self, name: str, text: str) -> None:
        self._write_lines(name, [*self.lines(name), text])

    def write(self, name: str, text: str) -> None:
        self.path(name).write_text(text)

    def remove(self, name: str) -> None:
        self.path(name).unlink()

    def lines_of(self, name: str, column: str, value: str) -> list[int]:
        """Editor line numbers whose ``column`` equals ``value``."""
        i = self.header(name).index(column)
        return [k for k, x in enumerate(self.lines(name), 1) if k > 1 and x.split(",")[i] == value]


@pytest.fixture
def raw_fixture_dir() -> Path:
    """The pristine minimal raw-data folder (do not modify)."""
    return RAW_MINIMAL


@pytest.fixture
def raw_dir(tmp_path) -> Path:
    """A private copy of the minimal raw-data folder."""
    target = tmp_path / "raw"
    shutil.copytree(RAW_MINIMAL, target)
    return target


@pytest.fixture
def raw_edit(raw_dir) -> RawEditor:
    """Editor of the ``raw_dir`` copy."""
    return RawEditor(raw_dir)


@contextmanager
def kept_logging():
    """Restore the root logger's handlers and level after running a workflow script in
    the test process (``workflow_support.run`` sets up the job's log file)."""
    root = logging.getLogger()
    handlers, level = root.handlers[:], root.level
    try:
        yield
    finally:
        root.handlers[:] = handlers
        root.setLevel(level)


def run_limited(cmd, cwd, seconds: int = 120, memory_gb: float = 2.0):
    """``subprocess.run(cmd)`` with a wall-clock and an address-space limit: a hang or a
    memory blow-up (an alias bomb on a defective version) fails the test, not the
    machine."""
    import resource
    import subprocess

    def limit():
        size = int(memory_gb * 2**30)
        resource.setrlimit(resource.RLIMIT_AS, (size, size))

    try:
        return subprocess.run(
            cmd, cwd=cwd, capture_output=True, text=True, timeout=seconds, preexec_fn=limit
        )
    except subprocess.TimeoutExpired:
        pytest.fail(f"{' '.join(map(str, cmd))[:200]} did not finish within {seconds} s (hangs)")


# --- No Snakemake in the fast tier, none in the checkout --------------------------------

SNAKEMAKE_TIERS = {"workflow", "cluster"}


def starts_snakemake(args) -> bool:
    """Whether a subprocess command line runs Snakemake (``snakemake ...``,
    ``python -m snakemake ...``, or a shell line that calls it)."""
    if isinstance(args, (str, bytes, os.PathLike)):
        text = os.fsdecode(args)
        return bool(re.search(r"(^|[\s;&|/])snakemake(\s|$)|-m\s+snakemake\b", text))
    argv = [os.fsdecode(a) for a in args]
    if any(Path(a).name == "snakemake" for a in argv):
        return True
    if any(a == "-m" and b.split(".")[0] == "snakemake" for a, b in zip(argv, argv[1:])):
        return True
    return any(starts_snakemake(a) for a in argv if " " in a)


@pytest.fixture(autouse=True)
def _snakemake_guard(request, monkeypatch):
    """Every test: a subprocess that starts Snakemake fails the test when the test is not
    marked workflow or cluster (the fast tier starts no Snakemake), or when it would run
    in the checkout itself (its results/ may be a user's; tests run in copies)."""
    tiers = SNAKEMAKE_TIERS & {m.name for m in request.node.iter_markers()}
    real = subprocess.Popen

    class Guarded(real):
        def __init__(self, args, *rest, **kwargs):
            if starts_snakemake(args):
                if not tiers:
                    raise RuntimeError(
                        f"{request.node.nodeid} starts Snakemake ({args!r}) in the fast "
                        "tier: mark it @pytest.mark.workflow (or cluster)"
                    )
                cwd = Path(kwargs.get("cwd") or os.getcwd()).resolve()
                if cwd == ROOT or (cwd.is_relative_to(ROOT) and cwd.name == QUICK):
                    raise RuntimeError(
                        f"{request.node.nodeid} starts Snakemake in the checkout ({cwd}): "
                        "run it in a copy (conftest.copy_repo, quick_project)"
                    )
            super().__init__(args, *rest, **kwargs)

    monkeypatch.setattr(subprocess, "Popen", Guarded)


# --- Snakemake in a temporary copy of the repository (workflow and cluster tiers) ------

ROOT = Path(__file__).resolve().parents[1]
REPO_COPY = ("Snakefile", "workflow", "config", "data", "profiles", ".test")
# The quick configuration's folder (snakemake-workflows' .test/, profiles/quick): the
# whole DAG on the shipped data with small budgets. Tests of behaviour run it; the
# shipped numbers come from the one full-size run of the session (fixture ``run``).
QUICK = ".test"


def copy_repo(dest: Path) -> Path:
    """Copy what a workflow run needs (never results/, logs/, .snakemake/) into ``dest``."""
    dest.mkdir(parents=True, exist_ok=True)
    for name in REPO_COPY:
        src = ROOT / name
        if src.is_dir():
            shutil.copytree(
                src,
                dest / name,
                ignore=shutil.ignore_patterns("__pycache__", "results", ".snakemake"),
            )
        else:
            shutil.copy2(src, dest / name)
    return dest


@dataclass(frozen=True)
class Project:
    """A copy of the repository (``root``) and Snakemake's working directory in it
    (``workdir``: ``root`` itself, or ``root/.test`` for the quick configuration, which
    runs as ``snakemake --profile profiles/quick``); ``package``: a folder put first on
    ``PYTHONPATH`` (None: the environment's). ``project / "results/x"`` is a path in the
    working directory."""

    root: Path
    workdir: Path
    package: Path | None = None
    profile: str | None = None

    def __truediv__(self, relative) -> Path:
        return self.workdir / relative

    def env(self) -> dict[str, str]:
        env = dict(os.environ)
        if self.package is not None:
            env["PYTHONPATH"] = os.pathsep.join(
                [str(self.package), *filter(None, [env.get("PYTHONPATH")])]
            )
        return env

    def run(self, *args: str, check: bool = True, cores: bool = True, timeout=None):
        """``python -m snakemake`` from ``root`` with the profile (else ``-c2`` unless
        ``cores`` is false) and ARGS; raises with the log tail on failure."""
        if self.profile:
            base = ["--profile", self.profile]
        else:
            base = ["-c2"] if cores else []
        proc = subprocess.run(
            [sys.executable, "-m", "snakemake", *base, *args],
            cwd=self.root,
            env=self.env(),
            capture_output=True,
            text=True,
            timeout=timeout,
        )
        if check and proc.returncode != 0:
            raise AssertionError(
                f"snakemake {' '.join(args)} failed in {self.workdir}:\n"
                f"{proc.stdout[-3000:]}\n{proc.stderr[-6000:]}"
            )
        return proc

    def moved(self, dest: Path) -> Project:
        """The same project after ``cp -a`` of its root to ``dest`` (not existing yet)."""
        subprocess.run(["cp", "-a", str(self.root), str(dest)], check=True)
        workdir = dest / self.workdir.relative_to(self.root)
        return Project(dest, workdir, self.package, self.profile)


def quick_project(dest: Path, package: Path | None = None) -> Project:
    """A copy of the repository that runs the quick configuration (``.test/``) through
    ``--profile profiles/quick``, as the README says."""
    root = copy_repo(dest)
    return Project(root, root / QUICK, package, profile="profiles/quick")


def readme_module_snippet() -> str:
    """The README's Snakefile of a host workflow that uses dmfcflow as a module."""
    text = (ROOT / "README.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", text, re.S)
    (snippet,) = [b for b in blocks if "module dmfcflow:" in b]
    return snippet


def host_snakefile(snakefile: Path, prefix: str = "") -> str:
    """The README's host Snakefile (``module dmfcflow``, every rule as ``dmfc_*``) with the
    module's ``snakefile:`` set to ``snakefile`` and ``prefix:`` added when given."""
    snippet = readme_module_snippet()
    assert snippet.count('"../dmfcflow/Snakefile"') == 1, snippet
    snippet = snippet.replace('"../dmfcflow/Snakefile"', f'"{snakefile}"')
    if prefix:
        snippet = snippet.replace(
            "    config:\n        config\n",
            f'    config:\n        config\n    prefix:\n        "{prefix}"\n',
        )
        assert f'"{prefix}"' in snippet
    return snippet


def snakemake(cwd, *args: str, check: bool = True, cores: bool = True):
    """``python -m snakemake [-c2] ARGS`` in ``cwd`` (a folder or a :class:`Project`);
    raises with the log tail on failure."""
    project = cwd if isinstance(cwd, Project) else Project(Path(cwd), Path(cwd))
    return project.run(*args, check=check, cores=cores)


# --- The session's runs (workflow tier) -------------------------------------------------

# Where the workflow tier keeps its quick run when set (.ci/run sets it), so that the
# cluster tier compares its SLURM run with that run instead of running it again.
SHARED_QUICK_RUN = "DMFCFLOW_QUICK_RUN"
SINGLE_TARGETS = ("results/reports/scenario_paper_baseline.html", "results/reports/campaign.html")


@pytest.fixture(scope="session")
def package(tmp_path_factory) -> Path:
    """A copy of the package source (``src/``) that the quick run imports, so that a test
    may edit package code without touching the checkout."""
    dest = tmp_path_factory.mktemp("package") / "src"
    shutil.copytree(ROOT / "src", dest, ignore=shutil.ignore_patterns("__pycache__", "*.egg-info"))
    return dest


@pytest.fixture(scope="session")
def quick(tmp_path_factory, package):
    """The session's run of the quick configuration in a copy of the repository:
    (project, {target: seconds}). It is split into single targets on the clean copy, so
    that each is shown to build alone: first one scenario report, then the campaign
    report, then everything else (target "all"). Tests that change it restore it; tests
    that need a variant copy it (:meth:`Project.moved`)."""
    shared = os.environ.get(SHARED_QUICK_RUN)
    if shared:  # kept for the cluster tier, which compares its SLURM run with it
        shutil.rmtree(shared, ignore_errors=True)
        dest = Path(shared)
    else:
        dest = tmp_path_factory.mktemp("quick") / "repo"
    project = quick_project(dest, package)
    seconds = {}
    for target in (*SINGLE_TARGETS, "all"):
        t0 = time.perf_counter()
        project.run(*([] if target == "all" else [target]))
        seconds[target] = time.perf_counter() - t0
    return project, seconds


@pytest.fixture(scope="session")
def run(tmp_path_factory):
    """The session's ONE run of the full-size shipped study (config/config.yaml), for the
    shipped numbers and byte identity: (copy, seconds). Tests that change it restore it;
    tests that need a variant copy it (:func:`copy_run`)."""
    d = copy_repo(tmp_path_factory.mktemp("workflow"))
    t0 = time.perf_counter()
    snakemake(d)
    return d, time.perf_counter() - t0


def copy_run(src: Path, dest: Path) -> Path:
    """A copy of a finished run (``results/``, ``.snakemake/`` records, mtimes kept), so
    that a variant reruns only what its change touches."""
    shutil.copytree(
        src, dest, ignore=shutil.ignore_patterns("locks", "incomplete", "shadow", "__pycache__")
    )
    return dest


# --- The Snakemake tiers on two workers (pytest-xdist ``--dist loadgroup``) -------------

# The session's runs: tests that read one run on the worker that built it.
SESSION_RUNS = {"run": "full", "quick": "quick"}


def _session_run(item) -> str | None:
    """The group of the session run a test reads (``run`` first), or None."""
    return next((g for name, g in SESSION_RUNS.items() if name in item.fixturenames), None)


def pytest_collection_modifyitems(config, items):
    """Give every test an ``xdist_group``, so that ``pytest -n 2 --dist loadgroup`` (the
    workflow tier in .ci/run) computes each session and module fixture once: "full" for
    tests of the full-size run (``run``), "quick" for those of the quick run (``quick``);
    any other test goes with its module (its module fixtures), or, where every test of
    the module that reads a session run reads the same one, with that run (so that a
    module's fixture, e.g. the browser, starts once). A test marked ``xdist_group``
    already keeps its group (independent module fixtures of one file run side by side).
    Without ``--dist loadgroup`` the marks change nothing; with it (and
    ``--no-loadscope-reorder``), the two session runs' tests come first, the full-size
    run's before the quick run's, so that the two longest groups start at once, one on
    each worker, and the short groups fill in behind them."""
    if not config.pluginmanager.hasplugin("xdist"):
        return
    module = {item: item.nodeid.split("::")[0] for item in items}
    runs = defaultdict(set)
    for item in items:
        runs[module[item]].add(_session_run(item))
    for item in items:
        if item.get_closest_marker("xdist_group"):
            continue
        group = _session_run(item)
        if group is None:
            found = runs[module[item]] - {None}
            group = found.pop() if len(found) == 1 else module[item]
        item.add_marker(pytest.mark.xdist_group(group))
    # (xdist's workers, which collect, see --dist as "no" and set "loadgroup" instead)
    if config.getoption("dist", None) == "loadgroup" or config.getoption("loadgroup", False):
        rank = {group: k for k, group in enumerate(SESSION_RUNS.values())}
        items.sort(key=lambda item: rank.get(item.get_closest_marker("xdist_group").args[0], 2))
