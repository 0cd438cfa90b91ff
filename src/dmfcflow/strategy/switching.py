"""Exact switch points of a K-section schedule for given operating points (dynamic programming).

For K operating points in a fixed order, section k holds point k on grid indices
[a_k, a_{k+1}] (a_0 = 0, a_K = m - 1, a_k < a_{k+1}; a switch point closes one section and
opens the next). Given the points, the best switch indices are a shortest-path problem
over the current-density grid, solved exactly by dynamic programming:

* ``W[k, a, b]``: worst band violation of point k on [j_a, j_b] (<= 0: in band);
* ``S[k, a, b]``: its load-weighted efficiency integral there;
* least infeasible switches: ``g_k(b) = min_a max(g_{k-1}(a), W[k, a, b])``; the schedule
  holds the band iff ``g_K(m - 1) <= 0``;
* most efficient switches in band: ``f_k(b) = max_{a: W[k, a, b] <= 0} f_{k-1}(a) + S[k, a, b]``.

The optimisers of :mod:`dmfcflow.strategy.efficient` then search the 4 K continuous
variables only, and every candidate is scored with its best switch points, the same
switch-point optimisation as the reference's grid scan (:mod:`dmfcflow.strategy.scan`).
Everything is vectorised over n candidate schedules: arrays (n, K, m, m).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from dmfcflow.strategy.objectives import cumulative_integral


def section_tables(viol, eta, j, weights) -> tuple[np.ndarray, np.ndarray]:
    """``W`` and ``S`` (n, K, m, m) from violations and eta (n, K, m) on grid ``j`` (m,).

    Entries with b <= a are +inf (W) and -inf (S). Invalid eta (NaN) must already be a
    violation in ``viol``; it contributes 0 to ``S``.
    """
    viol = np.asarray(viol, dtype=float)
    n, K, m = viol.shape
    W = np.full((n, K, m, m), np.inf)
    for a in range(m - 1):
        W[:, :, a, a + 1 :] = np.maximum.accumulate(viol[:, :, a:], axis=-1)[..., 1:]
    cum = cumulative_integral(np.where(np.isfinite(eta), eta, 0.0), j, weights)
    upper = np.triu(np.ones((m, m), dtype=bool), k=1)
    S = np.where(upper, cum[..., None, :] - cum[..., :, None], -np.inf)
    return W, S


@dataclass
class Switching:
    """Per candidate: worst violation ``G`` (n,), efficiency integral ``total`` (n,) and the
    switch indices ``idx`` (n, K + 1) of its best schedule (the most efficient in band,
    else the least infeasible)."""

    G: np.ndarray
    total: np.ndarray
    idx: np.ndarray


def best_switches(W: np.ndarray, S: np.ndarray) -> Switching:
    """Optimal switch indices for each candidate from :func:`section_tables` (exact)."""
    n, K, m, _ = W.shape
    rows = np.arange(n)
    g = np.full((n, m), np.inf)
    g[:, 0] = -np.inf
    f = np.full((n, m), -np.inf)
    f[:, 0] = 0.0
    back_g, back_f = [], []
    for k in range(K):
        cand_g = np.maximum(g[:, :, None], W[:, k])  # (n, a, b)
        a_g = np.argmin(cand_g, axis=1)
        g = np.take_along_axis(cand_g, a_g[:, None, :], axis=1)[:, 0]
        cand_f = np.where(W[:, k] <= 0.0, f[:, :, None] + S[:, k], -np.inf)
        a_f = np.argmax(cand_f, axis=1)
        f = np.take_along_axis(cand_f, a_f[:, None, :], axis=1)[:, 0]
        back_g.append(a_g)
        back_f.append(a_f)
    G = g[:, m - 1]
    feasible = G <= 0.0
    idx = np.empty((n, K + 1), dtype=int)
    idx[:, K] = m - 1
    total = np.zeros(n)
    for k in range(K - 1, -1, -1):
        b = idx[:, k + 1]
        idx[:, k] = np.where(feasible, back_f[k][rows, b], back_g[k][rows, b])
        total += S[rows, k, idx[:, k], b]
    return Switching(G, total, idx)


#: Rounds of single switch-point moves in :func:`polish_schedule` (each round tries every
#: switch in both directions, a run of one-grid-step moves while they pay).
SWITCH_MOVE_ROUNDS = 4


def polish_schedule(
    voltage_fn, efficiency_fn, bounds, j, weights, V_set_V: float, band: float, points, idx
):
    """Local polish of a K-section schedule, shared by GA, PSO and the reference.

    SLSQP of each section's operating point with its switch points fixed
    (:func:`~dmfcflow.strategy.scan.polish_efficiency`), then single switch points moved
    one grid step at a time, both neighbouring sections re-polished, while the efficiency
    integral grows (block coordinate ascent; at most :data:`SWITCH_MOVE_ROUNDS` rounds;
    deterministic). Returns ``(points, idx, integrals)``: the K points (4,), the K + 1
    switch indices and each section's weighted eta integral (-inf: not in band).
    """
    from dmfcflow.strategy.scan import polish_efficiency

    j = np.asarray(j, dtype=float)
    w = np.asarray(weights, dtype=float)
    done: dict = {}  # a switch moved back re-polishes a section from the same point

    def polish(x, a, b):
        key = (np.asarray(x, dtype=float).tobytes(), a, b)
        if key not in done:
            done[key] = polish_efficiency(
                voltage_fn, efficiency_fn, bounds, j[a : b + 1], w[a : b + 1], V_set_V, band, x
            )
        return done[key]

    idx = [int(i) for i in idx]
    pts, vals = [], []
    for k, x in enumerate(points):
        x1, v1 = polish(np.asarray(x, dtype=float), idx[k], idx[k + 1])
        pts.append(x1)
        vals.append(v1)
    if len(pts) == 1 or not np.all(np.isfinite(vals)):
        return pts, idx, vals
    for _ in range(SWITCH_MOVE_ROUNDS):
        moved = False
        for s in range(1, len(pts)):
            for step in (-1, 1):
                while idx[s - 1] < idx[s] + step < idx[s + 1]:
                    t = idx[s] + step
                    left, v_left = polish(pts[s - 1], idx[s - 1], t)
                    right, v_right = polish(pts[s], t, idx[s + 1])
                    gain = v_left + v_right - (vals[s - 1] + vals[s])
                    if not gain > 1e-12 * abs(sum(vals)):
                        break
                    pts[s - 1 : s + 1], vals[s - 1 : s + 1] = [left, right], [v_left, v_right]
                    idx[s] = t
                    moved = True
        if not moved:
            break
    return pts, idx, vals
