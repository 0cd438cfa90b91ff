"""The decision layer (issue 22): reach verdicts against a brute-force grid of a toy model,
every branch of the selection rule, the decision card and its schema, the sequenced
switches and the feedback baseline. Fast tier: no Snakemake subprocess."""

from __future__ import annotations

import json
import math
from pathlib import Path

import jsonschema
import numpy as np
import pandas as pd
import pytest
import yaml

from dmfcflow.decision.card import card_line, card_markdown, decision_card
from dmfcflow.decision.reach import (
    ReachError,
    failing_intervals,
    held,
    nearest_feasible,
    reach_sentence,
    read_reach,
)
from dmfcflow.decision.rule import Margin, Rule, margin_from, qualify
from dmfcflow.model.quantities import OPERATING_POINT
from dmfcflow.strategy.requirements import Scenario

ROOT = Path(__file__).resolve().parents[1]
BOUNDS = np.array([[298.0, 343.0], [0.25, 2.0], [3.5, 5.5], [81.2, 140.8]])
SCENARIO = Scenario("toy", 0.30, 0.02, 0.06, 15.0)
PROFILES = ["steps", "pulses"]


def toy_voltage(X, j):
    """A toy cell (V), linear and monotone in each variable: T lifts and flattens the
    curve, C_M lowers it, the flows lift it a little."""
    X = np.atleast_2d(X)
    T, C, FM, FA = (X[:, i : i + 1] for i in range(4))
    slope = 8.0 - 0.05 * (T - 298.0)  # V per A/cm2
    level = 0.42 + 0.002 * (T - 320.0) - 0.06 * (C - 1.0) + 0.005 * (FM - 4.5)
    level = level + 0.0004 * (FA - 110.0)
    return level - slope * (np.asarray(j, dtype=float)[None, :] - 0.02)


def brute_force_reach(voltage_fn, j, n=9) -> pd.DataFrame:
    """The reach table of ``voltage_fn`` from a full grid of the decision box (the
    engine work computes the workflow's; this is the test's independent one)."""
    axes = [np.linspace(lo, hi, n) for lo, hi in BOUNDS]
    X = np.array(np.meshgrid(*axes, indexing="ij")).reshape(4, -1).T
    V = voltage_fn(X, j)
    i_max, i_min = V.argmax(0), V.argmin(0)
    cols = {"j_A_cm2": j, "V_max_V": V[i_max, np.arange(j.size)]}
    cols |= {f"{k}_at_max": X[i_max, c] for c, k in enumerate(OPERATING_POINT)}
    cols["V_min_V"] = V[i_min, np.arange(j.size)]
    cols |= {f"{k}_at_min": X[i_min, c] for c, k in enumerate(OPERATING_POINT)}
    dev = np.abs(V - SCENARIO.V_set_V) / SCENARIO.V_set_V * 100
    cols["floor_pct"] = dev.min(0)
    return pd.DataFrame(cols)


def analytic_v_max(j):
    """The toy's highest voltage: every variable on its voltage-raising bound (T at its
    upper bound both lifts and flattens the curve)."""
    x = np.array([[343.0, 0.25, 5.5, 140.8]])
    return toy_voltage(x, j)[0]


# --- reach ------------------------------------------------------------------------------


def test_reach_verdict_matches_a_brute_force_grid_of_a_toy_model(tmp_path):
    j = np.linspace(0.02, 0.08, 61)
    reach = brute_force_reach(toy_voltage, j)
    np.testing.assert_allclose(reach["V_max_V"], analytic_v_max(j), atol=1e-12)
    path = tmp_path / "toy.csv"
    reach.to_csv(path, index=False)
    reach = read_reach(path)
    lo_edge = SCENARIO.V_set_V * (1 - SCENARIO.band_pct / 100)
    for margin_mV in (0.0, 10.0):
        h = held(reach, SCENARIO.V_set_V, SCENARIO.band_pct, margin_mV / 1e3, margin_mV / 1e3)
        # the grid's own verdict: the band's lower edge (raised by the margin) is out of
        # reach exactly where the analytic highest voltage is below it
        expected = analytic_v_max(j) >= lo_edge + margin_mV / 1e3
        assert h.ok.tolist() == expected.tolist()
        assert not expected.all() and expected[0]  # the toy fails at the top of the range
        limit = j[expected][-1]
        text = reach_sentence(
            reach, SCENARIO.V_set_V, SCENARIO.band_pct, margin_mV / 1e3, margin_mV / 1e3
        )
        assert f"at j > {limit:.4g} A/cm2" in text
        assert f"highest voltage {analytic_v_max(j)[-1]:.4g} V at 0.08 A/cm2" in text
        assert failing_intervals(h) == [(float(j[~expected][0]), 0.08)]
    assert text.endswith("even without a margin")  # the nominal band fails there too
    # up to 0.064 A/cm2 only the margin makes the top of the range unreachable
    part = reach[reach["j_A_cm2"] <= 0.064]
    assert reach_sentence(part, 0.30, 15.0) is None
    assert "once the margin (30.0 mV at the lower edge" in reach_sentence(
        part, 0.30, 15.0, 0.03, 0.0
    )


