"""The rules by which a headline row decides (bogie.reproduce.verdicts), on constructed curves."""

import json

import numpy as np
import pytest

from bogie.reproduce.summary import HeadlineRow, Reading, Reproduction
from bogie.reproduce.verdicts import (best_interval, chosen_reading, interval_verdict, sign_verdict,
                                      spread_verdict)


def test_a_flat_curve_is_not_testable():
    grid = np.linspace(0.5, 10.0, 20)
    flat = -0.173 + 1e-14 * np.sin(grid)  # the passive bogie's map: rounding noise only
    best, low, high, whole = best_interval(grid, flat)
    assert whole and low < grid[0] and high > grid[-1]
    verdict, note = interval_verdict(low, high, whole, 3.0, spread=float(np.ptp(flat)), noise=1e-3)
    assert verdict == "not testable" and "below the noise" in note
    # Without the noise test, the interval over the whole grid still decides nothing.
    assert interval_verdict(low, high, whole, 3.0)[0] == "not testable"


def test_an_interval_row_agrees_iff_the_papers_value_is_inside():
    grid = np.arange(1.0, 11.0)
    curve = 0.01 * (grid - 4.0) ** 2  # best at 4; within 0.005 of it only 4 itself
    best, low, high, whole = best_interval(grid, curve)
    assert (best, low, high, whole) == (4.0, 3.5, 4.5, False)
    for paper, expected in ((4.0, "agrees"), (3.6, "agrees"), (3.4, "differs"), (7.0, "differs")):
        assert interval_verdict(low, high, whole, paper)[0] == expected, paper
    # A range of the paper's (200-350 km/h) meets the interval or not.
    assert interval_verdict(low, high, whole, 4.4, 6.0)[0] == "agrees"
    assert interval_verdict(low, high, whole, 4.6, 6.0)[0] == "differs"
    wide = 0.001 * (grid - 4.0) ** 2  # 3 to 6 within 0.005 of the best: the hull, half a step wider
    assert best_interval(grid, wide)[1:3] == (1.5, 6.5)


def test_the_argmax_and_its_band():
    delays = np.array([5.0, 10.0, 15.0, 20.0, 30.0, 40.0])
    curve = np.array([-0.23, -0.226, -0.2225, -0.229, -0.235, -0.24])
    best, low, high, whole = best_interval(delays, curve, maximise=True)
    assert best == 15.0 and not whole and low <= 10.0 and high >= 15.0
    assert best_interval(delays, curve, band=1e-4, maximise=True)[1:3] == (12.5, 17.5)


def test_a_sign_below_the_noise_is_not_testable():
    assert sign_verdict(-0.02, "< 0", 1e-3)[0] == "agrees"
    assert sign_verdict(0.02, "< 0", 1e-3)[0] == "differs"
    assert sign_verdict(3e-14, "> 0", 1e-6)[0] == "not testable"
    assert sign_verdict(float("nan"), "> 0", 1e-6)[0] == "not testable"
    with pytest.raises(ValueError, match="expected"):
        sign_verdict(1.0, "<= 0", 1e-3)


def test_a_spread_within_its_limit_agrees():
    assert spread_verdict(np.array([-0.153, -0.160, -0.156]), 0.01)[1] == "agrees"
    assert spread_verdict(np.array([-0.10, -0.16]), 0.01)[1] == "differs"


def test_the_reading_with_the_most_testable_rows_is_chosen_whatever_the_verdicts():
    def rows(*verdicts):  # verdicts[row][reading]
        return [[Reading(f"r{k}", 0.0, v, "") for k, v in enumerate(row)] for row in verdicts]

    assert chosen_reading(rows(["not testable", "differs", "agrees"], ["not testable", "differs", "agrees"])) == 1
    assert chosen_reading(rows(["agrees", "differs"], ["differs", "differs"])) == 0  # equal: the first
    # Turning every verdict of a reading from "differs" into "agrees" does not change the choice.
    assert chosen_reading(rows(["not testable", "agrees", "differs"])) == 1


def test_a_row_has_one_of_three_verdicts_and_the_summary_counts_them():
    def row(verdict):
        return HeadlineRow("k", "w", "c", "-", None, "", 1.0, None, None, verdict, "")

    with pytest.raises(ValueError, match="verdict"):
        row("agree")
    summary = Reproduction("smoke", {}, (), (row("agrees"), row("not testable"), row("differs"), row("agrees")), 0.0)
    assert (summary.agreeing, summary.count("differs"), summary.count("not testable")) == (2, 1, 1)
    assert summary.tally() == "2 agree, 1 differ, 1 not testable"
    assert Reproduction.from_dict(summary.to_dict()) == summary


def test_a_reading_that_died_out_still_saves():
    # A run whose amplitude reaches exactly 0 has growth -inf: the summary must still be JSON.
    died = Reading("least effort", float("-inf"), "differs", "died out")
    row = HeadlineRow("k", "w", "c", "1/s", None, "", None, None, None, "differs", "r", alternatives=(died,))
    summary = Reproduction("smoke", {}, (), (row,), 0.0)
    assert died.ours is None and Reproduction.from_dict(json.loads(summary.to_json())) == summary
    with pytest.raises(ValueError, match="verdict"):
        Reading("x", 1.0, "agree", "")
