import numpy as np
import pytest

import bogie
from bogie import BogieParameters
from bogie.design import design_map, design_sweep, mass_effect, minimum_zeta_max
from bogie.sweep import Grid

FAULT = BogieParameters().with_yaw_damper_fault()


@pytest.mark.parametrize("mass, frequency, ratio", [(10.0, 5.0, 0.5), (850.0, 5.0, 0.5), (10.0, 2.0, 0.2)])
def test_fast_path_reaches_the_nsga2_front_minimum(mass, frequency, ratio):
    params = FAULT.replace(oscillator_mass=mass, oscillator_frequency=frequency, oscillator_damping_ratio=ratio)
    fast = minimum_zeta_max(params, method="de")
    full = minimum_zeta_max(params, method="nsga2", population=100, generations=100)
    # The fast path must be as good as NSGA-II's front extreme, to 5e-4.
    assert fast.zeta_max <= full.zeta_max + 5e-4
    assert fast.method == "de" and full.method == "nsga2"


def test_design_map_trend_of_fig_2(tmp_path):
    result = design_map(tmp_path / "map.jsonl", masses_kg=(10.0,), frequencies_hz=(2.5, 5.0, 10.0),
                        damping_ratios=(0.25, 0.5, 1.0), population=40, generations=150)
    assert result.zeta_max.shape == (1, 3, 3) and np.all(np.isfinite(result.zeta_max))
    # Section 3.2: larger f_o and xi_o give a more stable system.
    assert result.zeta_max[0, 2, 2] < result.zeta_max[0, 1, 1] < result.zeta_max[0, 0, 0]


def test_mass_effect_of_fig_4(tmp_path):
    result = mass_effect(tmp_path / "mass.jsonl", masses_kg=(10.0, 850.0), frequencies_hz=(5.0,),
                         damping_ratios=(0.5,), population=40, generations=150)
    # Section 3.2: a larger oscillator mass improves stability.
    assert result.zeta_max[1, 0, 0] < result.zeta_max[0, 0, 0]


def test_bad_grids_fail_before_any_work(tmp_path):
    with pytest.raises(ValueError, match="unknown parameter name"):
        design_sweep(Grid({"oscilator_mass": [10.0]}), tmp_path / "a.jsonl")
    with pytest.raises(ValueError, match="oscillator_mass"):
        design_sweep(Grid({"oscillator_mass": [10.0, -5.0]}), tmp_path / "b.jsonl")
    with pytest.raises(ValueError, match="method"):
        design_sweep(Grid({"oscillator_mass": [10.0]}), tmp_path / "c.jsonl", method="random")
    with pytest.raises(ValueError, match="no points"):
        Grid({"oscillator_mass": []})
    assert not any(tmp_path.iterdir())


@pytest.mark.parametrize("speed, delays", [(350.0, None), (500.0, None), (350.0, 0.015)])
def test_fast_selection_matches_the_eq_13_choice_from_the_nsga2_front(speed, delays):
    from bogie.delay import delayed_index
    from bogie.design import select_gains
    from bogie.linear.numpy_reference import zeta_max as numpy_zeta_max
    from bogie.design.optimize import optimize_gains

    budget = {"population": 40, "generations": 150} if delays else {}
    fast = select_gains(FAULT, speed, delays_s=delays, **budget)
    front = optimize_gains(FAULT, speed, population=100, generations=150, seed=1, delays_s=delays).select()
    # The fast design's index, recomputed by another path (NumPy's eigvals; the full-form CTA with
    # delay), meets its zeta_set; the fast zeta_set may be lower (it finds a lower minimum).
    if delays:
        check = delayed_index(FAULT, speed, fast.gains, delays, form="full").zeta_max
    else:
        check = numpy_zeta_max(bogie.LinearModel(FAULT, speed), np.array([fast.gains]))[0]
    assert check == pytest.approx(fast.zeta_max, abs=1e-8)
    assert check <= fast.zeta_set + 1e-6
    assert fast.zeta_set <= front.zeta_set + 5e-4
    if fast.zeta_set == pytest.approx(front.zeta_set, abs=1e-9):
        # Same constraint: the least effort agrees within 3 %.
        assert fast.effort <= front.effort * 1.03
