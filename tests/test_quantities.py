"""The table of quantities: names, units, labels and limits defined once."""

import re
from fractions import Fraction
from pathlib import Path

import pytest
from matplotlib.mathtext import MathTextParser

from dmfcflow.data.rawdata import PHYSICAL_LIMITS
from dmfcflow.model import quantities as q
from dmfcflow.model.parameters import PARAMETER_NAMES, published_parameters

SRC = Path(__file__).resolve().parents[1] / "src" / "dmfcflow"

# Base dimensions of the unit strings of the table: volt and ampere are independent,
# the ohm is V/A; ppm and "1" are dimensionless; min and h are times (scale ignored).
BASE = {
    "V": {"V": 1},
    "A": {"A": 1},
    "ohm": {"V": 1, "A": -1},
    "K": {"K": 1},
    "L": {"L": 1},
    "mol": {"mol": 1},
    "cm": {"cm": 1},
    "s": {"t": 1},
    "min": {"t": 1},
    "h": {"t": 1},
    "1": {},
    "ppm": {},
}


def dimension(unit: str) -> dict[str, Fraction]:
    """Exponents of the base dimensions of a unit string like ``A L2/(cm2 mol2)``."""
    num, _, den = unit.partition("/")
    out: dict[str, Fraction] = {}
    for sign, part in ((1, num), (-1, den.strip("()"))):
        for token in part.split():
            m = re.fullmatch(r"([A-Za-z]+|1)(\d*)", token)
            assert m, f"cannot read unit token {token!r} of {unit!r}"
            power = int(m.group(2) or 1)
            for base, e in BASE[m.group(1)].items():
                out[base] = out.get(base, Fraction(0)) + sign * power * e
    return {k: v for k, v in out.items() if v != 0}


def times(*units_and_powers) -> dict[str, Fraction]:
    """Dimension of a product of (unit string, power) pairs."""
    out: dict[str, Fraction] = {}
    for u, p in units_and_powers:
        for base, e in dimension(u).items():
            out[base] = out.get(base, Fraction(0)) + p * e
    return {k: v for k, v in out.items() if v != 0}


def test_every_coefficient_has_a_unit_and_the_parameter_names_come_from_the_table():
    assert q.COEFFICIENTS == PARAMETER_NAMES == ("V_th_V", *(f"k{i}" for i in range(1, 25)))
    for name in q.COEFFICIENTS:
        assert q.unit(name), name
        dimension(q.unit(name))  # every unit string is readable
    # the shipped parameter set agrees with the table (its reader checks that too)
    p = published_parameters()
    assert {n: p.units[n] for n in q.COEFFICIENTS} == {n: q.unit(n) for n in q.COEFFICIENTS}


def test_k15_unit_is_dimensionally_consistent():
    # j_lim = k15 e^(-k16/T) C_M^2 is a current density, so
    # [k15] = [j] / [C_M]^2 = (A/cm2) / (mol/L)^2 = A L2/(cm2 mol2);
    # the log argument C_M - j / (k15 e^(-k16/T) C_M) subtracts a concentration from a
    # concentration: [j] / ([k15] [C_M]) = [C_M]. The exponent -k16/T is a number: [k16] = K.
    assert q.unit("k15") == "A L2/(cm2 mol2)"
    j_lim = times((q.unit("k15"), 1), (q.unit("C_M_mol_L"), 2))
    assert j_lim == dimension(q.unit("j_A_cm2")) == {"A": 1, "cm": -2}
    assert times(
        (q.unit("j_A_cm2"), 1), (q.unit("k15"), -1), (q.unit("C_M_mol_L"), -1)
    ) == dimension(q.unit("C_M_mol_L"))
    assert times((q.unit("k16"), 1), (q.unit("T_K"), -1)) == {}
    # the unit written before the fix fails the same check
    assert times(("A L/(cm2 mol)", 1), (q.unit("C_M_mol_L"), 2)) != dimension(q.unit("j_A_cm2"))


