"""Shooting and continuation of hunting cycles, checked against the brute force and the linear
analysis."""

import numpy as np
import pytest

from bogie import BogieParameters
from bogie.nonlinear.bifurcation import bifurcation_diagrams, linear_critical_kmh
from bogie.cli import main
from bogie.nonlinear.continuation import (Branch, ShootingProblem, continue_branch, cycle_from_integration,
                                         periodic_orbit)
from bogie.nonlinear import SimulationSettings, initial_state, simulate, simulate_many
from bogie.nonlinear.cases import figure_11_cases, select_cases, with_gains
from bogie.linear.stability import critical_speed

BASE = BogieParameters()
CASE = select_cases(figure_11_cases(), ["passive-fault"])[0]


@pytest.fixture(scope="module")
def branch():
    linear = critical_speed(CASE.params(BASE), None, "passive").speed_kmh
    return continue_branch(CASE, BASE, start_speed_kmh=1.1 * linear, linear_critical_kmh=linear)


def test_every_cycle_converged_with_a_trivial_multiplier_of_one(branch):
    assert branch.status.startswith("amplitude vanished")
    assert all(c.converged and c.residual_m <= 1e-10 for c in branch.cycles)
    # 3e-4: central differences on a piecewise-smooth flow (flange kink) at 400 steps per period.
    # Measured 1.5e-4 at one cycle of this branch (246.00 km/h), whose perturbed runs cross the kink
    # differently (a step of 1e-6 instead of 1e-5 gives 6e-7 there), and below 2e-6 at the others.
    assert max(c.trivial_multiplier_error for c in branch.cycles) <= 3e-4


def test_the_branch_is_subcritical_and_ends_at_the_linear_critical_speed(branch):
    # The Hopf point, extrapolated to zero amplitude, is the eigen-analysis' critical speed
    # (measured 0.002 km/h apart); one fold below it, where the stable and unstable parts meet.
    assert branch.hopf_kmh == pytest.approx(branch.linear_critical_kmh, abs=0.05)
    assert len(branch.folds_kmh) == 1 and branch.nonlinear_critical_kmh == branch.folds_kmh[0]
    speeds, stable = branch.speeds_kmh, branch.stable
    fold = branch.folds_kmh[0]
    assert speeds.min() >= fold - 1e-6 and speeds.min() <= fold + 0.5
    # Stable from the start down to the fold, unstable from the fold up to the Hopf point.
    first_unstable = int(np.argmax(~stable))
    assert stable[:first_unstable].all() and not stable[first_unstable:].any()
    assert np.argmin(speeds) in (first_unstable - 1, first_unstable)


def test_the_corrector_takes_at_most_two_jacobians_per_cycle_and_chord_steps_of_one_run(monkeypatch):
    # Newton's corrector took a Jacobian (2 m + 3 runs) per iteration, 3.3 per cycle; the chord steps
    # with Broyden's update reuse the last point's and compute the converged cycle's own once.
    calls = {"jacobian": 0, "difference": 0}
    for name in calls:
        method = getattr(ShootingProblem, name)
        monkeypatch.setattr(ShootingProblem, name, lambda self, *args, _m=method, _n=name: (
            calls.__setitem__(_n, calls[_n] + 1), _m(self, *args))[1])
    linear = critical_speed(CASE.params(BASE), None, "passive").speed_kmh
    branch = continue_branch(CASE, BASE, start_speed_kmh=1.1 * linear, max_points=12)
    corrections = len(branch.cycles) - 1
    assert corrections == 11 and all(c.converged for c in branch.cycles)
    start = branch.cycles[0].iterations + 1  # the start's Newton, and the first tangent's
    # Measured 20: the 11 cycles' own, and 9 fresh ones in the long steps next to the fold (Newton: 36).
    assert calls["jacobian"] - start <= 2 * corrections
    assert calls["difference"] >= 2 * corrections


