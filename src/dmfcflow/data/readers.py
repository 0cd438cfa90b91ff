"""The one place files are parsed: YAML without duplicate keys, JSON with file/line errors.

Every YAML input (``cell.yaml``, model and bench parameter sets, the workflow config)
goes through :func:`load_yaml`, which rejects a key given twice in one mapping (plain
``yaml.safe_load`` silently keeps the last value). Intermediate JSON files go through
:func:`read_json`, whose error names the file, line and column (a truncated file from a
killed job, for instance).
"""

from __future__ import annotations

import csv
import io
import json
from pathlib import Path

import yaml
from yaml.constructor import ConstructorError

from dmfcflow.errors import DmfcflowError


class DuplicateKeyError(ConstructorError, DmfcflowError):
    """A YAML mapping gives the same key twice; ``problem_mark`` is the second one."""


class ReadError(DmfcflowError):
    """A file that cannot be parsed; the message names the file, line and column."""

    def __init__(self, path, message: str, line: int | None = None, column: int | None = None):
        self.path, self.message, self.line, self.column = str(path), message, line, column
        where = self.path
        if line is not None:
            where += f" line {line}"
            if column is not None:
                where += f", column {column}"
        super().__init__(f"{where}: {message}")

    def __reduce__(self):
        return (type(self), (self.path, self.message, self.line, self.column))


#: libyaml's parser where PyYAML was built with it (several times faster on the config
#: and the bench parameter sets), else the pure-Python one; the same documents either way.
_SafeLoader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


class _UniqueKeyLoader(_SafeLoader):
    """The safe YAML loader, raising :class:`DuplicateKeyError` on a repeated key."""

    def construct_mapping(self, node, deep=False):
        if isinstance(node, yaml.MappingNode):
            first: dict = {}
            for key_node, _ in node.value:  # explicit keys only: '<<' merges may override
                if key_node.tag == "tag:yaml.org,2002:merge":
                    continue
                key = self.construct_object(key_node, deep=True)
                try:
                    earlier = first.get(key)
                except TypeError:  # unhashable key: let SafeLoader report it
                    continue
                if earlier is not None:
                    raise DuplicateKeyError(
                        "while constructing a mapping",
                        node.start_mark,
                        f"duplicate key {key!r} (first given on line {earlier.line + 1}); "
                        "a YAML mapping must give each key once",
                        key_node.start_mark,
                    )
                first[key] = key_node.start_mark
        return super().construct_mapping(node, deep=deep)


def parse_yaml(text: str, source: str = "<string>"):
    """The YAML document in ``text`` (marks name ``source``); duplicate keys raise."""
    stream = io.StringIO(text)
    stream.name = str(source)  # the marks of both parsers name it
    loader = _UniqueKeyLoader(stream)
    try:
        return loader.get_single_data()
    finally:
        loader.dispose()


def load_yaml(path, text: str | None = None):
    """The YAML document of file ``path`` (or of ``text`` read from it); duplicate keys raise.

    Errors are ``yaml.YAMLError`` with the file name, line and column in their marks.
    """
    if text is None:
        text = Path(path).read_text(encoding="utf-8-sig")
    return parse_yaml(text, str(path))


def yaml_error_line(err: yaml.YAMLError) -> int | None:
    """Editor line (1-based) of a YAML error, or None."""
    mark = getattr(err, "problem_mark", None)
    return mark.line + 1 if mark is not None else None


def read_json(path):
    """The JSON document of file ``path``; a parse error raises :class:`ReadError`.

    The message names the file, the line and column where parsing stopped, and says
    when the document simply ends early (a truncated file: rerun the stage that wrote it).
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except UnicodeDecodeError as err:
        raise ReadError(path, f"not UTF-8 text ({err.reason} at byte {err.start})") from None
    try:
        return json.loads(text)
    except json.JSONDecodeError as err:
        truncated = not text[err.pos :].strip()
        why = (
            "the JSON document ends early (truncated file?); rerun the rule that wrote it"
            if truncated
            else "invalid JSON"
        )
        raise ReadError(path, f"{why}: {err.msg}", err.lineno, err.colno) from None


def csv_records(text: str, source):
    """Yield ``(line, row)`` for each record of CSV ``text``; ``line`` is its first line.

    Quoting is strict, so an unterminated quote or text after a closing quote raises
    :class:`ReadError` at the line where the record starts, as does a field over
    ``csv.field_size_limit()`` characters.
    """
    reader = csv.reader(io.StringIO(text), strict=True)
    start = 1
    try:
        for row in reader:
            yield start, row
            start = reader.line_num + 1
    except csv.Error as err:
        raise ReadError(source, _csv_reason(str(err), start, reader.line_num), start) from None


def _csv_reason(message: str, start: int, end: int) -> str:
    if "field larger than field limit" in message:
        return (
            f"a field is longer than the CSV field-size limit ({csv.field_size_limit()} "
            "characters): an unterminated quote, or not a CSV file"
        )
    if "unexpected end of data" in message:
        return (
            f'unterminated quote: a field opened with " on this line is never closed '
            f"(the file ends on line {end}); close the quote or remove it"
        )
    return f'malformed quoting ({message}): write a quoted field as "...", then , or the line end'
