"""The oscillator design maps (paper section 3.2, Figs. 2 and 4): the least zeta_max reachable by
any gains (:func:`bogie.design.eq13.minimum_zeta_max`) at every point of a grid of oscillator
frequency, damping ratio and mass, on the sweep engine (parallel, saved as it goes, resumable)."""

from __future__ import annotations

import dataclasses
import functools
from pathlib import Path
from typing import Any, Mapping, Sequence

import numpy as np

from bogie._internal.inputs import check_speed_kmh
from bogie._internal.result import Result, new_axes
from bogie.design.eq13 import METHODS, minimum_zeta_max
from bogie.design.optimize import DEFAULT_GAIN_BOUND, check_symmetric, gain_bounds
from bogie.linear.parameters import BogieParameters, check_conditions, field_names
from bogie.sweep import Grid, Progress, run_sweep

#: Fig. 2's grid: f_o 0-10 Hz and xi_o 0-1, 21 values each.
PAPER_FREQUENCIES_HZ = np.linspace(0.0, 10.0, 21)
PAPER_DAMPING_RATIOS = np.linspace(0.0, 1.0, 21)
PAPER_MASSES_KG = (10.0, 850.0)
#: Fig. 4: oscillator masses and suspension settings (f_o [Hz], xi_o).
MASS_EFFECT_MASSES_KG = (10.0, 50.0, 100.0, 200.0, 300.0, 450.0, 600.0, 850.0)
MASS_EFFECT_FREQUENCIES_HZ = (3.0, 5.0, 7.0, 9.0)
MASS_EFFECT_DAMPING_RATIOS = (0.5,)



def _design_point(point: Mapping[str, Any], settings: Mapping[str, Any]) -> dict[str, Any]:
    """Sweep task: the minimum zeta_max at one grid point (module level, so it pickles)."""
    values = dict(point)
    speed = values.pop("speed_kmh", settings["speed_kmh"])
    params = BogieParameters.from_dict(values, base=BogieParameters.from_dict(settings["params"]))
    return minimum_zeta_max(params, speed, tuple(settings["bounds"]), settings["method"], settings["seed"],
                            settings["population"], settings["generations"], threads=1,
                            symmetric=settings.get("symmetric", False)).to_dict()


