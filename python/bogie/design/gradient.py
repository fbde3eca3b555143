"""The least reachable zeta_max and the Eq. 13 design by a gradient method on exact sensitivities.

Both are smooth problems once the index's kinks are taken apart: ``zeta_max`` is the largest of the
modes' damping ratios, each smooth where its mode is simple, so every least-damped mode becomes a
constraint of its own (the active set of a minimax problem) with its exact gradient from
:mod:`bogie.linear.sensitivity` (:mod:`bogie.delay.sensitivity` with delays, one set of modes per
design delay: the worst case over them):

- the least reachable ``zeta_max``: ``min t`` over ``(k, t)`` subject to ``zeta_i(k) <= t``;
- Eq. 13: ``min sum k_j^2`` subject to ``zeta_i(k) <= zeta_set``;

both over the gain box, by SciPy's SLSQP in gains scaled to the box (``k = s u``, ``|u| <= 1``),
from several starts in turn: no gains (Eq. 13), the neighbouring condition's solution
(``warm_start``), the least-``zeta`` design (Eq. 13), the paper's gains, then quasi-random points of
the box. The best feasible end wins; the starts stop once a second one has ended at the best value
found (within :data:`AGREEMENT`), which is then taken as confirmed. The modes taken: the ``MODES``
least damped at every evaluation (order statistics, so the constraints keep their number while modes
swap ranks).
"""

from __future__ import annotations

from typing import Callable, Sequence

import numpy as np

from bogie.linear.model import PAPER_GAINS
from bogie.linear.parameters import BogieParameters

#: Least-damped modes taken as constraints, per design delay.
MODES = 4
#: Quasi-random starts of the box besides the named ones.
RANDOM_STARTS = 4
#: The least zeta_max first screens this many quasi-random gains of the box (one batch of the index,
#: no gradients) and starts from the best few: minimax problems of this kind have several local
#: minima (two, 2e-4 apart, at 547 km/h, 5 Hz / 0.77, 523 kg, where the named starts find the worse).
SCREEN = 256
SCREENED_STARTS = 3
#: With a neighbour's design to start from (along a study's grid), fewer screened points suffice.
WARM_SCREEN = 32
#: SLSQP's iterations per start: the least zeta_max (a minimax problem, slower), the least effort.
MINIMUM_ITERATIONS, EFFORT_ITERATIONS = 300, 100
#: A design may exceed zeta_set by this much (as the DE path's): SLSQP's own feasibility tolerance.
FEASIBILITY = 1e-6
#: Two ends agree when their objectives (zeta, or effort relative to the box's largest) differ by less.
AGREEMENT = 1e-7
#: Eq. 13 asks whether the limit is reachable after all where the least zeta_max found lies less
#: than this above it (a missed basin lies near; far above, the probe would only spend iterations).
PROBE_MARGIN = 0.01