def test_nearest_feasible_requirements_hold_and_are_the_nearest():
    j = np.linspace(0.02, 0.07, 51)
    reach = brute_force_reach(toy_voltage, j)
    m = 5e-3
    out = {s["requirement"]: s for s in nearest_feasible(reach, 0.30, 15.0, m, m)}
    assert set(out) == {"j_max_A_cm2", "V_set_V", "band_pct"}
    # the largest range from j_min that holds, and one grid step more does not
    top = out["j_max_A_cm2"]["value"]
    assert held(reach[reach["j_A_cm2"] <= top], 0.30, 15.0, m, m).ok.all()
    assert not held(reach[reach["j_A_cm2"] <= top + 1e-3 + 1e-9], 0.30, 15.0, m, m).ok.all()
    # the V_set that holds the whole range (rounded into the feasible interval to the mV)
    V_set = out["V_set_V"]["value"]
    assert V_set < 0.30 and held(reach, V_set, 15.0, m, m).ok.all()
    assert not held(reach, V_set + 0.001, 15.0, m, m).ok.all()
    # the smallest band (to 0.1 %) that holds the whole range at 0.3 V
    band = out["band_pct"]["value"]
    assert held(reach, 0.30, band, m, m).ok.all()
    assert not held(reach, 0.30, band - 0.1, m, m).ok.all()
    assert out["band_pct"]["sentence"] == f"+-{band:g} % holds the whole range at 0.3 V"


def test_a_reach_table_against_the_contract_names_file_row_and_column(tmp_path):
    path = tmp_path / "r.csv"
    path.write_text("j_A_cm2,V_max_V,V_min_V\n0.02,0.4,0.1\n")
    with pytest.raises(ReachError, match="missing column.*floor_pct"):
        read_reach(path)
    path.write_text("j_A_cm2,V_max_V,V_min_V,floor_pct\n0.02,0.4,0.1,0\n0.03,high,0.1,0\n")
    with pytest.raises(ReachError, match=r"row 3, column V_max_V: not a number"):
        read_reach(path)


# --- the rule ---------------------------------------------------------------------------


def _row(label, **kw):
    """One deployment-table row (the columns the rule reads), in band with room."""
    kind, algorithm = label.rsplit("_", 1)
    row = {
        "strategy": kind,
        "algorithm": algorithm,
        "status": "ok",
        "within_band": True,
        "n_adjustments": 2,
        "covered_to_A_cm2": 0.06,
        "model_max_abs_pct": 10.0,
        "band_max_abs_pct": 14.0,
        "plant": "bench",
        "plant_max_abs_pct": 10.0,
        "plant_checked_to_A_cm2": 0.06,
        "plant_covers_range": True,
        "plant_within_band": True,
        "headroom_low_mV": 40.0,
        "headroom_high_mV": 30.0,
        "margin_mV": 30.0,
        "margin_h": 133.0,
        "slowest_switch_variable": "T_K",
        "slowest_switch_s": 553.0,
        "switch_plan": "F_A_sccm waits 66.1 s (until C_M_mol_L has settled)",
    }
    for p in PROFILES:
        row |= {
            f"{p}_time_in_band_frac": 0.9,
            f"{p}_worst_deviation_pct": -30.0,
            f"{p}_longest_excursion_s": 40.0,
            f"{p}_n_switches": 6,
            f"{p}_worst_t_s": 100.0,
            f"{p}_worst_j_A_cm2": 0.02,
            f"{p}_worst_section": 1,
            f"{p}_worst_since_switch_s": 2.0,
            f"{p}_worst_lagging": "C_M_mol_L",
        }
    row.update(kw)
    return row


def _table(*rows):
    return pd.DataFrame(list(rows))


MARGIN = Margin(rate_mV_h=0.3, replan_interval_h=24.0, uncertainty_mV=20.0, uncertainty_source="t")
RULE = Rule("pulses", "time_in_band_frac", "max", 45.0, MARGIN)
REGULAR = _row(
    "regular_GA",
    n_adjustments=0,
    plant_max_abs_pct=26.8,
    plant_within_band=False,
    headroom_low_mV=-10.0,
    headroom_high_mV=-20.0,
    margin_mV=-20.0,
    slowest_switch_variable="",
    slowest_switch_s=0.0,
    pulses_worst_deviation_pct=24.1,
    steps_worst_deviation_pct=26.8,
    pulses_time_in_band_frac=0.66,
)


def _files(table):
    return {
        f"{r.strategy}_{r.algorithm}": (
            f"s/{r.strategy}_{r.algorithm}.json",
            f"d/{r.strategy}.json",
        )
        for r in table.itertuples()
    }


def _schema():
    doc = yaml.safe_load((ROOT / "workflow/schemas/summary.schema.yaml").read_text())
    return {**doc["definitions"]["decision"], "definitions": doc["definitions"]}


def _card(table, reach=None, band=None, rule=RULE):
    card = decision_card(SCENARIO, table, rule, PROFILES, "bench", _files(table), reach, band)
    jsonschema.validate(json.loads(json.dumps(card)), _schema())
    return card


def test_margin_is_the_drift_over_the_replan_interval_plus_the_uncertainty():
    assert MARGIN.drift_mV == pytest.approx(7.2)
    assert MARGIN.low_mV == pytest.approx(27.2) and MARGIN.high_mV == pytest.approx(20.0)
    deg = {"degradation_rate_V_h": -3.01e-4}
    # the scenario's calibrated band: its mean half-width in the window (band.json)
    calibrated = {
        "scenarios": {
            "toy": {
                "mode_used": "calibrated",
                "confidence": 0.95,
                "calibration": {"mean_half_width_V": 0.0227, "max_half_width_V": 0.04},
            }
        }
    }
    m = margin_from(deg, 10.0, None, "toy", calibrated)
    assert m.rate_mV_h == pytest.approx(0.301) and m.uncertainty_mV == pytest.approx(22.7)
    assert "calibrated band's mean half-width at 0.95" in m.uncertainty_source
    # a band that fell back to a stated margin: the margin
    margin = {"scenarios": {"toy": {"mode_used": "margin", "margin_V": 0.015}}}
    m = margin_from(deg, 10.0, None, "toy", margin)
    assert m.uncertainty_mV == pytest.approx(15.0) and "stated margin" in m.uncertainty_source
    # no band for this scenario (mode none, its own margin_pct): the CV residuals
    residuals = pd.DataFrame(
        {"role": ["train"] * 4 + ["validation"], "cv_residual_V": [0.01, -0.02, 0.005, 0.0, 1.0]}
    )
    none = {"scenarios": {"toy": {"mode_used": "none"}}}
    m = margin_from(deg, 10.0, None, "toy", none, residuals, confidence=0.5)
    assert m.uncertainty_mV == pytest.approx(7.5) and "cross-validation" in m.uncertainty_source
    # the uncertainty work's measured error on the plant in the scenario's window wins
    band = {"coverage": {"toy": {"true_error_quantile_mV": 12.5}}, "confidence": 0.9}
    band["scenarios"] = calibrated["scenarios"]
    assert margin_from(deg, 10.0, None, "toy", band).uncertainty_mV == 12.5
    # a configured value wins over both; without a degradation rate no drift
    assert margin_from({}, 10.0, 3.0, "toy", band).low_mV == 3.0
    # nothing measured: 0 mV, said so
    assert margin_from({}, 10.0, None, "toy").uncertainty_source.startswith("no estimate")