def design_sweep(
    grid: Grid,
    store: str | Path,
    params: BogieParameters | None = None,
    speed_kmh: float = 350.0,
    method: str = "gradient",
    bounds: tuple[float, float] = (-DEFAULT_GAIN_BOUND, DEFAULT_GAIN_BOUND),
    seed: int = 1,
    population: int = 60,
    generations: int = 300,
    executor=None,
    progress: Progress | None = None,
    symmetric: bool = False,
):
    """The minimum zeta_max at every point of ``grid``, on the sweep engine (parallel, saved as it goes, resumable).

    The axes are parameter names or ``speed_kmh``; each finished point is saved to ``store``. Each
    point is one :func:`bogie.design.eq13.minimum_zeta_max` with one thread.

    Parameters
    ----------
    grid : Grid
        The points: axes named after :class:`BogieParameters` fields (SI units) or ``speed_kmh`` [km/h].
    store : str or Path
        The sweep's JSON-lines store.
    params : BogieParameters, optional
        The bogie the points change (default: the built-in one with the yaw-damper fault).
    speed_kmh : float
        The speed [km/h] where the grid has no ``speed_kmh`` axis.
    method : {"gradient", "de", "nsga2"}
        The optimiser of each point (see :func:`bogie.design.minimum_zeta_max`).
    bounds : tuple of 2 float or of 2 sequences of 4 float
        The gain box: k1, k3 [N/m], k2, k4 [N s/m].
    seed : int
        The optimiser's seed, in [0, 2**32 - 1].
    population : int
        The optimiser's population.
    generations : int
        The optimiser's generations.
    executor : concurrent.futures.Executor, optional
        Runs the points (default: a process pool on all cores).
    progress : callable, optional
        Called as ``progress(points done, points in the grid)``.
    symmetric : bool
        Both actuators alike (``k1 = k3``, ``k2 = k4``; :func:`bogie.design.eq13.minimum_zeta_max`).

    Returns
    -------
    SweepResult
        Every point's :class:`MinimumZeta` as a dict, in grid order (``result.array("zeta_max")``).

    Raises
    ------
    ValueError
        An axis that is not a parameter or ``speed_kmh``; an unknown method; gain bounds that are not
        finite or not lower < upper; a grid point with a parameter out of its range, or with a
        ``speed_kmh`` (or a ``speed_kmh`` argument) outside [1, 1500] km/h; a store of another sweep, or damaged;
        :class:`bogie._internal.lock.FolderInUseError` (a ``ValueError``) for a store in use.
    bogie.sweep.SweepInterrupted
        Ctrl-C or a worker that died: the finished points are in the store.

    Examples
    --------
    >>> import tempfile
    >>> from concurrent.futures import ThreadPoolExecutor
    >>> from bogie.sweep import Grid
    >>> with tempfile.TemporaryDirectory() as folder, ThreadPoolExecutor(1) as pool:
    ...     result = design_sweep(Grid({"oscillator_mass": [10.0, 100.0]}), f"{folder}/store.jsonl",
    ...                           population=8, generations=2, executor=pool)
    >>> result.array("zeta_max").shape, result.computed
    ((2,), 2)
    """
    grid.validate_names(field_names() + ("speed_kmh",))
    if method not in METHODS:
        raise ValueError(f"method must be one of {METHODS}, got {method!r}")
    params = params if params is not None else BogieParameters().with_yaw_damper_fault()
    speed_kmh = check_speed_kmh(speed_kmh)  # the grid's points are checked below; this one too
    settings = {"params": params.to_dict(), "speed_kmh": speed_kmh, "method": method,
                "bounds": list(map(float, bounds)), "seed": int(seed), "population": int(population),
                "generations": int(generations)}
    low, high = gain_bounds(bounds)
    if check_symmetric(symmetric, low, high):
        settings["symmetric"] = True  # only then: stores made before the option resume unchanged
    check_conditions(params, grid.points())
    task = functools.partial(_design_point, settings=settings)
    header = {"task": "bogie.design.minimum_zeta_max", **settings}
    return run_sweep(task, grid, store, header=header, executor=executor, progress=progress)


@dataclasses.dataclass(frozen=True)
class OscillatorStudy(Result):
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
                   np.asarray(damping_ratios, float), result.array("zeta_max"), options.get("method", "gradient"))


class DesignMap(OscillatorStudy):
    """Fig. 2: minimum zeta_max over oscillator frequency and damping ratio, per oscillator mass."""

    FILE = "fig2_design_map.json"
    FIGURE = "fig2_design_map.png"
    FIGURE_DPI = 120

    def plot(self, ax=None):
        """One contour plot per mass (x: f_o, y: xi_o); returns the figure."""
        figure, axes = new_axes(ax, 1, len(self.masses_kg), size=(5.5, 4.5))
        levels = np.linspace(np.nanmin(self.zeta_max), np.nanmax(self.zeta_max), 15)
        for ax, mass, zeta in zip(axes[0], self.masses_kg, self.zeta_max):
            contour = ax.contourf(self.frequencies_hz, self.damping_ratios, zeta.T, levels=levels, cmap="viridis_r")
            ax.contour(self.frequencies_hz, self.damping_ratios, zeta.T, levels=levels, colors="k", linewidths=0.3)
            ax.set_xlabel("oscillator frequency f_o [Hz]")
            ax.set_ylabel("oscillator damping ratio xi_o [-]")
            ax.set_title(f"minimum zeta_max, m_o = {mass:g} kg ({self.method})")
            figure.colorbar(contour, ax=ax, label="minimum zeta_max [-]")
        figure.tight_layout()
        return figure


