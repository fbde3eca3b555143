"""The design of the paper's Eq. 13 and the least reachable zeta_max, by differential evolution.

The least zeta_max any gains in the box can reach (the extreme of the Pareto front of Eq. 12, the
quantity of Figs. 2 and 4) comes from one of three methods:

- ``"gradient"`` (default): the SQP on the exact sensitivities of the least-damped modes, from
  several starts (:mod:`bogie.design.gradient`); population and generations do not apply. At 50
  random conditions it finds the DE designs' effort to 1e-4 or lower (``bench/bench_eq13.py``).
- ``"de"``: differential evolution on zeta_max alone over the gain box (scipy, one batch call per
  generation), kept to check the other. Validated against NSGA-II in the tests: it reaches the
  NSGA-II front's minimum to 5e-4, or a lower one.
- ``"nsga2"``: the paper's NSGA-II (population and generations settable), the front's minimum.

:func:`select_gains` is the Eq. 13 design without a whole front: two solves, by DE or by the
gradient method.
"""

from __future__ import annotations

import dataclasses
from typing import Sequence

import numpy as np

from bogie._internal.inputs import check_speed_kmh, integer, real
from bogie._internal.result import Result
from bogie.delay.cta import delayed_index
from bogie.design import gradient
from bogie.design.gradient import FEASIBILITY
from bogie.design.optimize import (DEFAULT_GAIN_BOUND, MAX_SEED, PAPER_ZETA_LIMIT, check_symmetric, delays_tuple,
                                   gain_bounds, max_effort, optimize_gains, stability_index)
from bogie.linear.parameters import BogieParameters

METHODS = ("de", "nsga2", "gradient")
#: The methods of :func:`select_gains` (no NSGA-II front there).
DESIGN_METHODS = ("de", "gradient")


@dataclasses.dataclass(frozen=True)
class MinimumZeta(Result):
    """The least zeta_max found at one condition, its gains and the optimiser's effort."""

    zeta_max: float  #: [-]
    gains: tuple[float, float, float, float]  #: k1, k3 [N/m]; k2, k4 [N s/m]
    method: str  #: "de", "nsga2" or "gradient"
    evaluations: int  #: eigen-analyses spent


@dataclasses.dataclass(frozen=True)
class GainDesign(Result):
    """The Eq. 13 design at one condition: the least effort with ``zeta_max <= zeta_set``."""

    gains: tuple[float, float, float, float]  #: k1, k3 [N/m]; k2, k4 [N s/m]
    zeta_max: float  #: of the design [-]
    effort: float  #: k1^2 + ... + k4^2
    zeta_set: float  #: max(least reachable zeta_max, zeta_limit) [-]
    zeta_min: float  #: the least reachable zeta_max [-]
    gains_min: tuple[float, float, float, float]  #: the gains that reach it
    evaluations: int  #: eigen-analyses spent