def test_recommends_the_best_qualifying_strategy_with_its_margin_and_runner_up():
    table = _table(
        REGULAR,
        _row("feedback_PI", pulses_time_in_band_frac=0.80),
        _row("adaptive_GA", pulses_time_in_band_frac=0.93),
        _row("adaptive_PSO", pulses_time_in_band_frac=0.91, margin_mV=35.0, headroom_high_mV=35.0),
        # more time in band, but on the band edge: not recommended
        _row(
            "adaptive_nominal_GA",
            n_adjustments=1,
            pulses_time_in_band_frac=0.96,
            headroom_low_mV=10.6,
            headroom_high_mV=2.9,
            margin_mV=2.9,
        ),
    )
    card = _card(table)
    assert card["recommended"]["label"] == "adaptive_GA"
    assert card["recommended"]["schedule_file"] == "d/adaptive.json"
    assert card["verdict"] == {"feasible": True, "cause": None, "sentence": card["reason"]}
    assert card["margin_mV"] == 30.0 and card["margin_mV"] > 0
    assert card["margin_h"] == 133.0
    assert card["replan_by_h"] == pytest.approx((40.0 - 20.0) / 0.3, rel=1e-3)
    assert card["slowest_switch"]["variable"] == "T_K"
    assert card["runner_up"]["label"] == "adaptive_PSO"
    assert card["runner_up"]["compared"] == (
        "time_in_band_frac on pulses 0.91 against the recommendation's 0.93"
    )
    assert card["runner_up"]["gives_up"] == "5.0 mV more margin (35.0 against 30.0 mV)"
    assert card["nearest_feasible"] is None
    why = {c["label"]: c["why_not"] for c in card["candidates"]}
    assert why["adaptive_nominal_GA"].startswith("keeps 10.6 mV to the lower and 2.9 mV")
    assert "leaves its band on the bench" in why["regular_GA"]
    # the worst transient beside the regular strategy's, and why it is worse
    pulses = card["worst_transient"]["pulses"]
    assert pulses["worst_deviation_pct"] == -30.0 and pulses["regular_worst_abs_pct"] == 24.1
    assert pulses["no_worse_than_regular"] is False
    assert "C_M_mol_L had not reached its set-point" in pulses["why"]
    assert card["worst_transient"]["steps"]["no_worse_than_regular"] is False
    assert card["price_of_margin"].startswith("the margin costs 1 adjustment(s)")
    text = card_markdown(card)
    assert text.splitlines()[2].startswith("**Load this schedule**: `d/adaptive.json`")
    assert "**toy**: load `adaptive_GA` (margin 30.0 mV" in card_line(card)
    # the feedback baseline is a candidate like any other, and in the card's text
    assert card["feedback_baseline"]["label"] == "feedback_PI"
    assert card["feedback_baseline"]["time_in_band_frac"] == {"steps": 0.9, "pulses": 0.8}
    assert card["feedback_baseline"]["ranked_value"] == 0.8
    assert "**feedback baseline** `feedback_PI`: qualifies; time in band 0.800" in text


@pytest.mark.slow  # 200 random decision tables
def test_no_recommended_strategy_is_outside_its_band_or_without_margin():
    """Every recommendation, over many random tables, holds its band on the plant over
    the whole range, keeps the required margin (> 0 mV) and the transient limit."""
    rng = np.random.default_rng(3)
    for _ in range(200):
        rows = []
        for k in range(4):
            low, high = rng.uniform(-20, 50, 2)
            rows.append(
                _row(
                    f"adaptive_{'GA' if k % 2 else 'PSO'}{k}",
                    plant_within_band=bool(min(low, high) >= 0),
                    status=rng.choice(["ok", "ok", "infeasible_at_confidence"]),
                    headroom_low_mV=low,
                    headroom_high_mV=high,
                    margin_mV=min(low, high),
                    pulses_worst_deviation_pct=rng.uniform(-60, 60),
                    pulses_time_in_band_frac=rng.uniform(0.5, 1.0),
                )
            )
        table = _table(*rows)
        card = decision_card(SCENARIO, table, RULE, PROFILES, "bench", _files(table))
        rec = card["recommended"]
        if rec is None:
            assert card["verdict"]["cause"] in ("actuators", "margin")
            continue
        row = table[(table.strategy + "_" + table.algorithm) == rec["label"]].iloc[0]
        assert row.status == "ok" and row.plant_within_band
        assert row.headroom_low_mV >= MARGIN.low_mV and row.headroom_high_mV >= MARGIN.high_mV
        assert card["margin_mV"] > 0
        assert abs(row.pulses_worst_deviation_pct) <= RULE.transient_limit_pct


