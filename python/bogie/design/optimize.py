"""Optimal feedback gains by NSGA-II (paper section 3, Eq. 12-13).

The multi-objective problem ``min {zeta_max(K_c), K_c^T K_c}`` over the four gains
``[k1, k2, k3, k4]`` is solved by NSGA-II; every generation is evaluated by one batch call into the
C++ core (no per-individual Python). Two drivers: pymoo's NSGA-II (default; a vectorised pymoo
``Problem``) and pygmo's (``driver="pygmo"``, extra ``bogie[pygmo]``; a batch fitness evaluator),
whose own overhead per generation is far smaller than pymoo's. The design of the
paper's Eq. 13 is then taken from the Pareto set: ``zeta_set = max(min zeta_max, -0.15)`` and the
point of least effort with ``zeta_max <= zeta_set``.
"""

from __future__ import annotations

import contextlib
import dataclasses
import io
import json
import time
import warnings
import zipfile
from pathlib import Path
from typing import Any, Callable, Sequence

import numpy as np
from pymoo.algorithms.moo.nsga2 import NSGA2
from pymoo.core.population import Population
from pymoo.core.problem import Problem

from bogie._internal.atomic import write_atomically
from bogie._internal.lock import folder_lock
from bogie._internal.result import Result, new_axes
from bogie.linear.parameters import BogieParameters
from bogie._internal.inputs import check_speed_kmh, delays_s as checked_delays, integer, real
from bogie.linear.stability import zeta_max

#: The paper's NSGA-II settings (section 3.1).
PAPER_POPULATION = 500
PAPER_GENERATIONS = 1000
#: Default search box of every gain [N/m or N s/m].
DEFAULT_GAIN_BOUND = 1.0e5
DRIVERS = ("pymoo", "pygmo")
#: zeta_set of Eq. 13 before the front's own minimum is taken into account.
PAPER_ZETA_LIMIT = -0.15
#: The largest seed NumPy's and pygmo's generators take.
MAX_SEED = 2**32 - 1

Progress = Callable[[int, int, float], None]  # (generation, generations, best zeta_max so far)
#: The mark of an optimiser checkpoint (an NPZ file of plain arrays, read without pickle).
CHECKPOINT_FORMAT = "bogie NSGA-II checkpoint, version 1"


def gain_bounds(bounds: tuple[float, float] | Sequence[Sequence[float]] = (-DEFAULT_GAIN_BOUND, DEFAULT_GAIN_BOUND)
                ) -> tuple[np.ndarray, np.ndarray]:
    """Lower and upper bounds ``(4,)`` from ``(low, high)`` or from two 4-vectors; ``ValueError`` if empty."""
    low, high = (np.broadcast_to(np.asarray(b, dtype=float), (4,)).copy() for b in bounds)
    if not (np.all(np.isfinite(low)) and np.all(np.isfinite(high))):
        raise ValueError(f"gain bounds must be finite, got {bounds}")
    if np.any(low >= high):
        raise ValueError(f"infeasible gain bounds: every lower bound must be below its upper bound, got {bounds}")
    return low, high


def check_symmetric(symmetric: bool, low: np.ndarray, high: np.ndarray) -> bool:
    """``symmetric`` as a bool; ``ValueError`` for a box that bounds the two actuators' gains differently."""
    if not isinstance(symmetric, (bool, np.bool_)):
        raise ValueError(f"symmetric must be True or False, got {symmetric!r}")
    if symmetric and not (np.array_equal(low[:2], low[2:]) and np.array_equal(high[:2], high[2:])):
        raise ValueError(f"symmetric gains (k1 = k3, k2 = k4) need the same bounds for k1 and k3, and for k2 and k4 "
                         f"(got low {low.tolist()}, high {high.tolist()})")
    return bool(symmetric)


def max_effort(low: np.ndarray, high: np.ndarray) -> float:
    """The largest effort ``sum k_i^2`` in the gain box, the scale of the normalised effort."""
    return float(np.sum(np.maximum(low**2, high**2)))


