"""One 10 s run of the nonlinear bogie at a fixed 1e-4 s step: bogie's C++ RK4 against
scipy.integrate.solve_ivp on the NumPy right-hand side (RK45 at max_step 1e-4, and adaptive at
rtol 1e-8, atol 1e-11) and a Numba @njit RK4 of the same model; then the C++ batch over threads.

Run:  python bench/bench_nonlinear.py [--repeat 5] [--quick]
Cases: the faulty passive bogie (12 states, hunts to a ~13 mm limit cycle) and the faulty bogie
with the paper's undelayed control (16 states), both at 350 km/h from y_w1 = 3 mm. ``--quick``
integrates only 1 s with solve_ivp at max_step 1e-4 and scales its time by 10 (labelled). The Numba
part is skipped, with a note, if numba is not installed. "rel diff" is max|x - x_C++| / max|x_C++|
on the final state; the RK4 rows' RHS evals are 4 a step, by count, not measured.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import os
import time

import numpy as np
from _timing import best_time
from scipy.integrate import solve_ivp

from bogie import PAPER_GAINS, BogieParameters
from bogie.linear.control import Control
from bogie.nonlinear import SimulationSettings, simulate, simulate_many
from bogie.linear.numpy_reference import NonlinearNumpyModel

try:
    from numba import njit
except ImportError:
    njit = None

STEP, DURATION, SPEED, Y0 = 1e-4, 10.0, 350.0, 0.003


def _rk4(A, inverse_mass, x0, speed, f11, f22, l0, radius, lam0, lam2, limit, clearance, stiffness, h, steps):
    """Fixed-step RK4 of NonlinearNumpyModel.rhs with explicit loops (compiled by numba.njit)."""
    ns, n = x0.size, inverse_mass.size

    def rhs(x, dx):
        for i in range(ns):
            s = 0.0
            for j in range(ns):
                s += A[i, j] * x[j]
            dx[i] = s
        for k in range(2):
            y, psi, dy, dpsi = x[2 * k], x[2 * k + 1], x[n + 2 * k], x[n + 2 * k + 1]
            xi_x = l0 * dpsi / speed + (lam0 + lam2 * y * y) * y / radius
            xi_y = dy / speed - psi
            beta = math.hypot(f11 * xi_x, f22 * xi_y) / limit
            eps = 1.0 - beta / 3.0 + beta * beta / 27.0 if beta <= 3.0 else 1.0 / beta
            lateral = -2.0 * eps * f22 * xi_y
            if abs(y) > clearance:
                lateral -= stiffness * (y - math.copysign(clearance, y))
            dx[n + 2 * k] += inverse_mass[2 * k] * lateral
            dx[n + 2 * k + 1] += inverse_mass[2 * k + 1] * (-2.0 * eps * f11 * l0 * xi_x)

    x = x0.copy()
    k1, k2, k3, k4, stage = np.empty(ns), np.empty(ns), np.empty(ns), np.empty(ns), np.empty(ns)
    for _ in range(steps):
        rhs(x, k1)
        for i in range(ns):
            stage[i] = x[i] + 0.5 * h * k1[i]
        rhs(stage, k2)
        for i in range(ns):
            stage[i] = x[i] + 0.5 * h * k2[i]
        rhs(stage, k3)
        for i in range(ns):
            stage[i] = x[i] + h * k3[i]
        rhs(stage, k4)
        for i in range(ns):
            x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
    return x


def _numba_args(m: NonlinearNumpyModel, x0: np.ndarray, steps: int) -> tuple:
    return (m.A_suspension, m.inverse_mass, x0, m.speed, *m.kalker, m.contact_semispacing, m.wheel_radius,
            *m.conicity, m.saturation_limit, *m.flange, STEP, steps)


def _rel(x: np.ndarray, reference: np.ndarray) -> float:
    return float(np.max(np.abs(x - reference)) / np.max(np.abs(reference)))


def bench_case(name, params, control: Control, repeat, quick, rk4) -> None:
    settings = SimulationSettings(step_s=STEP, duration_s=DURATION, decimation=0)
    gains, configuration = control.gains, control.configuration
    run = simulate(params, SPEED, Y0, gains=gains, settings=settings, configuration=configuration)
    t_cpp = best_time(lambda: simulate(params, SPEED, Y0, gains=gains, settings=settings, configuration=configuration),
                      repeat)
    model = NonlinearNumpyModel.of(params, SPEED, gains, configuration)
    x0 = np.zeros(run.final_state.size)
    x0[0] = Y0
    rows = [("bogie C++ RK4, h 1e-4 (best of %d)" % repeat, t_cpp, 4 * round(DURATION / STEP), 0.0)]

    span = 1.0 if quick else DURATION  # solve_ivp at max_step 1e-4 is the slow one
    reference = run.final_state if not quick else simulate(
        params, SPEED, Y0, gains=gains, settings=SimulationSettings(step_s=STEP, duration_s=span, decimation=0),
        configuration=configuration).final_state
    start = time.perf_counter()
    sol = solve_ivp(model.rhs, (0.0, span), x0, method="RK45", max_step=STEP)
    t_fixed = (time.perf_counter() - start) * DURATION / span
    label = "scipy RK45, max_step 1e-4" + (" (1 s, time x10)" if quick else "")
    rows.append((label, t_fixed, sol.nfev, _rel(sol.y[:, -1], reference)))
    start = time.perf_counter()
    sol = solve_ivp(model.rhs, (0.0, DURATION), x0, method="RK45", rtol=1e-8, atol=1e-11)
    rows.append(("scipy RK45 adaptive, rtol 1e-8 atol 1e-11", time.perf_counter() - start, sol.nfev,
                 _rel(sol.y[:, -1], run.final_state)))

    if rk4 is not None:
        args = _numba_args(model, x0, round(DURATION / STEP))
        rk4(*args)  # warm-up
        t_numba = best_time(lambda: rk4(*args), repeat)
        rows.append(("numba @njit RK4, h 1e-4 (best of %d)" % repeat, t_numba, 4 * round(DURATION / STEP),
                     _rel(rk4(*args), run.final_state)))

    half = simulate(params, SPEED, Y0, gains=gains, settings=dataclasses.replace(settings, step_s=STEP / 2),
                    configuration=configuration)
    print(f"\n{name}: {run.final_state.size} states, {run.status}, amplitude {run.amplitude_m * 1e3:.3g} mm")
    print(f"{'method':<46}{'time [s]':>10}{'/ C++':>9}{'RHS evals':>11}{'rel diff':>10}")
    for label, t, nfev, diff in rows:
        print(f"{label:<46}{t:>10.4f}{t / t_cpp:>8.1f}x{nfev:>11}{diff:>10.1e}")
    kink = (f"; the flange contact (|y| > {params.flange_clearance * 1e3:g} mm) is a kink: the C++ splits its "
            "steps there, solve_ivp and the Numba RK4 step across it, which lowers their order"
            if run.amplitude_m > params.flange_clearance else "")
    print(f"(C++ RK4 at h 5e-5 vs 1e-4: rel diff {_rel(half.final_state, run.final_state):.1e}, the step's error{kink})")
    if np.max(np.abs(run.final_state)) < 1e-11:
        print(f"(the final state, max {np.max(np.abs(run.final_state)):.1e}, is below atol 1e-11: the adaptive"
              f" run's rel diff is meaningless; its abs diff is {np.max(np.abs(sol.y[:, -1] - run.final_state)):.1e})")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--repeat", type=int, default=5, help="timing repeats of the fast runs (best is kept)")
    parser.add_argument("--quick", action="store_true", help="solve_ivp at max_step 1e-4 over 1 s, time scaled x10")
    args = parser.parse_args()
    params = BogieParameters().with_yaw_damper_fault()
    print(f"nonlinear bogie, {DURATION:g} s at {SPEED:g} km/h, step {STEP:g} s, {os.cpu_count()} cores")
    rk4 = None
    if njit is None:
        print("numba is not installed: the Numba RK4 is skipped (pip install numba to include it)")
    else:
        rk4 = njit(_rk4)
        model = NonlinearNumpyModel.of(params, SPEED, configuration="passive")
        start = time.perf_counter()
        rk4(*_numba_args(model, np.zeros(12), 1))  # one signature serves both cases
        print(f"numba compile (first call, one step): {time.perf_counter() - start:.2f} s")
    bench_case("passive, yaw-damper fault", params, Control.passive(), args.repeat, args.quick, rk4)
    bench_case("controlled (1858, 40630, 1858, 40630), undelayed, fault", params, Control.feedback(PAPER_GAINS),
               args.repeat, args.quick, rk4)

    settings = SimulationSettings(step_s=STEP, duration_s=DURATION, decimation=0)
    initials = np.zeros((8, 12))
    initials[:, 0] = np.linspace(0.001, 0.008, 8)
    t_seq = best_time(lambda: [simulate(params, SPEED, x, settings=settings, configuration="passive")
                               for x in initials], args.repeat)
    t_batch = best_time(lambda: simulate_many(params, SPEED, initials, settings=settings, threads=2,
                                              configuration="passive"), args.repeat)
    print("\nC++ batch, 8 passive runs of 10 s")
    print(f"{'8 sequential simulate calls':<46}{t_seq:>10.4f}")
    print(f"{'simulate_many, threads=2':<46}{t_batch:>10.4f}{t_seq / t_batch:>8.2f}x speed-up")


if __name__ == "__main__":
    main()
