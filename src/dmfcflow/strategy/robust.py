"""Robust strategies: hold the band for a quantile of the model ensemble plus the mismatch.

The uncertainty of the identified model is a bootstrap ensemble of coefficient sets
(:mod:`dmfcflow.identification.bootstrap`) and the model-plant mismatch measured on the
validation runs (V). At an operating point x and current density j the *prediction
band* is

    V_lo = V_nom + Q_{(1-q)/2}(V_i - V_fit) - delta
    V_hi = V_nom + Q_{(1+q)/2}(V_i - V_fit) + delta

with V_nom the active model, V_i the ensemble members, V_fit the fitted set they were
refitted around, q = ``robustness.confidence`` and delta the mismatch quantile. The
robust voltage function returns, per point, the band edge farther from V_set, so
``|V_robust - V_set| <= a V_set`` holds exactly when the whole band lies in the +-a band.
It has the ``voltage_fn(X, j)`` form of :mod:`dmfcflow.strategy.problems`, so the
regular and adaptive problems and the GA/PSO solvers are used unchanged. The nominal
model, the fitted set and all members are evaluated in one broadcast call (coefficients
of shape (N + 2, 1, 1)) for any number of operating points, and both quantiles come from
one sort along the members, with numpy's interpolation: the numbers are those of separate
model calls and ``np.quantile``, for each point alone or many at once.
"""

from __future__ import annotations

import dataclasses
import functools
from dataclasses import dataclass

import numpy as np

from dmfcflow.model.parameters import ModelParameters
from dmfcflow.model.semi_empirical import voltage_grid
from dmfcflow.strategy.problems import VoltageFn, relative_deviation
from dmfcflow.strategy.types import Section, Strategy


@dataclass(frozen=True)
class StackedParameters:
    """N coefficient sets as one broadcastable set: ``k[i]`` and ``V_th_V`` of shape (N, 1, 1)."""

    k: np.ndarray
    V_th_V: np.ndarray

    @classmethod
    def of(cls, members: list[ModelParameters]) -> StackedParameters:
        k = np.array([m.k for m in members], dtype=float).T[:, :, None, None]
        V_th = np.array([m.V_th_V for m in members], dtype=float)[:, None, None]
        return cls(k, V_th)


def ensemble_voltage(X, j_A_cm2, members: list[ModelParameters]) -> np.ndarray:
    """Voltages (V) of every member at X (n, 4) and j (m,): shape (N, n, m), one call."""
    X = np.atleast_2d(np.asarray(X, dtype=float))
    return voltage_grid(X[None, :, :], j_A_cm2, StackedParameters.of(members))


@functools.lru_cache(maxsize=64)
def _lerp_plan(n: int, q: float) -> tuple[int, float | None]:
    """Index i and weight g of quantile q among n sorted values (numpy's linear method:
    virtual index ``(n - 1) q``); g None at the top (the largest value)."""
    virtual = (n - 1) * np.array([q], dtype=float)
    if virtual[0] >= n - 1:
        return n - 1, None
    previous = np.floor(virtual)
    return int(previous[0]), float((virtual - previous)[0])


def _sorted_quantile(a: np.ndarray, q: float) -> np.ndarray:
    """Quantile q along axis 0 of ``a`` sorted along axis 0, as ``np.quantile`` computes it
    (``_lerp``: ``a + (b - a) g``, or ``b - (b - a)(1 - g)`` for ``g >= 0.5``)."""
    i, g = _lerp_plan(a.shape[0], float(q))
    if g is None:
        return a[i]
    lo, hi = a[i], a[i + 1]
    diff = hi - lo
    return hi - diff * (1.0 - g) if g >= 0.5 else lo + diff * g