def delays_tuple(delays_s: float | Sequence[float] | None) -> tuple[float, ...]:
    """Design delays as a tuple [s] (empty: no delay); ``ValueError`` for negative or non-finite ones."""
    if delays_s is None:
        return ()
    return tuple(float(d) for d in checked_delays(delays_s, "delays_s"))


def stability_index(params: BogieParameters, speed_kmh: float, gains: np.ndarray,
                    delays_s: Sequence[float] = (), threads: int = 0, nodes: int | None = None) -> np.ndarray:
    """The objective zeta_max of gains ``(n, 4)``: undelayed without ``delays_s``; with delays, the
    band-limited index of the delayed loop, worst case over the given delays, by the CTA of
    ``nodes`` Chebyshev nodes (default: the index's). One C++ call."""
    if not delays_s:
        return zeta_max(params, speed_kmh, gains, threads=threads)
    from bogie.delay.cta import DEFAULT_NODES, delayed_index

    m = len(delays_s)
    tiled = np.repeat(np.asarray(gains, dtype=float), m, axis=0)
    # Thousands of candidates, unchecked: the reported design is checked.
    index = delayed_index(params, speed_kmh, tiled, np.tile(np.asarray(delays_s), len(gains)),
                          nodes=DEFAULT_NODES if nodes is None else nodes, threads=threads, check=False)
    return np.asarray(index.zeta_max).reshape(len(gains), m).max(axis=1)


class GainDesignProblem(Problem):
    """Eq. 12 as a vectorised pymoo problem: objectives ``[zeta_max, k1^2 + k2^2 + k3^2 + k4^2]``
    (zeta_max of the delayed loop, worst case over ``delays_s``, when delays are given)."""

    def __init__(self, params: BogieParameters, speed_kmh: float, low: np.ndarray, high: np.ndarray,
                 threads: int = 0, delays_s: Sequence[float] = (), symmetric: bool = False) -> None:
        variables = 2 if symmetric else 4  # symmetric: (k1, k2), and k3 = k1, k4 = k2
        super().__init__(n_var=variables, n_obj=2, xl=low[:variables], xu=high[:variables])
        self.params, self.speed_kmh, self.threads, self.delays_s = params, float(speed_kmh), threads, tuple(delays_s)
        self.symmetric = symmetric
        self.evaluations, self.seconds = 0, 0.0  # count and wall time of the evaluations

    def gains(self, X: np.ndarray) -> np.ndarray:
        """The gains ``(n, 4)`` of decision vectors ``(n, n_var)``."""
        return np.hstack([X, X]) if self.symmetric else X

    def _evaluate(self, X, out, *args, **kwargs):
        start = time.perf_counter()
        G = self.gains(np.asarray(X, dtype=float))
        zeta = stability_index(self.params, self.speed_kmh, G, self.delays_s, self.threads)
        out["F"] = np.column_stack([zeta, np.sum(G**2, axis=1)])
        self.evaluations += X.shape[0]
        self.seconds += time.perf_counter() - start


@dataclasses.dataclass(frozen=True)
class SelectedDesign(Result):
    """The design of Eq. 13 taken from a Pareto set (``selected_design.json``; no figure: the
    front's shows it)."""

    FILE = "selected_design.json"

    gains: tuple[float, float, float, float]  #: [k1, k2, k3, k4] [N/m, N s/m, N/m, N s/m]
    zeta_max: float  #: [-]
    effort: float  #: k1^2 + ... + k4^2
    zeta_set: float  #: max(min zeta_max of the front, zeta_limit)
    zeta_limit: float


