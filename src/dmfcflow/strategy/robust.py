"""Robust strategies: hold the requirement band for the model's uncertainty band.

The band at an operating point x and current density j (docs/uncertainty.md) is

    V_lo = V_nom - h(x, j),   V_hi = V_nom + h(x, j)

around the nominal model V_nom, with a half-width h of one of two kinds
(``robustness.mode``, :mod:`dmfcflow.identification.band_modes`):

* ``calibrated``: ``h = q_hat sqrt(sigma0^2 + kappa^2 spread(x, j)^2)``, where
  ``spread`` is the RMS deviation of the leave-operating-points-out fold models from the
  fitted set they were refitted around, and ``q_hat``, ``sigma0``, ``kappa`` come from
  the scenario's out-of-sample residuals (:mod:`dmfcflow.identification.band`);
* ``margin``: ``h = margin_V``, a stated margin.

The robust voltage function returns, per point, the band edge farther from V_set, so
``|V_robust - V_set| <= a V_set`` holds exactly when the whole band lies in the +-a band.
It has the ``voltage_fn(X, j)`` form of :mod:`dmfcflow.strategy.problems`, so the
regular and adaptive problems and the GA/PSO solvers are used unchanged. The nominal
model (when it is the fitted set, shared), the fitted set and the members are evaluated
in one broadcast call (coefficients of shape (N, 1, 1)) for any number of points.
"""

from __future__ import annotations

import dataclasses
import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from dmfcflow.errors import DmfcflowError
from dmfcflow.identification.band import read_ensemble
from dmfcflow.model.parameters import ModelParameters
from dmfcflow.model.semi_empirical import voltage_grid
from dmfcflow.strategy.io import load_coefficients
from dmfcflow.strategy.problems import VoltageFn, relative_deviation
from dmfcflow.strategy.regular import schedule_deviation
from dmfcflow.strategy.types import Section, Strategy

BAND_MODES = ("calibrated", "margin")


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


