"""One meaning of "no control" (bogie.linear.control): on every entry point that takes gains,
``gains=None`` is no feedback (the loop of zero gains), ``configuration`` defaults to the bogie with
its oscillators, and the passive bogie is asked for by name and takes no gains."""

import inspect

import numpy as np
import pytest

from bogie import PAPER_GAINS, BogieParameters
from bogie.delay.accuracy import node_convergence
from bogie.delay.cta import delay_matrix, delayed_eigenvalues, delayed_hunting_mode, delayed_index, delayed_root_locus
from bogie.delay.sensitivity import delayed_mode_sensitivities
from bogie.linear.control import Control
from bogie.linear.numpy_reference import NonlinearNumpyModel
from bogie.linear.sensitivity import mode_sensitivities
from bogie.linear.stability import (critical_speed, eigenvalues, hunting_mode_shape, modal_analysis, root_locus,
                                    zeta_max)
from bogie.nonlinear.bifurcation import mode_states
from bogie.nonlinear.cases import figure_11_cases, select_cases, with_gains
from bogie.nonlinear.simulation import SimulationSettings, simulate, simulate_many, wheel_rail_rhs

FAULT = BogieParameters().with_yaw_damper_fault()
ZERO = (0.0, 0.0, 0.0, 0.0)
WITH_CONFIGURATION = [zeta_max, eigenvalues, modal_analysis, hunting_mode_shape, critical_speed, root_locus,
                      simulate, simulate_many, wheel_rail_rhs, mode_states, NonlinearNumpyModel.of, mode_sensitivities]
DELAYED = [delayed_index, delayed_eigenvalues, delay_matrix, delayed_root_locus, delayed_hunting_mode,
           node_convergence, delayed_mode_sensitivities]


@pytest.mark.parametrize("function", WITH_CONFIGURATION + DELAYED, ids=lambda f: f.__qualname__)
def test_gains_default_to_no_feedback_and_the_configuration_to_the_oscillators(function):
    parameters = inspect.signature(function).parameters
    assert parameters["gains"].default in (None, inspect.Parameter.empty)  # optional, or positional and given
    if function in WITH_CONFIGURATION:
        assert parameters["configuration"].default == "with_oscillators"
    else:  # the CTA builds the feedback loop, so it always has the oscillators
        assert "configuration" not in parameters


def test_none_is_the_loop_of_zero_gains_everywhere():
    assert zeta_max(FAULT, 350.0, None) == zeta_max(FAULT, 350.0, ZERO)
    np.testing.assert_array_equal(eigenvalues(FAULT, 350.0, None), eigenvalues(FAULT, 350.0, ZERO))
    x = np.random.default_rng(3).normal(size=16) * 1e-3
    np.testing.assert_array_equal(wheel_rail_rhs(FAULT, 350.0, x, None), wheel_rail_rhs(FAULT, 350.0, x, ZERO))
    settings = SimulationSettings(duration_s=0.5)
    open_loop, zero = (simulate(FAULT, 350.0, 0.003, gains, settings=settings) for gains in (None, ZERO))
    np.testing.assert_allclose(open_loop.states, zero.states, rtol=0, atol=1e-15)
    assert open_loop.states.shape[1] == 16  # the oscillators are there without gains too
    assert mode_states(FAULT, 350.0, None, [0.001]).shape == (1, 16)


@pytest.mark.parametrize("function", DELAYED, ids=lambda f: f.__qualname__)
def test_a_delay_needs_gains_everywhere(function):
    # As Control(delay_s=...) and simulate(delay_s=...) without gains: no feedback, nothing to delay.
    with pytest.raises(ValueError, match="a delay acts in the feedback: give gains"):
        function(FAULT, 350.0, None, 0.015)
    with pytest.raises(ValueError, match="delay"):
        simulate(FAULT, 350.0, 0.003, None, 0.015)


def test_the_passive_bogie_is_asked_for_by_name_and_takes_no_gains():
    settings = SimulationSettings(duration_s=0.5)
    assert simulate(FAULT, 350.0, 0.003, settings=settings, configuration="passive").states.shape[1] == 12
    assert eigenvalues(FAULT, 350.0, configuration="passive").shape == (12,)
    for call in (lambda: zeta_max(FAULT, 350.0, PAPER_GAINS, "passive"),
                 lambda: simulate(FAULT, 350.0, 0.003, PAPER_GAINS, settings=settings, configuration="passive"),
                 lambda: wheel_rail_rhs(FAULT, 350.0, np.zeros(12), PAPER_GAINS, configuration="passive"),
                 lambda: Control(PAPER_GAINS, oscillators=False)):
        with pytest.raises(ValueError, match="passive"):
            call()


def test_a_nonlinear_case_says_its_control():
    cases = {case.name: case for case in with_gains(figure_11_cases(), BogieParameters())}
    assert cases["passive-fault"].control == Control.passive()
    assert cases["5hz-0.5-15ms"].control == Control.feedback(PAPER_GAINS, 0.015)
    assert cases["5hz-0.5-15ms"].configuration == "with_oscillators"
    gainless = select_cases(figure_11_cases(), ["5hz-0.5-0ms"])[0]
    with pytest.raises(ValueError, match="no gains: use bogie.nonlinear.cases.with_gains"):
        gainless.control