def select_design(gains: np.ndarray, zeta: np.ndarray, effort: np.ndarray,
                  zeta_limit: float = PAPER_ZETA_LIMIT) -> SelectedDesign:
    """Eq. 13: ``zeta_set = max(min zeta, zeta_limit)``, then the least effort with ``zeta <= zeta_set``.

    Parameters
    ----------
    gains : ndarray
        The designs' gains ``(n, 4)``: k1, k3 [N/m], k2, k4 [N s/m].
    zeta : ndarray
        Their zeta_max ``(n,)`` [-].
    effort : ndarray
        Their effort ``k1^2 + ... + k4^2`` ``(n,)``.
    zeta_limit : float
        The zeta_max asked for [-] (the paper's -0.15).

    Returns
    -------
    SelectedDesign
        The chosen gains, their zeta_max [-] and effort, ``zeta_set`` [-] and ``zeta_limit`` [-].

    Raises
    ------
    ValueError
        An empty set; a ``zeta_limit`` that is not a finite number.

    Examples
    --------
    >>> import numpy as np
    >>> design = select_design(np.array([[1.0, 2, 3, 4], [5, 6, 7, 8]]), [-0.2, -0.16], [30.0, 174.0])
    >>> design.gains, design.zeta_set
    ((1.0, 2.0, 3.0, 4.0), -0.15)
    """
    zeta, effort = np.asarray(zeta, dtype=float), np.asarray(effort, dtype=float)
    zeta_limit = real(zeta_limit, "zeta_limit")  # NaN would select nothing and say nothing
    if zeta.size == 0:
        raise ValueError("the Pareto set is empty: nothing to select from")
    zeta_set = max(float(zeta.min()), float(zeta_limit))
    feasible = np.flatnonzero(zeta <= zeta_set)
    best = feasible[np.argmin(effort[feasible])]
    return SelectedDesign(gains=tuple(float(g) for g in gains[best]), zeta_max=float(zeta[best]),
                          effort=float(effort[best]), zeta_set=zeta_set, zeta_limit=float(zeta_limit))


@dataclasses.dataclass(frozen=True)
class ParetoFront(Result):
    """The non-dominated designs of one NSGA-II run, sorted by increasing ``zeta_max``
    (``pareto_front_m<mass>kg.json|npz|csv``)."""

    gains: np.ndarray  #: (n, 4)
    zeta_max: np.ndarray  #: (n,)
    effort: np.ndarray  #: (n,) k1^2 + ... + k4^2
    settings: dict[str, Any]  #: speed, parameters, bounds, population, generations, seed, timing

    def select(self, zeta_limit: float = PAPER_ZETA_LIMIT) -> SelectedDesign:
        """The paper's design choice (Eq. 13)."""
        design = select_design(self.gains, self.zeta_max, self.effort, zeta_limit)
        if self.settings.get("delays_s"):  # the front was evaluated unchecked: check the design it reports (warns)
            from bogie.delay.cta import delayed_index

            delayed_index(BogieParameters.from_dict(self.settings["params"]), self.settings["speed_kmh"], design.gains,
                          np.asarray(self.settings["delays_s"]))
        return design

    def hypervolume(self, zeta_reference: float = 0.0) -> float:
        """Hypervolume of the front in (zeta_max, effort / max effort of the box), reference
        ``(zeta_reference, 1)``. The normalised effort lies in [0, 1], so fronts found in the same
        box compare directly."""
        from pymoo.indicators.hv import HV

        points = np.column_stack([self.zeta_max, self.effort / self.settings["max_effort"]])
        return float(HV(ref_point=np.array([zeta_reference, 1.0]))(points))

    @property
    def stem(self) -> str:
        """The files' name without suffix: ``pareto_front_m<oscillator mass>kg``."""
        return f"pareto_front_m{self.settings['params']['oscillator_mass']:g}kg"

    def file_name(self) -> str:
        return f"{self.stem}.json"

    def to_dict(self) -> dict[str, Any]:
        """Every field and the Eq. 13 design of the front (``selected``), JSON-ready."""
        return {**super().to_dict(), "selected": self.select().to_dict()}

    def write_files(self, folder: Path) -> None:
        """``<stem>.npz`` (the arrays, read without pickle) and ``<stem>.csv`` (one design per row)."""
        write_atomically(folder / f"{self.stem}.npz", _npz(gains=self.gains, zeta_max=self.zeta_max, effort=self.effort))
        rows = ["k1_N_per_m,k2_Ns_per_m,k3_N_per_m,k4_Ns_per_m,zeta_max,effort"]
        rows += [",".join(f"{x:.10g}" for x in (*g, z, e)) for g, z, e in zip(self.gains, self.zeta_max, self.effort)]
        write_atomically(folder / f"{self.stem}.csv", "\n".join(rows) + "\n")

    def rows(self) -> list[tuple[str, str]]:
        chosen = self.select()
        return [("designs", str(len(self.zeta_max))), ("least zeta_max", f"{self.zeta_max.min():.4f}"),
                ("Eq. 13 design", f"gains {[round(g, 1) for g in chosen.gains]}, zeta_max {chosen.zeta_max:.4f}")]

    def plot(self, ax=None, zeta_limit: float = PAPER_ZETA_LIMIT, label: str | None = None):
        """The paper's Fig. 3 view: effort against zeta_max, with the Eq. 13 design marked; returns the figure."""
        figure, axes = new_axes(ax, size=(6, 4.5))
        ax = axes[0, 0]
        ax.plot(self.zeta_max, self.effort, ".", markersize=4, label=label or "Pareto front")
        chosen = self.select(zeta_limit)
        ax.plot([chosen.zeta_max], [chosen.effort], "r*", markersize=12,
                label=f"Eq. 13: zeta_max {chosen.zeta_max:.3f}")
        ax.set_yscale("log")
        ax.set_xlabel("zeta_max [-]")
        ax.set_ylabel("K_c^T K_c [(N/m)^2, (N s/m)^2]")
        ax.legend(fontsize=8)
        return figure


