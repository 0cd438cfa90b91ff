"""Figures of the strategy stage (paper Fig. 4 and Fig. 7 style) and convergence."""

from __future__ import annotations

from collections.abc import Iterable, Mapping

import pandas as pd

from dmfcflow.report import plotting  # noqa: F401  (shared style)
from dmfcflow.report.plotting import COLORS, plt
from dmfcflow.strategy.problems import Scenario
from dmfcflow.strategy.types import Strategy


def _band(ax, scenario: Scenario):
    lo = scenario.V_set_V * (1 - scenario.band_pct / 100)
    hi = scenario.V_set_V * (1 + scenario.band_pct / 100)
    ax.axhspan(lo, hi, color="0.85", alpha=0.6, lw=0, label=f"$\\pm${scenario.band_pct:g} % band")
    ax.axhline(scenario.V_set_V, color="0.4", lw=0.8, ls=":")


def _plot_pieces(ax, frame: pd.DataFrame, label: str, color, ls="-"):
    first = True
    for _, piece in frame.groupby("section", sort=True):
        # V <= 0 is not a result (past the limiting current): never drawn
        V = piece["V_V"].where(piece["V_V"] > 0)
        ax.plot(piece["j_A_cm2"], V, color=color, ls=ls, label=label if first else None)
        first = False


def strategies_figure(curves: pd.DataFrame, scenario: Scenario):
    """Top: the unoptimised cases; bottom: regular (GA, PSO) and adaptive (GA, PSO)."""
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(5.0, 6.0), sharex=True)
    cases = curves[curves["algorithm"] == "none"]
    for k, (name, grp) in enumerate(cases.groupby("strategy", sort=True)):
        _plot_pieces(top, grp, name.replace("_", " ").capitalize(), COLORS[k % len(COLORS)])
    _band(top, scenario)
    top.set_ylabel("V (V)")
    top.set_title(f"{scenario.name}: unoptimised cases")
    top.legend(loc="best")
    styles = {
        ("regular", "GA"): (COLORS[0], "-"),
        ("regular", "PSO"): (COLORS[0], "--"),
        ("adaptive", "GA"): (COLORS[1], "-"),
        ("adaptive", "PSO"): (COLORS[2], "--"),
    }
    for (strategy, algorithm), (color, ls) in styles.items():
        grp = curves[(curves["strategy"] == strategy) & (curves["algorithm"] == algorithm)]
        if len(grp):
            _plot_pieces(bottom, grp, f"{strategy.capitalize()} ({algorithm})", color, ls)
    _band(bottom, scenario)
    bottom.set_xlabel("j (A/cm$^2$)")
    bottom.set_ylabel("V (V)")
    bottom.set_title("optimised strategies")
    bottom.legend(loc="best")
    return fig


def scenarios_figure(
    curves_by_scenario: Mapping[str, pd.DataFrame], scenarios: Mapping[str, Scenario]
):
    """One panel per scenario: the adaptive strategies (GA, PSO) within their band (Fig. 7)."""
    names = sorted(curves_by_scenario)
    fig, axes = plt.subplots(1, len(names), figsize=(4.0 * len(names), 3.4), squeeze=False)
    for ax, name in zip(axes[0], names, strict=True):
        curves = curves_by_scenario[name]
        scenario = scenarios[name]
        for algorithm, color, ls in (("GA", COLORS[1], "-"), ("PSO", COLORS[2], "--")):
            grp = curves[(curves["strategy"] == "adaptive") & (curves["algorithm"] == algorithm)]
            if len(grp):
                _plot_pieces(ax, grp, f"Adaptive ({algorithm})", color, ls)
        _band(ax, scenario)
        ax.set_title(
            f"{name}: $\\pm${scenario.band_pct:g} %, "
            f"[{scenario.j_min_A_cm2:g}, {scenario.j_max_A_cm2:g}] A/cm$^2$"
        )
        ax.set_xlabel("j (A/cm$^2$)")
        ax.set_ylabel("V (V)")
        ax.legend(loc="best", fontsize=7)
    return fig


def convergence_figure(strategies: Iterable[Strategy]):
    """Best objective against evaluations: regular (left) and adaptive per section (right)."""
    fig, (left, right) = plt.subplots(1, 2, figsize=(8.0, 3.2))
    colors = {"GA": COLORS[0], "PSO": COLORS[1]}
    for strat in sorted(strategies, key=lambda s: (s.kind, s.algorithm)):
        hist = pd.DataFrame(strat.history)
        if hist.empty:
            continue
        if "section" not in hist:
            hist["section"] = 0
        # the run that produced the result: the last attempt of each section
        last = hist.groupby("section")["attempt"].transform("max")
        hist = hist[(hist["attempt"] == last) & (hist["cv_best"] <= 0)]
        color = colors.get(strat.algorithm, COLORS[2])
        if strat.kind == "regular":
            left.plot(hist["n_evaluations"], hist["f_best"], color=color, label=strat.algorithm)
        else:
            for k, (_, grp) in enumerate(hist.groupby("section", sort=True)):
                right.plot(
                    grp["n_evaluations"],
                    grp["f_best"],
                    color=color,
                    ls=["-", "--", ":", "-."][k % 4],
                    label=f"{strat.algorithm} section {k + 1}",
                )
    left.set_xlabel("evaluations")
    left.set_ylabel("largest |deviation| (%)")
    left.set_title("regular")
    right.set_xlabel("evaluations (per section)")
    right.set_ylabel("eq. 2 objective")
    right.set_yscale("log")
    right.set_title("adaptive")
    for ax in (left, right):
        ax.legend(loc="best")
    return fig
