"""Issue 12's numerical guards, one test per probe: tiny and huge inputs, parameter ranges, diverged
runs, the CTA's convergence, empty batches, and the small input checks."""

import math
import warnings

import numpy as np
import pytest

import bogie
from bogie import PAPER_GAINS, BogieParameters
from bogie._internal.jsonio import dumps
from bogie.delay import CtaConvergenceWarning, delayed_index
from bogie.nonlinear import ContactGeometry, SimulationSettings, simulate, simulate_many
from bogie.linear.stability import eigenvalues, modal_analysis, zeta_max

FAULT = BogieParameters().with_yaw_damper_fault()


@pytest.mark.parametrize("speed_kmh", np.logspace(-12, 6, 37))
def test_speeds_over_many_decades_agree_or_are_refused(speed_kmh):
    # The probe: 1e-9 km/h gave zeta_max = 1.0 from the batch and -0.129 from the modal analysis.
    # Inside [1, 1500] km/h the batch, the modal path and NumPy agree; outside, one clear error.
    if not 1.0 <= speed_kmh <= 1500.0:
        for call in (lambda: zeta_max(FAULT, speed_kmh, PAPER_GAINS), lambda: modal_analysis(FAULT, speed_kmh),
                     lambda: bogie.LinearModel(FAULT, speed_kmh)):
            with pytest.raises(ValueError, match=r"speed_kmh = .* outside the allowed range \[1, 1500\] km/h"):
                call()
        return
    batch = zeta_max(FAULT, speed_kmh, PAPER_GAINS)
    values = np.linalg.eigvals(bogie.LinearModel(FAULT, speed_kmh).closed_loop(PAPER_GAINS))
    # Measured: 1.1e-14 at most (at 1 km/h); the bound allows for the two eigen-solvers' rounding.
    assert batch == pytest.approx(modal_analysis(FAULT, speed_kmh, PAPER_GAINS).zeta_max, abs=1e-10)
    assert batch == pytest.approx(np.max(values.real / np.abs(values)), abs=1e-10)


def _undelayed_band_index(speed_kmh=350.0):
    values = eigenvalues(FAULT, speed_kmh, PAPER_GAINS)
    inside = np.abs(values.imag) <= 2 * np.pi * 60
    return float(np.max(values.real[inside] / np.abs(values[inside])))


@pytest.mark.parametrize("delay_s", np.logspace(-15, -0.5, 30))
def test_delays_over_many_decades_are_resolved_or_no_delay(delay_s):
    # The probe: 1e-12 s gave 1.0 against -0.158 undelayed. Below 1 us the index is the undelayed
    # one, exactly; above it the CTA is converged (checked at two node counts) up to 0.3 s.
    undelayed = _undelayed_band_index()
    with warnings.catch_warnings():
        warnings.simplefilter("error", CtaConvergenceWarning)
        index = delayed_index(FAULT, 350.0, PAPER_GAINS, delay_s)
    if delay_s < bogie.delay.MIN_RESOLVED_DELAY_S:
        assert index.zeta_max == undelayed
    else:
        assert index.node_spread <= bogie.delay.CTA_SPREAD_TOLERANCE
    if delay_s <= 1e-3:  # d zeta_max / d tau is 3.5 per s near 0 (3.5e-6 measured at 1 us): continuity
        assert abs(index.zeta_max - undelayed) <= 10.0 * delay_s


def test_long_delays_warn_with_the_measured_spread():
    # The probe: at 10 s zeta_max was 0.0164 / 0.0197 / 0.0159 at N = 20 / 60 / 200, silently.
    with pytest.warns(CtaConvergenceWarning, match=r"not converged .* moves by up to [0-9.e-]+ between N = 20 and 30"):
        index = delayed_index(FAULT, 350.0, PAPER_GAINS, 10.0)
    assert index.node_spread > 1e-4
    with pytest.warns(CtaConvergenceWarning, match="critical speed with delay 2 s"):
        bogie.critical_speed(FAULT, PAPER_GAINS, delay_s=2.0)


