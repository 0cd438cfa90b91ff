"""Lazy package exports (PEP 562).

A stage package (``dmfcflow.strategy``, ``dmfcflow.identification``, ...) lists its
public names as ``from dmfcflow.<package>.<module> import name`` statements inside an
``if TYPE_CHECKING:`` block: type checkers, readers and :mod:`dmfcflow.sources` (which
declares a script's package files as its job's inputs) see the imports, while at run
time each name is imported from its module on first use. A job that needs one module of
a stage therefore does not import the whole stage (its optimisers, statsmodels, the
plotting) at start-up.
"""

from __future__ import annotations

import ast
import importlib
import sys
from collections.abc import Callable
from pathlib import Path


def _exports(file: str) -> dict[str, str]:
    """{public name: module} from the ``if TYPE_CHECKING:`` block of ``file``."""
    owner: dict[str, str] = {}
    for node in ast.parse(Path(file).read_text(), file).body:
        if isinstance(node, ast.If) and ast.unparse(node.test) == "TYPE_CHECKING":
            for statement in node.body:
                if isinstance(statement, ast.ImportFrom) and statement.module:
                    for alias in statement.names:
                        owner[alias.asname or alias.name] = statement.module
    return owner


def lazy_package(name: str, file: str) -> tuple[Callable, Callable, list[str]]:
    """``(__getattr__, __dir__, __all__)`` for package ``name`` whose ``__init__`` is
    ``file``."""
    owner = _exports(file)

    def __getattr__(attribute: str):
        module = owner.get(attribute)
        if module is None:
            raise AttributeError(f"module {name!r} has no attribute {attribute!r}")
        value = getattr(importlib.import_module(module), attribute)
        setattr(sys.modules[name], attribute, value)  # later lookups skip this hook
        return value

    def __dir__() -> list[str]:
        return sorted(set(vars(sys.modules[name])) | set(owner))

    return __getattr__, __dir__, sorted(owner)
