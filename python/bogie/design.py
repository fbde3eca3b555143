"""Oscillator design studies (paper section 3.2, Figs. 2 and 4): the minimum achievable zeta_max
over oscillator frequency, damping ratio and mass.

The quantity of Figs. 2 and 4 is the extreme of the Pareto front of Eq. 12: the least zeta_max any
gains in the box can reach. Two methods give it:

- ``"de"`` (default, the fast path): differential evolution on zeta_max alone over the gain box
  (scipy, one batch call per generation). Validated against NSGA-II in the tests: it reaches the
  NSGA-II front's minimum to 5e-4, or a lower one.
- ``"nsga2"``: the paper's NSGA-II (population and generations settable), the front's minimum.
"""

from __future__ import annotations

import dataclasses
import functools
from pathlib import Path
from typing import Any, Mapping, Sequence

import numpy as np

from bogie._inputs import integer
from bogie._json import JsonRecord
from bogie.delay import delayed_index
from bogie.optimize import (DEFAULT_GAIN_BOUND, MAX_SEED, PAPER_ZETA_LIMIT, delays_tuple, gain_bounds, max_effort,
                            optimize_gains, stability_index)
from bogie.parameters import BogieParameters, check_conditions, field_names
from bogie.sweep import Grid, Progress, run_sweep

METHODS = ("de", "nsga2")
#: Fig. 2's grid: f_o 0-10 Hz and xi_o 0-1, 21 values each.
PAPER_FREQUENCIES_HZ = np.linspace(0.0, 10.0, 21)
PAPER_DAMPING_RATIOS = np.linspace(0.0, 1.0, 21)
PAPER_MASSES_KG = (10.0, 850.0)
#: Fig. 4: oscillator masses and suspension settings (f_o [Hz], xi_o).
MASS_EFFECT_MASSES_KG = (10.0, 50.0, 100.0, 200.0, 300.0, 450.0, 600.0, 850.0)
MASS_EFFECT_FREQUENCIES_HZ = (3.0, 5.0, 7.0, 9.0)
MASS_EFFECT_DAMPING_RATIOS = (0.5,)


def minimum_zeta_max(
    params: BogieParameters,
    speed_kmh: float = 350.0,
    bounds: tuple[float, float] = (-DEFAULT_GAIN_BOUND, DEFAULT_GAIN_BOUND),
    method: str = "de",
    seed: int = 1,
    population: int = 60,
    generations: int = 300,
    threads: int = 0,
    delays_s: float | Sequence[float] | None = None,
    warm_start: Sequence[float] | None = None,
) -> dict[str, Any]:
    """The least zeta_max reachable with gains in ``bounds`` at one condition.

    ``population`` and ``generations`` are the optimiser's budget (DE: population is rounded to a
    multiple of the 4 gains). ``delays_s`` as in :func:`bogie.optimize.optimize_gains`.
    ``warm_start`` (DE only): gains of a neighbouring condition; the initial population is then
    spread around them (see :func:`warm_population`) instead of over the whole box.
    Returns ``{"zeta_max", "gains", "method", "evaluations"}``.
    """
    if method not in METHODS:
        raise ValueError(f"method must be one of {METHODS}, got {method!r}")
    low, high = gain_bounds(bounds)
    delays = delays_tuple(delays_s)
    if method == "nsga2":
        front = optimize_gains(params, speed_kmh, (low, high), population, generations, seed, threads=threads,
                               delays_s=delays or None)
        best = int(np.argmin(front.zeta_max))
        return {"zeta_max": float(front.zeta_max[best]), "gains": front.gains[best].tolist(), "method": method,
                "evaluations": int(front.settings["evaluations"])}
    x, fun, evaluations = _differential_evolution(
        lambda gains: stability_index(params, speed_kmh, gains, delays, threads), low, high, population,
        generations, seed, warm_start)
    return {"zeta_max": fun, "gains": x.tolist(), "method": method, "evaluations": evaluations}