def optimize_gains(
    params: BogieParameters | None = None,
    speed_kmh: float = 350.0,
    bounds: tuple[float, float] | Sequence[Sequence[float]] = (-DEFAULT_GAIN_BOUND, DEFAULT_GAIN_BOUND),
    population: int = PAPER_POPULATION,
    generations: int = PAPER_GENERATIONS,
    seed: int = 1,
    progress: Progress | None = None,
    checkpoint: str | Path | None = None,
    checkpoint_every: int = 25,
    threads: int = 0,
    driver: str = "pymoo",
    delays_s: float | Sequence[float] | None = None,
    symmetric: bool = False,
) -> ParetoFront:
    """Solve Eq. 12 by NSGA-II (the library's defaults but population and generations, as the paper).

    ``driver``: ``"pymoo"`` or ``"pygmo"`` (pygmo's population must be a multiple of 4).
    ``delays_s``: design for a delayed control: one delay [s], or several for the worst case over
    them (e.g. ``np.linspace(0, 0.02, 5)``); zeta_max is then the band-limited index (bogie.delay).
    ``seed`` makes a run reproducible. With ``checkpoint`` (a file path), the state needed to
    continue (the population, its ranks, the generation, the evaluation count, the random
    generator's state) is written there every ``checkpoint_every`` generations as plain arrays
    (NPZ, read without pickle), and a run started with an existing checkpoint of the same settings
    continues from it: an interrupted run loses at most that many generations and ends with the
    same front as an uninterrupted one. A checkpoint that cannot be read, or of other settings, is
    refused (``ValueError``). The checkpoint is locked while the run lasts (a second run on it
    raises :class:`bogie._internal.lock.FolderInUseError`) and removed when the run ends.

    Parameters
    ----------
    params : BogieParameters, optional
        The bogie, with its oscillators (default: the built-in one with the yaw-damper fault).
    speed_kmh : float
        Vehicle speed [km/h], in [1, 1500] km/h.
    bounds : tuple of 2 float or of 2 sequences of 4 float
        The gain box: ``(low, high)`` for every gain, or a lower and an upper 4-vector; k1, k3 [N/m],
        k2, k4 [N s/m].
    population : int
        NSGA-II's population, at least 4 (the paper's 500).
    generations : int
        NSGA-II's generations, at least 1 (the paper's 1000).
    seed : int
        The seed, in [0, 2**32 - 1].
    progress : callable, optional
        Called as ``progress(generation, generations, best zeta_max so far)``.
    checkpoint : str or Path, optional
        The checkpoint file (NPZ).
    checkpoint_every : int
        Generations between checkpoints, at least 1.
    threads : int
        Threads of the batch calls; 0 (default): all cores.
    driver : {"pymoo", "pygmo"}
        The NSGA-II implementation.
    delays_s : float or sequence of float, optional
        Design delays [s], each >= 0 (worst case over them); ``None`` (default): no delay.
    symmetric : bool
        Both actuators alike, ``k1 = k3`` and ``k2 = k4``: NSGA-II over two variables (the box must
        bound them alike).

    Returns
    -------
    ParetoFront
        The non-dominated gains ``(n, 4)`` [N/m, N s/m, N/m, N s/m], their zeta_max ``(n,)`` [-] and
        effort ``(n,)``, sorted by zeta_max, and the run's settings (with its timing and evaluations).

    Raises
    ------
    ValueError
        A speed outside [1, 1500] km/h; a population below 4 (or, with pygmo, not a multiple of 4);
        ``generations`` or ``checkpoint_every`` below 1; a seed outside [0, 2**32 - 1]; an unknown
        driver; gain bounds that are not finite or not lower < upper (or, with ``symmetric``, not
        alike for both actuators); a negative or non-finite delay; a checkpoint that cannot be read
        or was written for other settings;
        :class:`bogie._internal.lock.FolderInUseError` (a ``ValueError``) for a checkpoint in use.
    ImportError
        ``driver="pygmo"`` without pygmo installed.

    Examples
    --------
    >>> front = optimize_gains(population=8, generations=3)
    >>> front.gains.shape[1], bool((front.zeta_max[1:] >= front.zeta_max[:-1]).all())
    (4, True)
    """
    params = params if params is not None else BogieParameters().with_yaw_damper_fault()
    check_speed_kmh(speed_kmh)
    population = integer(population, "population", 4)
    generations = integer(generations, "generations", 1)
    checkpoint_every = integer(checkpoint_every, "checkpoint_every", 1)
    seed = integer(seed, "seed", 0, MAX_SEED)
    if driver not in DRIVERS:
        raise ValueError(f"driver must be one of {DRIVERS}, got {driver!r}")
    if driver == "pygmo" and population % 4:
        raise ValueError(f"population = {population} is not allowed by pygmo's NSGA-II: a multiple of 4")
    low, high = gain_bounds(bounds)
    delays = delays_tuple(delays_s)
    symmetric = check_symmetric(symmetric, low, high)
    settings = {
        "speed_kmh": float(speed_kmh), "params": params.to_dict(), "lower": low.tolist(), "upper": high.tolist(),
        "population": int(population), "generations": int(generations), "seed": int(seed),
        "max_effort": max_effort(low, high), "algorithm": f"{driver} NSGA-II (defaults)",
        "checkpoint_every": int(checkpoint_every), "delays_s": list(delays),
        **({"symmetric": True} if symmetric else {}),  # a checkpoint of the other kind is refused
    }
    problem = GainDesignProblem(params, speed_kmh, low, high, threads, delays, symmetric)
    start = time.perf_counter()
    run = _run_pymoo if driver == "pymoo" else _run_pygmo
    checkpoint = Path(checkpoint) if checkpoint is not None else None
    with _checkpoint_lock(checkpoint):
        X, F = run(problem, settings, progress, checkpoint)
        X = problem.gains(X)
        if checkpoint is not None and checkpoint.exists():
            checkpoint.unlink()
    order = np.argsort(F[:, 0], kind="stable")
    settings.update(seconds=time.perf_counter() - start, evaluations=problem.evaluations,
                    evaluation_seconds=problem.seconds)
    return ParetoFront(gains=X[order], zeta_max=F[order, 0], effort=F[order, 1], settings=settings)


