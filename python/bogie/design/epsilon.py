"""The Pareto front of Eq. 12 by the epsilon-constraint method on exact sensitivities.

Each point of the front is an Eq. 13 problem: the least effort ``sum k_j^2`` subject to
``zeta_max(k) <= zeta_set``, for ``zeta_set`` from the least reachable ``zeta_max`` up to 0, each
level started from the previous level's design (which meets the next, higher level). Near the
least ``zeta_max`` the effort rises steeply (by 15 times over its last 0.005 at the paper's
condition), so levels are then added between the neighbours whose step loses the most
hypervolume, while it is above :data:`HYPERVOLUME_STEP`. The solver is that of :mod:`bogie.design.gradient`; the front is a
:class:`bogie.design.optimize.ParetoFront` like NSGA-II's, with the same files.
"""

from __future__ import annotations

import time
from typing import Sequence

import numpy as np

from bogie._internal.inputs import check_speed_kmh, integer
from bogie.design import gradient
from bogie.design.optimize import (DEFAULT_GAIN_BOUND, MAX_SEED, ParetoFront, check_symmetric, delays_tuple,
                                   gain_bounds, max_effort, stability_index)
from bogie.linear.parameters import BogieParameters

#: Levels of zeta_set of a front (the issue's peer traces 29).
DEFAULT_LEVELS = 30
#: Levels are added between two neighbours while the step between them (zeta difference times
#: effort difference over the box's largest) exceeds this: twice the hypervolume it loses.
HYPERVOLUME_STEP = 2e-7


def epsilon_front(
    params: BogieParameters | None = None,
    speed_kmh: float = 350.0,
    bounds: tuple[float, float] = (-DEFAULT_GAIN_BOUND, DEFAULT_GAIN_BOUND),
    levels: int = DEFAULT_LEVELS,
    seed: int = 1,
    threads: int = 0,
    delays_s: float | Sequence[float] | None = None,
    symmetric: bool = False,
) -> ParetoFront:
    """The Pareto front of ``zeta_max`` and effort by the epsilon-constraint method.

    Parameters
    ----------
    params : BogieParameters, optional
        The bogie, with its oscillators (default: the built-in one with the yaw-damper fault, as
        :func:`bogie.design.optimize.optimize_gains`).
    speed_kmh : float
        Vehicle speed [km/h], in [1, 1500] km/h.
    bounds : tuple of 2 float or of 2 sequences of 4 float
        The gain box: k1, k3 [N/m], k2, k4 [N s/m].
    levels : int
        Levels of ``zeta_set``, evenly spaced from the least reachable ``zeta_max`` to 0 (at least 2),
        and at most three times as many more where the front is steep.
    seed : int
        Seed of the quasi-random starts, in [0, 2**32 - 1].
    threads : int
        Threads of the batch calls; 0 (default): all cores.
    delays_s : float or sequence of float, optional
        Design delays [s] (the worst case over them); ``None``: no delay.
    symmetric : bool
        Both actuators alike, ``k1 = k3`` and ``k2 = k4`` (two decision variables); the box must
        bound them alike.

    Returns
    -------
    ParetoFront
        The non-dominated designs by increasing ``zeta_max``; ``settings`` names the method
        (``"epsilon"``), the levels, the eigen-analyses spent and the time.

    Raises
    ------
    ValueError
        A speed, bound, level count, seed or delay out of its range; ``symmetric`` with a box that
        bounds the two actuators differently.

    Examples
    --------
    >>> front = epsilon_front(BogieParameters().with_yaw_damper_fault(), 350.0, levels=5)
    >>> len(front.zeta_max) >= 15, round(float(front.zeta_max[0]), 4), front.settings["method"]
    (True, -0.1598, 'epsilon')
    >>> round(front.hypervolume(), 3)
    0.157
    """
    start = time.perf_counter()
    params = params if params is not None else BogieParameters().with_yaw_damper_fault()
    check_speed_kmh(speed_kmh)
    low, high = gain_bounds(bounds)
    levels, seed = integer(levels, "levels", 2, 10_000), integer(seed, "seed", 0, MAX_SEED)
    delays = delays_tuple(delays_s)
    symmetric = check_symmetric(symmetric, low, high)
    gains_min, _, evaluations = gradient.minimum_zeta(params, speed_kmh, low, high, delays, seed, threads,
                                                      symmetric=symmetric)
    zeta_min = float(stability_index(params, speed_kmh, gains_min[np.newaxis], delays, threads)[0])
    scale = max_effort(low, high)

    def solve(zeta_set: float, start: np.ndarray) -> np.ndarray:
        nonlocal evaluations
        design, _, count = gradient.least_effort(params, speed_kmh, low, high, zeta_set, start, delays, seed, threads,
                                                 multistart=False, symmetric=symmetric)
        evaluations += count
        return design

    # (zeta_set, design) by level; every design meets its level and so every higher one.
    points, previous = [(zeta_min, gains_min)], gains_min
    for zeta_set in np.linspace(zeta_min, 0.0, levels)[1:]:
        previous = solve(float(zeta_set), previous)
        points.append((float(zeta_set), previous))
    for _ in range(3 * levels):  # refine where the front's hypervolume is lost most
        efforts = np.array([np.sum(g**2) for _, g in points]) / scale
        zetas = np.array([z for z, _ in points])
        lost = (efforts[:-1] - efforts[1:]) * (zetas[1:] - zetas[:-1])  # the staircase's step areas
        worst = int(np.argmax(lost))
        if lost[worst] <= HYPERVOLUME_STEP:
            break
        middle = 0.5 * (points[worst][0] + points[worst + 1][0])
        points.insert(worst + 1, (middle, solve(middle, points[worst][1])))
    gains = np.array([g for _, g in points])
    zeta = stability_index(params, speed_kmh, gains, delays, threads)
    effort = np.sum(gains**2, axis=1)
    keep = _non_dominated(zeta, effort)
    order = keep[np.argsort(zeta[keep])]
    settings = {
        "method": "epsilon", "algorithm": "epsilon-constraint, SQP on exact sensitivities",
        "params": params.to_dict(), "speed_kmh": float(speed_kmh), "bounds": [low.tolist(), high.tolist()],
        "max_effort": max_effort(low, high), "levels": levels, "seed": seed, "delays_s": list(delays),
        "evaluations": int(evaluations), "seconds": time.perf_counter() - start,
        **({"symmetric": True} if symmetric else {}),
    }
    return ParetoFront(gains=gains[order], zeta_max=zeta[order], effort=effort[order], settings=settings)


def _non_dominated(zeta: np.ndarray, effort: np.ndarray) -> np.ndarray:
    """Indices of the points no other point beats in both objectives (ties kept once)."""
    keep = []
    for i in range(len(zeta)):
        beaten = (zeta <= zeta[i]) & (effort <= effort[i]) & ((zeta < zeta[i]) | (effort < effort[i]))
        if not beaten.any() and not any(zeta[j] == zeta[i] and effort[j] == effort[i] for j in keep):
            keep.append(i)
    return np.array(keep, dtype=int)


__all__ = ["DEFAULT_LEVELS", "HYPERVOLUME_STEP", "epsilon_front"]
