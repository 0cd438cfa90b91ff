"""Checks of the workflow configuration that JSON Schema cannot express.

The schema (``workflow/schemas/config.schema.yaml``) fixes types and defaults; this
module checks relations between values and names the offending key.
"""

from __future__ import annotations

from dmfcflow.errors import DmfcflowError

FACTORS = ("T_K", "C_M_mol_L", "F_M_ccm", "F_A_sccm")


class ConfigError(DmfcflowError):
    """A configuration value that cannot work; the message names the key."""


def check_config(config: dict) -> None:
    """Raise ``ConfigError`` listing every semantic problem of ``config``."""
    problems: list[str] = []
    for name in FACTORS:
        low, high = config.get("bounds", {}).get(name, (0.0, 1.0))
        if not low < high:
            problems.append(f"bounds.{name}: lower bound {low} must be below upper {high}")
        elif low <= 0:
            problems.append(f"bounds.{name}: bounds must be positive, got lower bound {low}")
    for scen, spec in config.get("scenarios", {}).items():
        key = f"scenarios.{scen}"
        if spec["V_set_V"] <= 0:
            problems.append(f"{key}.V_set_V: must be > 0 V, got {spec['V_set_V']}")
        if spec["j_min_A_cm2"] <= 0:
            problems.append(f"{key}.j_min_A_cm2: must be > 0 A/cm2, got {spec['j_min_A_cm2']}")
        if not spec["j_min_A_cm2"] < spec["j_max_A_cm2"]:
            problems.append(
                f"{key}: j_min_A_cm2 ({spec['j_min_A_cm2']}) must be below "
                f"j_max_A_cm2 ({spec['j_max_A_cm2']})"
            )
        if not 0 < spec["band_pct"] < 100:
            problems.append(f"{key}.band_pct: must lie in (0, 100) percent, got {spec['band_pct']}")
        elif not 0 <= spec.get("margin_pct", 0.0) < spec["band_pct"]:
            problems.append(
                f"{key}.margin_pct: must lie in [0, band_pct) percentage points, "
                f"got {spec['margin_pct']}"
            )
    if not config.get("scenarios"):
        problems.append("scenarios: at least one scenario is needed")
    if problems:
        raise ConfigError("invalid configuration:\n  " + "\n  ".join(problems))


def _rows(schema: dict, prefix: str = ""):
    for key, sub in schema.get("properties", {}).items():
        name = f"{prefix}{key}"
        if "properties" in sub:
            yield name, sub, True
            yield from _rows(sub, f"{name}.")
        else:
            yield name, sub, False
        extra = sub.get("additionalProperties")
        if isinstance(extra, dict) and "properties" in extra:
            for sub_key, leaf in extra["properties"].items():
                yield f"{name}.<name>.{sub_key}", leaf, False


def schema_markdown(schema: dict) -> str:
    """The README's configuration table, generated from the JSON schema."""
    lines = ["| key | default | description |", "|---|---|---|"]
    for name, sub, is_section in _rows(schema):
        if is_section:
            lines.append(f"| **`{name}`** | | {sub.get('description', '').strip()} |")
            continue
        default = sub.get("default", "")
        default = "" if default in ({}, "") else f"`{default}`"
        text = " ".join(str(sub.get("description", "")).split())
        if "enum" in sub:
            text += " One of: " + ", ".join(f"`{v}`" for v in sub["enum"]) + "."
        lines.append(f"| `{name}` | {default} | {text} |")
    return "\n".join(lines)


if __name__ == "__main__":  # python -m dmfcflow.config SCHEMA -> markdown table
    import sys

    import yaml

    print(schema_markdown(yaml.safe_load(open(sys.argv[1]))))