class MassEffect(OscillatorStudy):
    """Fig. 4: minimum zeta_max against oscillator mass for several suspension settings."""

    FILE = "fig4_mass_effect.json"
    FIGURE = "fig4_mass_effect.png"
    FIGURE_DPI = 120

    def plot(self, ax=None):
        """Fig. 4: minimum zeta_max against the oscillator mass, a line per (f_o, xi_o); returns the figure."""
        figure, axes = new_axes(ax, size=(6.5, 4.5))
        ax = axes[0, 0]
        for i, f in enumerate(self.frequencies_hz):
            for j, xi in enumerate(self.damping_ratios):
                ax.plot(self.masses_kg, self.zeta_max[:, i, j], "o-", label=f"f_o = {f:g} Hz, xi_o = {xi:g}")
        ax.set_xlabel("oscillator mass m_o [kg]")
        ax.set_ylabel("minimum zeta_max [-]")
        ax.set_title(f"effect of oscillator mass ({self.method})")
        ax.legend(fontsize=8)
        figure.tight_layout()
        return figure


def design_map(store: str | Path, masses_kg: Sequence[float] = PAPER_MASSES_KG,
               frequencies_hz: Sequence[float] = PAPER_FREQUENCIES_HZ,
               damping_ratios: Sequence[float] = PAPER_DAMPING_RATIOS, **options: Any) -> DesignMap:
    """Fig. 2 on the sweep engine (options as :func:`design_sweep`).

    Parameters
    ----------
    store : str or Path
        The sweep's JSON-lines store.
    masses_kg : sequence of float
        Oscillator masses [kg] (the paper's 10 and 850 kg).
    frequencies_hz : sequence of float
        Oscillator frequencies f_o [Hz] (the paper's 0-10 Hz).
    damping_ratios : sequence of float
        Oscillator damping ratios xi_o [-] (the paper's 0-1).
    **options
        The other arguments of :func:`design_sweep` (params, speed [km/h], method, bounds, seed,
        population, generations, executor, progress).

    Returns
    -------
    DesignMap
        The minimum zeta_max [-] of shape (masses, frequencies, damping ratios).

    Raises
    ------
    ValueError
        An axis without values, and as :func:`design_sweep`.

    Examples
    --------
    >>> import tempfile
    >>> from concurrent.futures import ThreadPoolExecutor
    >>> with tempfile.TemporaryDirectory() as folder, ThreadPoolExecutor(1) as pool:
    ...     fig2 = design_map(f"{folder}/fig2.jsonl", masses_kg=(10.0,), frequencies_hz=(3.0, 5.0),
    ...                       damping_ratios=(0.5,), population=8, generations=2, executor=pool)
    >>> fig2.zeta_max.shape
    (1, 2, 1)
    """
    return DesignMap.run(store, masses_kg, frequencies_hz, damping_ratios, **options)


def mass_effect(store: str | Path, masses_kg: Sequence[float] = MASS_EFFECT_MASSES_KG,
                frequencies_hz: Sequence[float] = MASS_EFFECT_FREQUENCIES_HZ,
                damping_ratios: Sequence[float] = MASS_EFFECT_DAMPING_RATIOS, **options: Any) -> MassEffect:
    """Fig. 4 on the sweep engine (options as :func:`design_sweep`).

    Parameters
    ----------
    store : str or Path
        The sweep's JSON-lines store.
    masses_kg : sequence of float
        Oscillator masses [kg] (default: 10 to 850 kg).
    frequencies_hz : sequence of float
        Oscillator frequencies f_o [Hz] (default: 3, 5, 7, 9 Hz).
    damping_ratios : sequence of float
        Oscillator damping ratios xi_o [-] (default: 0.5).
    **options
        The other arguments of :func:`design_sweep` (params, speed [km/h], method, bounds, seed,
        population, generations, executor, progress).

    Returns
    -------
    MassEffect
        The minimum zeta_max [-] of shape (masses, frequencies, damping ratios).

    Raises
    ------
    ValueError
        An axis without values, and as :func:`design_sweep`.

    Examples
    --------
    >>> import tempfile
    >>> from concurrent.futures import ThreadPoolExecutor
    >>> with tempfile.TemporaryDirectory() as folder, ThreadPoolExecutor(1) as pool:
    ...     fig4 = mass_effect(f"{folder}/fig4.jsonl", masses_kg=(10.0, 100.0), frequencies_hz=(5.0,),
    ...                        population=8, generations=2, executor=pool)
    >>> fig4.zeta_max.shape
    (2, 1, 1)
    """
    return MassEffect.run(store, masses_kg, frequencies_hz, damping_ratios, **options)