def test_a_corrector_run_that_blows_up_halves_the_step(monkeypatch):
    # A run that diverged (non-finite end state) once reached the least-squares solve, whose SVD
    # raised and ended the branch; it now fails the correction like a too long step.
    # The second run of the fourth correction diverges: after a Broyden update from it, the
    # Jacobian would hold NaN.
    calls = {"since_jacobian": 0, "jacobians": 0, "diverged": 0}
    difference, jacobian = ShootingProblem.difference, ShootingProblem.jacobian

    def counted_jacobian(self, *args):
        calls["since_jacobian"], calls["jacobians"] = 0, calls["jacobians"] + 1
        return jacobian(self, *args)

    def sometimes_diverging(self, *args):
        calls["since_jacobian"] += 1
        result = difference(self, *args)
        if calls["jacobians"] >= 4 and calls["since_jacobian"] == 2 and not calls["diverged"]:
            calls["diverged"] = 1
            return np.full_like(result, np.nan)
        return result

    monkeypatch.setattr(ShootingProblem, "jacobian", counted_jacobian)
    monkeypatch.setattr(ShootingProblem, "difference", sometimes_diverging)
    linear = critical_speed(CASE.params(BASE), None, "passive").speed_kmh
    branch = continue_branch(CASE, BASE, start_speed_kmh=1.1 * linear, max_points=6)
    assert calls["diverged"] and branch.status == "max_points reached" and len(branch.cycles) == 6


def test_cycles_integrated_forward_repeat_themselves(branch):
    # With a step other than the shooting's (T / 1000 against T / 400), so the cycle is one of the
    # flow and not only of the discrete map: back to the start to RK4's error at T / 400, measured
    # 1e-7 of the state after one period of the unstable cycle, 1e-6 after 20 of the stable one
    # (the period's error adds up as a phase drift). Bounds: 10 times those.
    stable = next(c for c in branch.cycles if c.stable and c.speed_kmh < 300)
    unstable = next(c for c in branch.cycles if not c.stable and c.amplitude_m > 0.004)
    for cycle, periods, tolerance in ((stable, 20, 1e-5), (unstable, 1, 1e-6)):
        run = simulate(CASE.params(BASE), cycle.speed_kmh, cycle.state, configuration=CASE.configuration,
                       settings=SimulationSettings(step_s=cycle.period_s / 1000, duration_s=periods * cycle.period_s,
                                                   decimation=0, flange_margin_m=np.inf))
        assert np.max(np.abs(run.final_state - cycle.state)) <= tolerance * np.max(np.abs(cycle.state))


def test_the_fold_and_the_stable_part_agree_with_the_brute_force(branch, tmp_path):
    speeds = np.linspace(230.0, 370.0, 8)
    diagram = bifurcation_diagrams([CASE], tmp_path / "bf.jsonl", BASE, speeds,
                                   settings=SimulationSettings(duration_s=15.0, decimation=0))[0]
    # The brute-force fold (bisection to 1 km/h from the followed cycle) against the continuation.
    assert diagram.nonlinear_critical_kmh == pytest.approx(branch.folds_kmh[0], abs=1.0)
    stable = branch.stable
    top = branch.speeds_kmh[stable].max()
    for speed, amplitude in zip(diagram.branch_speeds_kmh, diagram.branch_amplitude_m):
        if speed > top:
            continue
        on_branch = np.interp(speed, branch.speeds_kmh[stable][::-1], branch.amplitudes_m[stable][::-1])
        # Amplitudes: max |y_w1| of the samples (0.5 ms steps against T / 400): 2e-4 relative.
        assert on_branch == pytest.approx(amplitude, rel=2e-3)
    # The brute force's unstable-cycle estimates (midpoints between the basins, with half their
    # distance as the error) bracket the continued unstable cycles (measured at 5 speeds here, and at
    # 15 more of the no-fault and 7 Hz cases).
    estimate, error = diagram.unstable_cycle_estimate()
    assert np.isfinite(estimate).sum() >= 3
    speeds, amplitudes = branch.speeds_kmh[~stable], branch.amplitudes_m[~stable]
    order = np.argsort(speeds)
    for speed, middle, half in zip(diagram.speeds_kmh, estimate, error):
        if np.isfinite(middle):
            assert abs(np.interp(speed, speeds[order], amplitudes[order]) - middle) <= half


def test_a_cycle_that_does_not_converge_is_reported():
    problem = ShootingProblem(CASE, BASE)
    guess = np.zeros(12)
    guess[6] = 0.05  # a lateral velocity kick at 250 km/h, below the fold: no cycle nearby
    cycle = periodic_orbit(problem, 200.0, guess, 0.25, max_iterations=3)
    assert not cycle.converged and cycle.iterations == 3 and np.isfinite(cycle.residual_m)
    with pytest.raises(ValueError, match="no hunting cycle"):
        continue_branch(CASE, BASE, start_speed_kmh=200.0)


