"""One delayed zeta_max evaluation: the reduced CTA in the C++ core against the paper's full-form
CTA matrix solved by numpy.linalg.eigvals, and a batch over delays.

Run:  python bench/bench_delay.py [--nodes 20] [--repeat 5]
"""

from __future__ import annotations

import argparse

import numpy as np
from _timing import best_time

from bogie import PAPER_GAINS, BogieParameters
from bogie import delay
from bogie.linear.numpy_reference import zeta_max_of_matrices


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--nodes", type=int, default=20)
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    params, speed, tau, N = BogieParameters().with_yaw_damper_fault(), 350.0, 0.015, args.nodes

    full = delay.delay_matrix(params, speed, PAPER_GAINS, tau, N, form="full")
    band = 2 * np.pi * delay.DEFAULT_BAND_HZ

    def numpy_full() -> float:  # the same band-limited index, from NumPy's eigenvalues
        return float(zeta_max_of_matrices(full, band=band))

    t_numpy = best_time(numpy_full, args.repeat)
    t_full_cpp = best_time(lambda: delay.delayed_index(params, speed, PAPER_GAINS, tau, N, form="full", threads=1),
                           args.repeat)
    t_reduced = best_time(lambda: delay.delayed_index(params, speed, PAPER_GAINS, tau, N, threads=1), args.repeat * 20)
    delays = np.linspace(0.0, 0.1, 400)
    t_batch = best_time(lambda: delay.delayed_index(params, speed, PAPER_GAINS, delays, N), args.repeat)
    agree = abs(delay.delayed_zeta_max(params, speed, PAPER_GAINS, tau, N) - numpy_full())

    print(f"delayed zeta_max, 350 km/h, tau 15 ms, N = {N}: full form {full.shape[0]} x {full.shape[0]}, "
          f"reduced {16 + 2 * N} x {16 + 2 * N}; |reduced - full numpy| = {agree:.1e}")
    print(f"{'method':<52}{'time [ms]':>10}{'ratio':>9}")
    for name, t in (("full CTA, numpy.linalg.eigvals", t_numpy), ("full CTA, bogie C++ (1 thread)", t_full_cpp),
                    ("reduced CTA, bogie C++ (1 thread)", t_reduced),
                    (f"reduced CTA, batch of {delays.size} delays, per evaluation", t_batch / delays.size)):
        print(f"{name:<52}{t * 1e3:>10.3f}{t_numpy / t:>8.1f}x")


if __name__ == "__main__":
    main()
