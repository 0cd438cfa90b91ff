"""Deterministic scan over a shared candidate grid: the exact optimum over the grid.

The model is evaluated once on ``candidates (N, 4) x j grid (m,)`` (voltage and
efficiency); every scenario with that current-density grid then reuses the matrices:

* regular deviation of each candidate, ``max_j |V - V_set| / V_set``, from the row
  maximum and minimum of V alone (so any number of V_set is one broadcast);
* the fewest sections that hold a band (greedy covering, optimal because "a section
  [j_a, j_b] can be held" is monotone in b; see :mod:`dmfcflow.strategy.reference`);
* for each number of sections K, the most efficient schedule that holds the band:
  dynamic programming over switch points on the grid,
  ``best[K][b] = max_a best[K-1][a] + S(a, b)`` with ``S(a, b)`` the best load-weighted
  efficiency integral over [j_a, j_b] of a candidate in the band on every grid point of it.
  Exact over the candidate grid; :func:`polish_efficiency` improves each section locally.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import minimize

from dmfcflow.strategy.batched import PointCache, batched_jacobian
from dmfcflow.strategy.objectives import (
    EfficiencyFn,
    cumulative_integral,
    eta_of,
    weight_normaliser,
)
from dmfcflow.strategy.problems import DecisionBounds, VoltageFn, relative_deviation
from dmfcflow.strategy.reference import blocked_voltage, candidate_grid, run_ends

#: Relative shrink of the band inside the SLSQP polish, so that the polished optimum (on
#: the band constraint) stays within the band after rounding.
POLISH_BAND_SHRINK = 1e-9


@dataclass
class GridScan:
    """Voltages ``V`` and efficiencies ``eta`` (N, m) of candidates ``X`` on grid ``j``.

    ``V`` decides the band (the nominal model, or the robust band edge of a robust kind);
    ``eta`` is always the efficiency model's own (nominal voltage, see
    :func:`~dmfcflow.strategy.objectives.eta_of`).
    ``weights`` are the load weights on ``j``; ``cum`` the cumulative weighted efficiency
    integral per candidate (invalid points contribute 0 there, and are never in band).
    """

    X: np.ndarray
    j: np.ndarray
    V: np.ndarray
    eta: np.ndarray
    weights: np.ndarray

    def __post_init__(self):
        self.valid = np.isfinite(self.eta)
        self.cum = cumulative_integral(np.where(self.valid, self.eta, 0.0), self.j, self.weights)
        self.Z = weight_normaliser(self.j, self.weights)
        Vf = np.where(np.isfinite(self.V), self.V, np.nan)
        allvalid = self.valid.all(axis=1) & np.isfinite(self.V).all(axis=1)
        self.V_max = np.where(allvalid, np.nanmax(Vf, axis=1), np.inf)
        self.V_min = np.where(allvalid, np.nanmin(Vf, axis=1), -np.inf)
        self.mean_eta = np.where(allvalid, self.cum[:, -1] / self.Z, np.nan)

    @classmethod
    def build(
        cls,
        voltage_fn: VoltageFn,
        efficiency_fn: EfficiencyFn,
        bounds: DecisionBounds,
        grid_points: int,
        j_grid,
        weights=None,
    ) -> GridScan:
        X = candidate_grid(bounds, grid_points)
        return cls.of_points(voltage_fn, efficiency_fn, X, j_grid, weights)

    @classmethod
    def of_points(cls, voltage_fn, efficiency_fn, X, j_grid, weights=None) -> GridScan:
        j = np.asarray(j_grid, dtype=float)
        V = blocked_voltage(voltage_fn, X, j)
        eta = eta_of(efficiency_fn, V, X, j, voltage_fn)
        w = np.ones_like(j) if weights is None else np.asarray(weights, dtype=float)
        return cls(np.asarray(X, dtype=float), j, V, eta, w)

    def regular_deviation(self, V_set_V) -> np.ndarray:
        """max |V - V_set| / V_set per candidate (fraction), (S, N) for S set points."""
        Vs = np.atleast_1d(np.asarray(V_set_V, dtype=float))[:, None]
        return np.maximum(self.V_max[None, :] - Vs, Vs - self.V_min[None, :]) / Vs

    def in_band(self, V_set_V: float, band: float) -> np.ndarray:
        """(N, m): candidate in the band (fraction ``band``) with a valid efficiency."""
        with np.errstate(invalid="ignore"):
            dev = np.abs(relative_deviation(self.V, V_set_V))
            return self.valid & (dev <= band)

    def section_table(self, inband: np.ndarray):
        """``S[a, b]``: best weighted eta integral on [j_a, j_b] in band; ``arg`` its candidate."""
        N, m = inband.shape
        # only candidates in band on at least one grid interval can hold a section
        useful = np.flatnonzero((inband[:, :-1] & inband[:, 1:]).any(axis=1))
        end = run_ends(inband[useful])
        cum = self.cum[useful]
        S = np.full((m, m), -np.inf)
        arg = np.full((m, m), -1, dtype=int)
        cols = np.arange(m)
        for a in range(m - 1):
            cand = np.flatnonzero(end[:, a] > a)
            if cand.size == 0:
                continue
            reach = end[cand, a]
            b = cols[a + 1 : int(reach.max()) + 1]  # the ends any candidate reaches
            val = cum[cand][:, b] - cum[cand, a : a + 1]
            val = np.where(b[None, :] <= reach[:, None], val, -np.inf)
            best = np.argmax(val, axis=0)
            S[a, b] = val[best, np.arange(b.size)]
            arg[a, b] = np.where(np.isfinite(S[a, b]), useful[cand[best]], -1)
        return S, arg

    def band_table(self, V_set_V: float, band: float):
        """:meth:`section_table` of the band (read-only). The last one is kept: a front and
        a certification ask for the schedules of one band for several section counts."""
        key = (float(V_set_V), float(band))
        last = self.__dict__.get("_last_band_table")
        if last is None or last[0] != key:
            tables = self.section_table(self.in_band(V_set_V, band))
            for table in tables:
                table.setflags(write=False)
            last = self._last_band_table = (key, tables)
        return last[1]

    def best_schedules(self, V_set_V: float, band: float, max_sections: int) -> list[dict]:
        """For K = 1..max_sections: the most efficient schedule of K sections in the band.

        Each entry: ``{"n_sections", "mean_eta" (None if impossible), "sections"}`` with
        sections ``(candidate, i_start, i_end)``.
        """
        S, arg = self.band_table(V_set_V, band)
        m = self.j.size
        best = np.full(m, -np.inf)
        best[0] = 0.0
        back = []
        out = []
        for K in range(1, int(max_sections) + 1):
            total = best[:, None] + S  # (a, b)
            a_star = np.argmax(total, axis=0)
            new = total[a_star, np.arange(m)]
            back.append(a_star)
            best = new
            if not np.isfinite(best[m - 1]):
                out.append({"n_sections": K, "mean_eta": None, "sections": []})
                continue
            sections, b = [], m - 1
            for k in range(K - 1, -1, -1):
                a = int(back[k][b])
                sections.append((int(arg[a, b]), a, b))
                b = a
            out.append(
                {
                    "n_sections": K,
                    "mean_eta": float(best[m - 1] / self.Z),
                    "sections": sections[::-1],
                }
            )
        return out


def polish_efficiency(
    voltage_fn: VoltageFn,
    efficiency_fn: EfficiencyFn,
    bounds: DecisionBounds,
    j,
    weights,
    V_set_V: float,
    band: float,
    x0,
):
    """Locally maximise the weighted eta integral over grid ``j`` subject to the band (SLSQP).

    Returns ``(x, integral)`` of the better of ``x0`` and the polished point (feasible only);
    deterministic. Integral in weight x A/cm2 (divide by the normaliser for a mean).
    """
    span = bounds.xu - bounds.xl
    j = np.asarray(j, dtype=float)
    w = np.asarray(weights, dtype=float)

    def to_x(u):
        return bounds.xl + np.clip(u, 0.0, 1.0) * span

    steps = 0.5 * np.diff(j)

    def values(U):
        """(integral, deviations, all eta valid) of each point of U (k, 4), one model call."""
        x = to_x(U)
        V = np.asarray(voltage_fn(x, j), dtype=float)
        eta = eta_of(efficiency_fn, V, x, j, voltage_fn)
        out = []
        for V_r, eta_r in zip(V, eta, strict=True):
            integral = float(np.sum(steps * (w[:-1] * eta_r[:-1] + w[1:] * eta_r[1:])))
            out.append(
                (integral, relative_deviation(V_r, V_set_V), bool(np.all(np.isfinite(eta_r))))
            )
        return out

    # SLSQP asks for objective and constraint at each u; a gradient's points in one call
    evaluate = PointCache(values)

    def feasible_value(u):
        integral, dev, ok = evaluate(u)
        # strictly inside the band as the strategies report it (percent of V_set)
        return integral if ok and np.all(100.0 * np.abs(dev) <= 100.0 * band) else -np.inf

    u0 = (np.asarray(x0, dtype=float) - bounds.xl) / span
    f0 = feasible_value(u0)

    def fun(u):
        val, _, ok = evaluate(u)
        return -val if ok else 1e3

    def margin(u):
        _, dev, ok = evaluate(u)
        d = np.where(np.isfinite(dev), dev, 10.0)
        held = band * (1.0 - POLISH_BAND_SHRINK)
        return np.concatenate([held - d, held + d]) if ok else -np.ones(2 * d.size)

    bounds_u = [(0.0, 1.0)] * 4
    res = minimize(
        fun,
        u0,
        method="SLSQP",
        bounds=bounds_u,
        constraints=[
            {"type": "ineq", "fun": margin, "jac": batched_jacobian(margin, evaluate, bounds_u)}
        ],
        options={"maxiter": 200, "ftol": 1e-12, "workers": evaluate.map},
    )
    u1 = np.clip(res.x, 0.0, 1.0)
    f1 = feasible_value(u1)
    return (to_x(u1), f1) if f1 > f0 else (to_x(u0), f0)
