"""What a strategy must achieve: a requirement over a current-density range, and the box.

A :class:`Requirement` says, for voltages ``V`` at current densities ``j`` (A/cm2), how
far they deviate from the target (:meth:`~Requirement.deviation`, a signed fraction) and
whether they are acceptable (:meth:`~Requirement.in_band`, from
:meth:`~Requirement.violation` <= 0). Every solver and check of the strategy stage reads
a requirement through these three methods only, so a new requirement type (a set point
that depends on j, an asymmetric band, ...) is one class registered in
:data:`REQUIREMENT_TYPES` (:func:`register_requirement`). The paper's requirement is
:class:`BandRequirement`: hold V_set within +-band % (section 2.3, eq. 2).

A :class:`Scenario` is a named requirement over [j_min, j_max]; it keeps ``V_set_V`` and
``band_pct`` (the band requirement's fields) for the consumers that report them. Its
numbers are checked by :func:`dmfcflow.config.scenario_problems`, the config check's own
rule, so the config check and the solvers reject the same values with the same sentences.

This module imports numpy only: the workflow reads it when it parses the Snakefile.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field

import numpy as np

from dmfcflow.config import scenario_problems
from dmfcflow.errors import DmfcflowError
from dmfcflow.model.quantities import OPERATING_POINT

VoltageFn = Callable[[np.ndarray, np.ndarray], np.ndarray]


class StrategyError(DmfcflowError):
    """A strategy request that cannot work (names the scenario / config key)."""


def relative_deviation(V, V_set_V):
    """(V - V_set) / V_set (fraction; NaN stays NaN)."""
    return (np.asarray(V, dtype=float) - V_set_V) / V_set_V


def deviation_summary(dev_fraction) -> dict[str, float]:
    """``{"min", "max", "max_abs"}`` of a deviation array, in percent (NaN if any is NaN)."""
    dev = np.asarray(dev_fraction, dtype=float).ravel() * 100.0
    if dev.size == 0 or np.any(~np.isfinite(dev)):
        return {"min": float("nan"), "max": float("nan"), "max_abs": float("nan")}
    return {
        "min": float(dev.min()),
        "max": float(dev.max()),
        "max_abs": float(np.abs(dev).max()),
    }


class Requirement(ABC):
    """How acceptable voltages V (V) are at current densities j (A/cm2).

    Subclasses implement :meth:`deviation` and :meth:`violation`; both broadcast ``V``
    (..., m) against ``j`` (m,) and keep NaN where V is NaN (undefined).
    """

    #: the name of the type in :data:`REQUIREMENT_TYPES`
    type_name: str = ""

    @abstractmethod
    def deviation(self, V, j) -> np.ndarray:
        """Signed deviation from the target, as a fraction of it (NaN where V is NaN)."""

    @abstractmethod
    def violation(self, V, j) -> np.ndarray:
        """How far V lies outside the acceptable range, as a fraction of the target: <= 0
        inside (the margin left), > 0 outside; NaN where V is NaN."""

    def in_band(self, V, j) -> np.ndarray:
        """Boolean: V defined and acceptable at each point."""
        with np.errstate(invalid="ignore"):
            viol = self.violation(V, j)
            return np.isfinite(viol) & (viol <= 0.0)

    def edges_V(self, j) -> tuple[np.ndarray, np.ndarray]:
        """Lowest and highest acceptable voltage (V) at each j (for figures)."""
        raise NotImplementedError

    def problems(self, key: str) -> list[str]:
        """Sentences naming ``key`` for every value that cannot work (none by default)."""
        return []


@dataclass(frozen=True)
class BandRequirement(Requirement):
    """Hold V_set_V (V) within +-band (a fraction of V_set): the paper's requirement."""

    V_set_V: float
    band: float
    type_name = "band"

    def deviation(self, V, j):
        return relative_deviation(V, self.V_set_V)

    def violation(self, V, j):
        return np.abs(relative_deviation(V, self.V_set_V)) - self.band

    def edges_V(self, j):
        j = np.asarray(j, dtype=float)
        ones = np.ones_like(j)
        return self.V_set_V * (1 - self.band) * ones, self.V_set_V * (1 + self.band) * ones


@dataclass(frozen=True)
class MarginBandRequirement(BandRequirement):
    """The band of :class:`BandRequirement` with room kept inside it: ``low_V`` (V) above
    its lower edge, ``high_V`` (V) below its upper one (the decision's margin,
    :class:`dmfcflow.decision.rule.Margin`). Violation: how far V lies outside the
    narrowed band, as a fraction of V_set."""

    low_V: float = 0.0
    high_V: float = 0.0
    type_name = "band_with_margin"

    def violation(self, V, j):
        lo, hi = self.edges_V(j)
        V = np.asarray(V, dtype=float)
        return np.maximum(lo - V, V - hi) / self.V_set_V

    def edges_V(self, j):
        lo, hi = super().edges_V(j)
        return lo + self.low_V, hi - self.high_V

    @property
    def empty(self) -> bool:
        """True where the margins leave nothing of the band."""
        lo, hi = self.edges_V(0.0)
        return bool(lo >= hi)


#: Requirement types by name: ``{name: factory(scenario fields mapping) -> Requirement}``.
REQUIREMENT_TYPES: dict[str, Callable[[Mapping], Requirement]] = {}