@dataclass(frozen=True)
class Uncertainty:
    """The uncertainty band around a nominal model (see the module docstring).

    ``mode`` calibrated: ``fitted`` and its fold ``members``, the conformal quantile
    ``q_hat`` and the scale ``sigma0_V`` (V), ``kappa`` at level ``confidence``;
    ``mode`` margin: the half-width ``margin_V`` (V). ``nominal`` is the default centre
    of :meth:`band` (the fitted set when None); ``facts`` what the strategy JSONs record
    of the band (identification verdict, fallback reason, label).
    Build with :meth:`calibrated` or :meth:`margin`.
    """

    mode: str
    confidence: float | None = None
    fitted: ModelParameters | None = None
    members: tuple[ModelParameters, ...] = ()
    q_hat: float = float("nan")
    sigma0_V: float = 0.0
    kappa: float = 0.0
    margin_V: float = 0.0
    nominal: ModelParameters | None = None
    facts: dict = field(default_factory=dict, compare=False)

    def __post_init__(self):
        if self.mode not in BAND_MODES:
            raise DmfcflowError(
                f"uncertainty band: mode must be one of {BAND_MODES}, got {self.mode!r}"
            )
        if self.mode == "calibrated":
            if self.fitted is None or not self.members:
                raise DmfcflowError("a calibrated band needs the fitted set and its fold members")
            if not (np.isfinite(self.q_hat) and self.q_hat > 0):
                raise DmfcflowError(f"a calibrated band needs q_hat > 0, got {self.q_hat}")
        elif not (np.isfinite(self.margin_V) and self.margin_V >= 0):
            raise DmfcflowError(f"a margin band needs margin_V >= 0, got {self.margin_V}")

    @classmethod
    def calibrated(
        cls, fitted, members, *, q_hat, sigma0_V, kappa, confidence, **facts
    ) -> Uncertainty:
        """A calibrated band (``sigma0_V`` in V)."""
        return cls(
            "calibrated",
            float(confidence),
            fitted,
            tuple(members),
            float(q_hat),
            float(sigma0_V),
            float(kappa),
            facts=facts,
        )

    @classmethod
    def margin(cls, margin_V, *, nominal=None, confidence=None, **facts) -> Uncertainty:
        """A stated margin of ``margin_V`` (V) around ``nominal``."""
        return cls(
            "margin",
            None if confidence is None else float(confidence),
            margin_V=float(margin_V),
            nominal=nominal,
            facts=facts,
        )

    @property
    def coefficient_sets(self) -> int:
        """Coefficient sets a band evaluation adds to the nominal model's."""
        return 1 + len(self.members) if self.mode == "calibrated" else 0

    def _stack(self, head: ModelParameters | None) -> StackedParameters:
        """``[head,] fitted, *members`` as one stacked set (cached per head set)."""
        cache = self.__dict__.setdefault("_stacks", {})
        key = id(head)
        if key not in cache:
            first = [] if head is None else [head]
            cache[key] = (head, StackedParameters.of([*first, self.fitted, *self.members]))
        return cache[key][1]

    def _scale_of(self, V_sets: np.ndarray) -> np.ndarray:
        """Half-width (V) of the calibrated band from the fitted set's and the members'
        voltages ``V_sets`` (1 + N, n, m): NaN where any of them is undefined."""
        dev = V_sets[1:] - V_sets[0]
        with np.errstate(invalid="ignore"):
            spread2 = np.mean(dev * dev, axis=0)
            half = self.q_hat * np.sqrt(self.sigma0_V**2 + self.kappa**2 * spread2)
        return np.where(np.isfinite(V_sets).all(axis=0), half, np.nan)

    def centre_and_half_width(self, X, j_A_cm2, nominal=None) -> tuple[np.ndarray, np.ndarray]:
        """(V_nom, h), each (n, m) in V, at X (n, 4) and j (m,).

        ``nominal`` is a voltage function (one call shared with the members when it is
        :func:`~dmfcflow.strategy.problems.model_voltage_fn`'s, which carries its
        ``parameters``), a parameter set, or None (the band's own centre).
        """
        X = np.atleast_2d(np.asarray(X, dtype=float))
        j = np.asarray(j_A_cm2, dtype=float)
        if nominal is None:
            nominal = self.nominal if self.nominal is not None else self.fitted
        p_nom = (
            nominal
            if isinstance(nominal, ModelParameters)
            else getattr(nominal, "parameters", None)
        )
        if not isinstance(p_nom, ModelParameters):
            p_nom = None
        if self.mode == "margin":
            V_nom = voltage_grid(X, j, p_nom) if p_nom is not None else nominal(X, j)
            V_nom = np.asarray(V_nom, dtype=float)
            return V_nom, np.where(np.isfinite(V_nom), self.margin_V, np.nan)
        shared = p_nom is not None and p_nom == self.fitted
        head = None if (p_nom is None or shared) else p_nom
        V = voltage_grid(X[None, :, :], j, self._stack(head))
        if head is not None:
            V_nom, V = V[0], V[1:]
        elif shared:
            V_nom = V[0]
        else:
            V_nom = np.asarray(nominal(X, j), dtype=float)
        return V_nom, self._scale_of(V)

    def half_width(self, X, j_A_cm2) -> np.ndarray:
        """Half-width h (V), (n, m), of the band at X (n, 4) and j (m,)."""
        return self.centre_and_half_width(X, j_A_cm2)[1]

    def band(self, X, j_A_cm2, nominal=None) -> tuple[np.ndarray, np.ndarray]:
        """(V_lo, V_hi), each (n, m) in V, of the band at X (n, 4), j (m,), around
        ``nominal`` (a voltage function or parameter set; default the band's centre)."""
        V_nom, h = self.centre_and_half_width(X, j_A_cm2, nominal)
        return V_nom - h, V_nom + h

    def describe(self) -> str:
        """A short sentence naming the band (for messages)."""
        if self.mode == "margin":
            return f"a margin of {1e3 * self.margin_V:.1f} mV"
        return (
            f"the calibrated band at confidence {self.confidence:g} (out-of-sample residuals, "
            f"q_hat {self.q_hat:.3g}, sigma0 {1e3 * self.sigma0_V:.1f} mV)"
        )

    def details(self) -> dict:
        """What a strategy JSON records of the band (``robustness``)."""
        out = {"band_mode": self.mode, **self.facts}
        if self.mode == "margin":
            out["margin_V"] = self.margin_V
        else:
            out |= {
                "n_members": len(self.members),
                "q_hat": self.q_hat,
                "sigma0_V": self.sigma0_V,
                "kappa": self.kappa,
            }
        return out


