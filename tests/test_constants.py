"""The physical constants (dmfcflow.model.constants) equal CODATA 2022 as scipy has it."""

import scipy.constants as sc

from dmfcflow.model import constants


def test_exact_si_constants_equal_scipy_codata_bit_for_bit():
    assert constants.FARADAY_C_MOL == sc.physical_constants["Faraday constant"][0]
    assert constants.GAS_CONSTANT_J_MOL_K == sc.R
    molar_volume = sc.physical_constants["molar volume of ideal gas (273.15 K, 101.325 kPa)"]
    assert constants.STANDARD_MOLAR_VOLUME_CM3_MOL == molar_volume[0] * 1e6


def test_voltage_equivalent_of_the_lhv():
    assert round(constants.voltage_equivalent_V(), 3) == 1.102
