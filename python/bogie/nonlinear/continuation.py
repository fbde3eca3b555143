"""Hunting limit cycles by shooting, and their branch by pseudo-arclength continuation in speed.

A cycle is a zero of ``G(p, T) = Phi(p, T; v) - p`` with the phase condition ``y_w1(0) = 0`` (a
Poincare section; the orbit crosses it upwards). The point ``p`` is the state ``x0``; with a delay
``tau`` in the control the loop's state also holds the past actuator forces, so ``p`` is ``x0``
followed by the forces ``u(theta_j)`` at the Chebyshev nodes on ``[-tau, 0]`` (their interpolant is
the history the C++ run starts from, and the run returns the forces at the same nodes before its
end). ``Phi`` is the C++ RK4 flow over one period with the step ``T / steps_per_period``. A
Jacobian is one batch call of ``2 m + 3`` runs (``m`` unknowns in ``p``): the orbit, one run
per perturbed component (the monodromy matrix ``M = dPhi/dp`` by central differences) and two at
perturbed speeds (``dPhi/dv``); two more runs at ``T +- dT`` give ``dPhi/dT``. Newton's method
(:func:`periodic_orbit`) takes one per iteration; the continuation's corrector takes chord steps
of one run each and one Jacobian at the converged cycle. The Floquet
multipliers are the eigenvalues of ``M`` (with a delay, those of the discretised monodromy
operator: the dominant ones converge with the nodes, see ``docs/continuation.md``); one of them is
1 (the trivial one, the orbit's own direction), reported as a check.

The branch is followed in speed by pseudo-arclength continuation (unknowns ``p, T, v``, scaled),
through folds, which are located where the tangent's speed component changes sign (regula falsi
on the step). Started from a stable cycle of a direct integration, it runs down to the fold and back
up along the unstable branch until the amplitude vanishes at the Hopf point, whose speed is then
extrapolated to zero amplitude and compared with the linear critical speed.

Nonsmooth parts: the flange force is continuous with a kink at ``|y| = delta`` (no jump, so the
saltation matrix is the identity and the flow is C1); the integrator splits every step where the
motion meets the kink, so the flow map and its finite-difference derivative keep RK4's fourth
order. The saturation law is C1 at ``beta = 3`` (a jump in the fourth derivative of the motion
only).
"""

from __future__ import annotations

import dataclasses
import functools
from typing import Any, Sequence

import numpy as np

from bogie._internal.inputs import MAX_SPEED_KMH, MIN_SPEED_KMH
from bogie._internal.result import Result, new_axes
from bogie.linear.model import LinearModel, state_names
from bogie.nonlinear.simulation import (Simulation, SimulationSettings, describe_actuators, history_nodes,
                                        simulate_many)
from bogie.nonlinear.cases import NonlinearCase
from bogie.linear.parameters import BogieParameters

#: Scales of the unknowns in the arclength norm: states [m or rad, and per second], period, speed.
SPEED_SCALE_KMH = 100.0
#: A correction is easy (the arclength step grows) when its chord steps converge in this many runs
#: without a fresh Jacobian.
EASY_UPDATES = 8


@dataclasses.dataclass(frozen=True)
class Cycle(Result):
    """A converged (or failed) periodic orbit at one speed (``cycle.json``; its figure: the Floquet
    multipliers against the unit circle)."""

    FILE = "cycle.json"
    COMPLEX = ("multipliers",)

    speed_kmh: float
    period_s: float
    state: np.ndarray         # on the section y_w1 = 0, rising
    amplitude_m: float        # max |y_w1| over the orbit
    multipliers: np.ndarray   # Floquet multipliers, by decreasing modulus
    residual_m: float         # max |Phi(p, T) - p| over the state at convergence
    iterations: int           # Newton's iterations (periodic_orbit), or the corrector's runs (a branch's cycles)
    converged: bool
    #: With a delay: the commanded forces u1, u2 [N] at the history nodes before the section (rows;
    #: a force limit clips them when they act).
    history: np.ndarray = dataclasses.field(default_factory=lambda: np.zeros((0, 2)))
    peak_force_n: float | None = None    # largest actuator force over the orbit [N] (None: not recorded)
    peak_stroke_m: float | None = None   # largest oscillator stroke, relative to its mount, over the orbit [m]

    @property
    def point(self) -> np.ndarray:
        """The shooting unknowns: the state, then the history's forces (flattened)."""
        return np.concatenate([self.state, self.history.ravel()])

    @property
    def trivial_multiplier_error(self) -> float:
        """|mu - 1| of the multiplier nearest 1 (the orbit's direction)."""
        return float(np.min(np.abs(self.multipliers - 1.0)))

    @property
    def stable(self) -> bool:
        """All multipliers but the trivial one inside the unit circle."""
        others = np.delete(self.multipliers, np.argmin(np.abs(self.multipliers - 1.0)))
        return bool(np.all(np.abs(others) < 1.0))

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> "Cycle":
        """The cycle of :meth:`to_dict` (the history as rows of u1, u2 even when empty)."""
        cycle = super().from_dict(data)
        return dataclasses.replace(cycle, history=np.asarray(cycle.history, dtype=float).reshape(-1, 2))

    def plot(self, ax=None):
        """The Floquet multipliers in the complex plane with the unit circle; returns the figure."""
        figure, axes = new_axes(ax, size=(4.5, 4.5))
        ax = axes[0, 0]
        angle = np.linspace(0.0, 2 * np.pi, 361)
        ax.plot(np.cos(angle), np.sin(angle), color="grey", lw=0.8)
        ax.plot(self.multipliers.real, self.multipliers.imag, "o", color="black" if self.stable else "tab:red")
        ax.set_aspect("equal")
        ax.set_xlabel("Re(mu)")
        ax.set_ylabel("Im(mu)")
        ax.set_title(f"{'stable' if self.stable else 'unstable'} cycle at {self.speed_kmh:.1f} km/h, "
                     f"{self.amplitude_m * 1e3:.2f} mm", fontsize=9)
        return figure

    def rows(self) -> list[tuple[str, str]]:
        rows = [("speed", f"{self.speed_kmh:.2f} km/h"), ("period", f"{self.period_s:.5f} s"),
                ("amplitude", f"{self.amplitude_m * 1e3:.3f} mm"), ("stable", str(self.stable)),
                ("converged", f"{self.converged} ({self.iterations} iterations, residual {self.residual_m:.1e} m)")]
        if self.peak_force_n is not None and (self.peak_force_n > 0 or self.peak_stroke_m > 0):  # has oscillators
            rows.append(("actuators", describe_actuators(self.peak_force_n, self.peak_stroke_m)))
        return rows