DELAYED = with_gains(select_cases(figure_11_cases(), ["5hz-0.5-15ms"]), BASE)[0]


@pytest.fixture(scope="module")
def delayed_branch():
    linear = linear_critical_kmh(DELAYED, BASE)
    return continue_branch(DELAYED, BASE, start_speed_kmh=1.1 * linear, linear_critical_kmh=linear)


def test_a_delayed_branch_runs_from_its_fold_to_the_hopf_point_of_the_cta(delayed_branch, tmp_path):
    # The shooting point holds the control history (9 Chebyshev nodes on [-15 ms, 0]); the branch
    # ends where the CTA's rightmost root crosses the axis (measured 0.001 km/h apart).
    branch = delayed_branch
    assert branch.status.startswith("amplitude vanished")
    assert branch.hopf_kmh == pytest.approx(branch.linear_critical_kmh, abs=0.05)
    assert all(c.converged and c.history.shape == (9, 2) for c in branch.cycles)
    assert max(c.trivial_multiplier_error for c in branch.cycles) <= 1e-4  # measured 1.5e-5
    diagram = bifurcation_diagrams([DELAYED], tmp_path / "bf.jsonl", BASE, np.linspace(370.0, 420.0, 6),
                                   settings=SimulationSettings(duration_s=15.0, decimation=0))[0]
    assert diagram.nonlinear_critical_kmh == pytest.approx(branch.nonlinear_critical_kmh, abs=1.0)  # 0.17 apart
    again = Branch.from_dict(branch.to_dict())
    assert np.array_equal(again.cycles[5].history, branch.cycles[5].history)


def test_delayed_cycles_integrated_forward_with_their_history_repeat_themselves(delayed_branch):
    # At T / 1000 against the shooting's T / 400: measured 9e-8 of the state after 20 periods of
    # the stable cycle, 8e-9 after one of an unstable one; the history the same. Bounds 10x.
    stable = delayed_branch.cycles[0]
    unstable = next(c for c in delayed_branch.cycles if not c.stable and c.amplitude_m < 0.006)
    problem = ShootingProblem(DELAYED, BASE)
    for cycle, periods, tolerance in ((stable, 20, 1e-6), (unstable, 1, 1e-7)):
        run = simulate_many(problem.params, cycle.speed_kmh, cycle.state, problem.gains, problem.delay_s,
                            settings=SimulationSettings(step_s=cycle.period_s / 1000, duration_s=periods * cycle.period_s,
                                                        decimation=0, flange_margin_m=np.inf),
                            initial_histories=cycle.history, configuration=problem.configuration)[0]
        assert np.max(np.abs(run.final_state - cycle.state)) <= tolerance * np.max(np.abs(cycle.state))
        assert np.max(np.abs(run.final_history - cycle.history)) <= tolerance * np.max(np.abs(cycle.history))


def test_the_delayed_cycle_converges_with_the_history_nodes(delayed_branch):
    # Spectral convergence: amplitude 3e-7 (relative) off with 4 intervals, 2e-10 with 8, against 12;
    # the dominant multipliers agree to the finite differences' noise (4e-8 measured).
    start = delayed_branch.cycles[0]
    cycles = {}
    for intervals in (4, 8, 12):
        problem = ShootingProblem(DELAYED, BASE, history_intervals=intervals)
        guess = np.concatenate([start.state, np.repeat(start.history[:1], intervals + 1, axis=0).ravel()])
        cycles[intervals] = periodic_orbit(problem, start.speed_kmh, guess, start.period_s)
        assert cycles[intervals].converged
    error = {k: abs(cycles[k].amplitude_m / cycles[12].amplitude_m - 1) for k in (4, 8)}
    assert error[8] <= 1e-8 and error[4] >= 30 * error[8]
    assert np.allclose(np.abs(cycles[8].multipliers[:3]), np.abs(cycles[12].multipliers[:3]), atol=1e-5)


