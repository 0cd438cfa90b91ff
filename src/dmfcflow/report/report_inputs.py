"""The report notebooks' optional parameters, without the renderer's imports.

The Snakefile reads :data:`OPTIONAL_REPORT_INPUTS` when it parses (common.smk
``papermill_parameters``); :mod:`dmfcflow.report.render` imports papermill and nbconvert
(about 1.5 s), so the table lives here, where the parse pays nothing for it.
"""

from __future__ import annotations

#: Report-notebook parameters whose input is absent when its stage is skipped: passed as
#: "" (never left at the notebook's default path, which may hold old results). Used by
#: the report rules (common.smk papermill_parameters) and `dmfcflow report`.
OPTIONAL_REPORT_INPUTS: dict[str, tuple[str, ...]] = {
    "scenario.ipynb": (
        "efficiency_figure",
        "mechanism",
        "mechanism_figure",
        "profiles_figure",
    ),
    "campaign.ipynb": (
        "degradation_fit",
        "degradation_figure",
        "validation_figure",
        "response_table",
        "anova",
        "design",
        "main_effects_figure",
        "step_response",
        "step_response_figure",
    ),
}