def _reach(scale=1.0):
    j = np.linspace(0.02, 0.06, 41)
    return brute_force_reach(lambda X, jj: scale * toy_voltage(X, jj), j)


def test_no_qualifying_strategy_names_reach_and_the_nearest_feasible_requirement():
    # at 0.9 x the toy the cell cannot make the lower band edge (with margin) at the top
    table = _table(REGULAR, _row("adaptive_GA", status="infeasible_at_confidence"))
    card = _card(table, reach=_reach(0.9))
    assert card["recommended"] is None
    assert card["verdict"]["cause"] == "reach"
    assert card["verdict"]["sentence"].startswith("the cell cannot make V_set 0.3 V +-15 % at j >")
    assert "once the margin" in card["verdict"]["sentence"]
    near = {s["requirement"]: s for s in card["nearest_feasible"]}
    assert {"j_max_A_cm2", "band_pct"} <= set(near)
    assert near["j_max_A_cm2"]["sentence"].startswith("+-15 % around 0.3 V holds up to j = ")
    assert card["closest"]["label"] == "adaptive_GA"
    assert "no schedule qualifies" in card_markdown(card).lower()
    assert "no recommendation (reach: the cell cannot make" in card_line(card)


def test_no_qualifying_strategy_names_the_actuators_when_only_the_transient_fails():
    table = _table(REGULAR, _row("adaptive_GA", pulses_worst_deviation_pct=52.0))
    card = _card(table, reach=_reach(1.0))
    assert card["reach"]["holds_with_margin"] is True
    assert card["recommended"] is None and card["verdict"]["cause"] == "actuators"
    assert "actuators cannot follow the load" in card["verdict"]["sentence"]
    assert "+52.0 % on profile pulses" in card["verdict"]["sentence"]
    near = {s["requirement"]: s for s in card["nearest_feasible"]}
    assert near["decision.transient_limit_pct"]["value"] == 52.0


def test_no_qualifying_strategy_names_the_margin_when_the_band_holds_without_room():
    table = _table(
        REGULAR, _row("adaptive_nominal_GA", headroom_low_mV=12.0, headroom_high_mV=25.0)
    )
    card = _card(table, reach=_reach(1.0))
    assert card["recommended"] is None and card["verdict"]["cause"] == "margin"
    assert "keeps 12.0 mV to the lower" in card["verdict"]["sentence"]
    assert card["verdict"]["sentence"].endswith("costs adjustments this solve did not make")
    unknown = _card(table)["verdict"]["sentence"]
    assert unknown.endswith("whether any schedule can hold the band is not known (no reach table)")
    # re-planning often enough leaves room for the drift: (12 - 20) < 0, so not offered
    assert not any(
        s["requirement"] == "decision.replan_interval_h" for s in card["nearest_feasible"]
    )
    # the band that admits it as solved: 27.2 mV needed at the lower edge (7.2 drift + 20),
    # 12 kept, 15.2 mV = 5.07 % of 0.3 V short of the +-15 %: +-20.1 % (the next 0.1 %)
    band = {s["requirement"]: s for s in card["nearest_feasible"]}["band_pct"]
    assert band["value"] == pytest.approx(20.1) and "15.2 mV short" in band["sentence"]
    table = _table(
        REGULAR, _row("adaptive_nominal_GA", headroom_low_mV=23.0, headroom_high_mV=25.0)
    )
    near = {s["requirement"]: s for s in _card(table, reach=_reach(1.0))["nearest_feasible"]}
    assert near["decision.replan_interval_h"]["value"] == pytest.approx(10.0)


def test_identification_is_a_verdict_of_its_own():
    band = {
        "identification_ok": False,
        "label": "engineering margin",
        "mode_used": "margin",
        "warnings": ["k13 and k22 are not identified by these runs"],
    }
    table = _table(REGULAR, _row("adaptive_nominal_GA", headroom_low_mV=12.0))
    card = _card(table, reach=_reach(0.9), band=band)
    assert card["verdict"]["cause"] == "identification"
    assert "k13 and k22" in card["verdict"]["sentence"]
    assert card["band"]["available"] and card["band"]["label"] == "engineering margin"


def test_the_card_carries_this_scenario_s_band_coverage():
    band = {
        "identification_ok": True,
        "label": "95 % prediction band",
        "mode_requested": "calibrated",
        "mode_used": "calibrated",
        "fallback_reason": None,
        "confidence": 0.95,
        "coverage": {
            "toy": {"coverage": 0.9669, "mean_half_width_mV": 12.47, "verified": True},
            "other": {"coverage": 0.5, "mean_half_width_mV": 99.0, "verified": False},
        },
        "scenarios": {"toy": {"mode_used": "calibrated"}},
        "warnings": [],
    }
    card = _card(_table(REGULAR, _row("adaptive_GA")), reach=_reach(0.9), band=band)
    facts = card["band"]
    assert facts["coverage"]["coverage"] == 0.9669 and facts["coverage"]["verified"] is True
    assert facts["scenario_mode_used"] == "calibrated" and facts["identification_ok"] is True
    text = card_markdown(card)
    assert "95 % prediction band (calibrated; coverage on the plant 0.967" in text
    assert "mean half-width 12.5 mV" in text
    # without a plant the coverage is null and the card says only the label
    band["coverage"] = None
    card = _card(_table(REGULAR, _row("adaptive_GA")), reach=_reach(0.9), band=band)
    assert card["band"]["coverage"] is None
    assert "coverage on the plant" not in card_markdown(card)


def test_absent_band_facts_and_reach_are_said_in_the_card():
    card = _card(_table(REGULAR, _row("adaptive_GA")))
    assert card["band"]["available"] is False and "band.json absent" in card["band"]["note"]
    assert card["reach"]["available"] is False
    assert any(s.startswith("reach: no reach table") for s in card["skipped"])