def _checkpoint_lock(checkpoint: Path | None):
    """The lock of a checkpoint (``<checkpoint>.lock``), so that two runs never share one."""
    if checkpoint is None:
        return contextlib.nullcontext()
    return folder_lock(checkpoint.parent, f"optimiser checkpoint {checkpoint.name}", name=f"{checkpoint.name}.lock")


def _run_pymoo(problem: GainDesignProblem, settings: dict[str, Any], progress: Progress | None,
               checkpoint: Path | None):
    generations = settings["generations"]
    algorithm = NSGA2(pop_size=settings["population"])
    algorithm.setup(problem, termination=("n_gen", generations), seed=settings["seed"], verbose=False)
    saved = _resume(checkpoint, settings, ("X", "F", "rank", "crowding"), ("generation", "evaluations", "random"))
    if saved is not None:
        _restore_pymoo(algorithm, problem, *saved)
    while algorithm.has_next():
        algorithm.next()
        generation = algorithm.n_gen - 1 if algorithm.has_next() else generations
        if progress is not None:
            progress(generation, generations, float(algorithm.opt.get("F")[:, 0].min()))
        if checkpoint is not None and algorithm.has_next() and generation % settings["checkpoint_every"] == 0:
            pop = algorithm.pop
            _write_checkpoint(checkpoint, settings,
                              {"generation": generation, "evaluations": problem.evaluations,
                               "random": algorithm.random_state.bit_generator.state},
                              {"X": pop.get("X"), "F": pop.get("F"), "rank": pop.get("rank"),
                               "crowding": pop.get("crowding")})
    result = algorithm.result()
    return np.atleast_2d(result.X), np.atleast_2d(result.F)


