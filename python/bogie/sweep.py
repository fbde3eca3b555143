"""The sweep engine: a grid of conditions evaluated in parallel, saved as it goes, resumable.

Any ``concurrent.futures``-style executor runs the points: by default local processes on all
cores; :func:`dask_executor` gives one on a Dask distributed cluster (``bogie[dask]``). Each
finished point is appended to a JSON-lines store at once (flushed and synced), so a sweep stopped
by Ctrl-C, a killed worker or a crash resumes where it stopped: points already in the store are
not computed again. On Ctrl-C the points already running are finished and saved before stopping.
A store is rewritten only atomically, read strictly (see :class:`_Store`), and locked while a
sweep runs on it; the worker processes end when the sweep's process dies, however it dies.
"""

from __future__ import annotations

import concurrent.futures as cf
from concurrent.futures.process import BrokenProcessPool
import contextlib
import ctypes
import dataclasses
import itertools
import json
import os
import signal
import sys
import threading
import time
from pathlib import Path
from typing import Any, Callable, Iterator, Mapping, Sequence

import numpy as np

from bogie._internal.jsonio import dumps
from bogie._internal.atomic import NO_LINK, refuse_link, write_atomically
from bogie._internal.lock import folder_lock

Task = Callable[[Mapping[str, Any]], Mapping[str, Any]]
Progress = Callable[[int, int], None]  # (points done, points in the grid)
_PR_SET_PDEATHSIG = 1  # prctl option, from <linux/prctl.h>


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
    """JSON lines: a header naming the sweep, then one line per finished point.

    Every line is written whole, ending in a newline, and synced. When a store is read, a last line
    cut short (no newline, not a record) is what a kill mid-write leaves: it is dropped and its
    point computed again. Any other line that is not a record is damage: the store is refused,
    naming the file and the line. A store that does not end in a newline is rewritten (atomically)
    before anything is appended, so that every record starts on a line of its own.
    """

    def __init__(self, path: str | Path, header: Mapping[str, Any]) -> None:
        self.path = Path(path)
        self.done: dict[str, Mapping[str, Any]] = {}
        header_line = json.dumps({"sweep": dict(header)}, sort_keys=True).encode("utf-8")
        refuse_link(self.path, "store")
        if self.path.exists() and self.path.stat().st_size > 0:
            self._read(header_line)
        else:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            write_atomically(self.path, header_line + b"\n")
        self._handle = os.fdopen(os.open(self.path, _APPEND), "a", encoding="utf-8")

    def _read(self, header_line: bytes) -> None:
        data = self.path.read_bytes()
        lines = data.split(b"\n")
        ended = lines[-1] == b""  # the file ends in a newline
        if ended:
            lines.pop()
        if lines[0] != header_line:
            raise ValueError(f"store {self.path} belongs to another sweep ({lines[0][:200]!r}); "
                             "use another path or remove it")
        kept = lines[:1]
        for number, line in enumerate(lines[1:], 2):
            try:
                point, result = _record(line)
            except ValueError as error:
                if isinstance(error, _Unreadable) and number == len(lines) and not ended:
                    continue  # cut by a kill mid-write: that point is computed again
                raise ValueError(f"store {self.path}, line {number}: {error}. The store is damaged: delete "
                                 "that line (its point is computed again) or the file (every point is)") from None
            self.done[_key(point)] = result
            kept.append(line)
        if not ended:
            write_atomically(self.path, b"\n".join(kept) + b"\n")

    def add(self, point: Mapping[str, Any], result: Mapping[str, Any]) -> None:
        self._handle.write(dumps({"point": dict(point), "result": dict(result)}, indent=None) + "\n")
        self._handle.flush()
        os.fsync(self._handle.fileno())
        self.done[_key(point)] = result

    def close(self) -> None:
        self._handle.close()


#: Appends to a store: never through a symbolic link planted after it was checked.
_APPEND = os.O_WRONLY | os.O_APPEND | NO_LINK


class _Unreadable(ValueError):
    """A line that is not JSON text, as a line cut short is (a record is a JSON object)."""