def test_the_delayed_critical_speed_of_a_vanishing_delay_is_the_undelayed_one():
    # The probe: --delay-ms 1e-9 said "unstable already at 20 km/h", 1e-7 gave 523.5 against 517.0.
    undelayed = bogie.critical_speed(FAULT, PAPER_GAINS).speed_kmh
    for delay_s in (1e-12, 1e-10, 1e-9):
        assert bogie.critical_speed(FAULT, PAPER_GAINS, delay_s=delay_s).speed_kmh == pytest.approx(undelayed, abs=0.02)
    with pytest.raises(ValueError, match=r"speed_range_kmh = 1e-09 km/h is outside the allowed range"):
        bogie.critical_speed(FAULT, PAPER_GAINS, speed_range_kmh=(1e-9, 800.0))


@pytest.mark.parametrize("name", ["primary_lateral_stiffness", "kalker_lateral", "semi_wheelbase", "frame_mass",
                                  "flange_clearance", "friction_coefficient"])
def test_extreme_values_are_refused_naming_the_parameter_and_its_range(name):
    # The probes: 1e300 gave a 5.9e196 Hz hunting frequency, 32 NaN in JSON, an unnamed balancing error.
    spec = next(s for s in bogie.PARAMETER_SPECS if s["name"] == name)
    assert math.isfinite(spec["upper"])
    with pytest.raises(ValueError, match=rf"{name} = 1e\+300 .* outside the allowed range"):
        BogieParameters(**{name: 1e300})
    BogieParameters(**{name: spec["upper"]})  # the range's ends are allowed


def test_json_is_never_written_with_nan():
    with pytest.raises(ValueError, match=r"cannot write \.modes\[1\]\.zeta = nan to JSON"):
        dumps({"modes": [{"zeta": 1.0}, {"zeta": float("nan")}]})
    assert dumps({"a": [1.0, None]}, indent=None) == '{"a": [1.0, null]}'


def test_a_diverged_or_flange_exceeded_run_says_when_and_which_state():
    # The probe: a diverged run was described as "final amplitude 0.000 mm, growth died out".
    run = simulate(FAULT, 350.0, 0.003, configuration="passive",
                   settings=SimulationSettings(duration_s=3.0, divergence_limit=0.005))
    assert run.status == "diverged" and not run.completed
    assert run.limit.limit == 0.005 and abs(run.limit.value) > 0.005
    assert run.limit.state in run.state_names and 0 < run.end_time_s < 3.0
    assert f"diverged at t = {run.end_time_s:.4g} s: {run.limit.state}" in run.describe_end()
    flange = simulate(FAULT, 350.0, 0.003, configuration="passive",
                      settings=SimulationSettings(duration_s=3.0, flange_margin_m=0.0))
    assert flange.status == "flange_exceeded" and flange.limit.state in ("y_w1", "y_w2")
    assert abs(flange.limit.value) > FAULT.flange_clearance
    short = SimulationSettings(duration_s=1.0)
    assert simulate(FAULT, 350.0, 0.003, configuration="passive", settings=short).limit is None


def test_a_step_too_large_for_the_fastest_mode_is_refused_before_the_run():
    with pytest.raises(ValueError, match=r"step_s = 0.5 s is too large .* largest stable step is 0.0\d+ s"):
        simulate(FAULT, 350.0, 0.003, configuration="passive",
                 settings=SimulationSettings(duration_s=1.0, step_s=0.5))
    with pytest.raises(ValueError, match=r"step = 2 is outside the allowed range \(0, duration\] s"):
        simulate(FAULT, 350.0, 0.003, configuration="passive",
                 settings=SimulationSettings(duration_s=1.0, step_s=2.0))
    # The probe's gains of 1e12 are refused by their range; at 1e9, the top of it, the closed loop's
    # fastest mode (|lambda| = 8.3e3 1/s) needs a step below 0.34 ms.
    with pytest.raises(ValueError, match="too large for this model"):
        simulate(FAULT, 350.0, 0.003, gains=(1e9, 1e9, 1e9, 1e9))
    with pytest.raises(ValueError, match=r"gains = 1e\+12 is outside the allowed range"):
        simulate(FAULT, 350.0, 0.003, gains=(1e12, 1e12, 1e12, 1e12))


