"""Time of one Fig. 11 diagram (31 speeds x 4 initial amplitudes x 15 s, plus the followed branch)
and of all eight cases, on the sweep engine (a process per core, each task a batch of its
amplitudes in one C++ call), against the same runs one by one in a Python loop over single C++
calls on one core (what a user without the sweep engine would write).

    python bench/bench_bifurcation.py
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path


from bogie import BogieParameters
from bogie.nonlinear.bifurcation import DEFAULT_AMPLITUDES_M, DEFAULT_SETTINGS, DEFAULT_SPEEDS_KMH, bifurcation_diagrams, mode_states
from bogie.nonlinear import simulate
from bogie.nonlinear.cases import figure_11_cases, select_cases, with_gains


def main() -> None:
    base = BogieParameters()
    cases = with_gains(figure_11_cases(), base)
    one = select_cases(cases, ["passive-fault"])
    with tempfile.TemporaryDirectory() as folder:
        start = time.perf_counter()
        diagram = bifurcation_diagrams(one, Path(folder) / "one.jsonl", base)[0]
        one_case = time.perf_counter() - start
        start = time.perf_counter()
        bifurcation_diagrams(cases, Path(folder) / "all.jsonl", base)
        all_cases = time.perf_counter() - start

    # The brute-force runs of the same case, one simulate() call at a time, on one core.
    case = one[0]
    params = case.params(base)
    start = time.perf_counter()
    for speed in DEFAULT_SPEEDS_KMH:
        for state in mode_states(params, speed, None, DEFAULT_AMPLITUDES_M, case.configuration):
            simulate(params, speed, state, settings=DEFAULT_SETTINGS, configuration=case.configuration)
    loop = time.perf_counter() - start
    runs = len(DEFAULT_SPEEDS_KMH) * len(DEFAULT_AMPLITUDES_M)
    print(f"Fig. 11 (b): {runs} runs of {DEFAULT_SETTINGS.duration_s:g} s at h = {DEFAULT_SETTINGS.step_s * 1e3:g} ms "
          f"+ followed branch: {one_case:.2f} s (fold {diagram.nonlinear_critical_kmh:.1f} km/h; target: under 180 s)")
    print(f"the same {runs} brute-force runs in a Python loop of single calls: {loop:.2f} s "
          f"({loop / one_case:.1f}x the sweep, which also follows the branch)")
    print(f"all {len(cases)} cases of Fig. 11: {all_cases:.2f} s")
    print(f"per run: {loop / runs * 1e3:.1f} ms for {DEFAULT_SETTINGS.duration_s / DEFAULT_SETTINGS.step_s:.0f} steps "
          f"({loop / runs / (DEFAULT_SETTINGS.duration_s / DEFAULT_SETTINGS.step_s) * 1e9:.0f} ns per RK4 step)")


if __name__ == "__main__":
    main()
