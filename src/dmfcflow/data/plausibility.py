"""Plausibility of polarization curves that pass the cell-by-cell checks of the contract.

:func:`check_curves` rejects curves that cannot be a fuel cell's (a run all at one
current density, a voltage that rises with current, a CO2 reading that never changes)
and warns about features that are possible but suspicious (a local voltage rise beyond
the noise, a power density no DMFC reaches, as when currents in A are given as
A/cm2). A polarization curve's voltage falls with current density: every loss term of
the paper's model (Sec. 2.1, eq. 1) grows with j.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

FILE = "polarization.csv"
# A rise of V with j is "beyond noise" above noise_allowance_V(sigma, n), and above
# RISE_FLOOR_V in any case (V).
RISE_FLOOR_V = 0.010
# Peak power density j*V above which the currents look like A rather than A/cm2
# (W/cm2): a plausibility bound for an air-fed DMFC (the shipped campaign peaks at
# 0.025 W/cm2; as A on its 9.48 cm2 cell it would read 0.24).
MAX_POWER_W_CM2 = 0.2


def noise_sigma_V(curves) -> float:
    """Robust voltage-noise estimate (V) from curves sorted by j, pooled over the runs.

    The second differences of a smooth curve sampled densely are noise, with variance
    6 sigma^2; their MAD (pooled, so that one bad point does not set it) estimates sigma.
    On sparse curves the curvature inflates it, which only makes the check lenient.
    """
    d2 = np.concatenate([np.diff(v, 2) for v in curves if len(v) >= 3] or [np.zeros(0)])
    if not len(d2):
        return 0.0
    return float(1.4826 * np.median(np.abs(d2 - np.median(d2))) / np.sqrt(6.0))


def noise_allowance_V(sigma: float, n: int) -> float:
    """Largest rise of V with j that noise alone explains on a curve of ``n`` points (V).

    The largest difference between two of n Gaussian samples, the range, is about
    ``2 sigma sqrt(2 ln n)``; two sigmas more keep a falling curve's noise clear of it.
    """
    return max(sigma * (2.0 * np.sqrt(2.0 * np.log(max(n, 2))) + 2.0), RISE_FLOOR_V)


def _lines(lines: np.ndarray) -> str:
    shown = ", ".join(str(int(x)) for x in lines[:5])
    return f"lines {shown}{', ...' if len(lines) > 5 else ''}"


def _check_run(run_id, j, v, lines, sigma, add, warnings: list[str]) -> None:
    """One run's curve: more than one current density, V not rising with j."""
    if np.unique(j).size == 1:
        add(
            FILE,
            f"run {run_id!r}: all {len(j)} points are at j = {j[0]:g} A/cm2 ({_lines(lines)}); "
            "a polarization curve needs points at two or more current densities",
            int(lines[0]),
            "j_A_cm2",
        )
        return
    order = np.argsort(j, kind="stable")
    j, v, lines = j[order], v[order], lines[order]
    lowest = np.minimum.accumulate(v)
    rise = v[1:] - lowest[:-1]
    k = int(np.argmax(rise)) + 1
    allowed = noise_allowance_V(sigma, len(v))
    if rise[k - 1] <= allowed:
        return
    i = int(np.flatnonzero(v[:k] == lowest[k - 1])[0])
    what = (
        f"run {run_id!r}: the voltage rises with current density by {1e3 * rise[k - 1]:.0f} mV, "
        f"from {v[i]:g} V at j = {j[i]:g} (line {lines[i]}) to {v[k]:g} V at j = {j[k]:g} "
        f"(line {lines[k]}), beyond the noise allowance of {1e3 * allowed:.0f} mV"
    )
    slope = np.polyfit(j, v, 1)[0]
    if slope > 0:
        add(
            FILE,
            f"{what}, and the whole curve rises ({slope:+.3g} V per A/cm2); a polarization "
            "curve falls as j rises: are j_A_cm2 and V_V swapped, or a sign wrong?",
            int(lines[k]),
            "V_V",
        )
    else:
        warnings.append(f"{FILE}: {what}; check that point (accepted)")


def _check_co2(pol: pd.DataFrame, lines: np.ndarray, add, warnings: list[str]) -> None:
    co2 = pol["co2_ppm"].to_numpy(dtype=float)
    if np.ptp(co2) == 0:
        value = "zero" if co2[0] == 0 else f"{co2[0]:g} ppm"
        add(
            FILE,
            f"co2_ppm is {value} on every row ({len(co2)} rows): no CO2 reading to fit "
            "the crossover model to; leave the column out if CO2 was not measured",
            int(lines[0]),
            "co2_ppm",
        )
        return
    flat = [str(r) for r, g in pol.groupby("run_id", sort=True)["co2_ppm"] if np.ptp(g) == 0]
    if flat:
        warnings.append(
            f"{FILE}: co2_ppm does not change along {len(flat)} run(s): {', '.join(flat)} "
            "(the crossover falls with current density; accepted)"
        )


def _check_power(pol: pd.DataFrame, lines: np.ndarray, cell: dict, warnings) -> None:
    power = pol["j_A_cm2"].to_numpy(dtype=float) * pol["V_V"].to_numpy(dtype=float)
    k = int(np.argmax(power))
    if power[k] <= MAX_POWER_W_CM2:
        return
    area = cell.get("active_area_cm2")
    advice = (
        f"if j_A_cm2 holds currents in A, divide it by active_area_cm2 = {area:g} cm2 "
        f"(cell.yaml), which gives a peak of {power[k] / area:.3g} W/cm2"
        if isinstance(area, (int, float)) and area > 0
        else "if j_A_cm2 holds currents in A, divide it by the active area"
    )
    warnings.append(
        f"{FILE}: the peak power density j*V = {power[k]:.3g} W/cm2 (run "
        f"{pol['run_id'].iloc[k]!r}, line {lines[k]}) is above the {MAX_POWER_W_CM2:g} W/cm2 "
        f"plausible for a DMFC; {advice} (accepted)"
    )


def check_curves(pol: pd.DataFrame, lines: np.ndarray, cell: dict, add) -> list[str]:
    """Check validated polarization rows; ``add(file, message, line, column)`` rejects.

    Returns the warnings (accepted, but recorded in the validation marker).
    """
    warnings: list[str] = []
    groups = pd.Series(np.arange(len(pol))).groupby(pol["run_id"].to_numpy(), sort=True)
    j_all = pol["j_A_cm2"].to_numpy(dtype=float)
    v_all = pol["V_V"].to_numpy(dtype=float)
    members = {run_id: idx.to_numpy() for run_id, idx in groups}
    sigma = noise_sigma_V(
        v_all[idx[np.argsort(j_all[idx], kind="stable")]] for idx in members.values()
    )
    for run_id, idx in members.items():
        _check_run(run_id, j_all[idx], v_all[idx], lines[idx], sigma, add, warnings)
    if "co2_ppm" in pol.columns:
        _check_co2(pol, lines, add, warnings)
    _check_power(pol, lines, cell, warnings)
    return warnings