def register_requirement(name: str, factory: Callable[[Mapping], Requirement]) -> None:
    """Make requirement type ``name`` available (``factory(spec) -> Requirement``)."""
    REQUIREMENT_TYPES[name] = factory


register_requirement(
    "band",
    lambda spec: BandRequirement(
        float(spec["V_set_V"]),
        (float(spec["band_pct"]) - float(spec.get("margin_pct", 0.0))) / 100.0,
    ),
)


@dataclass(frozen=True)
class Scenario:
    """A requirement: hold V_set_V (V) within +-band_pct % over [j_min, j_max] (A/cm2).

    ``margin_pct`` (percentage points, default 0) is a design margin: the solvers hold
    +-(band_pct - margin_pct) so that a few mV of model-plant mismatch do not carry the
    plant out of the requested band. Results are still reported against band_pct.
    ``requirement`` replaces the band requirement built from these fields (another
    :class:`Requirement` type; V_set_V and band_pct then only label reports).
    """

    name: str
    V_set_V: float
    j_min_A_cm2: float
    j_max_A_cm2: float
    band_pct: float
    margin_pct: float = 0.0
    requirement_override: Requirement | None = field(default=None, compare=False)

    def __post_init__(self):
        spec = {
            "V_set_V": self.V_set_V,
            "j_min_A_cm2": self.j_min_A_cm2,
            "j_max_A_cm2": self.j_max_A_cm2,
            "band_pct": self.band_pct,
            "margin_pct": self.margin_pct,
        }
        problems = scenario_problems(self.name, spec)
        if self.requirement_override is not None:
            problems += self.requirement_override.problems(f"scenarios.{self.name}")
        if problems:
            raise StrategyError("; ".join(problems))

    @classmethod
    def from_mapping(cls, name: str, spec: Mapping) -> Scenario:
        """From a config entry ``{V_set_V, j_min_A_cm2, j_max_A_cm2, band_pct[, margin_pct]}``."""
        problems = scenario_problems(name, spec)
        if problems:
            raise StrategyError("; ".join(problems))
        return cls(
            name,
            float(spec["V_set_V"]),
            float(spec["j_min_A_cm2"]),
            float(spec["j_max_A_cm2"]),
            float(spec["band_pct"]),
            float(spec.get("margin_pct", 0.0)),
        )

    @property
    def requirement(self) -> Requirement:
        """What the solvers hold: the override, else the band requirement (design band)."""
        if self.requirement_override is not None:
            return self.requirement_override
        return BandRequirement(self.V_set_V, self.band)

    @property
    def design_band_pct(self) -> float:
        """The band the solvers hold, band_pct - margin_pct (%)."""
        return self.band_pct - self.margin_pct

    @property
    def band(self) -> float:
        """The relative deviation the solvers permit (fraction, design band)."""
        return self.design_band_pct / 100.0

    def j_grid(self, n_points: int) -> np.ndarray:
        """The dense current-density grid (A/cm2), ``n_points`` evenly spaced, ends included."""
        if n_points < 2:
            raise StrategyError(f"optimisation.j_grid_points: need >= 2 points, got {n_points}")
        return np.linspace(self.j_min_A_cm2, self.j_max_A_cm2, int(n_points))


@dataclass(frozen=True)
class DecisionBounds:
    """Lower and upper bounds (4,) of the operating point (T_K, C_M_mol_L, F_M_ccm, F_A_sccm)."""

    xl: np.ndarray
    xu: np.ndarray

    def __post_init__(self):
        xl = np.asarray(self.xl, dtype=float).reshape(-1)
        xu = np.asarray(self.xu, dtype=float).reshape(-1)
        if xl.shape != (4,) or xu.shape != (4,):
            raise StrategyError(
                "bounds: need one [low, high] pair for each of " + ", ".join(OPERATING_POINT)
            )
        for name, lo, hi in zip(OPERATING_POINT, xl, xu, strict=True):
            if not (np.isfinite(lo) and np.isfinite(hi) and 0 < lo < hi):
                raise StrategyError(f"bounds.{name}: need 0 < low < high, got [{lo}, {hi}]")
        object.__setattr__(self, "xl", xl)
        object.__setattr__(self, "xu", xu)

    @classmethod
    def from_mapping(cls, bounds: Mapping) -> DecisionBounds:
        """From the config section ``bounds: {T_K: [lo, hi], ...}``."""
        missing = [c for c in OPERATING_POINT if c not in bounds]
        if missing:
            raise StrategyError(f"bounds: missing {', '.join(missing)}")
        pairs = [tuple(bounds[c]) for c in OPERATING_POINT]
        for name, pair in zip(OPERATING_POINT, pairs, strict=True):
            if len(pair) != 2:
                raise StrategyError(f"bounds.{name}: need [low, high], got {list(pair)}")
        return cls(np.array([p[0] for p in pairs]), np.array([p[1] for p in pairs]))

    @property
    def span(self) -> np.ndarray:
        return self.xu - self.xl

    def clip(self, X):
        return np.clip(X, self.xl, self.xu)

    def to_unit(self, X) -> np.ndarray:
        """Operating points X (..., 4) as fractions of the box (0 at xl, 1 at xu)."""
        return (np.asarray(X, dtype=float) - self.xl) / self.span

    def from_unit(self, U) -> np.ndarray:
        """Operating points (..., 4) of box fractions U, clipped onto the box."""
        return self.clip(self.xl + np.clip(np.asarray(U, dtype=float), 0.0, 1.0) * self.span)