def robust_voltage_fn(nominal: VoltageFn, unc: Uncertainty, V_set_V: float) -> VoltageFn:
    """The band edge farther from V_set (V): in band exactly when the whole band is."""

    def voltage_fn(X, j_A_cm2):
        V_nom, h = unc.centre_and_half_width(X, j_A_cm2, nominal)
        return np.where(V_nom >= V_set_V, V_nom + h, V_nom - h)

    label = f"q={unc.confidence:g}" if unc.mode == "calibrated" else f"margin={unc.margin_V:g} V"
    voltage_fn.__name__ = f"robust[{label}]"
    # the nominal model plus the band's sets per point (grid blocks)
    voltage_fn.coefficient_sets = 1 + unc.coefficient_sets
    return voltage_fn


def envelope_deviation(strategy: Strategy, nominal: VoltageFn, unc: Uncertainty, j_grid):
    """Deviation range (%) of the band over the strategy's sections."""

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
    ``within_band`` means the whole band is in the requirement band; a robust solve that
    cannot cover the range becomes ``infeasible_at_confidence``, its message naming the
    band. Without (a manual ``margin_pct`` scenario, or ``robustness.mode: none``), the
    nominal model decides.
    """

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
        extra.update(mode="margin_pct" if strategy.scenario.margin_pct > 0 else "nominal")
        return dataclasses.replace(strategy, robust_details=extra, **fields)
    env = envelope_deviation(strategy, nominal, unc, j)
    in_band = bool(np.isfinite(env.max_abs) and env.max_abs <= strategy.scenario.band_pct)
    # "ensemble": held and judged on the uncertainty band (band_mode says which)
    extra.update(mode="ensemble", band_deviation_pct=env.to_json(), **unc.details())
    fields["within_band"] = strategy.status == "ok" and in_band
    fields["confidence"] = unc.confidence
    at = strategy.infeasible_at_j_A_cm2
    if robust and strategy.status == "infeasible" and at is not None:
        # the band fails at a current density (not, e.g., an unsupported objective)
        fields["status"] = "infeasible_at_confidence"
        best = strategy.search.get("best_deviation_at_infeasible_pct")
        verdict = (
            "the data do not identify the model; "
            if unc.facts.get("identification_ok") is False
            else ""
        )
        fields["message"] = (
            f"{verdict}the +-{strategy.scenario.band_pct:g} % band cannot be held with "
            f"{unc.describe()} beyond j = {at:.6g} A/cm2"
            + (f"; best achievable band deviation there {best:.2f} %" if best else "")
        )
    elif not robust:
        fields["message"] = (
            f"{strategy.message}; nominal model only: {unc.describe()} reaches {env.max_abs:.2f} %"
        )
    elif unc.facts.get("identification_ok") is False:
        # held on the fallback, on a model the data do not pin down: say so where it is read
        fields["message"] = (
            f"the data do not identify the model: held on {unc.describe()} only; {strategy.message}"
        )
    return dataclasses.replace(strategy, robust_details=extra, **fields)


def _nominal_ends(section: Section, nominal: VoltageFn) -> Section:
    """The section with the nominal model's voltages (V) at its bounds."""
    V = np.asarray(
        nominal(section.point.vector()[None, :], [section.j_start_A_cm2, section.j_end_A_cm2])
    )[0]
    return dataclasses.replace(section, V_start_V=float(V[0]), V_end_V=float(V[1]))


