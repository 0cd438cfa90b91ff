"""Configuration: the schema, its defaults, and the checks the schema cannot express."""

import copy
import subprocess
import sys
from pathlib import Path

import pytest
import yaml
from snakemake.utils import validate

from dmfcflow.config import ConfigError, check_config

ROOT = Path(__file__).resolve().parents[1]
SCHEMA = ROOT / "workflow" / "schemas" / "config.schema.yaml"
CONFIG = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())


def _walk(schema, path=""):
    for key, sub in schema.get("properties", {}).items():
        yield f"{path}{key}", sub
        yield from _walk(sub, f"{path}{key}.")


def test_shipped_config_is_valid_and_every_key_documented():
    validate(copy.deepcopy(CONFIG), str(SCHEMA))
    check_config(CONFIG)
    schema = yaml.safe_load(SCHEMA.read_text())
    for key, sub in _walk(schema):
        assert "description" in sub, f"schema key {key} has no description"
        if not key.startswith(("scenarios", "reference_cases")) or key.count(".") == 0:
            assert "default" in sub, f"schema key {key} has no default"


def test_defaults_fill_a_minimal_config():
    config = {"scenarios": copy.deepcopy(CONFIG["scenarios"])}
    validate(config, str(SCHEMA))
    assert config["raw_dir"] == "data/raw"
    assert config["bounds"]["F_A_sccm"] == [81.2, 140.8]
    assert config["model"]["coefficients"] == "fitted"
    assert config["optimisation"]["algorithms"] == ["GA", "PSO"]


def _with(path, value):
    config = copy.deepcopy(CONFIG)
    node = config
    *parents, last = path
    for key in parents:
        node = node[key]
    node[last] = value
    return config


@pytest.mark.parametrize(
    "path, value, message",
    [
        (
            ("scenarios", "tight_band", "j_min_A_cm2"),
            0.07,
            r"scenarios.tight_band: j_min_A_cm2 \(0.07\) must be below j_max_A_cm2 \(0.06\)",
        ),
        (("scenarios", "wide_range", "band_pct"), 0.0, r"scenarios.wide_range.band_pct"),
        (("scenarios", "wide_range", "band_pct"), 100.0, r"must lie in \(0, 100\)"),
        (
            ("scenarios", "paper_baseline", "V_set_V"),
            -0.3,
            r"scenarios.paper_baseline.V_set_V: must be > 0 V",
        ),
        (
            ("scenarios", "paper_baseline", "j_min_A_cm2"),
            0.0,
            r"scenarios.paper_baseline.j_min_A_cm2: must be > 0",
        ),
        (("bounds", "T_K"), [343.0, 298.0], r"bounds.T_K: lower bound 343.0 must be below"),
        (("bounds", "C_M_mol_L"), [0.0, 2.0], r"bounds.C_M_mol_L: bounds must be positive"),
    ],
)
def test_semantic_errors_name_the_key(path, value, message):
    with pytest.raises(ConfigError, match=message):
        check_config(_with(path, value))


def test_no_scenarios_is_an_error():
    with pytest.raises(ConfigError, match="at least one scenario"):
        check_config(_with(("scenarios",), {}))


@pytest.mark.parametrize(
    "path, value",
    [
        (("model", "coefficients"), "guessed"),
        (("optimisation", "algorithms"), ["GA", "SA"]),
        (("scenarios", "paper_baseline", "band"), 20),
        (("bounds", "T_K"), [298.0]),
        (("raw_dir",), 3),
    ],
)
def test_schema_errors(path, value):
    from snakemake.exceptions import WorkflowError

    with pytest.raises(WorkflowError):
        validate(_with(path, value), str(SCHEMA))


@pytest.mark.workflow
def test_workflow_refuses_a_bad_config(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump(_with(("scenarios", "tight_band", "band_pct"), 150.0)))
    proc = subprocess.run(
        [sys.executable, "-m", "snakemake", "-n", "--configfile", str(bad)],
        cwd=ROOT,
        capture_output=True,
        text=True,
    )
    assert proc.returncode != 0
    assert "scenarios.tight_band.band_pct" in proc.stdout + proc.stderr


def test_readme_config_table_is_generated_from_the_schema():
    from dmfcflow.config import schema_markdown

    readme = (ROOT / "README.md").read_text()
    start = readme.index("<!-- config-table:start -->") + len("<!-- config-table:start -->")
    table = readme[start : readme.index("<!-- config-table:end -->")].strip()
    expected = schema_markdown(yaml.safe_load(SCHEMA.read_text())).strip()
    assert table == expected, (
        "README config table is stale: regenerate with "
        "`python -m dmfcflow.config workflow/schemas/config.schema.yaml`"
    )
