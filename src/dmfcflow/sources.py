"""The package source files a script runs: what a workflow job's code depends on.

A rule passes their version as a parameter (``code=package_code(...)`` in the rule
files, :func:`code_versions`: one content hash per stage package), so that editing the
package reruns exactly the jobs whose scripts import the edited module, directly or
through other package modules (lazy imports inside functions count too), while moving
the project or the package reruns nothing. The imports are read with :mod:`ast`, nothing
is imported.
"""

from __future__ import annotations

import ast
import hashlib
import json
import re
from functools import cache
from importlib.util import find_spec
from pathlib import Path

PACKAGE = "dmfcflow"


@cache
def package_root() -> Path:
    """The folder of the installed ``dmfcflow`` package (editable or not)."""
    return Path(find_spec(PACKAGE).origin).parent


def _code(path: Path) -> str:
    """The Python source of a script, or of a notebook's code cells (IPython magics and
    shell escapes, lines starting with ``%`` or ``!``, left out)."""
    if path.suffix != ".ipynb":
        return path.read_text()
    cells = json.loads(path.read_text())["cells"]
    lines = [
        line
        for cell in cells
        if cell["cell_type"] == "code"
        for line in "".join(cell["source"]).splitlines()
        if not line.lstrip().startswith(("%", "!"))
    ]
    return "\n".join(lines)


# An import statement of the package at the start of a line (at any indentation, so
# lazy imports inside functions and TYPE_CHECKING blocks count), up to the end of its
# line or of its parenthesised name list.
_IMPORT = re.compile(
    rf"^[ \t]*(?:from[ \t]+{PACKAGE}[\w.]*[ \t]+import[ \t]*(?:\([^)]*\)|[^\n]*)"
    rf"|import[ \t]+{PACKAGE}[^\n]*)",
    re.MULTILINE,
)


def _import_names(nodes) -> set[str]:
    names: set[str] = set()
    for node in nodes:
        if isinstance(node, ast.Import):
            names |= {alias.name for alias in node.names}
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names.add(node.module)
            names |= {f"{node.module}.{alias.name}" for alias in node.names}
    return names


@cache
def _imports(path: Path) -> frozenset[str]:
    """Absolute names the file imports, with ``from a import b`` also giving ``a.b``.

    Only the import statements found by ``_IMPORT`` are parsed (the workflow does this
    for every script at parse time); where one of them does not parse on its own (an
    import quoted in a string, say), the whole file is parsed instead."""
    code = _code(path)
    try:
        nodes = [
            node
            for match in _IMPORT.finditer(code)
            for node in ast.parse(match.group(0).strip()).body
        ]
    except SyntaxError:
        nodes = list(ast.walk(ast.parse(code, str(path))))
    names = _import_names(nodes)
    return frozenset(n for n in names if n == PACKAGE or n.startswith(PACKAGE + "."))


@cache
def _module_file(name: str) -> Path | None:
    """The file of package module ``name``; None when ``name`` is not a module."""
    path = package_root().joinpath(*name.split(".")[1:])
    if (path / "__init__.py").is_file():
        return path / "__init__.py"
    return path.with_suffix(".py") if path.with_suffix(".py").is_file() else None


def _with_parents(name: str) -> list[str]:
    """``a.b.c`` -> ``a, a.b, a.b.c``: importing a module runs its packages' __init__."""
    parts = name.split(".")
    return [".".join(parts[: i + 1]) for i in range(len(parts))]


@cache
def _direct(path: Path) -> frozenset[Path]:
    """The package files ``path`` imports directly (with their packages' __init__)."""
    files = (_module_file(m) for name in _imports(path) for m in _with_parents(name))
    return frozenset(f for f in files if f is not None)


@cache
def _closure(path: Path) -> frozenset[Path]:
    seen: set[Path] = set()
    todo = [path]
    while todo:
        for file in _direct(todo.pop()) - seen:
            seen.add(file)
            todo.append(file)
    return frozenset(seen)


# The module-level assignment ``PACKAGE_DATA = (...)`` (a tuple of string literals, on
# one or more lines): only that statement is parsed, not the whole module.
_PACKAGE_DATA = re.compile(r"^PACKAGE_DATA[ \t]*(?::[^=\n]*)?=[ \t]*\([^)]*\)", re.MULTILINE)


@cache
def _package_data(path: Path) -> frozenset[Path]:
    """The package data files module ``path`` reads, as it declares them in a module-level
    ``PACKAGE_DATA = ("paper/yang2019.yaml", ...)`` (paths inside the package; read with
    :mod:`ast`, nothing is imported): a job that runs the module reads them too."""
    match = _PACKAGE_DATA.search(path.read_text())
    if match is None:
        return frozenset()
    node = ast.parse(match.group(0)).body[0]
    names = ast.literal_eval(node.value)
    return frozenset(package_root().joinpath(*name.split("/")) for name in names)


def package_sources(script: str | Path) -> list[str]:
    """Sorted paths of every package file ``script`` (a ``.py`` script or an ``.ipynb``
    notebook) runs when it is executed, and of the package data files those modules
    declare they read (``PACKAGE_DATA``)."""
    code = _closure(Path(script).resolve())
    data = {d for module in code for d in _package_data(module)}
    return sorted(str(p) for p in code | data)


def stage_package(path: str | Path) -> str:
    """The stage package a package file belongs to: its first folder under the package
    root (``identification``, ``model``, ...), or ``dmfcflow`` for a top-level module."""
    parts = Path(path).relative_to(package_root()).parts
    return parts[0] if len(parts) > 1 else PACKAGE


def code_versions(*scripts: str | Path) -> dict[str, str]:
    """The version of the package code that ``scripts`` run: per stage package, the first
    16 hex digits of the SHA-256 of its files' relative paths and contents, sorted by
    package, e.g. ``{"dmfcflow": "9c1f...", "identification": "27ab...", ...}``.

    A job's parameter: an edit of a module changes the hash of its package for exactly
    the jobs that run it; the absolute location of the package does not enter."""
    root = package_root()
    files = sorted({Path(f) for script in scripts for f in package_sources(script)})
    digests: dict = {}
    for path in files:
        digest = digests.setdefault(stage_package(path), hashlib.sha256())
        digest.update(path.relative_to(root).as_posix().encode() + b"\0")
        digest.update(path.read_bytes() + b"\0")
    return {name: digests[name].hexdigest()[:16] for name in sorted(digests)}
