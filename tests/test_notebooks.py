"""Every file a report notebook reads is a declared input of its rule (fast tier).

The notebooks' code is parsed (not run): every path they open must come from a
parameter of the ``parameters`` cell, never from a literal or a path built in the
notebook; the path parameters must be exactly the rule's named inputs (besides the
notebook itself), with defaults equal to the rule's paths for ``paper_baseline``; and the
rule must pass them all to papermill. The rules are read with Snakemake's API in this
process (no subprocess, no DAG), from a temporary copy of the repository.
"""

from __future__ import annotations

import ast
from pathlib import Path
from types import SimpleNamespace

import nbformat
import pytest

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOKS = {
    "scenario.ipynb": "render_scenario_report",
    "campaign.ipynb": "render_campaign_report",
}
FILE_SUFFIXES = (".csv", ".json", ".png", ".yaml", ".yml", ".ipynb", ".html", ".txt")
# Calls that open a file (the notebooks' helpers `load`/`show` and the libraries).
READERS = {"load", "show", "read_csv", "read_json", "read_text", "open", "Image", "Path"}


def _code_cells(path: Path):
    nb = nbformat.read(path, as_version=4)
    return [c for c in nb.cells if c.cell_type == "code"]


def notebook_parameters(path: Path) -> dict[str, str]:
    """Name -> default of the notebook's ``parameters`` cell (literal assignments)."""
    cells = [c for c in _code_cells(path) if "parameters" in c.metadata.get("tags", [])]
    assert len(cells) == 1, f"{path.name}: expected one cell tagged 'parameters'"
    out = {}
    for node in ast.parse(cells[0].source).body:
        assert isinstance(node, ast.Assign) and isinstance(node.value, ast.Constant), (
            f"{path.name}: the parameters cell holds only NAME = literal lines"
        )
        out[node.targets[0].id] = node.value.value
    return out


def _looks_like_path(text: str) -> bool:
    """A file name or a relative path (no spaces: 'A/cm2' in a label is not a path)."""
    return " " not in text and ("/" in text or text.lower().endswith(FILE_SUFFIXES))


def _called(node: ast.Call) -> str:
    func = node.func
    return func.attr if isinstance(func, ast.Attribute) else getattr(func, "id", "")


def _unwrap(node: ast.expr) -> str:
    """``x``, ``str(x)`` and ``Path(x)`` -> "x"; anything else as source text."""
    while isinstance(node, ast.Call) and _called(node) in ("str", "Path") and node.args:
        node = node.args[0]
    return node.id if isinstance(node, ast.Name) else ast.unparse(node)


def _opened_names(tree: ast.AST) -> list[str]:
    """What is passed as the file of a reading call (first argument or filename=)."""
    names = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Call) and _called(node) in READERS:
            names += [_unwrap(node.args[0])] if node.args else []
            names += [_unwrap(k.value) for k in node.keywords if k.arg == "filename"]
    return names


@pytest.fixture(scope="module")
def rules(tmp_path_factory):
    """The workflow's rules, parsed in this process with the shipped config."""
    from conftest import copy_repo
    from snakemake.api import SnakemakeApi
    from snakemake.settings.types import ResourceSettings

    repo = copy_repo(tmp_path_factory.mktemp("rules"))
    with SnakemakeApi() as api:
        workflow = api.workflow(
            resource_settings=ResourceSettings(), snakefile=repo / "Snakefile", workdir=repo
        )
        found = {name: workflow._workflow.get_rule(name) for name in NOTEBOOKS.values()}
        yield found | {"_repo": repo}


@pytest.mark.parametrize("notebook", sorted(NOTEBOOKS))
def test_notebook_opens_only_its_parameters(notebook):
    path = ROOT / "workflow/notebooks" / notebook
    params = notebook_parameters(path)
    path_params = {k for k, v in params.items() if _looks_like_path(str(v))}
    helper_args = set()
    used = []
    for cell in _code_cells(path):
        if "parameters" in cell.metadata.get("tags", []):
            continue
        tree = ast.parse(cell.source)
        literals = [
            n.value
            for n in ast.walk(tree)
            if isinstance(n, ast.Constant)
            and isinstance(n.value, str)
            and _looks_like_path(n.value)
        ]
        assert not literals, f"{notebook}: path literal(s) outside the parameters: {literals}"
        for fn in (n for n in ast.walk(tree) if isinstance(n, ast.FunctionDef)):
            helper_args |= {a.arg for a in fn.args.args}
        used += _opened_names(tree)
    unknown = sorted(set(used) - path_params - helper_args)
    assert not unknown, f"{notebook} opens something that is not a path parameter: {unknown}"
    unread = sorted(path_params - set(used))
    assert not unread, f"{notebook}: path parameters never read: {unread}"


