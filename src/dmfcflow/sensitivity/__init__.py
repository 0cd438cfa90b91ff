"""Stage 5: main-effects sensitivity of the output voltage (paper Sec. 2.2, Fig. 2).

Two views: the design-data main effects with an ANOVA (Minitab style,
:mod:`~.design_effects`), and one-factor sweeps and local derivatives of the identified
model (:mod:`~.model_sweeps`); :mod:`~.paper` sets both beside the paper's findings,
:mod:`~.figures` draws them and :mod:`~.common` holds what the views share.
"""

from typing import TYPE_CHECKING

from dmfcflow._lazy import lazy_package

if TYPE_CHECKING:
    from dmfcflow.sensitivity.common import FACTOR_LABELS, FACTOR_UNITS, SensitivityError
    from dmfcflow.sensitivity.design_effects import (
        MISSING_TREATMENTS,
        MainEffectsStudy,
        anova_main_effects,
        apply_missing_treatment,
        design_runs,
        interpolate_responses,
        least_squares_means,
        main_effects,
        main_effects_study,
        response_table,
    )
    from dmfcflow.sensitivity.figures import plot_main_effects, plot_model_sweeps
    from dmfcflow.sensitivity.model_sweeps import (
        local_derivatives,
        one_factor_sweeps,
        sweep_summary,
    )
    from dmfcflow.sensitivity.paper import (
        PAPER_CITATION,
        PAPER_DIRECTIONS,
        PAPER_WEAKEST,
        paper_comparison,
    )

__getattr__, __dir__, __all__ = lazy_package(__name__, __file__)