def _check_period(period_s: float) -> None:
    if not (np.isfinite(period_s) and period_s > 0):
        raise ValueError(f"period = {period_s} s is outside the allowed range (0, inf)")


class ShootingProblem:
    """The flow of one case's nonlinear model over one period, and its derivatives.

    The shooting point is the state, then, for a delayed case, the actuator forces at
    ``history_intervals + 1`` Chebyshev nodes on ``[-tau, 0]`` (``[u1, u2]`` per node, flattened).
    """

    def __init__(self, case: NonlinearCase, base: BogieParameters, steps_per_period: int = 400,
                 history_intervals: int = 8):
        if steps_per_period < 50:
            raise ValueError(f"steps_per_period = {steps_per_period} is outside the allowed range [50, inf)")
        if history_intervals < 2:
            raise ValueError(f"history_intervals = {history_intervals} is outside the allowed range [2, inf)")
        self.case, self.params, self.steps = case, case.params(base), int(steps_per_period)
        control = case.control
        self.configuration, self.gains, self.delay_s = control.configuration, control.gains, control.delay_s
        self.delayed = self.delay_s > 0
        self.state_count = len(state_names(self.configuration))
        self.history_count = history_intervals + 1 if self.delayed else 0
        self.size = self.state_count + 2 * self.history_count
        self.rate_index = self.state_count // 2  # dy_w1/dt

    def split(self, point: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The state and the history (rows: nodes; columns u1, u2 [N]) of a shooting point."""
        return point[:self.state_count], point[self.state_count:].reshape(-1, 2)

    def point(self, run: Simulation) -> np.ndarray:
        """The shooting point at the end of a run (made with an initial history when delayed)."""
        return np.concatenate([run.final_state, run.final_history.ravel()]) if self.delayed else run.final_state

    def magnitudes(self, point: np.ndarray) -> np.ndarray:
        """Each unknown's typical size: the largest entry of its block (state, or history forces)."""
        sizes = np.empty(point.size)
        for block in (slice(0, self.state_count), slice(self.state_count, point.size)):
            sizes[block] = np.max(np.abs(point[block]), initial=0.0)
        return sizes

    def runs(self, points: np.ndarray, speeds_kmh, duration_s: float, step_s: float,
             settings: SimulationSettings | None = None,
             params: Sequence[BogieParameters] | None = None) -> list[Simulation]:
        """One batch of runs from shooting points (state, and history when delayed); ``params``:
        one bogie per point instead of the case's."""
        states, histories = points[:, :self.state_count], None
        if self.delayed:
            histories = points[:, self.state_count:].reshape(len(points), self.history_count, 2)
        # No samples kept: the one window over the whole run gives the amplitude max |y_w1|.
        settings = settings or SimulationSettings(decimation=0, flange_margin_m=np.inf, divergence_limit=np.inf,
                                                  window_s=duration_s)
        settings = dataclasses.replace(settings, step_s=step_s, duration_s=duration_s)
        return simulate_many(self.params if params is None else list(params), speeds_kmh, states, self.gains,
                             self.delay_s, settings=settings, initial_histories=histories,
                             configuration=self.configuration)

    def flow(self, point: np.ndarray, period_s: float, speed_kmh: float):
        """``Phi``, ``M = dPhi/dp``, ``dPhi/dT``, ``dPhi/dv`` and the orbit's run (its amplitude)."""
        _check_period(period_s)
        m = point.size
        # Central differences (error O(step^2)), in one batch: the orbit, +-step on each component,
        # +-dv on the speed; then the period's +-dT (another step length, so another call).
        sizes = self.magnitudes(point)
        steps = np.maximum(1e-5 * np.maximum(np.abs(point), 1e-3 * sizes), 1e-12)
        dv = 1e-4 * speed_kmh
        perturbations = np.diag(steps)
        points = np.vstack([point, point + perturbations, point - perturbations, point, point])
        speeds = np.r_[np.full(2 * m + 1, speed_kmh), speed_kmh + dv, speed_kmh - dv]
        runs = self.runs(points, speeds, period_s, period_s / self.steps)
        ends = np.array([self.point(r) for r in runs])
        monodromy = ((ends[1:m + 1] - ends[m + 1:2 * m + 1]) / (2 * steps[:, None])).T
        d_speed = (ends[2 * m + 1] - ends[2 * m + 2]) / (2 * dv)
        dT = 1e-6 * period_s
        longer, shorter = (self.point(self.runs(point[None], speed_kmh, T, T / self.steps)[0])
                           for T in (period_s + dT, period_s - dT))
        return ends[0], monodromy, (longer - shorter) / (2 * dT), d_speed, runs[0]

    def difference(self, point: np.ndarray, period_s: float, speed_kmh: float) -> np.ndarray:
        """``Phi - p`` from the orbit's run alone (the corrector's chord steps need no derivatives)."""
        _check_period(period_s)
        return self.point(self.runs(point[None], speed_kmh, period_s, period_s / self.steps)[0]) - point

    def jacobian(self, point: np.ndarray, period_s: float, speed_kmh: float):
        """``Phi - p``, the Jacobian ``[[M - I, dPhi/dT, dPhi/dv], [e_y^T, 0, 0]]`` of the shooting
        equations with the phase condition (unknowns ``p, T, v``), ``M`` and the orbit's run."""
        phi, M, d_period, d_speed, orbit = self.flow(point, period_s, speed_kmh)
        m = point.size
        J = np.zeros((m + 1, m + 2))
        J[:m, :m], J[:m, m], J[:m, m + 1], J[m, 0] = M - np.eye(m), d_period, d_speed, 1.0
        return phi - point, J, M, orbit


def _cycle(problem: ShootingProblem, point, period, speed, monodromy, orbit, residual, iterations, ok) -> Cycle:
    multipliers = np.linalg.eigvals(monodromy)
    multipliers = multipliers[np.argsort(-np.abs(multipliers))]
    state, history = problem.split(np.array(point, dtype=float))
    return Cycle(float(speed), float(period), state, orbit.amplitude_m, multipliers, float(residual), iterations, ok,
                 history, orbit.peak_force_n, orbit.peak_stroke_m)


def periodic_orbit(problem: ShootingProblem, speed_kmh: float, point: np.ndarray, period_s: float,
                   tolerance_m: float = 1e-10, max_iterations: int = 30,
                   section_rate_m_per_s: float | None = None) -> Cycle:
    """Newton on ``(p, T)`` at a fixed speed from a guess ``point``, or on ``(p, T, v)`` with a fixed section rate.

    The guess is the state near the section ``y_w1 = 0``, then the history when delayed (see
    :class:`ShootingProblem`). With ``section_rate_m_per_s``, Newton runs on ``(p, T, v)`` with
    ``dy_w1/dt`` on the section fixed instead (a cycle of given size, the speed free: the start next
    to a Hopf point). The tolerance applies to the state's residual (m, rad, m/s, rad/s), and to the
    history's in newtons scaled as the state. A cycle that does not converge comes back with
    ``converged = False``, its residual and iterations.

    Parameters
    ----------
    problem : ShootingProblem
        The case's flow over one period.
    speed_kmh : float
        Vehicle speed [km/h] (the start value when the speed is free), in [1, 1500] km/h.
    point : ndarray
        The guessed shooting point: the state (SI), then the history's forces [N] when delayed.
    period_s : float
        The guessed period [s], > 0.
    tolerance_m : float
        The largest residual ``|Phi(p, T) - p|`` accepted [m, in the state's units].
    max_iterations : int
        The most Newton steps.
    section_rate_m_per_s : float, optional
        ``dy_w1/dt`` on the section [m/s]; given, the speed is an unknown.

    Returns
    -------
    Cycle
        The speed [km/h], period [s], state on the section, amplitude [m], Floquet multipliers [-],
        residual [m], iterations and whether it converged.

    Raises
    ------
    ValueError
        A point of another size than the problem's unknowns; a period not > 0; and the checks of
        :func:`bogie.nonlinear.simulation.simulate_many` in the runs.

    Examples
    --------
    >>> from bogie import BogieParameters
    >>> from bogie.nonlinear.cases import figure_10_cases, select_cases
    >>> from bogie.nonlinear.simulation import initial_state
    >>> problem = ShootingProblem(select_cases(figure_10_cases(), ["passive-fault"])[0], BogieParameters())
    >>> guess, period = cycle_from_integration(problem, 400.0, initial_state("passive", 0.012))
    >>> cycle = periodic_orbit(problem, 400.0, guess, period)
    >>> cycle.converged, round(cycle.period_s, 4), round(cycle.amplitude_m * 1e3, 2), cycle.stable
    (True, 0.1864, 13.44, True)
    """
    x, T, v = np.array(point, dtype=float), float(period_s), float(speed_kmh)
    if x.size != problem.size:
        raise ValueError(f"point has {x.size} entries; case {problem.case.name} has {problem.size} unknowns "
                         f"({problem.state_count} states, {problem.history_count} history nodes x 2)")
    x[0] = 0.0
    m, free_speed, rate = x.size, section_rate_m_per_s is not None, problem.rate_index
    unknowns = m + 2 if free_speed else m + 1
    for iteration in range(1, max_iterations + 1):
        difference, J, M, orbit = problem.jacobian(x, T, v)
        residual = _residual(problem, difference, x)
        if residual <= tolerance_m and (not free_speed or abs(x[rate] - section_rate_m_per_s) <= 1e-12):
            return _cycle(problem, x, T, v, M, orbit, residual, iteration, True)
        if iteration == max_iterations:
            break
        equations = [difference, [x[0]]]
        if free_speed:  # dy_w1/dt, the first rate, is fixed on the section
            J = np.vstack([J, np.eye(1, m + 2, rate)])
            equations.append([x[rate] - section_rate_m_per_s])
        else:  # the speed is given
            J = J[:, :m + 1]
        scale = _scales(problem, x, T)
        rows = np.r_[scale[:m], scale[0], scale[rate]][:unknowns]
        step = _scaled_solve(J, -np.concatenate(equations), rows, scale[:unknowns])
        trial = (x + step[:m], T + step[m], v + step[m + 1] if free_speed else v)
        if not (np.all(np.isfinite(trial[0])) and trial[1] > 0 and trial[2] > 0):
            break  # the step leaves the physical range: report the last iterate
        x, T, v = trial
    return _cycle(problem, x, T, v, M, orbit, residual, iteration, False)


def _scaled_solve(J: np.ndarray, rhs: np.ndarray, rows: np.ndarray, columns: np.ndarray) -> np.ndarray:
    """``J d = rhs`` with equations and unknowns scaled to order one first: the history's forces
    (N) and the states (m) differ by 1e6, and an unscaled least-squares solve drops the small
    singular values that this alone creates."""
    return np.linalg.lstsq(rows[:, None] * J / columns[None, :], rows * rhs, rcond=None)[0] / columns


def _residual(problem: ShootingProblem, difference: np.ndarray, point: np.ndarray) -> float:
    """max |Phi - p| in the state's units: the history's forces scaled by (state size / force size)."""
    sizes = problem.magnitudes(point)
    ratio = sizes[0] / sizes[-1] if problem.delayed and sizes[-1] > 0 else 1.0
    state, history = difference[:problem.state_count], difference[problem.state_count:]
    return float(max(np.max(np.abs(state)), np.max(np.abs(history), initial=0.0) * ratio))


def cycle_from_integration(problem: ShootingProblem, speed_kmh: float, state: np.ndarray,
                           settle_s: float = 10.0) -> tuple[np.ndarray, float]:
    """A guess for Newton: integrate from ``state``, then again up to the last upward crossing of ``y_w1 = 0``.

    With a delay the run starts from a zero force history. The end of the second run is the guess
    (the shooting point), and the time between the last two crossings the period.

    Parameters
    ----------
    problem : ShootingProblem
        The case's flow.
    speed_kmh : float
        Vehicle speed [km/h], in [1, 1500] km/h (above the nonlinear critical speed).
    state : ndarray
        The initial state (SI, see :func:`bogie.linear.model.state_names`).
    settle_s : float
        The first run's duration [s].

    Returns
    -------
    tuple of (ndarray, float)
        The shooting point (the state, then the history's forces [N] when delayed) and the period [s].

    Raises
    ------
    ValueError
        A run that did not complete (diverged or left the flange clearance); no hunting cycle (fewer
        than three upward crossings, or an amplitude below 0.1 mm); and the checks of
        :func:`bogie.nonlinear.simulation.simulate_many`.

    Examples
    --------
    >>> from bogie import BogieParameters
    >>> from bogie.nonlinear.cases import figure_10_cases, select_cases
    >>> from bogie.nonlinear.simulation import initial_state
    >>> problem = ShootingProblem(select_cases(figure_10_cases(), ["passive-fault"])[0], BogieParameters())
    >>> guess, period = cycle_from_integration(problem, 400.0, initial_state("passive", 0.012))
    >>> guess.shape, round(period, 4)
    ((12,), 0.1864)
    """
    point = np.concatenate([state, np.zeros(2 * problem.history_count)])
    settings = SimulationSettings(decimation=1, window_s=min(2.0, settle_s / 2))
    run = problem.runs(point[None], speed_kmh, settle_s, 5e-4, settings)[0]
    if run.status != "completed":
        raise ValueError(f"case {problem.case.name} at {speed_kmh} km/h: the run {run.status.replace('_', ' ')} "
                         f"at {run.end_time_s:.2f} s; no cycle to start from")
    y = run.state("y_w1")
    up = np.flatnonzero((y[:-1] < 0) & (y[1:] >= 0))
    if up.size < 3 or run.amplitude_m < 1e-4:
        raise ValueError(f"case {problem.case.name} at {speed_kmh} km/h: no hunting cycle after {settle_s} s "
                         f"(amplitude {run.amplitude_m:.2e} m); start above the nonlinear critical speed")
    crossing = lambda i: run.times_s[i] - y[i] / (y[i + 1] - y[i]) * (run.times_s[i + 1] - run.times_s[i])  # noqa: E731
    end = crossing(up[-1])
    again = problem.runs(point[None], speed_kmh, end, end / round(end / 5e-4), settings)[0]
    return problem.point(again), float(end - crossing(up[-2]))


@dataclasses.dataclass(frozen=True)
class Branch(Result):
    """A branch of hunting cycles: points in continuation order, folds, and the Hopf end
    (``branch_<case>.json``: the summary, and every cycle with its state and multipliers)."""

    case: str
    title: str
    cycles: tuple[Cycle, ...]
    folds_kmh: tuple[float, ...]
    hopf_kmh: float | None          # extrapolated speed where the amplitude vanishes
    linear_critical_kmh: float | None
    status: str                     # why the continuation stopped
    paper_nonlinear_critical_kmh: float | None = None
    #: The unknowns at each fold: the shooting point, the period [s] and the speed [km/h].
    fold_points: tuple[np.ndarray, ...] = ()

    @property
    def speeds_kmh(self) -> np.ndarray:
        return np.array([c.speed_kmh for c in self.cycles])

    @property
    def amplitudes_m(self) -> np.ndarray:
        return np.array([c.amplitude_m for c in self.cycles])

    @property
    def stable(self) -> np.ndarray:
        return np.array([c.stable for c in self.cycles])

    @property
    def peak_forces_n(self) -> np.ndarray:
        """Each cycle's largest actuator force [N] (NaN where not recorded)."""
        return np.array([np.nan if c.peak_force_n is None else c.peak_force_n for c in self.cycles])

    @property
    def peak_strokes_m(self) -> np.ndarray:
        """Each cycle's largest oscillator stroke [m] (NaN where not recorded)."""
        return np.array([np.nan if c.peak_stroke_m is None else c.peak_stroke_m for c in self.cycles])

    @property
    def nonlinear_critical_kmh(self) -> float | None:
        """The lowest fold, or the Hopf point when no fold lies below it."""
        candidates = list(self.folds_kmh) + ([self.hopf_kmh] if self.hopf_kmh is not None else [])
        return min(candidates) if candidates else None

    def summary(self) -> dict[str, Any]:
        """Folds, Hopf point, critical speeds, status and the accuracy checks of the branch, JSON-ready."""
        return {"case": self.case, "title": self.title, "folds_kmh": list(self.folds_kmh), "hopf_kmh": self.hopf_kmh,
                "linear_critical_kmh": self.linear_critical_kmh, "nonlinear_critical_kmh": self.nonlinear_critical_kmh,
                "paper_nonlinear_critical_kmh": self.paper_nonlinear_critical_kmh, "status": self.status,
                "points": len(self.cycles),
                "max_trivial_multiplier_error": max((c.trivial_multiplier_error for c in self.cycles), default=None),
                "max_residual_m": max((c.residual_m for c in self.cycles), default=None),
                "max_peak_force_n": _largest(self.peak_forces_n), "max_peak_stroke_m": _largest(self.peak_strokes_m)}

    def to_dict(self) -> dict[str, Any]:
        """The summary, then every field (each cycle by :meth:`Cycle.to_dict`), JSON-ready."""
        return {"summary": self.summary(), **super().to_dict()}

    def file_name(self) -> str:
        return f"branch_{self.case}.json"

    def plot(self, ax=None):
        """Stable (solid) and unstable (dashed) cycles' amplitude against speed, folds marked; returns the figure."""
        figure, axes = new_axes(ax, size=(5.5, 4))
        ax = axes[0, 0]
        v, a, stable = self.speeds_kmh, self.amplitudes_m * 1e3, self.stable
        for mask, style, label in ((stable, "-", "stable cycles (continuation)"),
                                   (~stable, "--", "unstable cycles (continuation)")):
            ax.plot(np.where(mask, v, np.nan), np.where(mask, a, np.nan), style, color="black", lw=1.5, label=label)
        for fold in self.folds_kmh:
            ax.axvline(fold, color="tab:orange", lw=1, label=f"fold {fold:.1f} km/h")
        ax.set_xlabel("speed [km/h]")
        ax.set_ylabel("wheelset lateral amplitude [mm]")
        return figure


def _largest(values: np.ndarray) -> float | None:
    """The largest recorded value, None when there is none."""
    recorded = values[np.isfinite(values)]
    return float(recorded.max()) if recorded.size else None


def _scales(problem: ShootingProblem, point: np.ndarray, period: float) -> np.ndarray:
    """Scales of the unknowns ``p, T, v`` in the arclength norm: each block of ``p`` by its largest entry."""
    return np.append(1.0 / np.maximum(problem.magnitudes(point), 1e-6), [1.0 / period, 1.0 / SPEED_SCALE_KMH])


def continue_branch(
    case: NonlinearCase,
    base: BogieParameters | None = None,
    start_speed_kmh: float | str | None = None,
    start_amplitude_m: float = 0.012,
    speed_range_kmh: tuple[float, float] = (100.0, 900.0),
    step: float = 0.05,
    max_step: float = 0.2,
    max_points: int = 400,
    min_amplitude_m: float = 5e-5,
    steps_per_period: int = 400,
    linear_critical_kmh: float | None = None,
) -> Branch:
    """Follow the hunting branch of ``case`` from a stable cycle at ``start_speed_kmh``, through its folds.

    The start is found by direct integration from ``start_amplitude_m``; the branch is followed first
    towards lower speeds, through its folds, until the amplitude falls below ``min_amplitude_m`` (the
    Hopf point) or the speed leaves ``speed_range_kmh``. ``start_speed_kmh="hopf"``: start instead at
    the Hopf point of the linear analysis with a small cycle along the hunting mode
    (``min_amplitude_m`` x 4) and follow the branch away from it until it leaves the speed range.
    ``step``: initial arclength step (scaled).

    Parameters
    ----------
    case : NonlinearCase
        The case (a controlled one with its gains).
    base : BogieParameters, optional
        The bogie the case changes (default: the built-in one).
    start_speed_kmh : float or "hopf"
        A speed [km/h] with a stable hunting cycle, or ``"hopf"``; required.
    start_amplitude_m : float
        The initial amplitude of ``y_w1`` [m] of the integration to the start.
    speed_range_kmh : tuple of 2 float
        The continuation stops outside this range [km/h].
    step : float
        The initial arclength step (in scaled unknowns).
    max_step : float
        The largest arclength step (scaled).
    max_points : int
        The most cycles on the branch.
    min_amplitude_m : float
        The amplitude [m] below which the Hopf point is reached.
    steps_per_period : int
        RK4 steps per period, at least 50.
    linear_critical_kmh : float, optional
        The linear critical speed [km/h] recorded with the branch (found here with ``"hopf"``).

    Returns
    -------
    Branch
        The cycles in continuation order, the folds [km/h], the Hopf point [km/h] extrapolated to
        zero amplitude, and why the continuation stopped (``status``).

    Raises
    ------
    ValueError
        No ``start_speed_kmh``; ``steps_per_period`` below 50; a case without its gains; no hunting
        cycle to start from (see :func:`cycle_from_integration`); with ``"hopf"``, no linear critical
        speed; and the checks of :func:`bogie.nonlinear.simulation.simulate_many`.

    Examples
    --------
    >>> from bogie.nonlinear.cases import figure_10_cases, select_cases
    >>> case = select_cases(figure_10_cases(), ["passive-fault"])[0]
    >>> branch = continue_branch(case, start_speed_kmh=400.0, max_points=3)
    >>> branch.status, len(branch.cycles)
    ('max_points reached', 3)
    """
    from bogie.nonlinear.bifurcation import mode_states

    base = base if base is not None else BogieParameters()
    problem = ShootingProblem(case, base, steps_per_period)
    if start_speed_kmh is None:
        raise ValueError("start_speed_kmh is required: a speed with a stable hunting cycle, or 'hopf'")
    from_hopf = start_speed_kmh == "hopf"
    if from_hopf:
        first, linear_critical_kmh = _cycle_near_hopf(problem, 4 * min_amplitude_m)
    else:
        state0 = mode_states(problem.params, start_speed_kmh, problem.gains, [start_amplitude_m],
                             problem.configuration)[0]
        guess, period = cycle_from_integration(problem, start_speed_kmh, state0)
        first = periodic_orbit(problem, start_speed_kmh, guess, period)
    if not first.converged:
        return Branch(case.name, case.title, (first,), (), None, linear_critical_kmh,
                      f"no convergence at the start: residual {first.residual_m:.2e} m after {first.iterations} "
                      "iterations", case.paper_nonlinear_critical_kmh)
    n = problem.size  # the shooting point's unknowns; then the period z[n] and the speed z[n + 1]
    z = np.append(first.point, [first.period_s, first.speed_kmh])
    # Scaled as a cycle of 10 mm (the size of the flange-bound ones), whatever the start's size.
    scale = _scales(problem, first.point * max(1.0, 0.01 / first.amplitude_m), first.period_s)
    cycles, fold_points = [first], []
    ds = step
    status = "max_points reached"

    def tangent_at(J, previous):
        # Null vector of the scaled Jacobian: the branch's direction in scaled unknowns.
        t = np.linalg.svd(J / scale[None, :])[2][-1]
        if previous is None:  # from the Hopf point: growing amplitude (dy_w1/dt at the section); else slower
            return t if (t[problem.rate_index] > 0 if from_hopf else t[-1] < 0) else -t
        return t if t @ previous >= 0 else -t

    def correct(z_pred, t, J_chord, max_jacobians=4, max_updates=40):
        # Chord iterations: the updates start from the Jacobian J_chord (the last converged point's,
        # one step away), improved by Broyden's update along each step, and cost one run each; an
        # update that does not halve the residual takes a fresh Jacobian at the iterate (a Newton
        # step). The converged point's Jacobian (the tangent, the multipliers) is computed once, at the end.
        z_new, J, jacobians, previous = z_pred.copy(), J_chord, 0, np.inf
        predicted = delta = last_residual = None  # the predictor's residual size; the last step and its residual
        for update in range(max_updates + 1):
            if not (z_new[n] > 0 and MIN_SPEED_KMH <= z_new[n + 1] <= MAX_SPEED_KMH):
                return None  # a period gone non-physical or a speed beyond the model's: the step was too long
            residual = problem.difference(z_new[:n], z_new[n], z_new[n + 1])
            size = _residual(problem, residual, z_new[:n])
            if not np.isfinite(size):
                return None  # the run blew up: the step was too long
            if size <= 1e-10 and abs(z_new[0]) <= 1e-12:
                residual, J, M, orbit = problem.jacobian(z_new[:n], z_new[n], z_new[n + 1])
                return z_new, J, M, orbit, update + 1, _residual(problem, residual, z_new[:n]), jacobians
            predicted = size if predicted is None else predicted
            if update == max_updates or size > 10 * predicted:
                return None  # no convergence, or divergence: the step was too long
            if size > 0.5 * previous:  # the chord contracts too slowly here: Newton from this iterate
                if jacobians == max_jacobians:
                    return None
                residual, J = problem.jacobian(z_new[:n], z_new[n], z_new[n + 1])[:2]
                jacobians += 1
            elif delta is not None:  # Broyden's rank-one update along the last step (in scaled unknowns)
                weights = delta * scale**2
                J = J.copy()
                J[:n] += np.outer(residual - last_residual - J[:n] @ delta, weights / (weights @ delta))
            previous, last_residual = size, residual
            arclength = (scale * (z_new - z_pred)) @ t
            system = np.vstack([J, (t * scale)[None, :]])
            delta = _scaled_solve(system, -np.concatenate([residual, [z_new[0], arclength]]),
                                  np.r_[scale[:n], scale[0], 1.0], scale)
            z_new = z_new + delta
            if not np.all(np.isfinite(z_new)):
                return None

    J = problem.jacobian(z[:n], z[n], z[n + 1])[1]
    tangent = tangent_at(J, None)
    while len(cycles) < max_points:
        z_pred = z + ds * tangent / scale
        result = correct(z_pred, tangent, J)
        if result is None:
            ds /= 2
            if ds < 1e-4:
                status = f"the corrector failed at {z[n + 1]:.1f} km/h with the smallest step"
                break
            continue
        z_new, J_new, M, orbit, iterations, residual, jacobians = result
        new_tangent = tangent_at(J_new, tangent)
        if new_tangent @ tangent < 0.95 and ds > 1e-3:  # turned by more than 18 degrees: a shorter step
            ds /= 2
            continue
        if np.sign(new_tangent[-1]) != np.sign(tangent[-1]):
            fold_points.append(_locate_fold(z, tangent, ds, new_tangent[-1], scale,
                                            functools.partial(correct, J_chord=J), tangent_at))
        cycle = _cycle(problem, z_new[:n], z_new[n], z_new[n + 1], M, orbit, residual, iterations, True)
        shrink = cycles[-1].amplitude_m - cycle.amplitude_m
        cycles.append(cycle)
        z, tangent, J = z_new, new_tangent, J_new
        ds = min(ds * 1.5, max_step) if iterations <= EASY_UPDATES and jacobians == 0 else ds
        if shrink > 0:  # approaching the Hopf point: at most halve the amplitude per step
            ds = min(ds, 0.5 * cycle.amplitude_m * ds / shrink)
        if cycle.amplitude_m < min_amplitude_m and not from_hopf:
            status = "amplitude vanished (Hopf point)"
            break
        if not speed_range_kmh[0] <= z[n + 1] <= speed_range_kmh[1]:
            status = "left the speed range"
            break
    hopf = _hopf_speed(cycles[:3][::-1]) if from_hopf else (
        _hopf_speed(cycles) if status.startswith("amplitude vanished") else None)
    return Branch(case.name, case.title, tuple(cycles), tuple(float(f[n + 1]) for f in fold_points), hopf,
                  linear_critical_kmh, status, case.paper_nonlinear_critical_kmh, tuple(fold_points))


def _locate_fold(z, tangent, ds, end_rate, scale, correct, tangent_at, tolerance_kmh: float = 1e-3) -> np.ndarray:
    """The point ``(p, T, v)`` of extreme speed between z and the next point: the zero of the
    tangent's speed component over the arclength step, by regula falsi with the Illinois rule
    (``end_rate``: that component at the next point; a bisection took about 10 corrections per fold,
    this 3 to 5, each a Jacobian for its tangent)."""
    low, high, f_low, f_high = 0.0, ds, tangent[-1], end_rate
    best, middle, kept = z, None, 0  # kept: which end stayed the last time (-1 low, +1 high)
    for _ in range(40):
        previous, middle = middle, (low * f_high - high * f_low) / (f_high - f_low)
        result = correct(z + middle * tangent / scale, tangent)
        if result is None:
            break
        best = result[0]
        rate = tangent_at(result[1], tangent)[-1]
        if np.sign(rate) == np.sign(f_low):
            low, f_low = middle, rate
            f_high = f_high / 2 if kept == 1 else f_high  # the high end kept twice: halve its value
            kept = 1
        else:
            high, f_high = middle, rate
            f_low = f_low / 2 if kept == -1 else f_low
            kept = -1
        if rate == 0 or (previous is not None and abs(middle - previous) * SPEED_SCALE_KMH < tolerance_kmh):
            break
    return np.array(best, dtype=float)


def fold_speed_derivatives(case: NonlinearCase, base: BogieParameters, fold_point: np.ndarray,
                           parameters: Sequence[str], steps_per_period: int = 400,
                           relative_step: float = 1e-4) -> np.ndarray:
    """The derivatives of a fold's speed by parameters of ``base``, by the implicit function theorem.

    At a fold the shooting equations ``G(p, T; v, theta) = 0`` (the flow's periodicity and the
    phase condition) have a singular Jacobian in ``(p, T)``; with its left null vector ``w``, a
    change of a parameter ``theta`` moves the fold's speed by ``dv/dtheta = -(w . dG/dtheta) /
    (w . dG/dv)``. ``dG/dtheta`` comes from central differences of one period's flow at ``theta
    (1 +- relative_step)`` (at ``theta = 0``: +-``relative_step`` of the parameter's range).

    Parameters
    ----------
    case : NonlinearCase
        The case whose branch folds (with its gains).
    base : BogieParameters
        The bogie the case changes.
    fold_point : ndarray
        The unknowns at the fold (:attr:`Branch.fold_points`): shooting point, period [s], speed [km/h].
    parameters : sequence of str
        Names of parameters of ``base`` (finite, from the spec table).
    steps_per_period : int
        RK4 steps per period (the branch's).
    relative_step : float
        The differences' step, relative to each parameter's value.

    Returns
    -------
    ndarray
        ``dv_fold / dtheta`` [km/h per SI unit of each parameter].

    Raises
    ------
    ValueError
        A point of another size than the case's unknowns; an unknown or infinite parameter.
    """
    from bogie.linear.parameters import PARAMETER_SPECS

    problem = ShootingProblem(case, base, steps_per_period)
    n = problem.size
    point = np.asarray(fold_point, dtype=float)
    if point.size != n + 2:
        raise ValueError(f"fold_point has {point.size} entries; case {case.name} has {n + 2} (point, period, speed)")
    x, period, speed = point[:n], point[n], point[n + 1]
    _, J, _, _ = problem.jacobian(x, period, speed)
    scale = _scales(problem, x, period)
    rows = np.r_[scale[:n], scale[0]]
    # The left null vector of the Jacobian in (p, T), scaled as the corrector scales it.
    w = rows * np.linalg.svd(rows[:, None] * J[:, :n + 1] / scale[None, :n + 1])[0][:, -1]
    # dPhi/dv again, on a step 100 times finer than the corrector's: the saturation law is only C1,
    # so the central difference errs in the first order of its step (7e-4 of dv_fold/dtheta at
    # 1e-4 v, 2e-4 at 1e-6 v against differences of continued folds).
    dv = 1e-6 * speed
    faster, slower = problem.runs(np.vstack([x, x]), [speed + dv, speed - dv], period, period / steps_per_period)
    by_speed = w @ np.append((problem.point(faster) - problem.point(slower)) / (2 * dv), 0.0)
    specs = {spec["name"]: spec for spec in PARAMETER_SPECS}
    steps, bogies = [], []
    for name in parameters:
        if name not in specs or not np.isfinite(value := getattr(base, name)):
            raise ValueError(f"{name}: a fold's derivative needs a finite parameter of the spec table")
        steps.append(relative_step * (abs(value) if value != 0 else specs[name]["upper"] - specs[name]["lower"]))
        bogies += [case.params(base.replace(**{name: value + sign * steps[-1]})) for sign in (1.0, -1.0)]
    if not bogies:
        return np.zeros(0)
    # Every +-step of every parameter in one batch of one-period runs from the fold's point.
    ends = [problem.point(run) for run in problem.runs(np.repeat(x[None], len(bogies), axis=0), speed, period,
                                                       period / steps_per_period, params=bogies)]
    derivatives = np.zeros(len(parameters))
    for k, h in enumerate(steps):
        by_parameter = np.append((ends[2 * k] - ends[2 * k + 1]) / (2 * h), 0.0)
        derivatives[k] = -(w @ by_parameter) / by_speed
    return derivatives


def _cycle_near_hopf(problem: ShootingProblem, amplitude_m: float) -> tuple[Cycle, float]:
    """A small cycle next to the Hopf point, and the linear critical speed (by the CTA when
    delayed): the linear hunting motion ``x(t) = A Re(-i v e^(i omega t))`` at that speed is on the
    section at ``t = 0`` (``y_w1 = 0``, rising) and, before 0, gives the control history
    ``u(theta) = -K_c D T_1 x(theta)``; it is the guess for Newton with the amplitude
    fixed through the section's ``dy_w1/dt = A omega``."""
    from bogie.delay.cta import delayed_hunting_mode
    from bogie.linear.stability import critical_speed, hunting_mode_shape, modal_analysis

    params, gains, configuration = problem.params, problem.gains, problem.configuration
    linear = critical_speed(params, gains, configuration, delay_s=problem.delay_s or None)
    if linear.speed_kmh is None:
        raise ValueError(f"case {problem.case.name}: no linear critical speed ({linear}), so no Hopf point")
    speed = linear.speed_kmh
    if problem.delayed:
        lam, shape = delayed_hunting_mode(params, speed, gains, problem.delay_s)
        omega = lam.imag
    else:
        omega = modal_analysis(params, speed, gains, configuration).hunting.eigenvalue.imag
        shape = hunting_mode_shape(params, speed, gains, configuration)
    guess = amplitude_m * (-1j * shape).real
    if problem.delayed:
        force = LinearModel(params, speed).control_force_matrix(gains)
        theta = history_nodes(problem.delay_s, problem.history_count)
        past = amplitude_m * (-1j * shape[None, :] * np.exp(1j * omega * theta)[:, None]).real
        guess = np.concatenate([guess, (past @ force.T).ravel()])
    cycle = periodic_orbit(problem, speed, guess, 2 * np.pi / omega, section_rate_m_per_s=amplitude_m * omega)
    return cycle, speed


def _hopf_speed(cycles: Sequence[Cycle]) -> float | None:
    """The speed at zero amplitude, by the parabola in A through the last three points. In A, not
    A^2: the saturation law's -beta/3 term depends on |F|, so the force's first nonlinear term is
    quadratic, F |F|, and near the Hopf point the speed changes linearly with the amplitude."""
    tail = cycles[-3:]
    if len(tail) < 3:
        return None
    a = np.array([c.amplitude_m for c in tail])
    v = np.array([c.speed_kmh for c in tail])
    return float(np.polyfit(a, v, 2)[2])
