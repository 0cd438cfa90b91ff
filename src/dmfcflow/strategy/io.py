"""Reading the inputs of the strategy stage, with errors that name the file and key.

Strategy documents themselves are read by :meth:`dmfcflow.strategy.types.Strategy.from_json`.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Mapping

from dmfcflow.model.parameters import ModelParameters, load_parameter_set
from dmfcflow.strategy.problems import DecisionBounds, Scenario, StrategyError
from dmfcflow.strategy.types import OperatingPoint


def load_coefficients(path) -> ModelParameters:
    """The active coefficient table (``name,value`` CSV or a parameter-set YAML)."""
    try:
        return load_parameter_set(path)
    except (ValueError, KeyError, FileNotFoundError) as err:
        raise StrategyError(f"{path}: cannot read the model coefficients: {err}") from err


def coefficients_digest(p: ModelParameters) -> str:
    """sha256 of the coefficient values (name -> value, exact floats): provenance of a strategy."""
    text = json.dumps({name: float(v) for name, v in p.as_dict().items()}, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()


def scenario_and_bounds(
    name: str, spec: Mapping, bounds: Mapping
) -> tuple[Scenario, DecisionBounds]:
    """The scenario ``name`` and the decision bounds from their config sections."""
    return Scenario.from_mapping(name, spec), DecisionBounds.from_mapping(bounds)


def check_cases(cases: Mapping) -> dict[str, OperatingPoint]:
    """The reference_cases config section: name -> operating point (all four keys)."""
    return {
        str(name): OperatingPoint.from_mapping(op, f"reference_cases.{name}")
        for name, op in cases.items()
    }
