"""Shared timing helper of the benchmarks."""

import time


def best_time(function, repeat: int) -> float:
    """The shortest wall time of ``repeat`` calls [s]."""
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return min(times)