def _differential_evolution(objective, low: np.ndarray, high: np.ndarray, population: int, generations: int,
                            seed: int, warm_start: Sequence[float] | None) -> tuple[np.ndarray, float, int]:
    """scipy's DE over the gain box, vectorised: ``objective`` takes gains ``(n, 4)`` and returns
    ``(n,)``. Starts from ``warm_population`` around ``warm_start`` when given. Returns the best
    gains, their value and the number of evaluations."""
    from scipy.optimize import differential_evolution

    seed, count = integer(seed, "seed", 0, MAX_SEED), 0

    def batch(X: np.ndarray) -> np.ndarray:  # DE passes (4, n) when vectorised
        nonlocal count
        count += X.shape[1]
        return objective(X.T)

    init = "latinhypercube" if warm_start is None else warm_population(warm_start, low, high, population, seed)
    result = differential_evolution(
        batch, list(zip(low, high)), popsize=max(1, population // 4), maxiter=generations, tol=1e-10,
        seed=seed, vectorized=True, updating="deferred", polish=False, init=init,
    )
    return np.asarray(result.x, dtype=float), float(result.fun), count


def warm_population(center: Sequence[float], low: np.ndarray, high: np.ndarray, population: int,
                    seed: int, spread: float = 0.1) -> np.ndarray:
    """An initial DE population: half around ``center`` (the centre itself, then Gaussian steps of
    ``spread`` times the box width, clipped to the box), half uniform over the box, so that a
    minimum that moved away from the neighbour's is still found (at least 5 members, as DE needs)."""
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
    warm_start: Mapping[str, Any] | None = None,
) -> dict[str, Any]:
    """The Eq. 13 design without a whole Pareto front (the fast path of the studies).

    Two differential-evolution solves over the gain box: the least reachable zeta_max gives
    ``zeta_set = max(min zeta_max, zeta_limit)``; then the least effort with ``zeta_max <= zeta_set``
    (a penalty of 1000 per unit of zeta above it, on effort normalised by the box's largest; a
    design may exceed zeta_set by at most 1e-6). Validated
    against the Eq. 13 choice from the NSGA-II front in the tests. ``warm_start``: the result at a
    neighbouring condition; both solves then start around its designs (a smaller budget suffices).
    Returns ``{"gains", "zeta_max", "effort", "zeta_set", "zeta_min", "gains_min", "evaluations"}``.
    """
    low, high = gain_bounds(bounds)
    delays = delays_tuple(delays_s)
    best = minimum_zeta_max(params, speed_kmh, (low, high), "de", seed, population, generations, threads, delays or None,
                            warm_start=warm_start["gains_min"] if warm_start else None)
    zeta_set = max(best["zeta_max"], float(zeta_limit))
    gains, zeta, evaluations = np.asarray(best["gains"]), best["zeta_max"], best["evaluations"]
    if zeta_set > best["zeta_max"]:
        scale = max_effort(low, high)

        def penalised_effort(G: np.ndarray) -> np.ndarray:
            excess = np.maximum(0.0, stability_index(params, speed_kmh, G, delays, threads) - zeta_set)
            return np.sum(G**2, axis=1) / scale + 1e3 * excess

        candidate, _, count = _differential_evolution(penalised_effort, low, high, population, generations, seed,
                                                      warm_start["gains"] if warm_start else None)
        candidate_zeta = float(stability_index(params, speed_kmh, candidate[np.newaxis], delays, threads)[0])
        if candidate_zeta <= zeta_set + 1e-6:  # else keep the minimum-zeta design, which meets zeta_set
            gains, zeta = candidate, candidate_zeta
        evaluations += count
    if delays:  # the search ran unchecked; the design it reports is checked for the CTA's convergence (warns)
        delayed_index(params, speed_kmh, gains, np.asarray(delays), threads=threads)
    return {"gains": gains.tolist(), "zeta_max": zeta, "effort": float(np.sum(gains**2)), "zeta_set": zeta_set,
            "zeta_min": best["zeta_max"], "gains_min": best["gains"], "evaluations": int(evaluations)}


def _design_point(point: Mapping[str, Any], settings: Mapping[str, Any]) -> dict[str, Any]:
    """Sweep task: the minimum zeta_max at one grid point (module level, so it pickles)."""
    values = dict(point)
    speed = values.pop("speed_kmh", settings["speed_kmh"])
    params = BogieParameters.from_dict(values, base=BogieParameters.from_dict(settings["params"]))
    return minimum_zeta_max(params, speed, tuple(settings["bounds"]), settings["method"], settings["seed"],
                            settings["population"], settings["generations"], threads=1)


def design_sweep(
    grid: Grid,
    store: str | Path,
    params: BogieParameters | None = None,
    speed_kmh: float = 350.0,
    method: str = "de",
    bounds: tuple[float, float] = (-DEFAULT_GAIN_BOUND, DEFAULT_GAIN_BOUND),
    seed: int = 1,
    population: int = 60,
    generations: int = 300,
    executor=None,
    progress: Progress | None = None,
):
    """The minimum zeta_max at every point of ``grid`` (axes: parameter names or ``speed_kmh``),
    on the sweep engine: parallel, saved to ``store`` as it goes, resumable."""
    grid.validate_names(field_names() + ("speed_kmh",))
    if method not in METHODS:
        raise ValueError(f"method must be one of {METHODS}, got {method!r}")
    params = params if params is not None else BogieParameters().with_yaw_damper_fault()
    settings = {"params": params.to_dict(), "speed_kmh": float(speed_kmh), "method": method,
                "bounds": list(map(float, bounds)), "seed": int(seed), "population": int(population),
                "generations": int(generations)}
    gain_bounds(bounds)
    check_conditions(params, grid.points())
    task = functools.partial(_design_point, settings=settings)
    header = {"task": "bogie.design.minimum_zeta_max", **settings}
    return run_sweep(task, grid, store, header=header, executor=executor, progress=progress)


