"""Crossover sub-model: CO2 inversion, fit on synthetic data, JSON round trip."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from dmfcflow.model import crossover as cx
from dmfcflow.model.constants import FARADAY_C_MOL

AREA = 9.483
TRUE = cx.CrossoverModel(kx_ref=2.0e-8, E_x_K=1500.0, kappa_ref=0.25, E_L_K=1200.0, gamma_cm2_A=3.0)


def co2_of_flux(N, F_A, j, area=AREA):
    """Forward stoichiometry: ppm of CO2 in the dry cathode exhaust."""
    n_air = cx.air_molar_flow_mol_s(F_A)
    crossed = N * area
    gas = n_air - j * area / (4 * FARADAY_C_MOL) - 1.5 * crossed + crossed
    return 1e6 * crossed / gas


def synthetic(model, n_runs=30, rel_noise=0.02, seed=0):
    rng = np.random.default_rng(seed)
    rows = []
    for r in range(n_runs):
        T, C, FA = rng.uniform(298, 343), rng.uniform(0.25, 2.0), rng.uniform(81.2, 140.8)
        jl = float(model.limiting_current_density(T, C))
        for j in np.linspace(0, 0.9 * min(jl, 0.12), 10):
            N = float(model.flux_mol_s_cm2(j, T, C))
            rows.append(
                dict(
                    run_id=f"R{r}",
                    T_K=T,
                    C_M_mol_L=C,
                    F_A_sccm=FA,
                    j_A_cm2=j,
                    N_true=N,
                    co2_ppm=co2_of_flux(N, FA, j) * (1 + rng.normal(0, rel_noise)),
                )
            )
    return pd.DataFrame(rows)


def test_flux_from_co2_inverts_the_stoichiometry():
    N = np.array([1e-9, 5e-8, 2e-7])
    F_A = np.array([81.2, 108.7, 140.8])
    j = np.array([0.0, 0.05, 0.1])
    np.testing.assert_allclose(
        cx.flux_from_co2(co2_of_flux(N, F_A, j), F_A, j, AREA), N, rtol=1e-12
    )
    # magnitude: 1e-7 mol/(s cm2) over 9.48 cm2 into 100 sccm of air is ~1.3 % CO2
    assert co2_of_flux(1e-7, 100.0, 0.0) == pytest.approx(12830, rel=0.01)


def test_fit_recovers_synthetic_crossover():
    data = synthetic(TRUE)
    pts = cx.crossover_points(data, AREA)
    np.testing.assert_allclose(pts["N_cross_mol_s_cm2"], pts["N_true"], rtol=0.1, atol=1e-12)
    model = cx.fit_crossover(pts)
    pred = model.flux_mol_s_cm2(pts["j_A_cm2"], pts["T_K"], pts["C_M_mol_L"])
    rel = np.sqrt(np.mean((pred - pts["N_true"]) ** 2)) / pts["N_true"].mean()
    assert rel < 0.02  # below the 2 % measurement noise
    assert model.fit["relative_rmse"] < 0.05
    assert model.E_x_K == pytest.approx(TRUE.E_x_K, rel=0.15)
    # zero at and beyond the limiting current, never negative
    jl = model.limiting_current_density(323.0, 0.5)
    assert model.flux_mol_s_cm2(np.array([jl, 2 * jl]), 323.0, 0.5).tolist() == [0.0, 0.0]


def test_json_round_trip(tmp_path):
    from dmfcflow.workflow_support import write_json

    path = tmp_path / "crossover.json"
    write_json(TRUE.to_dict(), path)
    back = cx.CrossoverModel.from_json(path)
    j, T, C = np.array([0.0, 0.03, 0.06]), np.array([300.0, 323.0, 340.0]), 1.0
    np.testing.assert_allclose(back.flux_mol_s_cm2(j, T, C), TRUE.flux_mol_s_cm2(j, T, C))
    # broadcasting: (n, 1) points x (m,) current densities
    assert back.flux_mol_s_cm2(j, T[:, None], C).shape == (3, 3)


def test_bad_inputs_are_named(tmp_path):
    with pytest.raises(cx.CrossoverError, match="co2_ppm"):
        cx.crossover_points(synthetic(TRUE, 2).drop(columns="co2_ppm"), AREA)
    (tmp_path / "bad.json").write_text('{"kx_ref": 1.0}')
    with pytest.raises(cx.CrossoverError, match="bad.json.*E_x_K"):
        cx.CrossoverModel.from_json(tmp_path / "bad.json")
