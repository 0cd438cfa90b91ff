"""The semi-empirical model (paper eq. 1) against arithmetic written out by hand."""

import math

import numpy as np
import pytest

from dmfcflow.model.parameters import ModelParameters, published_parameters
from dmfcflow.model.semi_empirical import (
    area_specific_resistance,
    cell_voltage,
    closed_circuit_loss,
    limiting_current_density,
    open_circuit_voltage,
    voltage_grid,
)

P = published_parameters()


def test_printed_set_at_table2_case2_by_hand():
    # Case 2 of the paper's Table 2: T = 323 K, C_M = 0.5 M, F_M = 5 ccm, F_A = 140.8 sccm,
    # j = 0.02 A/cm2, with the printed coefficients.
    T, C, FM, FA, j = 323.0, 0.5, 5.0, 140.8, 0.02
    ocv = 1.21 + (-3.7534e-5) * T + (-3.1534e-4) * T * math.log(C) + 6.6200e-5 * T * math.log(FA)
    ocv += -0.7499
    # 1.21 - 0.0121235 + 0.0706004 + 0.1057870 - 0.7499 = 0.6243639 V
    assert ocv == pytest.approx(0.6243639, abs=1e-7)
    asr = 6.9897 * math.exp(916.91 / T - 4.6392)  # 1.1555 ohm cm2
    p1 = -0.8801 * j**2 + (-0.5791) * T + (-4.8053) * C**2 + 4.8053 * C - 1.2135
    arg = C - j / (5.34657e7 * math.exp(-5182.4 / T) * C)
    b1 = math.log(j) - 36.4865 + 2.8580e-4 * math.log(1 / arg)
    p2 = -0.1160 * j + 0.5793 * T + 4.8062 * C**2 - 4.8062 * C + 1.2016
    b2 = math.log(j) + (-8.2586e-4) * math.log(FA) - 36.4679
    V = ocv - asr * j - p1 * b1 - p2 * b2 + 29.8714 * j**2 * math.log(FM)
    assert open_circuit_voltage(T, C, FA, P) == pytest.approx(ocv, rel=1e-13)
    assert area_specific_resistance(T, P) == pytest.approx(asr, rel=1e-13)
    assert cell_voltage(j, T, C, FM, FA, P) == pytest.approx(V, abs=1e-12)
    # the printed set predicts about -0.0455 V where the paper reports 0.4638 V
    assert V == pytest.approx(-0.045505, abs=2e-6)


def test_round_number_set_by_hand():
    # A set of round numbers so that every term can be checked on paper.
    k = np.zeros(24)
    k[0] = 1e-3  # k1: OCV slope, 1e-3 V/K * 300 K = 0.3 V
    k[3] = -0.5  # k4
    k[4], k[5], k[6] = 2.0, 0.0, 0.0  # R = 2 ohm cm2 at any T
    k[11] = 0.01  # k12: anode prefactor 0.01 V
    k[12] = 3.0  # k13
    k[13] = 1.0  # k14
    k[14], k[15] = 1.0, 0.0  # k15 = 1 A L2/(cm2 mol2), k16 = 0: j_lim = C^2
    k[20] = 0.02  # k21: cathode prefactor 0.02 V
    k[22] = 1.0  # k23
    k[23] = 10.0  # k24
    p = ModelParameters(k, V_th_V=1.2)
    T, C, FM, FA, j = 300.0, 1.0, math.e, 100.0, 0.5
    # OCV = 1.2 + 0.3 - 0.5 = 1.0 V ; ohmic = 2 * 0.5 = 1.0 V
    # anode: 0.01 * (ln 0.5 + 3 + ln(1 / (1 - 0.5))) = 0.01 * 3 = 0.03 V (ln 0.5 cancels ln 2)
    # cathode: 0.02 * (ln 0.5 + 1) = 0.02 * 0.306853 = 0.0061371 V
    # feed: + 10 * 0.25 * ln e = 2.5 V
    expected = 1.0 - 1.0 - 0.03 - 0.02 * (math.log(0.5) + 1.0) + 2.5
    assert cell_voltage(j, T, C, FM, FA, p) == pytest.approx(expected, abs=1e-12)
    # 1.0 - 1.0 - 0.03 - 0.0061371 + 2.5 = 2.4638629 V
    assert expected == pytest.approx(2.4638629, abs=1e-7)
    assert limiting_current_density(T, C, p) == pytest.approx(1.0)


def test_nan_at_and_past_limiting_current_and_below_zero():
    T, C = 298.0, 0.25
    j_lim = limiting_current_density(T, C, P)
    assert j_lim == pytest.approx(5.34657e7 * math.exp(-5182.4 / 298.0) * 0.0625, rel=1e-12)
    j = np.array([-0.01, 0.0, 0.5 * j_lim, 0.999 * j_lim, j_lim, 1.5 * j_lim])
    V = cell_voltage(j, T, C, 4.0, 100.0, P)
    assert np.isnan(V[0])
    assert V[1] == pytest.approx(open_circuit_voltage(T, C, 100.0, P))
    assert np.isfinite(V[2:4]).all()
    assert np.isnan(V[4:]).all()
    assert np.isnan(closed_circuit_loss(0.0, T, C, 4.0, 100.0, P))


def test_broadcasting_shapes_and_consistency():
    rng = np.random.default_rng(3)
    X = rng.uniform([298, 0.25, 3.5, 81.2], [343, 2.0, 5.5, 140.8], size=(7, 5, 4))
    j = np.linspace(0.01, 0.06, 9)
    V = voltage_grid(X, j, P)
    assert V.shape == (7, 5, 9)
    # same numbers point by point
    i, k, m = 3, 2, 4
    assert V[i, k, m] == pytest.approx(cell_voltage(j[m], *X[i, k], P), rel=1e-12)
    # scalar op point with an array of j, and arrays of op points with one j
    assert cell_voltage(j, 323, 0.5, 5, 140.8, P).shape == (9,)
    assert cell_voltage(0.02, X[..., 0], X[..., 1], X[..., 2], X[..., 3], P).shape == (7, 5)
    with pytest.raises(ValueError, match="4 columns"):
        voltage_grid(X[..., :3], j, P)