class ModeConstraints:
    """The ``MODES`` least-damped modes' zeta and their gradients by the gains, for the worst case
    over the design delays (none: the undelayed loop), cached for the last gains asked (SLSQP asks
    the objective, the constraints and their Jacobian at the same point)."""

    def __init__(self, params: BogieParameters, speed_kmh: float, delays_s: Sequence[float], threads: int) -> None:
        self.params, self.speed_kmh, self.delays_s, self.threads = params, float(speed_kmh), tuple(delays_s), threads
        self.evaluations = 0
        self._gains: np.ndarray | None = None
        self._zeta = self._gradient = np.empty(0)

    def at(self, gains: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """zeta ``(m,)`` and d zeta / dk ``(m, 4)`` of the modes at ``gains`` (all delays' modes)."""
        if self._gains is None or not np.array_equal(gains, self._gains):
            self._gains = np.array(gains, dtype=float)
            self._zeta, self._gradient = self._evaluate(self._gains)
        return self._zeta, self._gradient

    def _evaluate(self, gains: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        if not self.delays_s:
            from bogie.linear.sensitivity import mode_sensitivities

            s = mode_sensitivities(self.params, self.speed_kmh, gains, modes=MODES, threads=1)
            self.evaluations += 1
            zeta, gradient = s.zeta, s.d_zeta[:, :4]
        else:
            from bogie.delay.sensitivity import delayed_mode_sensitivities

            batch = np.tile(gains, (len(self.delays_s), 1))
            s = delayed_mode_sensitivities(self.params, self.speed_kmh, batch, np.asarray(self.delays_s), modes=MODES,
                                           threads=self.threads)
            self.evaluations += len(self.delays_s)
            zeta, gradient = s.zeta.reshape(-1), s.d_zeta[:, :, :4].reshape(-1, 4)
        # A delay with fewer modes in the band than asked: the missing ones are constraints that always
        # hold (zeta = -1, the least a damping ratio can be), so that SLSQP sees as many at every point.
        missing = ~np.isfinite(zeta)
        zeta[missing], gradient[missing] = -1.0, 0.0
        return zeta, gradient


def quasi_random_starts(low: np.ndarray, high: np.ndarray, count: int, seed: int) -> np.ndarray:
    """``count`` points of the gain box by a scrambled Sobol sequence (``(count, 4)``; the first
    ``count`` of a power-of-2 set, which keeps the sequence's balance)."""
    from scipy.stats import qmc

    if count == 0:
        return np.empty((0, 4))
    points = qmc.Sobol(4, scramble=True, seed=seed).random_base2(int(np.ceil(np.log2(count))))[:count]
    return low + points * (high - low)


def screened_starts(params: BogieParameters, speed_kmh: float, low: np.ndarray, high: np.ndarray,
                    delays_s: Sequence[float], seed: int, threads: int, count: int = SCREEN) -> np.ndarray:
    """The :data:`SCREENED_STARTS` gains of least zeta_max among ``count`` quasi-random ones and the
    paper's gains, by one batch of the index (the design's: worst case over the delays)."""
    from bogie.design.optimize import stability_index

    candidates = np.vstack([np.clip(PAPER_GAINS, low, high), quasi_random_starts(low, high, count, seed)])
    zeta = stability_index(params, speed_kmh, candidates, tuple(delays_s), threads)
    return candidates[np.argsort(zeta)[:SCREENED_STARTS]]


def _starts(named: Sequence[Sequence[float] | None], low: np.ndarray, high: np.ndarray, seed: int) -> np.ndarray:
    rows = [np.clip(np.asarray(g, dtype=float), low, high) for g in named if g is not None]
    return np.vstack(rows + [quasi_random_starts(low, high, RANDOM_STARTS, seed)])


def _slsqp(objective: Callable, jacobian: Callable, constraints: dict, x0: np.ndarray, bounds: list, iterations: int):
    from scipy.optimize import minimize

    return minimize(objective, x0, jac=jacobian, constraints=[constraints], bounds=bounds, method="SLSQP",
                    options={"maxiter": iterations, "ftol": 1e-12})


def _multistart(starts: np.ndarray, solve: Callable[[np.ndarray], tuple[np.ndarray, float] | None]):
    """The best of ``solve(start)`` (an end and its objective, or None when infeasible) over the
    starts in turn, stopping once two ends agree with the best to :data:`AGREEMENT`."""
    ends: list[tuple[np.ndarray, float]] = []
    for start in starts:
        end = solve(start)
        if end is not None:
            ends.append(end)
        if ends:
            best = min(value for _, value in ends)
            if sum(value <= best + AGREEMENT for _, value in ends) >= 2:
                break
    return min(ends, key=lambda end: end[1]) if ends else None


def minimum_zeta(params: BogieParameters, speed_kmh: float, low: np.ndarray, high: np.ndarray,
                 delays_s: Sequence[float] = (), seed: int = 1, threads: int = 0,
                 warm_start: Sequence[float] | None = None) -> tuple[np.ndarray, float, int]:
    """The least reachable zeta_max in the box: ``min t`` s.t. ``zeta_i(k) <= t``, from
    ``warm_start``, the best screened gains (:func:`screened_starts`), then quasi-random ones.

    Returns the gains ``(4,)`` [N/m, N s/m, N/m, N s/m], their zeta_max [-] and the number of
    eigen-analyses spent (one per mode-set evaluation and design delay).
    """
    modes = ModeConstraints(params, speed_kmh, delays_s, threads)
    scale = np.maximum(np.abs(low), np.abs(high))

    def constraint(x):
        zeta, _ = modes.at(x[:4] * scale)
        return x[4] - zeta

    def constraint_jacobian(x):
        _, gradient = modes.at(x[:4] * scale)
        return np.column_stack([-gradient * scale, np.ones(len(gradient))])

    bounds = [(lo, hi) for lo, hi in zip(low / scale, high / scale)] + [(-1.0, 1.0)]

    def solve(start):
        t0 = float(np.max(modes.at(start)[0]))
        result = _slsqp(lambda x: x[4], lambda x: np.eye(5)[4], {"type": "ineq", "fun": constraint,
                        "jac": constraint_jacobian}, np.append(start / scale, t0), bounds, MINIMUM_ITERATIONS)
        gains = np.clip(result.x[:4] * scale, low, high)
        return gains, float(np.max(modes.at(gains)[0]))

    count = SCREEN if warm_start is None else WARM_SCREEN
    screened = screened_starts(params, speed_kmh, low, high, delays_s, seed, threads, count)
    gains, zeta = _multistart(_starts([warm_start, *screened], low, high, seed), solve)
    return gains, zeta, modes.evaluations + (count + 1) * max(1, len(delays_s))


def least_effort(params: BogieParameters, speed_kmh: float, low: np.ndarray, high: np.ndarray, zeta_set: float,
                 feasible: np.ndarray, delays_s: Sequence[float] = (), seed: int = 1, threads: int = 0,
                 warm_start: Sequence[float] | None = None,
                 multistart: bool = True) -> tuple[np.ndarray, float, int]:
    """Eq. 13: ``min sum k_j^2`` s.t. ``zeta_i(k) <= zeta_set``, from ``feasible`` (gains that meet
    ``zeta_set``, such as the least-zeta design) and the other starts; without ``multistart``, from
    ``feasible`` alone (a continuation: a front's next level from the last).

    Returns the gains, their zeta_max and the eigen-analyses spent; the gains of least effort among
    the ends within :data:`FEASIBILITY` of ``zeta_set`` (``feasible`` itself when no end is better).
    """
    modes = ModeConstraints(params, speed_kmh, delays_s, threads)
    scale = np.maximum(np.abs(low), np.abs(high))
    effort_scale = float(np.sum(scale**2))

    def constraint(u):
        zeta, _ = modes.at(u * scale)
        return zeta_set - zeta

    def constraint_jacobian(u):
        _, gradient = modes.at(u * scale)
        return -gradient * scale

    bounds = list(zip(low / scale, high / scale))

    def solve(start):
        result = _slsqp(lambda u: float(np.sum((u * scale) ** 2)) / effort_scale,
                        lambda u: 2.0 * u * scale**2 / effort_scale,
                        {"type": "ineq", "fun": constraint, "jac": constraint_jacobian}, start / scale, bounds,
                        EFFORT_ITERATIONS)
        gains = np.clip(result.x * scale, low, high)
        feasible_end = float(np.max(modes.at(gains)[0])) <= zeta_set + FEASIBILITY
        return (gains, float(np.sum(gains**2)) / effort_scale) if feasible_end else None

    # No gains first: where the bogie without feedback already meets zeta_set, that is the design.
    starts = (_starts([np.zeros(4), warm_start, feasible, PAPER_GAINS], low, high, seed) if multistart
              else np.asarray(feasible, dtype=float)[np.newaxis])
    found = _multistart(starts, solve)
    best = np.asarray(feasible, dtype=float)
    if found is not None and found[1] * effort_scale < float(np.sum(best**2)):
        best = found[0]
    return best, float(np.max(modes.at(best)[0])), modes.evaluations


__all__ = ["AGREEMENT", "FEASIBILITY", "MODES", "PROBE_MARGIN", "RANDOM_STARTS", "SCREEN", "SCREENED_STARTS", "WARM_SCREEN", "MINIMUM_ITERATIONS", "EFFORT_ITERATIONS", "ModeConstraints",
           "least_effort", "minimum_zeta", "quasi_random_starts", "screened_starts"]
