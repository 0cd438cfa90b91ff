"""Reading the inputs of the strategy stage, with errors that name the file and key."""

from __future__ import annotations

import json
from collections.abc import Mapping
from pathlib import Path

from dmfcflow.model.parameters import ModelParameters, load_parameter_set
from dmfcflow.strategy.problems import DecisionBounds, Scenario, StrategyError

STRATEGY_KEYS: dict[str, tuple[str, ...]] = {
    "regular": ("scenario", "algorithm", "status", "operating_point", "deviation_pct"),
    "adaptive": ("scenario", "algorithm", "status", "sections", "n_adjustments", "deviation_pct"),
}


def load_coefficients(path) -> ModelParameters:
    """The active coefficient table (``name,value`` CSV or a parameter-set YAML)."""
    try:
        return load_parameter_set(path)
    except (ValueError, KeyError, FileNotFoundError) as err:
        raise StrategyError(f"{path}: cannot read the model coefficients: {err}") from err


def load_strategy(path) -> dict:
    """A strategy JSON written by this stage, checked for the interface-#5 keys."""
    path = Path(path)
    try:
        data = json.loads(path.read_text())
    except (OSError, json.JSONDecodeError) as err:
        raise StrategyError(f"{path}: not a readable strategy JSON: {err}") from err
    kind = data.get("strategy")
    if kind not in STRATEGY_KEYS:
        raise StrategyError(f"{path}: key 'strategy' must be regular or adaptive, got {kind!r}")
    missing = [k for k in STRATEGY_KEYS[kind] if k not in data]
    if missing:
        raise StrategyError(f"{path}: missing key(s) {', '.join(missing)}")
    return data


def scenario_and_bounds(
    name: str, spec: Mapping, bounds: Mapping
) -> tuple[Scenario, DecisionBounds]:
    """The scenario ``name`` and the decision bounds from their config sections."""
    return Scenario.from_mapping(name, spec), DecisionBounds.from_mapping(bounds)


def check_cases(cases: Mapping) -> dict:
    """The reference_cases config section, each with the four operating-point keys."""
    from dmfcflow.model.semi_empirical import OPERATING_POINT_COLUMNS

    out = {}
    for name, op in cases.items():
        missing = [c for c in OPERATING_POINT_COLUMNS if c not in op]
        if missing:
            raise StrategyError(f"reference_cases.{name}: missing {', '.join(missing)}")
        out[str(name)] = {c: float(op[c]) for c in OPERATING_POINT_COLUMNS}
    return out
