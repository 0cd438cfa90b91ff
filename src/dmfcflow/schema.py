"""The config schema check of the Snakefile, parsed with libyaml.

:func:`validate_config` does what ``snakemake.utils.validate(config, schema)`` does for
a config dict (JSON Schema 2020-12 validation, schema defaults filled in for missing
keys, in the same order) but reads the schema (``workflow/schemas/config.schema.yaml``)
with PyYAML's C loader: Snakemake's pure-Python YAML reader takes about 0.2 s for it,
on every run, the no-op rerun included.
"""

from __future__ import annotations

from pathlib import Path

import yaml

from dmfcflow.errors import DmfcflowError

try:  # libyaml; the pure-Python loader gives the same objects, slower
    from yaml import CSafeLoader as _Loader
except ImportError:  # pragma: no cover - PyYAML built without libyaml
    from yaml import SafeLoader as _Loader


class ConfigSchemaError(DmfcflowError):
    """The configuration does not match the schema; the message names the key."""


def load_schema(path) -> dict:
    """The schema file (YAML or JSON) as a dict."""
    with open(path, encoding="utf-8") as fh:
        return yaml.load(fh, Loader=_Loader)


def _default_filling(validator_class):
    """``validator_class`` that also sets every ``default`` of a missing property
    (the recipe of the jsonschema FAQ, as Snakemake uses it)."""
    from jsonschema import validators

    validate_properties = validator_class.VALIDATORS["properties"]

    def set_defaults(validator, properties, instance, schema):
        for name, subschema in properties.items():
            if "default" in subschema:
                instance.setdefault(name, subschema["default"])
        yield from validate_properties(validator, properties, instance, schema)

    return validators.extend(validator_class, {"properties": set_defaults})


def validate_config(config: dict, schema_path) -> None:
    """Validate ``config`` against the schema at ``schema_path`` and fill in its
    defaults in place; raise :class:`ConfigSchemaError` on the first violation."""
    from jsonschema import Draft202012Validator, ValidationError
    from referencing import Registry, Resource

    schema = load_schema(schema_path)
    # local $refs resolve against the schema file itself
    schema["$id"] = Path(schema_path).resolve().as_uri()
    registry = Registry().with_resource(schema["$id"], Resource.from_contents(schema))
    try:
        _default_filling(Draft202012Validator)(schema, registry=registry).validate(config)
    except ValidationError as err:
        raise ConfigSchemaError(f"Error validating config file.\n{err}") from None
