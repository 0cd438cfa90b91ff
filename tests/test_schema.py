"""The Snakefile's schema check (dmfcflow.schema) against snakemake.utils.validate: the
same defaults in the same key order, and the same violations."""

import copy
import json
from pathlib import Path

import pytest
import yaml
from snakemake.exceptions import WorkflowError
from snakemake.utils import validate

from dmfcflow.schema import ConfigSchemaError, validate_config

ROOT = Path(__file__).resolve().parents[1]
SCHEMA = ROOT / "workflow" / "schemas" / "config.schema.yaml"
CONFIG = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())


@pytest.mark.parametrize(
    "config",
    [CONFIG, {"scenarios": CONFIG["scenarios"]}, {"scenarios": CONFIG["scenarios"], "sweeps": {}}],
    ids=["shipped", "minimal", "no-sweeps"],
)
def test_defaults_and_their_order_equal_snakemakes(config):
    ours, theirs = copy.deepcopy(config), copy.deepcopy(config)
    validate_config(ours, SCHEMA)
    validate(theirs, str(SCHEMA))
    # the params of every job are built from this dict: key order matters too
    assert json.dumps(ours) == json.dumps(theirs)
    assert ours["optimisation"]["algorithms"] == ["GA", "PSO"]


@pytest.mark.parametrize(
    "path, value",
    [
        (("bounds", "T_K"), [298.0]),  # a $ref'd definition
        (("optimisation", "pop_size"), "many"),
        (("no_such_key",), 1),
    ],
)
def test_violations_are_reported_as_snakemake_reports_them(path, value):
    config = copy.deepcopy(CONFIG)
    node = config
    for key in path[:-1]:
        node = node[key]
    node[path[-1]] = value
    with pytest.raises(WorkflowError) as theirs:
        validate(copy.deepcopy(config), str(SCHEMA))
    with pytest.raises(ConfigSchemaError, match="Error validating config file") as ours:
        validate_config(config, SCHEMA)
    # the first violation, the same message
    assert str(ours.value).splitlines()[1] in str(theirs.value)