def _restore_pymoo(algorithm: NSGA2, problem: GainDesignProblem, state: dict[str, Any],
                   arrays: dict[str, np.ndarray]) -> None:
    """Put a set-up NSGA-II where it was after generation ``state["generation"]``: the population
    in its order with the ranks and crowding distances of its survival, the random generator."""
    pop = Population.new(X=arrays["X"], F=arrays["F"], rank=arrays["rank"], crowding=arrays["crowding"])
    pop.set(G=np.zeros((len(pop), 0)), H=np.zeros((len(pop), 0)))  # no constraints, as evaluated
    pop.apply(lambda individual: individual.evaluated.update({"F", "G", "H"}))
    algorithm.pop, algorithm.is_initialized, algorithm.start_time = pop, True, time.time()
    algorithm.random_state.bit_generator.state = state["random"]
    algorithm.n_gen = state["generation"]
    algorithm._set_optimum()
    algorithm.termination.update(algorithm)
    algorithm.n_gen += 1  # what the end of a generation's advance does
    problem.evaluations = state["evaluations"]


class _PygmoProblem:
    """Eq. 12 for pygmo: ``batch_fitness`` evaluates a whole population in one C++ call."""

    def __init__(self, problem: GainDesignProblem) -> None:
        self.problem = problem

    def fitness(self, x):
        return self.batch_fitness(np.asarray(x))

    def batch_fitness(self, dvs):
        X = np.asarray(dvs, dtype=float).reshape(-1, self.problem.n_var)
        out: dict[str, np.ndarray] = {}
        self.problem._evaluate(X, out)
        return out["F"].ravel()

    def get_bounds(self):
        return (self.problem.xl.tolist(), self.problem.xu.tolist())

    def get_nobj(self) -> int:
        return 2


def _run_pygmo(problem: GainDesignProblem, settings: dict[str, Any], progress: Progress | None,
               checkpoint: Path | None):
    try:
        import pygmo as pg
    except ImportError as error:  # pragma: no cover - depends on the environment
        raise ImportError("driver='pygmo' needs pygmo: pip install 'bogie[pygmo]'") from error
    generations, chunk, seed = settings["generations"], settings["checkpoint_every"], settings["seed"]
    bfe = pg.bfe(pg.member_bfe())
    saved = _resume(checkpoint, settings, ("X", "F"), ("generation", "evaluations"))
    done = saved[0]["generation"] if saved else 0
    problem.evaluations = saved[0]["evaluations"] if saved else 0  # before pygmo copies the problem
    if saved:
        population = pg.population(pg.problem(_PygmoProblem(problem)), seed=seed)
        for x, f in zip(saved[1]["X"], saved[1]["F"]):
            population.push_back(x, f)  # with its fitness: not evaluated again
    else:
        population = pg.population(pg.problem(_PygmoProblem(problem)), size=settings["population"], seed=seed, b=bfe)
    # Every run evolves in chunks of the checkpoint interval, each by a new NSGA-II seeded from the
    # generation count: the state between chunks is the population alone, so a resumed run repeats
    # the same steps.
    while done < generations:
        nsga2 = pg.nsga2(gen=min(chunk, generations - done), seed=(seed + done) % (MAX_SEED + 1))  # pygmo takes 32-bit seeds
        nsga2.set_bfe(bfe)
        population = pg.algorithm(nsga2).evolve(population)
        done = min(generations, done + chunk)
        if progress is not None:
            progress(done, generations, float(population.get_f()[:, 0].min()))
        if checkpoint is not None and done < generations:
            evaluations = population.problem.extract(_PygmoProblem).problem.evaluations
            _write_checkpoint(checkpoint, settings, {"generation": done, "evaluations": evaluations},
                              {"X": population.get_x(), "F": population.get_f()})
    # pygmo evaluates a copy of the problem: take its counters back.
    evaluated = population.problem.extract(_PygmoProblem).problem
    problem.evaluations, problem.seconds = evaluated.evaluations, evaluated.seconds
    F = population.get_f()
    front = pg.non_dominated_front_2d(F)
    return population.get_x()[front], F[front]


