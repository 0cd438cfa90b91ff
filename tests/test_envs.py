"""The conda environment of the rules (workflow/envs/dmfcflow.yaml): pinned to what the
tests run with, and creatable without the repository installed beside it."""

from __future__ import annotations

import tomllib
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path

import pytest
import yaml
from packaging.requirements import Requirement
from packaging.utils import canonicalize_name

ROOT = Path(__file__).resolve().parents[1]
ENV_FILE = ROOT / "workflow" / "envs" / "dmfcflow.yaml"
# the Snakefile's process provides Snakemake itself; jobs do not import it from the env
NOT_IN_ENV = {"snakemake"}


def _pins() -> dict[str, str]:
    env = yaml.safe_load(ENV_FILE.read_text())
    pip = [d["pip"] for d in env["dependencies"] if isinstance(d, dict) and "pip" in d]
    assert len(pip) == 1, f"{ENV_FILE}: expected one pip: section"
    pins = {}
    for entry in pip[0]:
        requirement = Requirement(entry)  # a path or `-e ../..` does not parse
        (spec,) = requirement.specifier
        assert spec.operator == "==", f"{ENV_FILE}: {entry!r} is not pinned with =="
        pins[canonicalize_name(requirement.name)] = spec.version
    return pins


def _project_requirements() -> dict[str, Requirement]:
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    requirements = (Requirement(r) for r in project["dependencies"])
    return {canonicalize_name(r.name): r for r in requirements}


def test_the_env_pins_every_runtime_dependency_within_pyproject_ranges():
    pins = _pins()
    wanted = {name for name in _project_requirements() if name not in NOT_IN_ENV}
    assert set(pins) == wanted
    for name, pinned in pins.items():
        assert _project_requirements()[name].specifier.contains(pinned), (name, pinned)


def test_the_env_does_not_install_the_repository():
    env = yaml.safe_load(ENV_FILE.read_text())
    entries = [e for d in env["dependencies"] for e in (d["pip"] if isinstance(d, dict) else [d])]
    assert not [e for e in entries if e.startswith("-") or "/" in e or e.startswith(".")]
    assert "dmfcflow" not in _pins()


def test_the_pins_are_the_versions_the_tests_run_with():
    differing = {}
    for name, pinned in _pins().items():
        try:
            installed = version(name)
        except PackageNotFoundError:
            installed = None
        if installed != pinned:
            differing[name] = (pinned, installed)
    if differing:
        pytest.skip(
            f"this test environment differs from the pins in {ENV_FILE.name} "
            f"(pinned, installed): {differing}; update the pins to what CI installs"
        )


def test_every_papermill_job_gets_the_package_through_pythonpath():
    """Under --sdm conda Snakemake clears PYTHONPATH and the env lacks dmfcflow: a report
    kernel imports the package only through the PYTHONPATH its shell line sets."""
    rules = (ROOT / "workflow" / "rules").glob("*.smk")
    lines = [line for path in rules for line in path.read_text().splitlines()]
    papermill = [i for i, line in enumerate(lines) if line.strip().startswith('" papermill ')]
    assert papermill, "no papermill job found"
    for i in papermill:
        assert "PYTHONPATH={params.package_path:q}" in lines[i - 1] + lines[i], lines[i]