@dataclass(frozen=True)
class Uncertainty:
    """The ensemble (around ``fitted``), the mismatch ``mismatch_V`` (V) and the level q."""

    fitted: ModelParameters
    members: tuple[ModelParameters, ...]
    mismatch_V: float
    confidence: float

    def _stack(self, nominal: ModelParameters | None) -> StackedParameters:
        """``[nominal,] fitted, *members`` as one stacked set (cached per nominal set)."""
        cache = self.__dict__.setdefault("_stacks", {})
        key = id(nominal)
        if key not in cache:
            head = [] if nominal is None else [nominal]
            cache[key] = (nominal, StackedParameters.of([*head, self.fitted, *self.members]))
        return cache[key][1]

    def band(self, X, j_A_cm2, nominal: VoltageFn) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(V_nom, V_lo, V_hi), each (n, m), of the prediction band at X (n, 4), j (m,).

        One model call for the nominal model (when it is :func:`model_voltage_fn`'s, which
        carries its ``parameters``), the fitted set and every member at all points at once.
        """
        X = np.atleast_2d(np.asarray(X, dtype=float))
        j = np.asarray(j_A_cm2, dtype=float)
        p_nominal = getattr(nominal, "parameters", None)
        if not isinstance(p_nominal, ModelParameters):
            p_nominal = None
        V = voltage_grid(X[None, :, :], j, self._stack(p_nominal))
        if p_nominal is None:
            V_nom = np.asarray(nominal(X, j), dtype=float)
        else:
            V_nom, V = V[0], V[1:]
        spread = np.sort(V[1:] - V[0], axis=0)
        q = self.confidence
        with np.errstate(invalid="ignore"):
            lo = _sorted_quantile(spread, (1.0 - q) / 2.0)
            hi = _sorted_quantile(spread, (1.0 + q) / 2.0)
        # a member past its limiting current makes the band undefined there (NaN and
        # +inf sort last, -inf first)
        undefined = ~(np.isfinite(spread[0]) & np.isfinite(spread[-1]))
        lo = np.where(undefined, np.nan, lo)
        hi = np.where(undefined, np.nan, hi)
        return V_nom, V_nom + lo - self.mismatch_V, V_nom + hi + self.mismatch_V


def robust_voltage_fn(nominal: VoltageFn, unc: Uncertainty, V_set_V: float) -> VoltageFn:
    """The band edge farther from V_set (V): in band exactly when the whole band is."""

    def voltage_fn(X, j_A_cm2):
        _, lo, hi = unc.band(X, j_A_cm2, nominal)
        return np.where(np.abs(hi - V_set_V) >= np.abs(lo - V_set_V), hi, lo)

    voltage_fn.__name__ = f"robust[q={unc.confidence:g}]"
    # the nominal model, the fitted set and every member per point (grid blocks)
    voltage_fn.coefficient_sets = len(unc.members) + 2
    return voltage_fn


def envelope_deviation(strategy: Strategy, nominal: VoltageFn, unc: Uncertainty, j_grid):
    """Deviation range (%) of the prediction band over the strategy's sections."""
    from dmfcflow.strategy.regular import schedule_deviation

    fn = robust_voltage_fn(nominal, unc, strategy.scenario.V_set_V)
    return schedule_deviation(strategy.sections, strategy.scenario, fn, j_grid)