def minimum_zeta_max(
    params: BogieParameters,
    speed_kmh: float = 350.0,
    bounds: tuple[float, float] = (-DEFAULT_GAIN_BOUND, DEFAULT_GAIN_BOUND),
    method: str = "gradient",
    seed: int = 1,
    population: int = 60,
    generations: int = 300,
    threads: int = 0,
    delays_s: float | Sequence[float] | None = None,
    warm_start: Sequence[float] | None = None,
    symmetric: bool = False,
) -> MinimumZeta:
    """The least zeta_max reachable with gains in ``bounds`` at one condition.

    ``population`` and ``generations`` are the optimiser's budget (DE: population is rounded to a
    multiple of the 4 gains). ``delays_s`` as in :func:`bogie.design.optimize.optimize_gains`.
    ``warm_start``: gains of a neighbouring condition; DE spreads its initial population around
    them (see :func:`warm_population`) instead of over the whole box, the gradient method starts
    from them first.

    Parameters
    ----------
    params : BogieParameters
        The bogie, with its oscillators.
    speed_kmh : float
        Vehicle speed [km/h], in [1, 1500] km/h.
    bounds : tuple of 2 float or of 2 sequences of 4 float
        The gain box: ``(low, high)`` for every gain, or a lower and an upper 4-vector; k1, k3 [N/m],
        k2, k4 [N s/m].
    method : {"gradient", "de", "nsga2"}
        the SQP on the exact sensitivities (default; :mod:`bogie.design.gradient`: the delayed index
        is then that of the exact roots while it searches, and the CTA's for the result, as the
        others), differential evolution on zeta_max alone, or the minimum of an NSGA-II front.
    seed : int
        The optimiser's seed, in [0, 2**32 - 1]; a run is reproducible.
    population : int
        The population (NSGA-II: at least 4).
    generations : int
        The generations (NSGA-II: at least 1).
    threads : int
        Threads of the batch calls; 0 (default): all cores.
    delays_s : float or sequence of float, optional
        Design delays [s], each >= 0: zeta_max is then the band-limited index of the delayed loop,
        worst case over them; ``None`` (default): no delay.
    warm_start : sequence of 4 float, optional
        Gains ``[k1, k2, k3, k4]`` [N/m, N s/m, N/m, N s/m] to start the DE population around.
    symmetric : bool
        Both actuators alike, ``k1 = k3`` and ``k2 = k4`` (two decision variables; the reading of
        the paper's single reported pair): ``"gradient"`` and ``"de"`` only, and the box must bound
        k1 and k3, k2 and k4 alike.

    Returns
    -------
    MinimumZeta
        The least zeta_max [-] found, its gains ``[k1, k2, k3, k4]`` [N/m, N s/m, N/m, N s/m], the
        method and the number of eigen-analyses.

    Raises
    ------
    ValueError
        An unknown method; gain bounds that are not finite or not lower < upper; a negative or
        non-finite delay; a seed outside [0, 2**32 - 1]; with ``"nsga2"``, the checks of
        :func:`bogie.design.optimize.optimize_gains`.

    Examples
    --------
    >>> from bogie import BogieParameters
    >>> fault = BogieParameters().with_yaw_damper_fault()
    >>> best = minimum_zeta_max(fault, 350.0)
    >>> best.method, round(best.zeta_max, 4)
    ('gradient', -0.1598)
    >>> rough = minimum_zeta_max(fault, 350.0, method="de", population=8, generations=5)
    >>> rough.method, rough.evaluations, rough.zeta_max < -0.1
    ('de', 48, True)
    """
    if method not in METHODS:
        raise ValueError(f"method must be one of {METHODS}, got {method!r}")
    check_speed_kmh(speed_kmh)
    low, high = gain_bounds(bounds)
    delays = delays_tuple(delays_s)
    symmetric = check_symmetric(symmetric, low, high)
    if method == "gradient":
        gains, _, evaluations = gradient.minimum_zeta(params, speed_kmh, low, high, delays,
                                                      integer(seed, "seed", 0, MAX_SEED), threads, warm_start,
                                                      symmetric)
        zeta = float(stability_index(params, speed_kmh, gains[np.newaxis], delays, threads)[0])
        return MinimumZeta(zeta, _gains(gains), method, evaluations)
    if method == "nsga2":
        front = optimize_gains(params, speed_kmh, (low, high), population, generations, seed, threads=threads,
                               delays_s=delays or None, symmetric=symmetric)
        best = int(np.argmin(front.zeta_max))
        return MinimumZeta(float(front.zeta_max[best]), _gains(front.gains[best]), method,
                           int(front.settings["evaluations"]))
    x, fun, evaluations = _differential_evolution(
        lambda gains: stability_index(params, speed_kmh, gains, delays, threads), low, high, population,
        generations, seed, warm_start, symmetric)
    return MinimumZeta(fun, _gains(x), method, evaluations)


