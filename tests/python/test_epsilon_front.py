"""The Pareto front by the epsilon-constraint method (bogie.design.epsilon) against NSGA-II: a
larger hypervolume, and no NSGA-II design better than the epsilon method at its own zeta level.

The NSGA-II run here is the quick one (population 100, 100 generations); ``bench/bench_pareto.py``
compares with the paper's budget (500 x 1000) in the same run.
"""

import numpy as np
import pytest

from bogie import BogieParameters
from bogie.design import gradient
from bogie.design.eq13 import minimum_zeta_max
from bogie.design.epsilon import epsilon_front
from bogie.design.optimize import optimize_gains

FAULT = BogieParameters().with_yaw_damper_fault()
BOX = np.full(4, -1e5), np.full(4, 1e5)


@pytest.fixture(scope="module")
def fronts():
    return epsilon_front(FAULT, 350.0), optimize_gains(FAULT, 350.0, population=100, generations=100, seed=1)


def test_the_front_is_sorted_non_dominated_and_starts_at_the_least_zeta(fronts):
    ours, _ = fronts
    assert np.all(np.diff(ours.zeta_max) > 0) and np.all(np.diff(ours.effort) < 0)  # a front: each trade
    assert ours.zeta_max[0] == pytest.approx(minimum_zeta_max(FAULT, 350.0).zeta_max, abs=1e-9)
    assert ours.zeta_max[-1] == pytest.approx(0.0, abs=1e-6)  # the last level: zeta_set = 0
    assert ours.settings["method"] == "epsilon" and ours.select().zeta_set == -0.15


def test_the_hypervolume_is_at_least_nsga2s(fronts):
    ours, theirs = fronts
    assert ours.hypervolume() >= theirs.hypervolume()  # measured 0.157183 against 0.157054


def test_no_nsga2_design_is_better_at_its_own_level(fronts):
    # At the zeta_max of each sampled NSGA-II design, the epsilon method's least effort (continued
    # from the front's design just below that level) is no higher than the NSGA-II design's.
    ours, theirs = fronts
    stable = np.flatnonzero(theirs.zeta_max < 0)
    for i in stable[np.linspace(0, len(stable) - 1, 12).astype(int)]:
        below = np.flatnonzero(ours.zeta_max <= theirs.zeta_max[i])[-1]
        gains, zeta, _ = gradient.least_effort(FAULT, 350.0, *BOX, float(theirs.zeta_max[i]), ours.gains[below],
                                               multistart=False)
        assert zeta <= theirs.zeta_max[i] + gradient.FEASIBILITY
        assert np.sum(gains**2) <= theirs.effort[i] * (1 + 1e-4)


def test_bad_input_is_named():
    with pytest.raises(ValueError, match="levels = 1"):
        epsilon_front(FAULT, 350.0, levels=1)
    with pytest.raises(ValueError, match="speed"):
        epsilon_front(FAULT, 0.0)