def _record(line: bytes) -> tuple[Mapping[str, Any], Mapping[str, Any]]:
    """The point and result of a line of a store; ``ValueError`` saying what is wrong with it."""
    try:
        entry = json.loads(line.decode("utf-8"))
    except UnicodeDecodeError:
        raise _Unreadable("not UTF-8 text") from None
    except json.JSONDecodeError as error:
        raise _Unreadable(f"not JSON ({error.msg}, column {error.colno})") from None
    if not (isinstance(entry, dict) and isinstance(entry.get("point"), dict) and isinstance(entry.get("result"), dict)):
        raise ValueError(f"not a record of a point and its result: {line[:120].decode('utf-8', 'replace')}")
    return entry["point"], entry["result"]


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
    process pool of ``max_workers`` processes, all cores, which end if this process dies).
    The store is locked (``<store>.lock``) while the sweep runs: a second sweep on it raises
    :class:`bogie._internal.lock.FolderInUseError`.

    Parameters
    ----------
    task : callable
        Takes a point (a dict: axis name -> value) and returns a JSON-serialisable mapping.
    grid : Grid
        The points (the grid is part of the store's header).
    store : str or Path
        The JSON-lines store: points already in it are not computed again.
    header : mapping, optional
        What identifies the sweep (default: the task's module and name).
    executor : concurrent.futures.Executor, optional
        Runs the points (default: a process pool).
    max_workers : int, optional
        The default pool's processes (default: all cores).
    progress : callable, optional
        Called as ``progress(points done, points in the grid)``.

    Returns
    -------
    SweepResult
        Every point's result in grid order, and how many were computed by this call.

    Raises
    ------
    ValueError
        A store of another sweep (another header or grid), or a damaged one; a store or lock file that
        is a symbolic link; :class:`bogie._internal.lock.FolderInUseError` (a ``ValueError``) for a
        store in use.
    SweepInterrupted
        Ctrl-C (the running points are finished and saved first) or a worker process that died.
    Exception
        Whatever a task raises (the points saved before it stay in the store).

    Examples
    --------
    >>> import tempfile
    >>> from concurrent.futures import ThreadPoolExecutor
    >>> def square(point):
    ...     return {"y": point["x"] ** 2}
    >>> with tempfile.TemporaryDirectory() as folder, ThreadPoolExecutor(2) as pool:
    ...     first = run_sweep(square, Grid({"x": [1, 2, 3]}), f"{folder}/store.jsonl", executor=pool)
    ...     again = run_sweep(square, Grid({"x": [1, 2, 3]}), f"{folder}/store.jsonl", executor=pool)
    >>> first.array("y"), first.computed, again.computed
    (array([1., 4., 9.]), 3, 0)
    """
    if header is None:
        function = getattr(task, "func", task)  # functools.partial: name the function it wraps
        header = {"task": f"{function.__module__}.{function.__qualname__}"}
    header = dict(header)
    header["grid"] = {name: list(values) for name, values in grid.axes.items()}
    store, points = Path(store), grid.points()
    with folder_lock(store.parent, f"sweep store {store.name}", name=f"{store.name}.lock"):
        saved = _Store(store, header)
        try:
            computed = _evaluate(task, points, saved, executor, max_workers, progress)
        finally:
            saved.close()
    return SweepResult(grid=grid, results=[saved.done[_key(p)] for p in points], computed=computed)


def _evaluate(task: Task, points: list[dict[str, Any]], saved: _Store, executor: cf.Executor | None,
              max_workers: int | None, progress: Progress | None) -> int:
    """Run the points not in the store, saving each as it finishes; returns how many were run."""
    pending = [p for p in points if _key(p) not in saved.done]
    total, computed = len(points), 0
    if progress is not None:
        progress(total - len(pending), total)
    owned = executor is None and pending
    pool = (cf.ProcessPoolExecutor(max_workers=max_workers or os.cpu_count(), initializer=_init_worker,
                                  initargs=(os.getpid(),))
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
        raise SweepInterrupted(f"interrupted: {len(saved.done)} of {total} points are saved in {saved.path}; "
                               "run again to resume") from None
    except BrokenProcessPool as error:
        raise SweepInterrupted(f"a worker process died: {len(saved.done)} of {total} points are saved in "
                               f"{saved.path}; run again to resume") from error
    finally:
        if owned:
            pool.shutdown(wait=True, cancel_futures=True)
    return computed


def _init_worker(parent: int) -> None:
    """Initializer of the sweep's worker processes; ``parent`` is the sweep's process id."""
    # Ctrl-C reaches every process of the terminal: workers finish their point, the parent stops.
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    _end_with_parent(parent)


def _end_with_parent(parent: int) -> None:
    """End this process when its parent dies, even by SIGKILL (which runs no clean-up in the parent)."""
    if sys.platform.startswith("linux"):  # the kernel sends SIGKILL when the parent dies
        with contextlib.suppress(OSError, AttributeError):
            ctypes.CDLL(None, use_errno=True).prctl(_PR_SET_PDEATHSIG, signal.SIGKILL)
    if os.getppid() != parent:  # it died before the guard above was set: nobody will collect our work
        os.kill(os.getpid(), signal.SIGKILL)
    threading.Thread(target=_watch_parent, args=(parent,), name="bogie-parent-watch", daemon=True).start()


def _watch_parent(parent: int) -> None:
    """Elsewhere (and as a second guard): an orphan is adopted by another process, so its parent
    pid changes; checked once a second."""
    while os.getppid() == parent:
        time.sleep(1.0)
    os.kill(os.getpid(), signal.SIGKILL)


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
