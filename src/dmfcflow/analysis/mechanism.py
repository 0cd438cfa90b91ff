"""Why the adaptive strategy works: methanol at the diffusion/catalyst-layer interface.

The paper (section 4.2, Figs. 5-6) compares the interface methanol concentration of the
regular and the adaptive strategy at j_min, at the adjustment (before and after it) and
at j_max. Here the virtual bench's along-channel model (N segments of the serpentine at
one cell voltage) plays the role of the paper's 3-D CFD model; the facet average and
standard deviation become the mean and (population) standard deviation over the
equal-area segments, in mol/L.

Evaluation points, per algorithm:

* adaptive: ``j_min`` (first section), for each adjustment ``k`` the switch current
  density ``j_s = j_start`` of section k+1 with the operating point of section k
  (``switch_k_before``) and of section k+1 (``switch_k_after``), and ``j_max`` (last
  section);
* regular: its one operating point at ``j_min``, at every adaptive switch current
  density (``switch_k``) and at ``j_max``, so both strategies are compared at the same j.

``section`` numbers the adaptive sections from 0, as in ``curves.csv``.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from dmfcflow.errors import DmfcflowError

OPERATING_POINT = ("T_K", "C_M_mol_L", "F_M_ccm", "F_A_sccm")
POINT_COLUMNS = ("strategy", "algorithm", "status", "point", "order", "section", "j_A_cm2")
MECHANISM_COLUMNS = (
    *POINT_COLUMNS,
    *OPERATING_POINT,
    "V_V",
    "limited",
    "c_interface_mean_mol_L",
    "c_interface_std_mol_L",
    "c_interface_min_mol_L",
    "c_interface_max_mol_L",
    "c_channel_outlet_mol_L",
    "j_local_std_A_cm2",
    "N_cross_mol_s_cm2",
    "co2_ppm",
)
PROFILE_COLUMNS = (
    "strategy",
    "algorithm",
    "point",
    "order",
    "j_A_cm2",
    "segment",
    "x",
    "c_interface_mol_L",
    "c_channel_mol_L",
    "j_local_A_cm2",
)


class StrategyFormatError(DmfcflowError):
    """A strategy document that lacks what the mechanism analysis needs."""


def _operating_point(doc: dict, where: str) -> tuple[float, float, float, float] | None:
    op = doc.get("operating_point")
    if not isinstance(op, dict):
        return None
    try:
        values = tuple(float(op[name]) for name in OPERATING_POINT)
    except (KeyError, TypeError, ValueError) as err:
        raise StrategyFormatError(
            f"{where}: operating_point needs numeric {list(OPERATING_POINT)} ({err})"
        ) from err
    return values if all(np.isfinite(values)) else None


def _number(doc: dict, key: str, where: str) -> float:
    try:
        return float(doc[key])
    except (KeyError, TypeError, ValueError) as err:
        raise StrategyFormatError(f"{where}: needs a numeric {key} ({err!r})") from err


def _row(strategy, algorithm, status, point, order, section, j, op):
    return {
        "strategy": strategy,
        "algorithm": algorithm,
        "status": status,
        "point": point,
        "order": order,
        "section": section,
        "j_A_cm2": float(j),
        **dict(zip(OPERATING_POINT, op, strict=True)),
    }


def switch_current_densities(adaptive: dict, where: str = "adaptive strategy") -> list[float]:
    """Current densities of the adjustments: j_start of every section after the first."""
    sections = adaptive.get("sections") or []
    return [
        _number(sec, "j_start_A_cm2", f"{where} sections[{i}]")
        for i, sec in enumerate(sections[1:], start=1)
    ]


def evaluation_points(regular: dict, adaptive: dict, algorithm: str | None = None) -> pd.DataFrame:
    """The operating points at which the bench is run (see module docstring).

    ``regular`` and ``adaptive`` are the strategy JSON documents of one algorithm
    (interface #5). A strategy without a usable operating point/sections contributes no
    rows (its status says why).
    """
    algorithm = algorithm or adaptive.get("algorithm") or regular.get("algorithm") or "none"
    rows = []
    sections = adaptive.get("sections") or []
    where_a = f"adaptive_{algorithm}.json"
    ops = []
    for i, sec in enumerate(sections):
        op = _operating_point(sec, f"{where_a} sections[{i}]")
        if op is None:
            raise StrategyFormatError(f"{where_a}: sections[{i}] has no usable operating_point")
        ops.append(op)
    switches = switch_current_densities(adaptive, where_a)
    op_r = _operating_point(regular, f"regular_{algorithm}.json")
    if op_r is not None:
        status_r = str(regular.get("status", "ok"))
        j_lo = float(regular.get("j_min_A_cm2", adaptive.get("j_min_A_cm2", np.nan)))
        j_hi = float(regular.get("j_max_A_cm2", adaptive.get("j_max_A_cm2", np.nan)))
        rows.append(_row("regular", algorithm, status_r, "j_min", 0, 0, j_lo, op_r))
        for k, j_s in enumerate(switches, start=1):
            rows.append(
                _row("regular", algorithm, status_r, f"switch_{k}", 2 * k - 1, 0, j_s, op_r)
            )
        rows.append(
            _row("regular", algorithm, status_r, "j_max", 2 * len(switches) + 1, 0, j_hi, op_r)
        )
    status_a = str(adaptive.get("status", "ok"))
    if sections:
        j_lo = _number(sections[0], "j_start_A_cm2", f"{where_a} sections[0]")
        j_hi = _number(sections[-1], "j_end_A_cm2", f"{where_a} sections[{len(ops) - 1}]")
        rows.append(_row("adaptive", algorithm, status_a, "j_min", 0, 0, j_lo, ops[0]))
        for k, j_s in enumerate(switches, start=1):
            rows.append(
                _row(
                    "adaptive",
                    algorithm,
                    status_a,
                    f"switch_{k}_before",
                    2 * k - 1,
                    k - 1,
                    j_s,
                    ops[k - 1],
                )
            )
            rows.append(
                _row("adaptive", algorithm, status_a, f"switch_{k}_after", 2 * k, k, j_s, ops[k])
            )
        rows.append(
            _row(
                "adaptive",
                algorithm,
                status_a,
                "j_max",
                2 * len(switches) + 1,
                len(ops) - 1,
                j_hi,
                ops[-1],
            )
        )
    return pd.DataFrame(rows, columns=[*POINT_COLUMNS, *OPERATING_POINT])


def interface_statistics(c_interface_mol_L) -> dict[str, float]:
    """Mean, population std, min and max of the segment interface concentrations, mol/L."""
    c = np.asarray(c_interface_mol_L, dtype=float)
    if c.size == 0 or not np.all(np.isfinite(c)):
        nan = float("nan")
        return {"mean": nan, "std": nan, "min": nan, "max": nan}
    return {
        "mean": float(np.mean(c)),
        "std": float(np.std(c)),
        "min": float(np.min(c)),
        "max": float(np.max(c)),
    }


def evaluate_points(points: pd.DataFrame, simulate, **simulate_kwargs):
    """Run ``simulate`` (the bench's steady state) at every point.

    ``simulate(T_K, C_M_mol_L, F_M_ccm, F_A_sccm, j_A_cm2, **simulate_kwargs)`` returns an
    object with ``V_V``, ``limited``, ``N_cross_mol_s_cm2``, ``co2_ppm``, ``x``,
    ``j_local_A_cm2``, ``c_channel_mol_L`` and ``c_interface_mol_L`` (interface #2).
    Returns ``(table, profiles)``: one row per point with the interface statistics, and
    one row per point and channel segment.
    """
    table, profiles = [], []
    for rec in points.to_dict("records"):
        state = simulate(*(rec[c] for c in OPERATING_POINT), rec["j_A_cm2"], **simulate_kwargs)
        c_int = np.asarray(state.c_interface_mol_L, dtype=float)
        c_ch = np.asarray(state.c_channel_mol_L, dtype=float)
        j_loc = np.asarray(state.j_local_A_cm2, dtype=float)
        x = np.asarray(state.x, dtype=float)
        stats = interface_statistics(c_int)
        table.append(
            {
                **rec,
                "V_V": float(state.V_V),
                "limited": bool(state.limited),
                "c_interface_mean_mol_L": stats["mean"],
                "c_interface_std_mol_L": stats["std"],
                "c_interface_min_mol_L": stats["min"],
                "c_interface_max_mol_L": stats["max"],
                "c_channel_outlet_mol_L": float(c_ch[-1]) if c_ch.size else float("nan"),
                "j_local_std_A_cm2": float(np.std(j_loc)) if j_loc.size else float("nan"),
                "N_cross_mol_s_cm2": float(state.N_cross_mol_s_cm2),
                "co2_ppm": float(state.co2_ppm),
            }
        )
        for seg in range(x.size):
            profiles.append(
                {
                    "strategy": rec["strategy"],
                    "algorithm": rec["algorithm"],
                    "point": rec["point"],
                    "order": rec["order"],
                    "j_A_cm2": rec["j_A_cm2"],
                    "segment": seg + 1,
                    "x": float(x[seg]),
                    "c_interface_mol_L": float(c_int[seg]),
                    "c_channel_mol_L": float(c_ch[seg]),
                    "j_local_A_cm2": float(j_loc[seg]),
                }
            )
    return (
        pd.DataFrame(table, columns=list(MECHANISM_COLUMNS)),
        pd.DataFrame(profiles, columns=list(PROFILE_COLUMNS)),
    )


def mechanism_analysis(strategies: list[tuple[dict, dict]], simulate, **simulate_kwargs):
    """Points and bench results for several (regular, adaptive) pairs, e.g. one per algorithm."""
    frames = [evaluation_points(reg, ada) for reg, ada in strategies]
    frames = [f for f in frames if not f.empty]
    points = (
        pd.concat(frames, ignore_index=True)
        if frames
        else pd.DataFrame(columns=[*POINT_COLUMNS, *OPERATING_POINT])
    )
    return evaluate_points(points, simulate, **simulate_kwargs)


def _location(point: str) -> str:
    return point.removesuffix("_before").removesuffix("_after")


def plot_mechanism(table: pd.DataFrame, path, title: str = "") -> None:
    """Mean and standard deviation of the interface concentration vs j (paper Fig. 6)."""
    from dmfcflow.report.plotting import plt, savefig

    fig, axes = plt.subplots(1, 2, figsize=(10, 3.8))
    colours = {"regular": "C0", "adaptive": "C1"}
    algorithms = list(dict.fromkeys(table["algorithm"]))
    for (strategy, algorithm), group in table.groupby(["strategy", "algorithm"], sort=False):
        g = group.sort_values("order", kind="stable")
        k = algorithms.index(algorithm)
        style = dict(
            color=colours.get(strategy, "C2"),
            marker="osd^"[k % 4],
            ls=["-", "--", ":", "-."][k % 4],
            ms=4,
            label=f"{strategy} ({algorithm})",
        )
        axes[0].plot(g["j_A_cm2"], g["c_interface_mean_mol_L"], **style)
        axes[1].plot(g["j_A_cm2"], g["c_interface_std_mol_L"], **style)
    axes[0].set(xlabel="j (A/cm²)", ylabel="mean c_interface (mol/L)", title="(a) Mean")
    axes[1].set(xlabel="j (A/cm²)", ylabel="std of c_interface (mol/L)", title="(b) Std")
    axes[0].legend(fontsize=7)
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    savefig(fig, path)


def plot_profiles(profiles: pd.DataFrame, path, title: str = "") -> None:
    """Interface concentration along the channel at every evaluation point (cf. Fig. 5)."""
    from dmfcflow.report.plotting import plt, savefig

    algorithms = list(dict.fromkeys(profiles["algorithm"])) or ["none"]
    locations = list(
        dict.fromkeys(_location(p) for p in profiles.sort_values("order", kind="stable")["point"])
    ) or ["none"]
    fig, axes = plt.subplots(
        len(algorithms),
        len(locations),
        figsize=(2.8 * len(locations) + 1, 2.6 * len(algorithms) + 0.6),
        squeeze=False,
        sharey=True,
    )
    colours = {"regular": "C0", "adaptive": "C1"}
    dashes = {"": "-", "before": "-", "after": ":"}
    for r, algorithm in enumerate(algorithms):
        for c, loc in enumerate(locations):
            ax = axes[r, c]
            sub = profiles[(profiles["algorithm"] == algorithm)]
            sub = sub[sub["point"].map(_location) == loc]
            for (strategy, point), g in sub.groupby(["strategy", "point"], sort=False):
                when = point.rsplit("_", 1)[-1] if point.endswith(("_before", "_after")) else ""
                ax.plot(
                    g["x"],
                    g["c_interface_mol_L"],
                    ls=dashes[when],
                    color=colours.get(strategy, "C2"),
                    label=f"{strategy} {when}".strip(),
                )
            if len(sub):
                j = sub["j_A_cm2"].iloc[0]
                ax.set_title(f"{algorithm}: {loc}, j = {j:.4g} A/cm²", fontsize=8)
                ax.legend(fontsize=6)
            else:
                ax.set_title(f"{algorithm}: {loc}", fontsize=8)
                ax.text(
                    0.5,
                    0.5,
                    "no point\n(strategy infeasible)",
                    ha="center",
                    va="center",
                    transform=ax.transAxes,
                    fontsize=7,
                    color="0.4",
                )
            if r == len(algorithms) - 1:
                ax.set_xlabel("position along channel (inlet 0 → outlet 1)")
            if c == 0:
                ax.set_ylabel("c_interface (mol/L)")
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    savefig(fig, path)
