"""Batch zeta_max: bogie's C++ core against NumPy's batched eigvals on the same closed loops.

Run:  python bench/bench_zeta_max.py [--n 4000] [--repeat 5]
Prints evaluations per second of each way and their ratio, and the single-call latency from Python.
For a fair NumPy, run with OPENBLAS_CORETYPE and OPENBLAS_L2_SIZE unset (see the README).
"""

from __future__ import annotations

import argparse
import os

import numpy as np
from _timing import best_time

import bogie
from bogie import PAPER_GAINS, BogieParameters, LinearModel
from bogie.linear.numpy_reference import closed_loops as numpy_closed_loops
from bogie.linear.numpy_reference import zeta_max_of_matrices as numpy_zeta_max


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--n", type=int, default=4000, help="gain vectors per batch")
    parser.add_argument("--repeat", type=int, default=5, help="timing repeats (best is kept)")
    args = parser.parse_args()

    params = BogieParameters().with_yaw_damper_fault()
    speed_kmh = 350.0
    gains = np.random.default_rng(0).uniform(-1e5, 1e5, size=(args.n, 4))
    model = LinearModel(params, speed_kmh)

    ours = bogie.zeta_max(params, speed_kmh, gains)
    reference = numpy_zeta_max(numpy_closed_loops(model, gains))
    agreement = np.max(np.abs(ours - reference))

    t_ours = best_time(lambda: bogie.zeta_max(params, speed_kmh, gains), args.repeat)
    t_ours_1 = best_time(lambda: bogie.zeta_max(params, speed_kmh, gains, threads=1), args.repeat)
    stack = numpy_closed_loops(model, gains)
    t_np_eig = best_time(lambda: numpy_zeta_max(stack), args.repeat)
    t_np_all = best_time(lambda: numpy_zeta_max(numpy_closed_loops(model, gains)), args.repeat)

    single = gains[0]
    calls = 2000
    t_single = best_time(lambda: [bogie.zeta_max(params, speed_kmh, single) for _ in range(calls)], 3) / calls
    one = model.closed_loop(single)
    t_single_np = best_time(lambda: [numpy_zeta_max(one[np.newaxis]) for _ in range(calls)], 3) / calls

    n = args.n
    print(f"batch zeta_max, {n} gain vectors, 16 x 16 closed loops, 350 km/h, {os.cpu_count()} cores")
    print(f"max |ours - numpy| = {agreement:.2e}")
    print(f"{'method':<46}{'evals/s':>12}{'ratio':>9}")
    rows = [
        ("bogie.zeta_max (C++, all cores)", t_ours),
        ("bogie.zeta_max (C++, threads=1)", t_ours_1),
        ("numpy.linalg.eigvals on prebuilt stack", t_np_eig),
        ("numpy: build stack + eigvals", t_np_all),
    ]
    for name, t in rows:
        print(f"{name:<46}{n / t:>12.0f}{t_np_eig / t:>8.2f}x")
    print(f"speed-up against numpy eigvals on the same matrices: {t_np_eig / t_ours:.2f}x "
          f"(per core {t_np_eig / t_ours_1:.2f}x)")
    print(f"single call from Python: bogie.zeta_max {t_single * 1e6:.1f} us, "
          f"numpy eigvals of one matrix {t_single_np * 1e6:.1f} us")
    print(f"closed loop of the paper's gains: zeta_max = {bogie.zeta_max(params, speed_kmh, PAPER_GAINS):.4f}")


if __name__ == "__main__":
    main()