def test_the_step_check_survives_its_kept_spectra_being_emptied(monkeypatch):
    # A continuation's runs once failed with a KeyError: a batch whose first speed was kept and whose
    # others were not emptied the full store of spectra, and then read the kept one from it.
    from bogie.nonlinear import simulation

    monkeypatch.setattr(simulation, "SPECTRA_KEPT", 2)
    monkeypatch.setattr(simulation, "_SPECTRA", {})
    settings = SimulationSettings(duration_s=0.01)
    simulation.check_step([FAULT], np.array([350.0]), np.zeros((0, 4)), settings, "passive")
    assert len(simulation._SPECTRA) == 1
    simulation.check_step([FAULT], np.array([350.0, 351.0, 352.0]), np.zeros((0, 4)), settings, "passive")
    assert len(simulation._SPECTRA) == 3  # emptied, then all three computed


def test_a_run_too_large_to_keep_is_refused_with_its_size():
    settings = SimulationSettings(duration_s=1e5, step_s=5e-4, decimation=1)
    with pytest.raises(ValueError, match=r"would take \d+\.\d GiB \(limit 4 GiB\).*raise decimation"):
        simulate(FAULT, 350.0, 0.003, configuration="passive", settings=settings)


def test_empty_batches_give_empty_results():
    # The probe: gains of shape (0, 4) were taken as "no gains" and gave one result.
    none = np.zeros((0, 4))
    assert zeta_max(FAULT, 350.0, none).shape == (0,)
    assert zeta_max([], 350.0, PAPER_GAINS).shape == (0,)
    assert zeta_max(FAULT, [], PAPER_GAINS).shape == (0,)
    assert eigenvalues(FAULT, 350.0, none).shape == (0, 16)
    assert delayed_index(FAULT, 350.0, none, 0.015).zeta_max.shape == (0,)
    assert delayed_index(FAULT, 350.0, PAPER_GAINS, []).zeta_max.shape == (0,)
    assert simulate_many(FAULT, [], np.zeros(12), configuration="passive") == []
    assert simulate_many(FAULT, 350.0, np.zeros((0, 12)), configuration="passive") == []
    assert zeta_max(FAULT, 350.0, None) == zeta_max(FAULT, 350.0)  # None stays the open loop


def test_numpy_numbers_are_accepted_and_too_large_integers_refused():
    assert BogieParameters(frame_mass=np.int64(2400)).frame_mass == 2400.0
    assert BogieParameters(frame_mass=np.float32(2400)).frame_mass == 2400.0
    with pytest.raises(ValueError, match="frame_mass must be a number"):
        BogieParameters(frame_mass=10**400)
    with pytest.raises(ValueError, match="frame_mass must be a number"):
        BogieParameters(frame_mass="2400")


def test_batch_inputs_of_any_kind_are_numbers_or_named():
    # An iterator of parameter sets is a batch like a list; integers beyond a float are named.
    assert zeta_max((p for p in [FAULT]), 350.0, PAPER_GAINS) == pytest.approx(zeta_max(FAULT, 350.0, PAPER_GAINS))
    with pytest.raises(ValueError, match="speed_kmh must be numbers"):
        zeta_max(FAULT, [10**400], PAPER_GAINS)
    with pytest.raises(ValueError, match="delay_s must be numbers"):
        delayed_index(FAULT, 350.0, PAPER_GAINS, [10**400])
    with pytest.raises(ValueError, match="band_hz = -1"):  # checked before an empty batch returns
        delayed_index(FAULT, [], PAPER_GAINS, 0.015, band_hz=-1)
    with pytest.raises(ValueError, match=r"critical_speed takes one gain vector"):
        bogie.critical_speed(FAULT, np.zeros((0, 4)))  # was the open loop, silently


def test_counts_are_integers_not_rounded():
    with pytest.raises(ValueError, match=r"nodes = 2.5 must be an integer in \[2, 400\]"):
        delayed_index(FAULT, 350.0, PAPER_GAINS, 0.015, nodes=2.5)
    with pytest.raises(ValueError, match=r"threads = 1.5 must be an integer"):
        zeta_max(FAULT, 350.0, PAPER_GAINS, threads=1.5)
    with pytest.raises(ValueError, match=r"decimation = 2.5 must be an integer"):
        SimulationSettings(decimation=2.5).core()
    with pytest.raises(ValueError, match=r"threads = 1.5 must be an integer"):  # was a raw pybind11 TypeError
        simulate_many(FAULT, 350.0, np.zeros(12), configuration="passive",
                      settings=SimulationSettings(duration_s=0.1), threads=1.5)
    assert delayed_index(FAULT, 350.0, PAPER_GAINS, 0.015, nodes=np.int64(20)).zeta_max == \
        delayed_index(FAULT, 350.0, PAPER_GAINS, 0.015, nodes=20.0).zeta_max