def test_a_delayed_branch_started_at_the_hopf_point_finds_the_same_folds(delayed_branch):
    # The guess: the CTA's hunting mode at its critical speed, its past turned into the control
    # history; followed away from the Hopf point through the four folds (measured 1e-8 km/h from
    # those reached from above).
    from_hopf = continue_branch(DELAYED, BASE, start_speed_kmh="hopf", speed_range_kmh=(100.0, 450.0))
    first = from_hopf.cycles[0]
    assert first.converged and first.amplitude_m == pytest.approx(2e-4, rel=0.05) and first.history.shape == (9, 2)
    assert first.speed_kmh == pytest.approx(delayed_branch.linear_critical_kmh, abs=2.0)
    assert sorted(from_hopf.folds_kmh) == pytest.approx(sorted(delayed_branch.folds_kmh), abs=1e-3)
    assert from_hopf.hopf_kmh == pytest.approx(delayed_branch.linear_critical_kmh, abs=0.05)


def test_continuation_command(tmp_path, capsys):
    assert main(["continuation", "--quick", "--cases", "passive-fault", "--speeds-kmh", "220", "380", "5",
                 "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "passive-fault" in out and "245.9" in out and "333.20" in out
    assert (tmp_path / "continuation.png").stat().st_size > 10_000
    assert (tmp_path / "branch_passive-fault.json").exists()


def test_a_branch_started_at_the_hopf_point_finds_the_same_fold(branch):
    # From the other end: a 0.2 mm cycle next to the linear analysis' Hopf point, followed away
    # from it, down to the fold and up the stable part. The two folds agree to the bisection's
    # tolerance (measured 1e-7 km/h apart).
    from_hopf = continue_branch(CASE, BASE, start_speed_kmh="hopf", speed_range_kmh=(100.0, 450.0))
    assert from_hopf.cycles[0].converged and from_hopf.cycles[0].amplitude_m == pytest.approx(2e-4, rel=0.05)
    assert from_hopf.cycles[0].speed_kmh == pytest.approx(branch.linear_critical_kmh, abs=1.0)
    assert from_hopf.status == "left the speed range"
    assert len(from_hopf.folds_kmh) == 1
    assert from_hopf.folds_kmh[0] == pytest.approx(branch.folds_kmh[0], abs=1e-3)
    assert from_hopf.hopf_kmh == pytest.approx(branch.linear_critical_kmh, abs=0.05)


def test_a_cycle_reports_its_actuator_force_and_stroke_and_a_limit_caps_the_force():
    # The 5 Hz / 0.5 controlled bogie on its flange-bound cycle at 550 km/h: the law asks for
    # 22.5 kN; with a 5 kN limit the force sits on the limit and the cycle is another one.
    case = with_gains(select_cases(figure_11_cases(), ["5hz-0.5-0ms"]), BASE)[0]
    cycles = {}
    for limit in (np.inf, 5e3):
        base = BASE.replace(actuator_force_limit=limit)
        problem = ShootingProblem(case, base)
        guess, period = cycle_from_integration(problem, 550.0, initial_state("with_oscillators", 0.011))
        cycles[limit] = periodic_orbit(problem, 550.0, guess, period)
        assert cycles[limit].converged
    free, limited = cycles[np.inf], cycles[5e3]
    assert limited.peak_force_n == 5e3 < free.peak_force_n
    assert abs(limited.amplitude_m - free.amplitude_m) > 1e-4
    # The peaks are those of the orbit: the commanded force and the stroke along one period,
    # sampled at T / 2000, reach them to within the sampling.
    problem = ShootingProblem(case, BASE)
    run = simulate_many(problem.params, 550.0, free.state, problem.gains, settings=SimulationSettings(
        step_s=free.period_s / 2000, duration_s=free.period_s, decimation=1))[0]
    z = run.state("y_o1") - run.state("y_f") - BASE.oscillator_arm * run.state("phi_f")
    assert np.max(np.abs(run.forces_n)) == pytest.approx(free.peak_force_n, rel=1e-4)
    assert np.max(np.abs(z)) <= free.peak_stroke_m * (1 + 1e-4)
    assert free.peak_stroke_m > 0.005 and "peak force" in dict(free.rows())["actuators"]
    assert type(free).from_dict(free.to_dict()).peak_force_n == free.peak_force_n
