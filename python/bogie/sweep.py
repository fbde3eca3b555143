"""The sweep engine: a grid of conditions evaluated in parallel, saved as it goes, resumable.

Any ``concurrent.futures``-style executor runs the points: by default local processes on all
cores; :func:`dask_executor` gives one on a Dask distributed cluster (``bogie[dask]``). Each
finished point is appended to a JSON-lines store at once (flushed and synced), so a sweep stopped
by Ctrl-C, a killed worker or a crash resumes where it stopped: points already in the store are
not computed again. On Ctrl-C the points already running are finished and saved before stopping.
"""

from __future__ import annotations

import concurrent.futures as cf
from concurrent.futures.process import BrokenProcessPool
import contextlib
import dataclasses
import itertools
import json
import os
import signal
from pathlib import Path
from typing import Any, Callable, Iterator, Mapping, Sequence

import numpy as np

Task = Callable[[Mapping[str, Any]], Mapping[str, Any]]
Progress = Callable[[int, int], None]  # (points done, points in the grid)


class SweepInterrupted(RuntimeError):
    """A sweep stopped before its end; the finished points are in the store."""


@dataclasses.dataclass(frozen=True)
class Grid:
    """A Cartesian grid of conditions: axis name -> values (the first axis varies slowest)."""

    axes: Mapping[str, Sequence[Any]]

    def __post_init__(self) -> None:
        if not self.axes:
            raise ValueError("a grid needs at least one axis")
        clean = {}
        for name, values in self.axes.items():
            values = [v.item() if isinstance(v, np.generic) else v for v in np.atleast_1d(np.asarray(values)).tolist()]
            if len(values) == 0:
                raise ValueError(f"grid axis {name!r} has no values: the grid has no points")
            clean[str(name)] = tuple(values)
        object.__setattr__(self, "axes", clean)

    def validate_names(self, allowed: Sequence[str]) -> None:
        """``ValueError`` naming any axis that is not in ``allowed``."""
        unknown = [name for name in self.axes if name not in allowed]
        if unknown:
            raise ValueError(f"unknown parameter name(s) {unknown} in the grid; allowed: {', '.join(allowed)}")

    @property
    def shape(self) -> tuple[int, ...]:
        return tuple(len(v) for v in self.axes.values())

    def __len__(self) -> int:
        return int(np.prod(self.shape))

    def points(self) -> list[dict[str, Any]]:
        """Every point of the grid as a dict, the last axis varying fastest."""
        names = list(self.axes)
        return [dict(zip(names, combo)) for combo in itertools.product(*self.axes.values())]


def _key(point: Mapping[str, Any]) -> str:
    return json.dumps(dict(point), sort_keys=True)


@dataclasses.dataclass(frozen=True)
class SweepResult:
    """Results of every grid point, in grid order."""

    grid: Grid
    results: list[Mapping[str, Any]]
    computed: int  #: points computed by this call (the others came from the store)

    def array(self, name: str) -> np.ndarray:
        """Result ``name`` of every point as an array of the grid's shape (followed by the result's
        own shape when it is a list)."""
        values = np.array([r[name] for r in self.results], dtype=float)
        return values.reshape(self.grid.shape + values.shape[1:])


class _Store:
    """JSON lines: a header naming the sweep, then one line per finished point."""

    def __init__(self, path: str | Path, header: Mapping[str, Any]) -> None:
        self.path = Path(path)
        self.done: dict[str, Mapping[str, Any]] = {}
        header_line = json.dumps({"sweep": dict(header)}, sort_keys=True)
        if self.path.exists() and self.path.stat().st_size > 0:
            lines = self.path.read_text(encoding="utf-8").splitlines()
            if lines[0] != header_line:
                raise ValueError(f"store {self.path} belongs to another sweep ({lines[0][:200]}); "
                                 "use another path or remove it")
            cut = False
            for line in lines[1:]:
                try:
                    entry = json.loads(line)
                except json.JSONDecodeError:  # a line cut by a crash mid-write: that point is redone
                    cut = True
                    continue
                self.done[_key(entry["point"])] = entry["result"]
            if cut:  # rewrite without the cut line, so that appends start on a fresh line
                self.path.write_text("\n".join([header_line] + [json.dumps({"point": json.loads(k), "result": r})
                                                               for k, r in self.done.items()]) + "\n",
                                     encoding="utf-8")
        else:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            self.path.write_text(header_line + "\n", encoding="utf-8")
        self._handle = open(self.path, "a", encoding="utf-8")

    def add(self, point: Mapping[str, Any], result: Mapping[str, Any]) -> None:
        self._handle.write(json.dumps({"point": dict(point), "result": dict(result)}) + "\n")
        self._handle.flush()
        os.fsync(self._handle.fileno())
        self.done[_key(point)] = result

    def close(self) -> None:
        self._handle.close()