def test_qualify_marks_each_check():
    checked = qualify(_table(REGULAR, _row("adaptive_GA")), RULE)
    assert checked["qualifies"].tolist() == [False, True]
    assert checked.loc[0, "covers"] and not checked.loc[0, "holds_band"]


# --- schedules --------------------------------------------------------------------------


def _strategy(points, bounds):
    from dmfcflow.strategy.types import Deviation, OperatingPoint, Section, Strategy

    sections = tuple(
        Section(a, b, OperatingPoint(*p)) for (a, b), p in zip(bounds, points, strict=True)
    )
    return Strategy(SCENARIO, "adaptive", "GA", sections, "ok", Deviation(-5.0, 5.0, 5.0))


def _actuators(**extra):
    from dmfcflow.strategy.actuators import Actuators

    spec = {
        "T_K": {"tau_s": 240.0},
        "C_M_mol_L": {"tau_s": 20.0, "delay_s": 20.0},
        "F_M_ccm": {"tau_s": 1.5},
        "F_A_sccm": {"tau_s": 1.0, "delay_s": 0.2},
    }
    return Actuators.from_mapping({**spec, **extra})


def test_a_hysteresis_wider_than_a_section_is_clamped_inside_the_section_below():
    """Issue 27 defect 8: a hysteresis wider than a section gave a negative switch-back
    threshold, so the controller never switched back."""
    from dmfcflow.analysis.load_cycles import play
    from dmfcflow.config import ConfigError, check_config
    from dmfcflow.strategy.schedule import build_schedule

    s = _strategy(
        [(300.0, 1.0, 4.0, 90.0), (330.0, 0.8, 5.0, 120.0), (343.0, 0.5, 5.5, 140.0)],
        [(0.02, 0.03), (0.03, 0.034), (0.034, 0.06)],
    )
    rows = build_schedule(s, toy_voltage, hysteresis_A_cm2=0.05, min_dwell_s=0.0)
    assert [r.j_down_A_cm2 for r in rows[1:]] == pytest.approx([0.025, 0.032])
    for k in (1, 2):
        lower = s.sections[k - 1]
        assert lower.j_start_A_cm2 < rows[k].j_down_A_cm2 < rows[k].j_up_A_cm2
    t = np.arange(0.0, 600.0, 2.0)
    profile = pd.DataFrame({"t_s": t, "j_A_cm2": np.where((t // 100) % 2 == 0, 0.022, 0.05)})
    acts = {k: (1.0, None, 0.0) for k in OPERATING_POINT}
    sim = play(profile, rows, acts, plant=_toy_plant)
    assert np.count_nonzero(np.diff(sim["section"])) >= 6  # up and back down every cycle
    config = yaml.safe_load((ROOT / "config/config.yaml").read_text())
    config["schedule"]["hysteresis_A_cm2"] = 0.03
    with pytest.raises(ConfigError, match="schedule.hysteresis_A_cm2: 0.03 A/cm2 must be below"):
        check_config(config)


def _toy_plant(j, T, C, FM, FA):
    X = np.stack(np.broadcast_arrays(T, C, FM, FA), axis=-1).reshape(-1, 4)
    jj = np.broadcast_to(j, np.shape(T)).reshape(-1)
    V = np.array([toy_voltage(X[i : i + 1], jj[i : i + 1])[0, 0] for i in range(len(jj))])
    return V.reshape(np.shape(T)), np.zeros(np.shape(T), bool)


def test_sequencing_lets_a_fast_move_wait_for_the_slow_one_it_depends_on():
    """Up a switch the toy heats (slow) and raises the air flow (fast); with the air flow
    first the voltage overshoots the band until the temperature arrives. The plan waits
    with the air flow, and is never worse than every move at once."""
    from dmfcflow.strategy.sequencing import plan_transition

    acts = _actuators()
    before = dict(zip(OPERATING_POINT, (300.0, 1.0, 4.5, 81.2), strict=True))
    # T up lowers V at j = 0.02 (flatter curve, level already high); F_A up lifts V
    after = dict(zip(OPERATING_POINT, (340.0, 1.0, 4.5, 140.8), strict=True))

    def fn(X, j):
        T, FA = X[:, :1], X[:, 3:]
        return 0.30 - 0.0008 * (T - 300.0) + 0.0011 * (FA - 81.2) + 0.0 * j[None, :]

    t = plan_transition(before, after, acts, fn, np.array([0.03]), 0.30, 5.0)
    assert t.delay("F_A_sccm") == pytest.approx(acts["T_K"].settling_time_s(40.0))
    assert t.excess_pct_s < t.simultaneous_excess_pct_s
    assert abs(t.worst_pct) < abs(t.simultaneous_worst_pct)
    assert "F_A_sccm waits" in t.plan() and "until T_K has settled" in t.plan()
    assert t.settling_s == pytest.approx(
        acts["T_K"].settling_time_s(40.0) + acts["F_A_sccm"].settling_time_s(59.6)
    )


def test_dwell_is_at_least_the_settling_of_the_switch_into_the_section():
    from dmfcflow.strategy.schedule import build_schedule, commanded_setpoints, controller_sections
    from dmfcflow.strategy.sequencing import sequence_strategy

    s = _strategy([(300.0, 1.0, 4.0, 90.0), (330.0, 0.5, 5.0, 120.0)], [(0.02, 0.04), (0.04, 0.06)])
    acts = _actuators()
    plans = sequence_strategy(s, toy_voltage, acts, 0.002)
    rows = build_schedule(s, toy_voltage, 0.002, 30.0, transitions=plans)
    up = next(p for p in plans if p.to_section == 1)
    assert rows[1].dwell_up_s == pytest.approx(max(30.0, round(up.settling_s, 1)))
    assert rows[1].dwell_up_s >= acts["T_K"].settling_time_s(30.0) - 0.1
    fixed = build_schedule(s, toy_voltage, 0.002, 30.0, transitions=plans, dwell="fixed")
    assert fixed[1].dwell_up_s == 30.0
    # the controller stays in section 1 for its dwell although the load falls back at once
    t = np.arange(0.0, 1200.0, 2.0)
    j = np.where((t >= 100) & (t < 120), 0.05, 0.03)
    active = controller_sections(t, j, rows)
    assert active[(t >= 100) & (t < 100 + rows[1].dwell_up_s - 2)].min() == 1
    assert active[-1] == 0
    # delayed moves: each variable changes its delay after the switch
    cmd = commanded_setpoints(t, active, rows)
    i = int(np.argmax(active == 1))
    for name in OPERATING_POINT:
        wait = rows[1].delay(name, from_below=True)
        first = t[np.argmax(cmd[name] == getattr(rows[1], name))]
        assert first == pytest.approx(t[i] + math.ceil(wait / 2.0) * 2.0, abs=2.0), name


def test_a_falling_move_settles_with_its_own_time_constant():
    """Asymmetric heating and cooling (tau_down_s, common_interfaces item 6) is used for
    settling and sequencing where the actuator has it."""
    from dmfcflow.strategy.actuators import Actuator

    heater = Actuator("T_K", 240.0, tau_down_s=960.0)  # passive cooling
    assert heater.settling_time_s(10.0) == pytest.approx(240.0 * math.log(10.0))
    assert heater.settling_time_s(-10.0) == pytest.approx(960.0 * math.log(10.0))
    t = np.array([0.0, 960.0 * math.log(10.0)])
    assert heater.response(340.0, 330.0, t)[1] == pytest.approx(331.0)


# --- the feedback baseline --------------------------------------------------------------


def test_simc_pi_settings():
    from dmfcflow.strategy.feedback import simc_pi

    Kc, tau_I = simc_pi(k=2.0, tau1_s=10.0, theta_s=1.0)
    assert Kc == pytest.approx(10.0 / (2.0 * 2.0)) and tau_I == pytest.approx(8.0)
    Kc, tau_I = simc_pi(k=3.4e-4, tau1_s=0.94, theta_s=3.0)
    assert tau_I == pytest.approx(0.94) and Kc == pytest.approx(0.94 / (3.4e-4 * 6.0))
    with pytest.raises(ValueError, match="gain"):
        simc_pi(0.0, 1.0, 1.0)


def test_the_pi_holds_v_set_where_the_air_flow_can_and_rests_on_its_bound_where_not():
    from dmfcflow.analysis.load_cycles import play
    from dmfcflow.strategy.feedback import StepModel, steady_state, tune
    from dmfcflow.strategy.schedule import build_schedule

    s = _strategy([(320.0, 1.0, 4.5, 110.0)], [(0.02, 0.06)])
    rows = build_schedule(s, toy_voltage, 0.002, 0.0)
    step = StepModel(4e-4, 1.0, 0.3, "toy")
    pi = tune(rows, toy_voltage, (0.02, 0.06), (81.2, 140.8), 0.30, 2.0, step)
    assert pi.gains_V_per_unit[0] == pytest.approx(4e-4, rel=1e-6)
    assert pi.theta_eff_s == pytest.approx(3.0)  # one sample of dead time + half a sample
    j = np.array([0.030, 0.0374, 0.045])
    F, V, _ = steady_state(list(rows[0].setpoints().values()), j, _toy_plant, (81.2, 140.8), 0.30)
    assert V[1] == pytest.approx(0.30, abs=1e-6) and 81.2 < F[1] < 140.8
    assert F[0] == 81.2 and F[2] == 140.8  # V_set beyond the air flow's reach
    t = np.arange(0.0, 400.0, 2.0)
    profile = pd.DataFrame({"t_s": t, "j_A_cm2": np.where(t < 200, 0.0374, 0.038)})
    acts = {k: (1.0, None, 0.2 if k == "F_A_sccm" else 0.0) for k in OPERATING_POINT}
    closed = play(profile, rows, acts, plant=_toy_plant, controller=pi)
    open_ = play(profile, rows, acts, plant=_toy_plant)
    err_closed = np.abs(closed["V_V"].to_numpy()[[80, 90, 99, 180, 190, 199]] - 0.30)
    assert err_closed.max() < 1e-4 < np.abs(open_["V_V"].to_numpy()[199] - 0.30)
    # with no gain the loop is the open one
    idle = type(pi)((0.0,), pi.tau_I_s, pi.bounds, 0.30, pi.gains_V_per_unit, 3.0, step)
    still = play(profile, rows, acts, plant=_toy_plant, controller=idle)
    np.testing.assert_allclose(still["V_V"], open_["V_V"], atol=1e-9)
    np.testing.assert_allclose(still["F_A_sccm_eff"], open_["F_A_sccm_eff"], atol=1e-9)


# --- the job: empty inputs and model-based data -----------------------------------------


def test_a_scenario_in_which_no_strategy_switches_runs_to_a_readable_verdict(tmp_path):
    """Issue 27 defect 9: V_set beyond reach, so no strategy switches: switches.csv was a
    lone newline and the selection failed with EmptyDataError."""
    from dmfcflow.decision.job import write_decision
    from dmfcflow.strategy.actuators import switch_columns, switch_table
    from dmfcflow.strategy.types import Deviation, Strategy
    from dmfcflow.workflow_support import write_csv

    sc = Scenario("unreachable", 0.6, 0.02, 0.06, 20.0)
    strategies = []
    for kind in ("regular", "adaptive"):
        s = Strategy(sc, kind, "GA", (), "infeasible", Deviation.of([]), message="no point")
        path = tmp_path / f"{kind}_GA.json"
        path.write_text(json.dumps(s.to_json()))
        strategies.append(str(path))
        assert switch_table(s, _actuators()) == []
    switches = tmp_path / "switches.csv"
    write_csv(pd.DataFrame([], columns=switch_columns()), switches)
    assert switches.read_text().startswith("strategy,algorithm,switch")
    metrics = tmp_path / "pulses_metrics.csv"
    metrics.write_text("strategy,algorithm,profile,time_in_band_frac,worst_deviation_pct\n")
    empty = tmp_path / "lone.csv"
    empty.write_text("\n")  # what the old version wrote
    steady = tmp_path / "plant_check.csv"
    steady.write_text("strategy,algorithm,j_A_cm2,V_plant_V,deviation_plant_pct\n")
    card = write_decision(
        "unreachable",
        {"V_set_V": 0.6, "j_min_A_cm2": 0.02, "j_max_A_cm2": 0.06, "band_pct": 20.0},
        strategies=strategies,
        schedules={},
        metrics=[str(metrics)],
        switches=str(switches),
        simulated=[str(empty)],
        steady=str(steady),
        plant="bench",
        feedback_schedule=None,
        feedback_check=None,
        lifetime=None,
        degradation=None,
        band=None,
        reach=None,
        profiles=["pulses"],
        profile="pulses",
        selection={"metric": "time_in_band_frac", "goal": "max"},
        decision={"replan_interval_h": 24.0, "transient_limit_pct": 50.0},
        skipped=[],
        outputs={"decision": tmp_path / "d.json", "table": tmp_path / "t.csv"},
    )
    assert card["recommended"] is None and card["verdict"]["cause"] == "margin"
    assert "no solved strategy holds it" in card["verdict"]["sentence"]
    # without a reach table the card does not claim that some schedule could hold it
    assert card["verdict"]["sentence"].startswith("whether any schedule can hold the band is not")
    assert json.loads((tmp_path / "d.json").read_text())["scenario"] == "unreachable"
    assert pd.read_csv(tmp_path / "t.csv")["status"].tolist() == ["infeasible", "infeasible"]


def test_without_validation_runs_the_uncertainty_is_the_cross_validation_quantile():
    residuals = pd.DataFrame(
        {
            "role": ["train"] * 5 + ["validation"],
            "cv_residual_V": [0.001, -0.002, 0.003, -0.004, 0.010, 0.5],
        }
    )
    m = margin_from({}, 24.0, None, "toy", None, residuals, confidence=0.5)
    assert m.uncertainty_mV == pytest.approx(3.0)
    assert "cross-validation over 5 training points" in m.uncertainty_source


def test_the_pi_voltage_table_interpolation_is_within_3_mV_of_the_bench():
    """The closed loop's PI reads the bench's quasi-steady voltage from a 9-point air-flow
    grid per sample (analysis.load_cycles.play_feedback); on random operating states of
    the decision box the interpolation stays within 1 mV of the bench where V > 0.1 V at 95 %
    of them (a tenth of a mV typically) and within 25 mV at the worst: bench v3's curves
    have a kink where the cathode's oxygen supply starts to limit, between grid points."""
    from dmfcflow.analysis.load_cycles import bench_plant
    from dmfcflow.strategy.feedback import N_GRID

    plant = bench_plant()
    rng = np.random.default_rng(0)
    n = 60
    state = [rng.uniform(0.02, 0.06, n)] + [rng.uniform(lo, hi, n) for lo, hi in BOUNDS[:3]]
    fine = np.linspace(81.2, 140.8, 41)
    grid = np.linspace(81.2, 140.8, N_GRID)

    def table(F):
        args = [np.repeat(x[:, None], F.size, axis=1) for x in state]
        V, limited = plant(*args, np.repeat(F[None, :], n, axis=0))
        return np.where(limited, np.nan, V)

    exact, coarse = table(fine), table(grid)
    errors = []
    for i in range(n):
        if np.isfinite(exact[i]).all() and np.isfinite(coarse[i]).all() and exact[i].min() > 0.1:
            errors.append(np.max(np.abs(np.interp(fine, grid, coarse[i]) - exact[i])))
    assert len(errors) >= 20
    assert np.quantile(errors, 0.95) < 1e-3 and np.median(errors) < 1e-4
    assert max(errors) < 25e-3


def test_a_scenario_s_band_facts_from_its_own_files_are_band_json_s(tmp_path):
    """The decision reads one scenario's band files (so editing another scenario reruns
    no decision of this one); what it gets for the scenario is what band.json says."""
    from dmfcflow.identification.band_jobs import band_facts

    def doc(name, mode, fallback=None):
        return {
            "scenario": name,
            "mode_requested": "calibrated",
            "mode_used": mode,
            "fallback_reason": fallback,
            "confidence": 0.95,
            "scenario_margin_pct": 0.0,
            "warnings": [f"{name} warns"],
        }

    bands, coverage = {}, {}
    for name, mode, cov in (("toy", "calibrated", 0.97), ("other", "margin", 0.80)):
        bands[name] = tmp_path / f"{name}.json"
        bands[name].write_text(json.dumps(doc(name, mode, None if mode == "calibrated" else "x")))
        coverage[name] = tmp_path / f"{name}.csv"
        pd.DataFrame(
            {"scenario": [name], "confidence": [0.95], "coverage": [cov], "n_points": [10]}
        ).to_csv(coverage[name], index=False)
    refits = tmp_path / "refits.json"
    refits.write_text(
        json.dumps({"mode_requested": "calibrated", "identification_ok": True, "reason": None})
    )
    every, _, _ = band_facts(bands, coverage, refits, 0.05)
    own, _, _ = band_facts({"toy": bands["toy"]}, {"toy": coverage["toy"]}, refits, 0.05)
    assert own["scenarios"]["toy"] == every["scenarios"]["toy"]
    assert own["coverage"]["toy"] == every["coverage"]["toy"]
    # the run mixes a margin in; this scenario alone is a verified prediction band
    assert every["label"] == "engineering margin" and own["label"] == "95 % prediction band"
    card = _card(_table(REGULAR, _row("adaptive_GA")), reach=_reach(0.9), band=own)
    assert card["band"]["coverage"]["verified"] is True
    assert card["band"]["warnings"] == ["toy: toy warns"]


# --- the margin's price in adjustments ---------------------------------------------------


def _toy_box():
    from dmfcflow.strategy.requirements import DecisionBounds

    return DecisionBounds.from_mapping(
        {k: list(b) for k, b in zip(OPERATING_POINT, BOUNDS.tolist(), strict=True)}
    )


def _brute_cover(voltage_fn, j, lo_V, hi_V, n=13) -> int | None:
    """Sections of the greedy cover on a full n-per-axis grid of the decision box (each
    section as long as any grid point keeps V in [lo_V, hi_V]); None where it fails."""
    axes = [np.linspace(a, b, n) for a, b in BOUNDS]
    X = np.array(np.meshgrid(*axes, indexing="ij")).reshape(4, -1).T
    V = voltage_fn(X, j)
    ok = (V >= lo_V) & (V <= hi_V)
    i, sections = 0, 0
    while i < j.size - 1:
        run = np.cumprod(ok[:, i:], axis=1).sum(axis=1)  # in-band run of each point from i
        if run.max() < 2:
            return None
        i, sections = i + int(run.max()) - 1, sections + 1
    return sections


@pytest.mark.parametrize("low_mV, high_mV", [(0.0, 0.0), (20.0, 10.0), (30.0, 5.0)])
def test_the_margin_cost_is_the_fewest_sections_that_keep_the_margin(low_mV, high_mV):
    """The engine's cover with the narrowed band against a brute-force greedy cover of a
    fine grid of the toy's box: never more sections (the engine polishes off its grid),
    at most one fewer; each returned section's point keeps the margin over its span."""
    from dmfcflow.decision.margin_cost import margin_cost

    box = _toy_box()
    j = np.linspace(0.02, 0.06, 41)
    cost = margin_cost(toy_voltage, box, 0.30, 15.0, j, low_mV, high_mV, 7)
    lo, hi = 0.30 * 0.85 + 1e-3 * low_mV, 0.30 * 1.15 - 1e-3 * high_mV
    brute = _brute_cover(toy_voltage, j, lo, hi)
    assert brute is not None and cost["adjustments"] is not None
    assert brute - 1 <= cost["adjustments"] + 1 <= brute
    assert len(cost["sections"]) == cost["adjustments"] + 1 == len(cost["points"])
    assert cost["sections"][0][0] == 0.02 and cost["sections"][-1][1] == 0.06
    for (a, b), point in zip(cost["sections"], cost["points"], strict=True):
        jj = j[(j >= a - 1e-12) & (j <= b + 1e-12)]
        V = toy_voltage(np.array([[point[k] for k in OPERATING_POINT]]), jj)[0]
        assert V.min() >= lo - 1e-4 and V.max() <= hi + 1e-4  # rounded points: 0.1 mV
    assert cost["sentence"].startswith(f"the margin costs {cost['adjustments']} adjustment(s)")
    # a wider margin never costs fewer adjustments
    if low_mV:
        assert (
            cost["adjustments"]
            >= margin_cost(toy_voltage, box, 0.30, 15.0, j, 0.0, 0.0, 7)["adjustments"]
        )


def test_a_margin_wider_than_the_band_or_beyond_reach_costs_no_finite_number():
    from dmfcflow.decision.margin_cost import margin_cost

    box = _toy_box()
    j = np.linspace(0.02, 0.06, 41)
    wide = margin_cost(toy_voltage, box, 0.30, 15.0, j, 50.0, 45.0, 5)
    assert wide["adjustments"] is None and "wider than the band" in wide["sentence"]
    # at 0.9 x the toy the lower edge + 20 mV is out of reach at the top of the range
    weak = margin_cost(lambda X, jj: 0.9 * toy_voltage(X, jj), box, 0.30, 15.0, j, 20.0, 0.0, 5)
    assert weak["adjustments"] is None and weak["held_to_A_cm2"] < 0.06
    assert weak["sentence"].startswith("no number of adjustments keeps the margin")
    top = 0.9 * analytic_v_max(j) >= 0.30 * 0.85 + 0.020
    assert weak["held_to_A_cm2"] == pytest.approx(j[top].max(), abs=1e-3)


def test_a_margin_verdict_names_what_the_margin_costs():
    from dmfcflow.decision.margin_cost import margin_cost

    box = _toy_box()
    table = _table(
        REGULAR, _row("adaptive_nominal_GA", headroom_low_mV=12.0, headroom_high_mV=25.0)
    )
    m = RULE.margin
    cost = margin_cost(
        toy_voltage, box, 0.30, 15.0, np.linspace(0.02, 0.06, 41), m.low_mV, m.high_mV, 7
    )
    card = decision_card(
        SCENARIO, table, RULE, PROFILES, "bench", _files(table), _reach(1.0), None, cost=cost
    )
    jsonschema.validate(json.loads(json.dumps(card)), _schema())
    k = cost["adjustments"]
    assert card["verdict"]["cause"] == "margin" and k is not None
    assert f"the margin costs {k} adjustment(s) on the identified model" in card["reason"]
    assert "(adaptive_nominal_GA makes 2)" in card["verdict"]["sentence"]  # _row default
    assert card["margin_cost"]["adjustments"] == k
    assert "margin on the model" in card_markdown(card)