def _differential_evolution(objective, low: np.ndarray, high: np.ndarray, population: int, generations: int,
                            seed: int, warm_start: Sequence[float] | None,
                            symmetric: bool = False) -> tuple[np.ndarray, float, int]:
    """scipy's DE over the gain box, vectorised: ``objective`` takes gains ``(n, 4)`` and returns
    ``(n,)``. Starts from ``warm_population`` around ``warm_start`` when given. ``symmetric``: over
    ``(k1, k2)`` with ``k3 = k1``, ``k4 = k2``. Returns the best gains, their value and the number
    of evaluations."""
    if symmetric:
        start = None if warm_start is None else np.asarray(warm_start, dtype=float).reshape(2, 2).mean(axis=0)
        x, fun, count = _differential_evolution(lambda pairs: objective(np.hstack([pairs, pairs])), low[:2], high[:2],
                                                population, generations, seed, start)
        return np.concatenate([x, x]), fun, count
    from scipy.optimize import differential_evolution

    seed, count = integer(seed, "seed", 0, MAX_SEED), 0
    population, generations = integer(population, "population", 1), integer(generations, "generations", 1)

    def batch(X: np.ndarray) -> np.ndarray:  # DE passes (4, n) when vectorised
        nonlocal count
        count += X.shape[1]
        return objective(X.T)

    init = "latinhypercube" if warm_start is None else warm_population(warm_start, low, high, population, seed)
    result = differential_evolution(
        batch, list(zip(low, high)), popsize=max(1, population // len(low)), maxiter=generations, tol=1e-10,
        seed=seed, vectorized=True, updating="deferred", polish=False, init=init,
    )
    return np.asarray(result.x, dtype=float), float(result.fun), count


def warm_population(center: Sequence[float], low: np.ndarray, high: np.ndarray, population: int,
                    seed: int, spread: float = 0.1) -> np.ndarray:
    """An initial DE population: half around ``center``, half uniform over the box.

    Around ``center``: the centre itself, then Gaussian steps of ``spread`` times the box width,
    clipped to the box; the uniform half means that a minimum that moved away from the neighbour's is
    still found (at least 5 members, as DE needs).

    Parameters
    ----------
    center : sequence of 4 float
        Gains ``[k1, k2, k3, k4]`` [N/m, N s/m, N/m, N s/m] of a neighbouring condition.
    low, high : ndarray
        The gain box's lower and upper bounds ``(4,)`` [N/m, N s/m, N/m, N s/m].
    population : int
        Members wanted (at least 5 are made).
    seed : int
        Seed of the random generator, >= 0.
    spread : float
        The Gaussian steps' standard deviation, as a fraction of the box width [-].

    Returns
    -------
    ndarray
        The population ``(max(5, population), 4)``; row 0 is ``center``.

    Raises
    ------
    ValueError
        A ``center`` of other than 4 entries, or a negative seed (NumPy's messages: nothing is checked
        here).

    Examples
    --------
    >>> import numpy as np
    >>> from bogie import PAPER_GAINS
    >>> points = warm_population(PAPER_GAINS, np.full(4, -1e5), np.full(4, 1e5), 8, seed=1)
    >>> points.shape, points[0].tolist()
    ((8, 4), [1858.0, 40630.0, 1858.0, 40630.0])
    """
    rng = np.random.default_rng(seed)
    size = max(5, population)
    near = size // 2
    points = rng.uniform(low, high, (size, 4))
    points[:near] = np.clip(np.asarray(center, dtype=float) + rng.normal(0.0, spread, (near, 4)) * (high - low),
                            low, high)
    points[0] = center
    return points


def select_gains(
    params: BogieParameters,
    speed_kmh: float = 350.0,
    bounds: tuple[float, float] = (-DEFAULT_GAIN_BOUND, DEFAULT_GAIN_BOUND),
    zeta_limit: float = PAPER_ZETA_LIMIT,
    seed: int = 1,
    population: int = 60,
    generations: int = 300,
    threads: int = 0,
    delays_s: float | Sequence[float] | None = None,
    warm_start: GainDesign | None = None,
    method: str = "gradient",
    symmetric: bool = False,
) -> GainDesign:
    """The Eq. 13 design without a whole Pareto front (the fast path of the studies).

    Two solves over the gain box: the least reachable zeta_max gives
    ``zeta_set = max(min zeta_max, zeta_limit)``; then the least effort with ``zeta_max <= zeta_set``
    (a design may exceed zeta_set by at most 1e-6). By differential evolution (``"de"``: a penalty
    of 1000 per unit of zeta above zeta_set, on effort normalised by the box's largest), validated
    against the Eq. 13 choice from the NSGA-II front in the tests; or by the SQP on the exact
    sensitivities (``"gradient"``, :mod:`bogie.design.gradient`). ``warm_start``: the result at a
    neighbouring condition; both solves then start around its designs (a smaller budget suffices).

    Parameters
    ----------
    params : BogieParameters
        The bogie, with its oscillators.
    speed_kmh : float
        Vehicle speed [km/h], in [1, 1500] km/h.
    bounds : tuple of 2 float or of 2 sequences of 4 float
        The gain box: ``(low, high)`` for every gain, or a lower and an upper 4-vector; k1, k3 [N/m],
        k2, k4 [N s/m].
    zeta_limit : float
        The zeta_max asked for [-] (the paper's -0.15), unless the least reachable one is higher.
    seed : int
        The optimiser's seed, in [0, 2**32 - 1].
    population : int
        DE's population per solve (``"de"`` only).
    generations : int
        DE's generations per solve (``"de"`` only).
    threads : int
        Threads of the batch calls; 0 (default): all cores.
    delays_s : float or sequence of float, optional
        Design delays [s], each >= 0 (worst case over them); ``None`` (default): no delay.
    warm_start : GainDesign, optional
        The design at a neighbouring condition.
    method : {"gradient", "de"}
        the SQP on the exact sensitivities (default) or differential evolution.
    symmetric : bool
        Both actuators alike, ``k1 = k3`` and ``k2 = k4`` (two decision variables), as the paper's
        single reported pair implies; the box must bound k1 and k3, k2 and k4 alike.

    Returns
    -------
    GainDesign
        The gains ``[k1, k2, k3, k4]`` [N/m, N s/m, N/m, N s/m], their zeta_max [-] and effort,
        ``zeta_set`` [-], the least reachable zeta_max [-] with its gains, the eigen-analyses spent.

    Raises
    ------
    ValueError
        An unknown method; a speed outside [1, 1500] km/h; gain bounds that are not finite or not
        lower < upper; a negative or non-finite delay; a seed outside [0, 2**32 - 1]; ``symmetric``
        with a box that bounds the two actuators differently.

    Warns
    -----
    CtaConvergenceWarning
        With delays: the reported design's index is not converged in the CTA's nodes.

    Examples
    --------
    >>> from bogie import BogieParameters
    >>> design = select_gains(BogieParameters().with_yaw_damper_fault(), 350.0)
    >>> design.zeta_set, round(design.zeta_max, 6), f"{design.effort:.4e}"
    (-0.15, -0.15, '1.3824e+09')
    """
    if method not in DESIGN_METHODS:
        raise ValueError(f"method must be one of {DESIGN_METHODS}, got {method!r}")
    low, high = gain_bounds(bounds)
    delays = delays_tuple(delays_s)
    best = minimum_zeta_max(params, speed_kmh, (low, high), method, seed, population, generations, threads,
                            delays or None, warm_start=warm_start.gains_min if warm_start else None,
                            symmetric=symmetric)
    zeta_limit = real(zeta_limit, "zeta_limit")
    zeta_set = max(best.zeta_max, zeta_limit)
    gains, zeta, evaluations = np.asarray(best.gains), best.zeta_max, best.evaluations
    zeta_min, gains_min = best.zeta_max, best.gains

    def index(candidate: np.ndarray) -> float:  # the design's index, as every method reports it
        return float(stability_index(params, speed_kmh, candidate[np.newaxis], delays, threads)[0])

    def least_effort(target: float, start: np.ndarray, **options) -> tuple[np.ndarray, int]:
        if method == "gradient":
            candidate, _, count = gradient.least_effort(params, speed_kmh, low, high, target, start, delays, seed,
                                                        threads, symmetric=symmetric, **options)
            return candidate, count
        scale = max_effort(low, high)

        def penalised_effort(G: np.ndarray) -> np.ndarray:
            excess = np.maximum(0.0, stability_index(params, speed_kmh, G, delays, threads) - target)
            return np.sum(G**2, axis=1) / scale + 1e3 * excess

        candidate, _, count = _differential_evolution(penalised_effort, low, high, population, generations, seed,
                                                      options.get("warm_start"), symmetric)
        return candidate, count

    if method == "gradient" and zeta_limit < best.zeta_max < zeta_limit + gradient.PROBE_MARGIN:
        # A local method may miss the least zeta_max: just above the limit, whether the limit is
        # reachable is asked of the effort problem itself (one start, the least-zeta gains).
        probe, count = least_effort(zeta_limit, gains, multistart=False)
        evaluations += count
        probe_zeta = index(probe)
        if probe_zeta <= zeta_limit + FEASIBILITY:
            zeta_set, gains, zeta = zeta_limit, probe, probe_zeta
            zeta_min, gains_min = zeta, _gains(probe)
    if zeta_set > zeta_min:
        candidate, count = least_effort(zeta_set, gains, warm_start=warm_start.gains if warm_start else None)
        evaluations += count
        candidate_zeta = index(candidate)
        if candidate_zeta <= zeta_set + FEASIBILITY:  # else keep the least-zeta design, which meets zeta_set
            gains, zeta = candidate, candidate_zeta
    if delays:  # the search ran unchecked; the design it reports is checked for the CTA's convergence (warns)
        delayed_index(params, speed_kmh, gains, np.asarray(delays), threads=threads)
    return GainDesign(_gains(gains), zeta, float(np.sum(gains**2)), zeta_set, zeta_min, gains_min, int(evaluations))


def _gains(values) -> tuple[float, float, float, float]:
    return tuple(float(g) for g in values)