def band_rows(strategy: Strategy, nominal: VoltageFn, unc: Uncertainty, j_grid) -> list[dict]:
    """The band along a strategy's curve: one row per section grid point."""
    rows = []
    V_set = strategy.scenario.V_set_V
    for section, x, j in strategy.pieces(j_grid):
        if j.size == 0:
            continue
        V_nom, h = (a[0] for a in unc.centre_and_half_width(x[None, :], j, nominal))
        for jj, v, hh in zip(j, V_nom, h, strict=True):
            a, b = v - hh, v + hh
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


def job_uncertainty(inputs: dict, confidence: float | None = None) -> Uncertainty | None:
    """The :class:`Uncertainty` of a job's named inputs ``ensemble`` (the fold members)
    and ``mismatch`` (the scenario's band document, ``results/fit/band/{scenario}.json``),
    declared where the strategies are robust (workflow/rules/common.smk
    ``uncertainty_inputs``); None without them (a manual ``margin_pct`` or
    ``robustness.mode: none``). A margin band is centred on the input ``coefficients``."""
    if "mismatch" not in inputs:
        return None
    return load_uncertainty(
        inputs.get("ensemble"), inputs["mismatch"], confidence, inputs.get("coefficients")
    )


def load_uncertainty(
    ensemble_path, band_path, confidence: float | None = None, coefficients_path=None
) -> Uncertainty | None:
    """The :class:`Uncertainty` of an ``ensemble.csv`` and a scenario band document
    (rule fit_band): :func:`uncertainty_of` with the centre at ``coefficients_path``, else
    at the document's ``centre`` (the active set it was built for)."""

    doc = json.loads(Path(band_path).read_text())
    nominal = None
    if coefficients_path is not None:
        nominal = load_coefficients(coefficients_path)
    fitted, members = None, []
    if doc.get("mode_used") == "calibrated":
        if ensemble_path is None:
            raise DmfcflowError(f"{band_path}: a calibrated band needs the ensemble.csv input")

        fitted, members = read_ensemble(ensemble_path)
    try:
        return uncertainty_of(doc, fitted, members, nominal, confidence)
    except (KeyError, TypeError) as err:
        raise DmfcflowError(f"{band_path}: not a band document (missing {err})") from None


def uncertainty_of(
    doc: dict, fitted=None, members=(), nominal=None, confidence: float | None = None
) -> Uncertainty | None:
    """The :class:`Uncertainty` of a band document (``results/fit/band/{scenario}.json``)
    and, for a calibrated band, the fitted set and fold members it was calibrated with;
    None where the document's mode is ``none``. ``nominal`` (default: the document's
    ``centre``) is the default centre; ``confidence``, when given, must be the level a
    calibrated band was calibrated at."""
    mode = doc.get("mode_used")
    if mode == "none":
        return None
    if nominal is None and doc.get("centre"):
        nominal = ModelParameters.from_mapping(doc["centre"], name="centre")
    facts = {
        "identification_ok": doc.get("identification_ok"),
        "fallback_reason": doc.get("fallback_reason"),
    }
    if mode == "margin":
        return Uncertainty.margin(
            doc["margin_V"], nominal=nominal, margin_source=doc.get("margin_source"), **facts
        )
    if mode != "calibrated":
        raise DmfcflowError(
            f"band document: mode_used must be calibrated, margin or none, got {mode!r}"
        )
    if confidence is not None and abs(float(confidence) - float(doc["confidence"])) > 1e-12:
        raise DmfcflowError(
            f"band document: calibrated at confidence {doc['confidence']}, asked for "
            f"{confidence} (robustness.confidence changed without rebuilding the band)"
        )
    cal = doc["calibration"]
    unc = Uncertainty.calibrated(
        fitted,
        members,
        q_hat=cal["q_hat"],
        sigma0_V=cal["sigma0_V"],
        kappa=cal["kappa"],
        confidence=doc["confidence"],
        **facts,
    )
    return unc if nominal is None else dataclasses.replace(unc, nominal=nominal)