def test_selecting_a_design_at_a_nan_limit_is_refused():
    # The probe: select(nan) was accepted (no design is <= NaN, and nothing said so).
    from bogie.design.optimize import select_design

    gains, zeta, effort = np.zeros((2, 4)), np.array([-0.2, -0.1]), np.array([2.0, 1.0])
    with pytest.raises(ValueError, match="zeta_limit = nan must be finite"):
        select_design(gains, zeta, effort, float("nan"))
    assert select_design(gains, zeta, effort, -0.15).effort == 2.0


def test_a_contact_table_must_hold_the_centred_wheelset():
    y = np.linspace(-0.01, 0.01, 21)
    with pytest.raises(ValueError, match="must contain the centred wheelset"):
        ContactGeometry.table(y[11:], 0.3 * y[11:])
    with pytest.raises(ValueError, match=r"r_left - r_right = 0.0001 m at y = 0"):
        ContactGeometry.table(y, 0.3 * y + 1e-4)
    assert ContactGeometry.table(y, 0.3 * y).conicity_at_centre == pytest.approx(0.15, rel=1e-9)


def test_speeds_and_tolerances_are_checked_before_any_work(tmp_path):
    # Found while writing the lower-level docstrings: a design sweep's own speed, a bifurcation
    # speed above the model's range (it failed inside a sweep task, after other points were saved)
    # and a negative neutral tolerance of the modal analysis went unchecked.
    from bogie.design.maps import design_sweep
    from bogie.nonlinear.bifurcation import bifurcation_diagrams
    from bogie.nonlinear.cases import figure_11_cases, select_cases
    from bogie.sweep import Grid

    with pytest.raises(ValueError, match=r"speed_kmh = 3000 km/h is outside the allowed range"):
        design_sweep(Grid({"oscillator_mass": [10.0]}), tmp_path / "d.jsonl", speed_kmh=3000.0)
    with pytest.raises(ValueError, match=r"speeds_kmh = 3000 km/h is outside the allowed range"):
        bifurcation_diagrams(select_cases(figure_11_cases(), ["passive-fault"]), tmp_path / "b.jsonl",
                             speeds_kmh=(300.0, 3000.0))
    with pytest.raises(ValueError, match=r"neutral_tolerance = -1 is outside the allowed range"):
        bogie.modal_analysis(FAULT, 350.0, neutral_tolerance=-1.0)
    assert not any(tmp_path.iterdir())


def test_one_case_functions_refuse_batches_and_out_of_range_values():
    # delay_matrix and delayed_eigenvalues are one case: a batch used to be cut to its first entry.
    from bogie.delay.accuracy import scalar_delay_roots
    from bogie.delay.cta import delay_matrix, delayed_eigenvalues
    from bogie.nonlinear.bifurcation import classify

    for call in (lambda: delay_matrix(None, [350.0, 400.0], PAPER_GAINS),
                 lambda: delay_matrix(None, 350.0, np.tile(PAPER_GAINS, (2, 1))),
                 lambda: delayed_eigenvalues(None, 350.0, PAPER_GAINS, [0.01, 0.02]),
                 lambda: delay_matrix([BogieParameters(), BogieParameters()], 350.0, PAPER_GAINS),
                 lambda: modal_analysis(None, [350.0, 400.0]),
                 lambda: modal_analysis(None, 350.0, np.tile(PAPER_GAINS, (2, 1)))):
        with pytest.raises(ValueError, match="one"):
            call()
    with pytest.raises(ValueError, match=r"tau = 0 s is outside the allowed range \(0, inf\)"):
        scalar_delay_roots(-1.0, -2.0, 0.0)
    with pytest.raises(ValueError, match="'finished' is not a run's status"):
        classify("finished", 0.01, 0.01)
    from bogie.delay.accuracy import cta_accuracy

    with pytest.raises(ValueError, match="band_hz = 0.01 Hz holds no root"):
        cta_accuracy(band_hz=0.01)