def _npz(**arrays: np.ndarray) -> bytes:
    """The bytes of an NPZ file of ``arrays``."""
    buffer = io.BytesIO()
    np.savez(buffer, **arrays)
    return buffer.getvalue()


def _write_checkpoint(path: Path, settings: dict[str, Any], state: dict[str, Any],
                      arrays: dict[str, np.ndarray]) -> None:
    """An NPZ file of ``arrays`` and a JSON ``state`` (with the format mark and the settings)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    meta = json.dumps({"format": CHECKPOINT_FORMAT, "settings": settings, **state})
    write_atomically(path, _npz(state=np.array(meta), **arrays))  # a crash keeps the previous one


def _resume(path: Path | None, settings: dict[str, Any], names: Sequence[str], keys: Sequence[str]):
    """``(state, arrays)`` of the checkpoint at ``path`` (``None`` if there is none), with the arrays
    ``names`` and the state ``keys`` a driver needs; ``ValueError`` for one that cannot be read or was
    written for other settings. Never unpickles anything."""
    if path is None:
        return None
    legacy = path.with_suffix(".pkl")
    if legacy != path and legacy.exists():
        warnings.warn(f"{legacy} is a checkpoint of an older bogie (a pickle, which could run code): it is "
                      "never loaded; remove it", stacklevel=3)
    if not path.exists():
        return None
    try:
        with np.load(path, allow_pickle=False) as saved:
            arrays = {name: saved[name] for name in names}
            state = json.loads(str(saved["state"]))
        if not isinstance(state, dict) or state.get("format") != CHECKPOINT_FORMAT:
            raise ValueError(f"no {CHECKPOINT_FORMAT!r} mark")
        _check_state(arrays, state, keys, settings["generations"])
    except (OSError, EOFError, KeyError, TypeError, ValueError, zipfile.BadZipFile) as error:
        raise ValueError(f"checkpoint {path} cannot be used ({type(error).__name__}: {error}): it is damaged or "
                         "not a bogie checkpoint; remove it to start afresh") from None
    if state.get("settings") != settings:
        raise ValueError(f"checkpoint {path} was written for other settings; remove it or use another path")
    return state, arrays


def _check_state(arrays: dict[str, np.ndarray], state: dict[str, Any], keys: Sequence[str], generations: int) -> None:
    """``ValueError`` unless a checkpoint's arrays form a population of gains with their objectives,
    its state has ``keys``, its generation lies inside the run and its random state is one."""
    size = arrays["X"].shape[0] if arrays["X"].ndim else 0
    shapes = {"X": (size, 4), "F": (size, 2), "rank": (size,), "crowding": (size,)}
    wrong = [name for name, a in arrays.items() if a.shape != shapes[name] or a.dtype.kind not in "iuf"]
    if size == 0 or wrong:
        raise ValueError(f"arrays {wrong or ['X']} do not form a population")
    missing = [key for key in keys if key not in state]
    if missing:
        raise ValueError(f"the state has no {missing}")
    if not (isinstance(state["generation"], int) and 1 <= state["generation"] < generations):
        raise ValueError(f"generation {state['generation']!r} is not inside the run of {generations}")
    if "random" in keys:  # pymoo's generator (PCG64) takes it, or raises
        np.random.Generator(np.random.PCG64()).bit_generator.state = state["random"]
