"""Stage 4: staged identification of the semi-empirical model (paper Sec. 2.2).

Resistance sub-model from the high-frequency resistance, open-circuit sub-model from the
j = 0 points (OLS), closed-circuit sub-model by nonlinear least squares on the
degradation-compensated curves, then uncertainty, cross-validation and figures.

Modules: :mod:`~.stages` (the three stages), :mod:`~.varpro` (variable projection of the
closed-circuit stage), :mod:`~.uncertainty`, :mod:`~.validation` (predictions, CV,
residuals), :mod:`~.box` (decision-box check), :mod:`~.bench_comparison` (model against
the virtual bench; imported from its module, so the fit does not load the bench),
:mod:`~.figures`, :mod:`~.result` (result types) and
:mod:`~.pipeline` (:func:`identify`, the whole stage).
"""

from typing import TYPE_CHECKING

from dmfcflow._lazy import lazy_package

if TYPE_CHECKING:
    from dmfcflow.identification.box import box_check
    from dmfcflow.identification.figures import plot_parity, plot_runs, plot_validation
    from dmfcflow.identification.pipeline import fit_summary, identify
    from dmfcflow.identification.result import (
        UNITS,
        ConvergenceError,
        FitResult,
        IdentificationError,
        IdentificationResult,
        StageResult,
        coefficient_table,
    )
    from dmfcflow.identification.stages import fit_open_circuit, fit_resistance, fit_staged
    from dmfcflow.identification.validation import cross_validate, per_run_rmse, predict, rmse
    from dmfcflow.identification.varpro import (
        LINEAR_NAMES,
        NONLINEAR_BOUNDS,
        NONLINEAR_NAMES,
        from_k,
        to_k,
    )

__getattr__, __dir__, __all__ = lazy_package(__name__, __file__)