@pytest.mark.parametrize("notebook", sorted(NOTEBOOKS))
def test_notebook_reads_exactly_its_rules_inputs(notebook, rules):
    rule = rules[NOTEBOOKS[notebook]]
    inputs = dict(rule.input.items())
    # the workflow's own files, relative to the working directory (common.smk
    # project_path: a copied project reruns nothing)
    assert inputs.pop("notebook") == f"workflow/notebooks/{notebook}"
    # the package files the job runs are its code, not parameters: the version of the
    # render script's and the notebook's own imports is the job's `code` parameter
    # (report_code, common.smk)
    from dmfcflow.sources import code_versions

    assert "code" not in inputs
    code = dict(rule.params.items())["code"]
    assert code == code_versions(
        ROOT / "workflow/scripts/render_report.py", ROOT / "workflow/notebooks" / notebook
    )
    assert {"report", "dmfcflow"} <= set(code)
    # the HTML template of nbconvert (read by nbconvert, not by the notebook)
    assert inputs.pop("template") == "workflow/notebooks/report.html.j2"
    params = notebook_parameters(ROOT / "workflow/notebooks" / notebook)
    path_params = {k: v for k, v in params.items() if _looks_like_path(str(v))}
    assert set(path_params) == set(inputs), (
        f"{notebook}: parameters and rule {rule.name}'s inputs differ: "
        f"only in the notebook {sorted(set(path_params) - set(inputs))}, "
        f"only in the rule {sorted(set(inputs) - set(path_params))}"
    )
    for name, pattern in inputs.items():
        if callable(pattern):  # an input function of the scenario (its own load profile)
            pattern = pattern(SimpleNamespace(scenario="paper_baseline"))
        assert isinstance(pattern, str), f"{rule.name}: input {name} must be one file"
        assert path_params[name] == pattern.format(scenario="paper_baseline"), name
    # every named input is passed by name (papermill_parameters, common.smk)
    assert rule.params.parameters.__name__ == "papermill_parameters"


@pytest.mark.parametrize("notebook", sorted(NOTEBOOKS))
def test_contents_link_every_section(notebook):
    """The table of contents links each "## " heading once, in order, by the anchor id
    nbconvert gives it (the browser test checks the links resolve in the HTML)."""
    import re

    from dmfcflow.report.tables import html_anchor

    nb = nbformat.read(ROOT / "workflow/notebooks" / notebook, as_version=4)
    markdown = [c.source for c in nb.cells if c.cell_type == "markdown"]
    headings = [m for src in markdown for m in re.findall(r"^## (.+)$", src, re.M)]
    tocs = [src for src in markdown if src.startswith("**Contents**")]
    assert len(tocs) == 1, f"{notebook}: one table of contents"
    links = re.findall(r"\[([^\]]+)\]\(#([^)]+)\)", tocs[0])
    assert [text for text, _ in links] == headings
    assert [anchor for _, anchor in links] == [html_anchor(h) for h in headings]
    first_code = next(i for i, c in enumerate(nb.cells) if c.cell_type == "code")
    assert nb.cells.index(next(c for c in nb.cells if c.source in tocs)) < first_code
    # a scenario report opens with its decision card, the campaign with its summary
    first = {"scenario.ipynb": "Decision", "campaign.ipynb": "Summary"}[notebook]
    assert headings[0] == first, f"{notebook} opens with its {first.lower()}"


@pytest.mark.slow  # two notebook kernels and nbconvert
def test_render_report_runs_papermill_and_nbconvert_in_one_job(tmp_path):
    """dmfcflow.report.render: the parameters reach the notebook by name, the HTML hides
    the code (nbconvert --no-input), uses the self-contained template and is the same
    bytes on a second run."""
    import nbformat

    from dmfcflow.report.render import render_report

    nb = nbformat.v4.new_notebook()
    params = nbformat.v4.new_code_cell('label = "default"\nempty = "x"')
    params.metadata["tags"] = ["parameters"]
    nb.cells = [
        params,
        nbformat.v4.new_code_cell('print(f"label={label} empty={empty!r}")'),
        nbformat.v4.new_code_cell(
            "import pandas as pd\nfrom dmfcflow.report.tables import table\n"
            'table(pd.DataFrame({"V_V": [0.3, 0.25]}))'
        ),
    ]
    nb.metadata["kernelspec"] = {
        "name": "python3",
        "display_name": "Python 3",
        "language": "python",
    }
    source = tmp_path / "n.ipynb"
    nbformat.write(nb, source)
    out_nb, out_html = tmp_path / "out.ipynb", tmp_path / "out.html"
    args = ({"label": "given", "empty": ""}, "python3", ROOT / "workflow/notebooks/report.html.j2")
    render_report(source, out_nb, out_html, *args, cwd=tmp_path)
    html = out_html.read_text()
    # the same inputs, the same bytes (no random table or cell ids)
    render_report(source, tmp_path / "again.ipynb", tmp_path / "again.html", *args, cwd=tmp_path)
    assert (tmp_path / "again.html").read_text() == html
    assert "<table" in html
    assert "label=given empty=&#39;&#39;" in html or "label=given empty=''" in html
    assert "print(f" not in html  # inputs hidden
    assert "require.js" not in html and "mathjax" not in html.lower()
    assert not Path(str(out_html) + ".tmp").exists()
    executed = nbformat.read(out_nb, as_version=4)
    assert any("injected-parameters" in c.metadata.get("tags", []) for c in executed.cells)