def run_sweep(
    task: Task,
    grid: Grid,
    store: str | Path,
    header: Mapping[str, Any] | None = None,
    executor: cf.Executor | None = None,
    max_workers: int | None = None,
    progress: Progress | None = None,
) -> SweepResult:
    """Evaluate ``task(point)`` at every point of ``grid``, in parallel, resumably.

    ``task`` must be picklable (a module-level function) and return a JSON-serialisable mapping.
    ``header`` identifies the sweep (task and settings) in the store, so that a store is never
    resumed by a different sweep. ``executor``: any ``concurrent.futures`` executor (default: a
    process pool of ``max_workers`` processes, all cores).
    """
    if header is None:
        function = getattr(task, "func", task)  # functools.partial: name the function it wraps
        header = {"task": f"{function.__module__}.{function.__qualname__}"}
    header = dict(header)
    header["grid"] = {name: list(values) for name, values in grid.axes.items()}
    points = grid.points()
    saved = _Store(store, header)
    pending = [p for p in points if _key(p) not in saved.done]
    total, computed = len(points), 0
    if progress is not None:
        progress(total - len(pending), total)
    owned = executor is None and pending
    pool = (cf.ProcessPoolExecutor(max_workers=max_workers or os.cpu_count(), initializer=_ignore_interrupts)
            if owned else executor)
    futures: dict[cf.Future, Mapping[str, Any]] = {}
    try:
        futures = {pool.submit(task, point): point for point in pending}
        for future in cf.as_completed(futures):
            saved.add(futures[future], future.result())
            computed += 1
            if progress is not None:
                progress(total - len(pending) + computed, total)
    except KeyboardInterrupt:
        computed += _drain(futures, saved)
        raise SweepInterrupted(f"interrupted: {len(saved.done)} of {total} points are saved in {store}; "
                               "run again to resume") from None
    except BrokenProcessPool as error:
        raise SweepInterrupted(f"a worker process died: {len(saved.done)} of {total} points are saved in "
                               f"{store}; run again to resume") from error
    finally:
        saved.close()
        if owned:
            pool.shutdown(wait=True, cancel_futures=True)
    return SweepResult(grid=grid, results=[saved.done[_key(p)] for p in points], computed=computed)


def _ignore_interrupts() -> None:
    # Ctrl-C reaches every process of the terminal: workers finish their point, the parent stops.
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _drain(futures: dict[cf.Future, Mapping[str, Any]], saved: _Store) -> int:
    """After Ctrl-C: cancel the points not started, finish and save the running ones."""
    for future in futures:
        future.cancel()
    finished = 0
    running = [f for f in futures if not f.cancelled() and _key(futures[f]) not in saved.done]
    for future in cf.as_completed(running):
        with contextlib.suppress(Exception):
            saved.add(futures[future], future.result())
            finished += 1
    return finished


@contextlib.contextmanager
def dask_executor(address: str) -> Iterator[cf.Executor]:
    """A ``concurrent.futures`` executor on the Dask distributed cluster at ``address``
    (``pip install 'bogie[dask]'``)."""
    try:
        from distributed import Client
    except ImportError as error:  # pragma: no cover - depends on the environment
        raise ImportError("Dask sweeps need the dask extra: pip install 'bogie[dask]'") from error
    with Client(address) as client:
        yield client.get_executor()
