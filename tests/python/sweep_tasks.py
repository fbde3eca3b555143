"""Sweep tasks for the tests: module level so that worker processes can import them."""

import os
import time
from pathlib import Path


def counting_task(point, log_dir, seconds=0.0):
    """Record each call in a file per point, return a value derived from the point."""
    time.sleep(seconds)
    name = "_".join(f"{k}={v}" for k, v in sorted(point.items()))
    with open(Path(log_dir) / f"{name}.log", "a", encoding="utf-8") as handle:
        handle.write(f"{os.getpid()}\n")
    return {"value": point["a"] * 10 + point["b"], "pid": os.getpid()}


def crashing_task(point, log_dir):
    """Kill the worker process at point a=1, b=1 while the file `crash` exists in log_dir."""
    if point == {"a": 1, "b": 1} and (Path(log_dir) / "crash").exists():
        os._exit(3)
    return counting_task(point, log_dir)


def value_task(point, seconds=0.0):
    """A value that depends on the point alone (a rerun gives the same), after ``seconds``."""
    time.sleep(seconds)
    return {"value": point["a"] * 1000 + point["b"]}


def sleeping_task(point, log_dir, seconds):
    """Write this worker's pid to ``pid_<a>`` in log_dir, then sleep."""
    (Path(log_dir) / f"pid_{point['a']}").write_text(str(os.getpid()), encoding="utf-8")
    time.sleep(seconds)
    return {"value": point["a"]}