def finish(
    strategy: Strategy,
    kind: str,
    nominal: VoltageFn,
    unc: Uncertainty | None,
    robust: bool,
) -> Strategy:
    """The solved strategy as kind ``kind``: nominal deviation, band deviation, status.

    ``deviation_pct`` is always the nominal model's. With an uncertainty ``unc``,
    ``within_band`` means the whole prediction band is in the band; a robust solve that
    cannot cover the range becomes ``infeasible_at_confidence``. Without (a manual
    ``margin_pct`` scenario), the nominal model decides.
    """
    from dmfcflow.strategy.regular import schedule_deviation

    j = strategy.scenario.j_grid(strategy.j_grid_points or 2)
    nominal_dev = schedule_deviation(strategy.sections, strategy.scenario, nominal, j)
    extra: dict = {"nominal_model": not robust}
    fields: dict = {
        "kind": kind,
        "deviation_pct": nominal_dev,
        "sections": tuple(_nominal_ends(s, nominal) for s in strategy.sections),
    }
    if unc is None:
        fields["within_band"] = strategy.status == "ok" and nominal_dev.max_abs <= (
            strategy.scenario.band_pct
        )
        extra.update(mode="margin_pct")
    else:
        env = envelope_deviation(strategy, nominal, unc, j)
        in_band = bool(np.isfinite(env.max_abs) and env.max_abs <= strategy.scenario.band_pct)
        extra.update(
            mode="ensemble",
            band_deviation_pct=env.to_json(),
            mismatch_V=unc.mismatch_V,
            n_ensemble=len(unc.members),
        )
        fields["within_band"] = strategy.status == "ok" and in_band
        fields["confidence"] = unc.confidence
        at = strategy.infeasible_at_j_A_cm2
        if robust and strategy.status == "infeasible" and at is not None:
            # the band fails at a current density (not, e.g., an unsupported objective)
            fields["status"] = "infeasible_at_confidence"
            best = strategy.search.get("best_deviation_at_infeasible_pct")
            fields["message"] = (
                f"the +-{strategy.scenario.band_pct:g} % band cannot be held at confidence "
                f"{unc.confidence:g} (ensemble quantile + {1e3 * unc.mismatch_V:.1f} mV "
                f"mismatch) beyond j = {at:.6g} A/cm2"
                + (f"; best achievable band deviation there {best:.2f} %" if best else "")
            )
        elif not robust:
            fields["message"] = (
                f"{strategy.message}; nominal model only: the prediction band at "
                f"confidence {unc.confidence:g} reaches {env.max_abs:.2f} %"
            )
    return dataclasses.replace(strategy, robust_details=extra, **fields)


def _nominal_ends(section: Section, nominal: VoltageFn) -> Section:
    """The section with the nominal model's voltages (V) at its bounds."""
    V = np.asarray(
        nominal(section.point.vector()[None, :], [section.j_start_A_cm2, section.j_end_A_cm2])
    )[0]
    return dataclasses.replace(section, V_start_V=float(V[0]), V_end_V=float(V[1]))


def band_rows(strategy: Strategy, nominal: VoltageFn, unc: Uncertainty, j_grid) -> list[dict]:
    """Prediction band along a strategy's curve: one row per section grid point."""
    rows = []
    V_set = strategy.scenario.V_set_V
    for section, x, j in strategy.pieces(j_grid):
        if j.size == 0:
            continue
        V_nom, lo, hi = (a[0] for a in unc.band(x[None, :], j, nominal))
        for jj, v, a, b in zip(j, V_nom, lo, hi, strict=True):
            rows.append(
                {
                    "strategy": strategy.kind,
                    "algorithm": strategy.algorithm,
                    "section": section,
                    "j_A_cm2": float(jj),
                    "V_nominal_V": float(v),
                    "V_low_V": float(a),
                    "V_high_V": float(b),
                    "deviation_low_pct": float(relative_deviation(a, V_set) * 100.0),
                    "deviation_high_pct": float(relative_deviation(b, V_set) * 100.0),
                }
            )
    return rows


def job_uncertainty(inputs: dict, confidence: float) -> Uncertainty | None:
    """The :class:`Uncertainty` of a job's named inputs ``ensemble`` and ``mismatch``
    (declared where the strategies are robust, workflow/rules/common.smk); None without
    them (nominal coefficients or a manual ``margin_pct``)."""
    if "ensemble" not in inputs:
        return None
    return load_uncertainty(inputs["ensemble"], inputs["mismatch"], confidence)


def load_uncertainty(ensemble_path, mismatch_path, confidence: float) -> Uncertainty:
    """The :class:`Uncertainty` of an ``ensemble.csv`` and a ``mismatch.json`` (fit stage)."""
    import json

    from dmfcflow.identification.bootstrap import read_ensemble

    fitted, members = read_ensemble(ensemble_path)
    mismatch = json.loads(open(mismatch_path).read())
    return Uncertainty(fitted, tuple(members), float(mismatch["quantile_abs_V"]), confidence)
