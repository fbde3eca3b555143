"""One hunting branch by continuation against the brute-force diagram of the same speed range.

    python bench/bench_continuation.py

The branch (passive bogie with fault, 7 Hz undelayed, 5 Hz with 15 ms delay: from 1.1 times the
linear critical speed down through the fold and up the unstable part to the Hopf point; the
delayed one with its control history among the unknowns) and the brute-force diagram over the branch's
speed range (31 speeds x 4 amplitudes x 15 s, plus the followed branch and its fold bisection),
timed in one run; both give the fold, only the continuation the unstable branch and the Hopf point.
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

import numpy as np

from bogie import BogieParameters
from bogie.nonlinear.bifurcation import bifurcation_diagrams, linear_critical_kmh
from bogie.nonlinear.continuation import continue_branch
from bogie.nonlinear.cases import figure_11_cases, select_cases, with_gains


def main() -> None:
    base = BogieParameters()
    for name in ("passive-fault", "7hz-0.5-0ms", "5hz-0.5-15ms"):
        case = with_gains(select_cases(figure_11_cases(), [name]), base)[0]
        linear = linear_critical_kmh(case, base)
        start = time.perf_counter()
        branch = continue_branch(case, base, start_speed_kmh=1.1 * linear, linear_critical_kmh=linear)
        continuation = time.perf_counter() - start
        low, high = branch.speeds_kmh.min(), branch.speeds_kmh.max()
        with tempfile.TemporaryDirectory() as folder:
            start = time.perf_counter()
            diagram = bifurcation_diagrams([case], Path(folder) / "bf.jsonl", base, np.linspace(low - 10, high, 31))[0]
            brute = time.perf_counter() - start
        print(f"{name}: continuation {continuation:.2f} s ({len(branch.cycles)} cycles, folds "
              f"{', '.join(f'{f:.2f}' for f in branch.folds_kmh)} km/h, Hopf {branch.hopf_kmh:.2f} km/h, "
              f"linear {linear:.2f} km/h); brute force {brute:.2f} s (fold {diagram.nonlinear_critical_kmh:.2f} km/h); "
              f"ratio {brute / continuation:.2f}")


if __name__ == "__main__":
    main()
