"""``dmfcflow report --scenario NAME``: a scenario report rendered by hand from a finished
run, the same self-contained HTML the rule ``render_scenario_report`` renders.

The notebook's parameters cell holds the workflow's paths for ``paper_baseline`` under
``results/`` (tests/test_notebooks.py keeps them equal to the rule's inputs); the paths
of another scenario and results folder are those with the scenario's name and the folder
put in. A file of a stage the data did not allow is passed as "" (as the rule does,
:data:`dmfcflow.report.report_inputs.OPTIONAL_REPORT_INPUTS`); any other missing file is an
error naming it. The load-cycle figure is the scenario's own profile's
(``load_profile`` in the decision card).
"""

from __future__ import annotations

import ast
import json
from pathlib import Path, PurePosixPath

import nbformat

from dmfcflow.errors import DmfcflowError
from dmfcflow.report.render import render_report
from dmfcflow.report.report_inputs import OPTIONAL_REPORT_INPUTS

DEFAULT_SCENARIO = "paper_baseline"
DEFAULT_RESULTS = "results"


class ReportInputError(DmfcflowError):
    """A report cannot be rendered by hand: a result it reads is missing."""


def notebook_defaults(notebook) -> dict[str, str]:
    """Name -> default of a notebook's ``parameters`` cell (literal assignments)."""
    nb = nbformat.read(str(notebook), as_version=4)
    cell = next(c for c in nb.cells if "parameters" in c.metadata.get("tags", []))
    out = {}
    for node in ast.parse(cell.source).body:
        if isinstance(node, ast.Assign) and isinstance(node.value, ast.Constant):
            out[node.targets[0].id] = node.value.value
    return out


def _moved(path: str, scenario: str, results_dir: str, profile: str | None) -> str:
    parts = list(PurePosixPath(path).parts)
    if parts and parts[0] == DEFAULT_RESULTS:
        parts[0:1] = list(PurePosixPath(results_dir).parts)
    out = []
    for part in parts:
        stem, dot, suffix = part.partition(".")
        if stem == DEFAULT_SCENARIO:
            part = scenario + dot + suffix
        out.append(part)
    moved = str(PurePosixPath(*out))
    if profile and "/dynamics/" in f"/{moved}":
        moved = str(PurePosixPath(moved).with_name(f"{profile}.png"))
    return moved


def scenario_parameters(notebook, scenario: str, results_dir: str = DEFAULT_RESULTS) -> dict:
    """The papermill parameters of ``scenario``'s report from ``results_dir`` (module
    docstring); raises :class:`ReportInputError` naming a missing required file."""
    defaults = notebook_defaults(notebook)
    optional = OPTIONAL_REPORT_INPUTS[Path(notebook).name]
    summary = _moved(defaults["summary"], scenario, results_dir, None)
    if not Path(summary).is_file():
        raise ReportInputError(
            f"{summary}: no summary of scenario {scenario!r} in {results_dir}/ (run "
            f"`snakemake {summary}` first, or give the results folder with --results-dir)"
        )
    card = json.loads(Path(summary).read_text()).get("decision") or {}
    profile = (card.get("requirement") or {}).get("profile")
    params = {"scenario": scenario}
    missing = []
    for name, default in defaults.items():
        if name == "scenario":
            continue
        path = _moved(default, scenario, results_dir, profile)
        if Path(path).is_file():
            params[name] = path
        elif name in optional:
            params[name] = ""  # its stage was skipped for this data set
        else:
            missing.append(path)
    if missing:
        raise ReportInputError(
            f"scenario {scenario!r}: missing result(s) {', '.join(missing)} (run the workflow "
            "for it first)"
        )
    return params


def render_scenario(
    scenario: str,
    results_dir: str = DEFAULT_RESULTS,
    out_dir: str | None = None,
    workflow_dir: str = "workflow",
    kernel: str = "python3",
) -> Path:
    """Render ``scenario``'s report by hand into ``out_dir`` (default
    ``<results_dir>/reports/by_hand``); returns the HTML path."""
    notebook = Path(workflow_dir) / "notebooks" / "scenario.ipynb"
    template = Path(workflow_dir) / "notebooks" / "report.html.j2"
    for path in (notebook, template):
        if not path.is_file():
            raise ReportInputError(f"{path}: not found (give the workflow folder: --workflow-dir)")
    params = scenario_parameters(notebook, scenario, results_dir)
    out = Path(out_dir or Path(results_dir) / "reports" / "by_hand")
    out.mkdir(parents=True, exist_ok=True)
    html = out / f"scenario_{scenario}.html"
    render_report(notebook, out / f"scenario_{scenario}.ipynb", html, params, kernel, template)
    return html
