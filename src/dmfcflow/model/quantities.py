"""The table of quantities: every variable's name, unit, plot label and limits, defined once.

Each :class:`Quantity` is one column of the workflow's tables (its ``name``), with the
paper's symbol, one canonical unit string, a mathtext plot label, physical limits and a
short description. The operating point x = (T, C_M, F_M, F_A) of paper eq. 1 is the
column tuple :data:`OPERATING_POINT`; the coefficients V_th and k1..k24 of eq. 1 (paper
Sec. 2.2) are in :data:`COEFFICIENTS`. Modules, CSV headers and figures take names,
units and labels from here (:func:`unit`, :func:`label`, :func:`quantity`).

Unit strings are plain text: ``cm2`` is cm², ``L2/mol2`` is L²/mol², a space multiplies,
``1`` is dimensionless. The paper prints every flow in ccm; here the feed flow F_M is
``cm3/min`` and the air flow F_A ``sccm`` (standard cm³/min, 0 °C and 1 atm, see
:mod:`dmfcflow.model.constants`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Limit:
    """A physical interval ``[low, high]`` (ends open if flagged) in ``unit``."""

    low: float
    high: float
    unit: str
    low_open: bool = False
    high_open: bool = False
    note: str = ""

    def contains(self, value):
        """Whether ``value`` (scalar or array; NaN is outside) lies in the interval."""
        value = np.asarray(value, dtype=float)
        above = value > self.low if self.low_open else value >= self.low
        below = value < self.high if self.high_open else value <= self.high
        return above & below

    def describe(self) -> str:
        """The interval as text, e.g. ``"(0, 5] mol/L"``."""
        left = "(" if self.low_open else "["
        right = ")" if self.high_open else "]"
        return f"{left}{self.low:g}, {self.high:g}{right} {self.unit}"


@dataclass(frozen=True)
class Quantity:
    """One quantity: column ``name``, mathtext ``symbol``, canonical ``unit``.

    ``unit_tex`` is the unit in mathtext for plot labels (default: ``unit``);
    ``limit`` the physical interval a measured value must lie in (None: no check).
    """

    name: str
    symbol: str
    unit: str
    description: str
    unit_tex: str | None = None
    limit: Limit | None = None

    @property
    def label(self) -> str:
        """Plot label with symbol and unit, e.g. ``"$j$ (A cm$^{-2}$)"``."""
        tex = self.unit if self.unit_tex is None else self.unit_tex
        return f"${self.symbol}$" if tex in ("", "1") else f"${self.symbol}$ ({tex})"


def _limit(low, high, unit, note, low_open=False, high_open=False) -> Limit:
    return Limit(float(low), float(high), unit, low_open, high_open, note)


_VARIABLES: tuple[Quantity, ...] = (
    Quantity(
        "T_K",
        "T",
        "K",
        "cell (operating) temperature",
        limit=_limit(273.0, 373.0, "K", "liquid feed: between freezing and boiling water"),
    ),
    Quantity(
        "C_M_mol_L",
        "C_M",
        "mol/L",
        "methanol concentration of the feed solution",
        "mol L$^{-1}$",
        _limit(0.0, 5.0, "mol/L", "dilute methanol feed; ln(C_M)", low_open=True),
    ),
    Quantity(
        "F_M_ccm",
        "F_M",
        "cm3/min",
        "feed (methanol solution) flow rate",
        "cm$^3$ min$^{-1}$",
        _limit(0.0, 100.0, "cm3/min", "methanol solution feed > 0", low_open=True),
    ),
    Quantity(
        "F_A_sccm",
        "F_A",
        "sccm",
        "air flow rate (standard cm3/min, 0 degC and 1 atm)",
        limit=_limit(0.0, 5000.0, "sccm", "air feed > 0", low_open=True),
    ),
    Quantity(
        "j_A_cm2",
        "j",
        "A/cm2",
        "current density (per active area)",
        "A cm$^{-2}$",
        _limit(0.0, 5.0, "A/cm2", "above 5 looks like mA/cm2"),
    ),
    Quantity(
        "V_V",
        "V",
        "V",
        "cell (output) voltage",
        limit=_limit(-0.05, 1.3, "V", "below -0.05 V is negative beyond noise"),
    ),
    Quantity(
        "V_comp_V",
        "V_{comp}",
        "V",
        "cell voltage compensated to the reference operating time (degradation removed)",
    ),
    Quantity(
        "co2_ppm",
        "x_{CO_2}",
        "ppm",
        "CO2 in the dry cathode exhaust (volume fraction)",
        limit=_limit(0.0, 1.0e6, "ppm", "a volume fraction"),
    ),
    Quantity(
        "asr_ohm_cm2",
        "R",
        "ohm cm2",
        "area-specific resistance (high-frequency resistance times area)",
        r"$\Omega$ cm$^2$",
        _limit(0.0, 10.0, "ohm cm2", "above 10 looks like mOhm cm2", low_open=True),
    ),
    Quantity(
        "t_h",
        "t",
        "h",
        "cumulative operating time",
        limit=_limit(0.0, 1.0e5, "h", "cumulative operating hours"),
    ),
    Quantity(
        "start_h",
        "t_0",
        "h",
        "cumulative operating time at the start of a run",
        limit=_limit(0.0, 1.0e5, "h", "cumulative hours at the start of the run"),
    ),
    Quantity(
        "t_s",
        "t",
        "s",
        "time since the start of a step experiment",
        limit=_limit(0.0, 1.0e6, "s", "time since the start of the step experiment"),
    ),
    Quantity(
        "t_step_s",
        "t_{step}",
        "s",
        "time of the step within a step experiment",
        limit=_limit(0.0, 1.0e6, "s", "time of the step within the experiment"),
    ),
    Quantity(
        "seq",
        "n",
        "-",
        "run order (an ordinal, no unit)",
        "",
        _limit(0.0, 1.0e6, "-", "integer run order"),
    ),
    Quantity(
        "active_area_cm2",
        "A",
        "cm2",
        "active (MEA) area",
        "cm$^2$",
        _limit(0.0, 1.0e4, "cm2", "cell.yaml", low_open=True),
    ),
    Quantity(
        "N_cross_mol_s_cm2",
        "N_{cross}",
        "mol/(s cm2)",
        "methanol crossover flux (per active area)",
        "mol s$^{-1}$ cm$^{-2}$",
    ),
    Quantity(
        "c_interface_mol_L",
        "c_{int}",
        "mol/L",
        "methanol concentration at the diffusion/catalyst-layer interface",
        "mol L$^{-1}$",
    ),
    Quantity("eta", r"\eta", "1", "energy conversion efficiency (paper eq. 3), a fraction"),
    Quantity(
        "P_W_cm2",
        "P",
        "W/cm2",
        "power density P = V j (per active area)",
        "W cm$^{-2}$",
    ),
    Quantity(
        "deviation_pct",
        r"\Delta V / V_{set}",
        "%",
        "deviation of the cell voltage from the set voltage, relative",
    ),
)

#: Operating-point columns, in the order of paper eq. 1 (T, C_M, F_M, F_A).
OPERATING_POINT: tuple[str, ...] = ("T_K", "C_M_mol_L", "F_M_ccm", "F_A_sccm")

# name, unit, description of V_th and k1..k24 (paper eq. 1, Sec. 2.2). Logarithms take
# the quantity in the unit of its column, so the units are those of the prefactors.
# k15: the mass-transport log argument is C_M - j / (k15 e^(-k16/T) C_M), so
# k15 C_M has the unit of j / C_M and k15 that of j / C_M^2 = A L2/(cm2 mol2).
_COEFFICIENTS: tuple[tuple[str, str, str], ...] = (
    ("V_th_V", "V", "reversible no-loss voltage"),
    ("k1", "V/K", "OCV temperature slope"),
    ("k2", "V/K", "OCV T*ln(C_M) term"),
    ("k3", "V/K", "OCV T*ln(F_A) term"),
    ("k4", "V", "OCV offset (sums with V_th)"),
    ("k5", "ohm cm2", "ASR prefactor (enters only as k5*exp(k7))"),
    ("k6", "K", "ASR activation temperature"),
    ("k7", "1", "ASR exponent offset (enters only as k5*exp(k7))"),
    ("k8", "V cm4/A2", "anode prefactor j^2 term"),
    ("k9", "V/K", "anode prefactor T term"),
    ("k10", "V L2/mol2", "anode prefactor C_M^2 term"),
    ("k11", "V L/mol", "anode prefactor C_M term"),
    ("k12", "V", "anode prefactor constant"),
    ("k13", "1", "anode bracket offset"),
    ("k14", "1", "anode mass-transport log weight"),
    ("k15", "A L2/(cm2 mol2)", "limiting-current prefactor"),
    ("k16", "K", "limiting-current activation temperature"),
    ("k17", "V cm2/A", "cathode prefactor j term"),
    ("k18", "V/K", "cathode prefactor T term"),
    ("k19", "V L2/mol2", "cathode prefactor C_M^2 term"),
    ("k20", "V L/mol", "cathode prefactor C_M term"),
    ("k21", "V", "cathode prefactor constant"),
    ("k22", "1", "cathode bracket ln(F_A) weight"),
    ("k23", "1", "cathode bracket offset"),
    ("k24", "V cm4/A2", "feed-flow j^2 ln(F_M) term"),
)

#: Names of the model coefficients, V_th first (paper eq. 1).
COEFFICIENTS: tuple[str, ...] = tuple(name for name, _, _ in _COEFFICIENTS)


def _coefficient(name: str, unit_: str, description: str) -> Quantity:
    symbol = "V_{th}" if name == "V_th_V" else f"k_{{{name[1:]}}}"
    return Quantity(name, symbol, unit_, description)


#: Every quantity by column name.
QUANTITIES: dict[str, Quantity] = {
    **{q.name: q for q in _VARIABLES},
    **{name: _coefficient(name, u, d) for name, u, d in _COEFFICIENTS},
}


def quantity(name: str) -> Quantity:
    """The :class:`Quantity` of column ``name`` (KeyError naming the known ones)."""
    try:
        return QUANTITIES[name]
    except KeyError:
        raise KeyError(f"no quantity {name!r}; known: {', '.join(QUANTITIES)}") from None


def unit(name: str) -> str:
    """Canonical unit string of ``name``, e.g. ``unit("F_M_ccm") == "cm3/min"``."""
    return quantity(name).unit


def label(name: str, prefix: str = "", unit_tex: str | None = None) -> str:
    """Mathtext plot label of ``name``, e.g. ``label("j_A_cm2") == "$j$ (A cm$^{-2}$)"``.

    ``prefix`` scales the unit (``label("N_cross_mol_s_cm2", "n")`` is in nmol s⁻¹ cm⁻²);
    ``unit_tex`` replaces it (``label("eta", unit_tex="%")`` for a fraction in %).
    """
    q = quantity(name)
    if not prefix and unit_tex is None:
        return q.label
    tex = unit_tex if unit_tex is not None else prefix + (q.unit_tex or q.unit)
    return f"${q.symbol}$ ({tex})"


def physical_limits() -> dict[str, Limit]:
    """``{name: Limit}`` of every quantity that has physical limits, in table order."""
    return {q.name: q.limit for q in QUANTITIES.values() if q.limit is not None}


def per_unit(numerator: str, denominator: str) -> str:
    """The unit ``numerator/denominator``, bracketing a compound denominator (``V/(cm3/min)``)."""
    compound = any(c in denominator for c in " /")
    return f"{numerator}/({denominator})" if compound else f"{numerator}/{denominator}"
