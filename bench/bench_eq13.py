"""Eq. 13 by the gradient method against the differential-evolution path, at the paper's DE budget.

Run:  python bench/bench_eq13.py [--conditions 50] [--delayed-share 0.4]
1. The paper's condition (350 km/h, 5 Hz / 0.5, faulty bogie), without delay and at 15 ms: the
   time of each method (best of 10 for the gradient, after a warm-up; best of 3 DE runs), their designs.
2. Random conditions (speed, oscillator frequency and damping, mass, fault state, and a delay for
   a share of them): both designs evaluated with the same index; the gradient one must be
   feasible, with effort within 1 % of the DE one or lower, and its least zeta_max no higher than
   DE's + 1e-4. Where it is lower, the DE design is the suboptimal one (both are feasible).
Both methods on all cores (threads=0).
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from bogie import BogieParameters
from bogie.design.eq13 import select_gains
from bogie.design.optimize import stability_index


def timed(function, repeat: int = 1):
    best, result = np.inf, None
    for _ in range(repeat):
        start = time.perf_counter()
        result = function()
        best = min(best, time.perf_counter() - start)
    return result, best


def paper_condition() -> None:
    params = BogieParameters().with_yaw_damper_fault()
    select_gains(params, 350.0, method="gradient")  # imports and first calls
    print("Eq. 13 at 350 km/h, 5 Hz / 0.5, faulty bogie")
    print(f"{'delay':>8}{'method':>10}{'time [s]':>10}{'evaluations':>13}{'effort':>13}{'zeta_max':>10}  gains")
    for delay in (None, 0.015):
        # Best of several for both: a design of 10-40 ms on a shared 2-core machine varies by a half.
        ours, t_ours = timed(lambda: select_gains(params, 350.0, delays_s=delay, method="gradient"), 10)
        theirs, t_theirs = timed(lambda: select_gains(params, 350.0, delays_s=delay, method="de"), 3)
        for name, design, t in (("gradient", ours, t_ours), ("de", theirs, t_theirs)):
            print(f"{(delay or 0) * 1e3:>6g}ms{name:>10}{t:>10.3f}{design.evaluations:>13}{design.effort:>13.5e}"
                  f"{design.zeta_max:>10.5f}  {np.round(design.gains).tolist()}")
        print(f"{'':>8}gradient {t_theirs / t_ours:.0f} times faster")


def random_conditions(count: int, delayed_share: float, seed: int = 5) -> None:
    rng = np.random.default_rng(seed)
    rows, lower = [], 0
    t_ours_total = t_theirs_total = 0.0
    for i in range(count):
        params = BogieParameters(oscillator_frequency=rng.uniform(2.0, 10.0),
                                 oscillator_damping_ratio=rng.uniform(0.2, 1.0),
                                 oscillator_mass=rng.uniform(5.0, 850.0)).with_yaw_damper_fault(bool(rng.integers(2)))
        speed = float(rng.uniform(200.0, 550.0))
        delay = float(rng.uniform(0.005, 0.03)) if rng.uniform() < delayed_share else None
        ours, t_ours = timed(lambda: select_gains(params, speed, delays_s=delay, method="gradient"))
        theirs, t_theirs = timed(lambda: select_gains(params, speed, delays_s=delay, method="de"))
        t_ours_total, t_theirs_total = t_ours_total + t_ours, t_theirs_total + t_theirs
        index = stability_index(params, speed, np.array([ours.gains, theirs.gains]), () if delay is None else (delay,))
        feasible = index[0] <= ours.zeta_set + 1e-6
        ratio = (ours.effort + 1e-6) / (theirs.effort + 1e-6)
        lower += ratio < 0.999
        rows.append((feasible, ratio, ours.zeta_min - theirs.zeta_min))
        print(f"{i:>3} {speed:6.1f} km/h f_o {params.oscillator_frequency:5.2f} xi_o {params.oscillator_damping_ratio:4.2f} "
              f"m_o {params.oscillator_mass:6.1f} fault {params.yaw_damper_fault!s:>5} delay "
              f"{(delay or 0) * 1e3:5.1f} ms | effort ratio {ratio:.4f} zeta_min diff {rows[-1][2]:+.1e} "
              f"feasible {feasible} ({index[0]:.5f} vs DE {index[1]:.5f}) | {t_ours:.2f} s vs {t_theirs:.2f} s")
    feasible, ratios, diffs = zip(*rows)
    print(f"{count} conditions: all feasible {all(feasible)}; effort ratio max {max(ratios):.4f}, min "
          f"{min(ratios):.4f} ({lower} lower than DE by more than 0.1 %); zeta_min diff max {max(diffs):+.1e}; "
          f"total time {t_ours_total:.1f} s against {t_theirs_total:.1f} s ({t_theirs_total / t_ours_total:.0f}x)")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--conditions", type=int, default=50)
    parser.add_argument("--delayed-share", type=float, default=0.4)
    args = parser.parse_args()
    paper_condition()
    random_conditions(args.conditions, args.delayed_share)


if __name__ == "__main__":
    main()