@pytest.mark.parametrize(
    "term",
    [
        # each additive term of eq. 1 (paper Sec. 2.2) as (coefficient, factors) must be a voltage
        ("k1", [("T_K", 1)]),
        ("k2", [("T_K", 1)]),  # times ln(C_M): a number
        ("k3", [("T_K", 1)]),
        ("k4", []),
        ("k5", [("j_A_cm2", 1)]),  # times e^(k6/T + k7)
        ("k8", [("j_A_cm2", 2)]),  # times the bracket [ln j + k13 + k14 ln(...)]: a number
        ("k9", [("T_K", 1)]),
        ("k10", [("C_M_mol_L", 2)]),
        ("k11", [("C_M_mol_L", 1)]),
        ("k12", []),
        ("k17", [("j_A_cm2", 1)]),
        ("k18", [("T_K", 1)]),
        ("k19", [("C_M_mol_L", 2)]),
        ("k20", [("C_M_mol_L", 1)]),
        ("k21", []),
        ("k24", [("j_A_cm2", 2)]),  # times ln(F_M)
    ],
)
def test_every_term_of_eq1_is_a_voltage(term):
    name, factors = term
    got = times((q.unit(name), 1), *((q.unit(f), p) for f, p in factors))
    assert got == dimension(q.unit("V_V")), f"{name}: {got}"


def test_dimensionless_coefficients_and_exponents():
    for name in ("k7", "k13", "k14", "k22", "k23"):
        assert dimension(q.unit(name)) == {}
    assert times((q.unit("k6"), 1), (q.unit("T_K"), -1)) == {}


def test_units_and_labels_of_the_main_quantities():
    assert q.OPERATING_POINT == ("T_K", "C_M_mol_L", "F_M_ccm", "F_A_sccm")
    assert [q.unit(n) for n in q.OPERATING_POINT] == ["K", "mol/L", "cm3/min", "sccm"]
    assert q.label("j_A_cm2") == "$j$ (A cm$^{-2}$)"
    assert q.label("V_V") == "$V$ (V)"
    assert q.label("F_M_ccm") == "$F_M$ (cm$^3$ min$^{-1}$)"
    assert q.label("k7") == "$k_{7}$"  # dimensionless: no unit in the label
    for name in ("V_comp_V", "co2_ppm", "asr_ohm_cm2", "t_h", "t_s", *q.COEFFICIENTS):
        assert name in q.QUANTITIES
    with pytest.raises(KeyError, match="no quantity 'F_M_cm3'"):
        q.unit("F_M_cm3")


def test_every_label_is_valid_mathtext():
    parser = MathTextParser("agg")
    for quantity in q.QUANTITIES.values():
        parser.parse(quantity.label)  # raises ValueError on bad mathtext


def test_physical_limits_come_from_the_table():
    assert PHYSICAL_LIMITS == q.physical_limits()
    for name, limit in PHYSICAL_LIMITS.items():
        assert limit.unit == q.unit(name)
    assert PHYSICAL_LIMITS["F_M_ccm"].describe() == "(0, 100] cm3/min"
    assert PHYSICAL_LIMITS["T_K"].contains(298.0) and not PHYSICAL_LIMITS["T_K"].contains(400.0)


def _python_sources():
    return sorted(SRC.rglob("*.py"))


def test_the_operating_point_tuple_is_written_in_one_module_only():
    literal = re.compile(r'"T_K",\s*"C_M_mol_L",\s*"F_M_ccm",\s*"F_A_sccm"')
    holders = sorted(
        str(p.relative_to(SRC)) for p in _python_sources() if literal.search(p.read_text())
    )
    assert holders == ["model/quantities.py"]


def test_stale_unit_strings_are_gone():
    stale = {'"A L/(cm2 mol)"': [], '"ccm"': []}
    for path in _python_sources():
        text = path.read_text()
        for s, where in stale.items():
            if s in text:
                where.append(str(path.relative_to(SRC)))
    assert stale == {s: [] for s in stale}
