"""Virtual DMFC test bench: physics-based steady state, dynamics and campaign generator.

The bench stands in for the paper's laboratory rig (its raw data are not public) and for
its 3-D CFD model. Public interface::

    from dmfcflow.bench import load_bench_parameters, simulate, polarization_curve
    load_bench_parameters("bench_v1")  # the first bench, kept for comparison

See :mod:`dmfcflow.bench.cell` (through-plane model, with equations and references),
:mod:`dmfcflow.bench.channel` (along-channel solve), :mod:`dmfcflow.bench.dynamics`,
:mod:`dmfcflow.bench.calibration` and :mod:`dmfcflow.bench.campaign`.
"""

from typing import TYPE_CHECKING

from dmfcflow._lazy import lazy_package

if TYPE_CHECKING:
    from dmfcflow.bench.channel import (
        BenchInputError,
        BenchSolution,
        SteadyState,
        limiting_current_density,
        polarization_curve,
        segment_positions,
        simulate,
        solve,
    )
    from dmfcflow.bench.parameters import (
        BenchParameterError,
        BenchParameters,
        available_parameter_sets,
        bench_parameter_file,
        load_bench_parameters,
    )

__getattr__, __dir__, __all__ = lazy_package(__name__, __file__)