@dataclasses.dataclass(frozen=True)
class OscillatorStudy(JsonRecord):
    """Minimum zeta_max on a grid of oscillator mass, frequency and damping ratio."""

    masses_kg: np.ndarray  #: (m,)
    frequencies_hz: np.ndarray  #: (f,)
    damping_ratios: np.ndarray  #: (d,)
    zeta_max: np.ndarray  #: (m, f, d)
    method: str

    @classmethod
    def run(cls, store: str | Path, masses_kg: Sequence[float], frequencies_hz: Sequence[float],
            damping_ratios: Sequence[float], **options: Any):
        """The study on the sweep engine (options as :func:`design_sweep`)."""
        grid = Grid({"oscillator_mass": masses_kg, "oscillator_frequency": frequencies_hz,
                     "oscillator_damping_ratio": damping_ratios})
        result = design_sweep(grid, store, **options)
        return cls(np.asarray(masses_kg, float), np.asarray(frequencies_hz, float),
                   np.asarray(damping_ratios, float), result.array("zeta_max"), options.get("method", "de"))


class DesignMap(OscillatorStudy):
    """Fig. 2: minimum zeta_max over oscillator frequency and damping ratio, per oscillator mass."""

    def plot(self, axes=None):
        """One contour plot per mass (x: f_o, y: xi_o); returns the axes."""
        import matplotlib.pyplot as plt

        if axes is None:
            _, axes = plt.subplots(1, len(self.masses_kg), figsize=(5.5 * len(self.masses_kg), 4.5), squeeze=False)
            axes = axes[0]
        levels = np.linspace(np.nanmin(self.zeta_max), np.nanmax(self.zeta_max), 15)
        for ax, mass, zeta in zip(axes, self.masses_kg, self.zeta_max):
            contour = ax.contourf(self.frequencies_hz, self.damping_ratios, zeta.T, levels=levels, cmap="viridis_r")
            ax.contour(self.frequencies_hz, self.damping_ratios, zeta.T, levels=levels, colors="k", linewidths=0.3)
            ax.set_xlabel("oscillator frequency f_o [Hz]")
            ax.set_ylabel("oscillator damping ratio xi_o [-]")
            ax.set_title(f"minimum zeta_max, m_o = {mass:g} kg ({self.method})")
            ax.figure.colorbar(contour, ax=ax, label="minimum zeta_max [-]")
        return axes


class MassEffect(OscillatorStudy):
    """Fig. 4: minimum zeta_max against oscillator mass for several suspension settings."""

    def plot(self, ax=None):
        """Fig. 4: minimum zeta_max against the oscillator mass, a line per (f_o, xi_o); returns the axes."""
        import matplotlib.pyplot as plt

        ax = ax if ax is not None else plt.subplots(figsize=(6.5, 4.5))[1]
        for i, f in enumerate(self.frequencies_hz):
            for j, xi in enumerate(self.damping_ratios):
                ax.plot(self.masses_kg, self.zeta_max[:, i, j], "o-", label=f"f_o = {f:g} Hz, xi_o = {xi:g}")
        ax.set_xlabel("oscillator mass m_o [kg]")
        ax.set_ylabel("minimum zeta_max [-]")
        ax.set_title(f"effect of oscillator mass ({self.method})")
        ax.legend(fontsize=8)
        return ax


def design_map(store: str | Path, masses_kg: Sequence[float] = PAPER_MASSES_KG,
               frequencies_hz: Sequence[float] = PAPER_FREQUENCIES_HZ,
               damping_ratios: Sequence[float] = PAPER_DAMPING_RATIOS, **options: Any) -> DesignMap:
    """Fig. 2 on the sweep engine (options as :func:`design_sweep`)."""
    return DesignMap.run(store, masses_kg, frequencies_hz, damping_ratios, **options)


def mass_effect(store: str | Path, masses_kg: Sequence[float] = MASS_EFFECT_MASSES_KG,
                frequencies_hz: Sequence[float] = MASS_EFFECT_FREQUENCIES_HZ,
                damping_ratios: Sequence[float] = MASS_EFFECT_DAMPING_RATIOS, **options: Any) -> MassEffect:
    """Fig. 4 on the sweep engine (options as :func:`design_sweep`)."""
    return MassEffect.run(store, masses_kg, frequencies_hz, damping_ratios, **options)
