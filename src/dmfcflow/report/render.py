"""Execute a report notebook with papermill and write its HTML with nbconvert, in one
process (rules ``render_scenario_report`` and ``render_campaign_report``).

One interpreter instead of the two command-line tools saves their start-up and imports
(about 0.8 s a report). The kernel papermill starts finds this package through
``PYTHONPATH`` (:func:`kernel_environment`): the conda environment of the rules does not
install it, and Snakemake clears ``PYTHONPATH`` under ``--sdm conda``.
"""

from __future__ import annotations

import os
from pathlib import Path

import nbformat
import papermill
from nbconvert import HTMLExporter

import dmfcflow

#: Folder holding the ``dmfcflow`` package this process imported (the kernel's path).
PACKAGE_PARENT = str(Path(dmfcflow.__file__).resolve().parents[1])


def kernel_environment(environ=None) -> dict[str, str]:
    """``environ`` (default: this process's) with :data:`PACKAGE_PARENT` first on
    ``PYTHONPATH``, so that the kernel imports the same dmfcflow as this process."""
    env = dict(os.environ if environ is None else environ)
    rest = [p for p in env.get("PYTHONPATH", "").split(os.pathsep) if p and p != PACKAGE_PARENT]
    env["PYTHONPATH"] = os.pathsep.join([PACKAGE_PARENT, *rest])
    return env


def render_report(
    notebook,
    output_notebook,
    output_html,
    parameters: dict,
    kernel: str,
    template,
    cwd=".",
) -> None:
    """Run ``notebook`` with ``parameters`` on ``kernel`` into ``output_notebook``, then
    write its HTML (inputs hidden, nbconvert ``--no-input``) with ``template``.

    Table ids (:func:`dmfcflow.report.tables.table`) and cell ids are fixed, so the same
    inputs give the same HTML bytes. A failing cell raises papermill's
    ``PapermillExecutionError``; the executed notebook, with the traceback, is still
    written (papermill's behaviour), the HTML is not.
    """

    os.environ.update(kernel_environment())
    executed = papermill.execute_notebook(
        str(notebook),
        str(output_notebook),
        parameters=parameters,
        kernel_name=kernel,
        cwd=str(cwd),
        progress_bar=False,
    )
    # papermill gives its injected cell a random id; a fixed one keeps the HTML the same
    for cell in executed.cells:
        if "injected-parameters" in cell.metadata.get("tags", []):
            cell.id = "injected-parameters"
    nbformat.write(executed, str(output_notebook))
    exporter = HTMLExporter(template_file=str(Path(template).resolve()))
    # what nbconvert's --no-input sets
    exporter.exclude_input = True
    exporter.exclude_input_prompt = True
    exporter.exclude_output_prompt = True
    body, _ = exporter.from_notebook_node(executed)
    tmp = Path(str(output_html) + ".tmp")
    tmp.write_text(body, encoding="utf-8")
    tmp.replace(output_html)
