"""Bench calibration trade-off: the weight front, switched-off groups, freed bounds."""

import numpy as np
import pytest

from dmfcflow.bench.calibration import (
    FREE_PARAMETERS,
    TARGET_WEIGHTS,
    evaluate,
    weighted_residuals,
)
from dmfcflow.bench.identifiability import bound_check
from dmfcflow.bench.parameters import load_bench_parameters
from dmfcflow.bench.tradeoff import (
    FREED_PARAMETERS,
    concentration_response,
    weight_front,
)

P = load_bench_parameters()
FREE = tuple(P.provenance["free_parameters"])


@pytest.fixture(scope="module")
def ev():
    return evaluate(P)


def _block(ev, group):
    """Slice of ``group`` in the weighted residual vector."""
    start = 0
    for name, r in ev.group_residuals().items():
        if name == group:
            return slice(start, start + r.size)
        start += r.size
    raise KeyError(group)


def test_switched_off_group_contributes_nothing(ev):
    on = weighted_residuals(ev)
    off = weighted_residuals(ev, {**TARGET_WEIGHTS, "sections": (0.05, 0.0)})
    sec = _block(ev, "sections")
    assert np.any(on[sec] != 0) and np.all(off[sec] == 0)
    keep = np.ones(on.size, bool)
    keep[sec] = False
    np.testing.assert_array_equal(on[keep], off[keep])


def test_freed_bounds_are_checked_with_their_own_ranges():
    bounds = {**FREE_PARAMETERS, **FREED_PARAMETERS}
    rows = {r["name"]: r for r in bound_check(P, tuple(bounds), bounds=bounds)}
    # order_anode is fixed at 1.0 in the shipped set: the top of its literature range
    assert rows["order_anode"]["on_bound"] and rows["order_anode"]["upper_bound"] == 1.0
    assert not rows["flooding_exponent"]["on_bound"]
    assert not rows["k_channel_ref_cm_s"]["on_bound"]
    assert set(rows) == set(bounds)


@pytest.mark.slow  # two bench re-calibrations
def test_weight_front_trades_measured_voltages_against_regression_outputs():
    """Less weight on the four measured Table 2 voltages raises their worst miss and
    lets the regression outputs (section ends) come closer (short re-calibrations)."""
    low, high = weight_front(P, (0.25, 1), max_nfev=6)
    worst = [np.abs(r["point_residuals_V"][:4]).max() for r in (low, high)]
    assert worst[0] > worst[1] + 0.002
    assert low["done_when"]["section_max_outside_V"] < high["done_when"]["section_max_outside_V"]
    assert low["label"] == "table2 x0.25" and high["study"] == "weight_front"


def test_bench_loss_at_0p02_falls_with_methanol_where_the_papers_does_not():
    """The binding conflict of the section ends: from 0.5 M (case 2) to 1.2 M (the GA
    left section) the paper keeps the loss from open circuit at 0.02 A/cm2 (>= 0.16 V),
    the bench's (mixed-potential cathode) falls, in every shipped parameter set."""
    for name in (None, "bench_v1", "bench_v2", "bench_v3_sections_first"):
        rows = {r["label"]: r for r in concentration_response(load_bench_parameters(name))}
        assert rows["ga_left"]["loss_bench_V"] < rows["regular"]["loss_bench_V"]
        assert rows["regular"]["loss_bench_V"] < rows["case_2"]["loss_bench_V"]
        # the bench's voltages are its own: loss = its OCV - its V
        r = rows["case_2"]
        assert r["loss_bench_V"] == pytest.approx(r["ocv_bench_V"] - r["V_bench_V"])
    assert rows["regular"]["loss_paper_V"] > rows["case_2"]["loss_paper_V"] + 0.02
    assert rows["ga_left"]["loss_paper_V"] > rows["case_2"]["loss_paper_V"]
