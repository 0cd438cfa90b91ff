"""Physical constants used by the analyses, each with its source.

Since the 2019 revision of the SI the Avogadro constant, the elementary charge and the
Boltzmann constant are exact (BIPM, The International System of Units, 9th ed., 2019,
Table 1), so the Faraday constant, the gas constant and the ideal-gas molar volume are
exact products of them; they are computed here as CODATA 2022 (and ``scipy.constants``,
which tests/test_constants.py compares them with) computes them, without importing
scipy. Thermochemical data carry their own citation.
"""

from __future__ import annotations

#: Defining constants of the SI (exact): N_A in 1/mol, e in C, k in J/K.
AVOGADRO_1_MOL: float = 6.02214076e23
ELEMENTARY_CHARGE_C: float = 1.602176634e-19
BOLTZMANN_J_K: float = 1.380649e-23

#: Faraday constant F = N_A e, C/mol (exact; 96485.33212... C/mol).
FARADAY_C_MOL: float = AVOGADRO_1_MOL * ELEMENTARY_CHARGE_C

#: Molar gas constant R = N_A k, J/(mol K) (exact; 8.314462618... J/(mol K)).
GAS_CONSTANT_J_MOL_K: float = AVOGADRO_1_MOL * BOLTZMANN_J_K

#: Electrons released per methanol molecule oxidised (CH3OH + H2O -> CO2 + 6 H+ + 6 e-).
ELECTRONS_PER_METHANOL: int = 6

#: Standard temperature and pressure of the "standard cm3/min" (sccm) flow unit:
#: 0 degC and 1 atm, the reference of thermal mass-flow controllers (SEMI E12).
STP_TEMPERATURE_K: float = 273.15
STP_PRESSURE_PA: float = 101325.0

#: Molar volume of an ideal gas at 273.15 K and 101.325 kPa, R T / p, cm3/mol
#: (CODATA 2022 "molar volume of ideal gas (273.15 K, 101.325 kPa)" = 22.41396954 L/mol).
STANDARD_MOLAR_VOLUME_CM3_MOL: float = (
    GAS_CONSTANT_J_MOL_K * STP_TEMPERATURE_K / STP_PRESSURE_PA * 1e6
)

#: Standard enthalpy of combustion of liquid methanol (products CO2(g) + 2 H2O(l)),
#: i.e. its higher heating value, kJ/mol: -726.1 +- 0.1 kJ/mol (NIST Chemistry WebBook,
#: SRD 69, "Methanol", Condensed phase thermochemistry data, Delta_c H deg liquid).
HHV_METHANOL_LIQUID_KJ_MOL: float = 726.1

#: Enthalpy of vaporisation of water at 298.15 K, kJ/mol: Delta_f H deg(H2O, g) -
#: Delta_f H deg(H2O, l) = -241.826 - (-285.830) = 44.004 kJ/mol (CODATA Key Values for
#: Thermodynamics, Cox, Wagman & Medvedev, 1989).
WATER_VAPORISATION_KJ_MOL: float = 44.004

#: Lower heating value of liquid methanol, kJ/mol (product water as vapour):
#: HHV - 2 * Delta_vap H(H2O) = 726.1 - 88.0 = 638.1 kJ/mol, rounded to 638 kJ/mol. The
#: efficiency definition it enters follows the paper's ref. Casalegno et al., J. Power
#: Sources 196 (2011) 2669.
LHV_METHANOL_LIQUID_KJ_MOL: float = 638.0

LHV_SOURCE: str = (
    "LHV of liquid methanol 638 kJ/mol = HHV 726.1 kJ/mol (NIST Chemistry WebBook, "
    "Delta_c H deg liquid) - 2 x 44.0 kJ/mol (vaporisation of product water, CODATA Key "
    "Values); voltage equivalent LHV/(6F) = 1.102 V"
)


def voltage_equivalent_V(LHV_kJ_mol: float = LHV_METHANOL_LIQUID_KJ_MOL) -> float:
    """Voltage equivalent of a methanol heating value, LHV / (6 F), V (638 kJ/mol -> 1.102 V)."""
    return float(LHV_kJ_mol) * 1e3 / (ELECTRONS_PER_METHANOL * FARADAY_C_MOL)
