"""The oscillator design maps (paper section 3.2, Figs. 2 and 4): the least zeta_max reachable by
any gains (:func:`bogie.design.eq13.minimum_zeta_max`) at every point of a grid of oscillator
frequency, damping ratio and mass, on the sweep engine (parallel, saved as it goes, resumable)."""

from __future__ import annotations

import dataclasses
import functools
from pathlib import Path
from typing import Any, Mapping, Sequence

import numpy as np

from bogie._internal.result import Result, new_axes
from bogie.design.eq13 import METHODS, minimum_zeta_max
from bogie.design.optimize import DEFAULT_GAIN_BOUND, gain_bounds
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
                            settings["population"], settings["generations"], threads=1).to_dict()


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
                   np.asarray(damping_ratios, float), result.array("zeta_max"), options.get("method", "de"))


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
    """Fig. 2 on the sweep engine (options as :func:`design_sweep`)."""
    return DesignMap.run(store, masses_kg, frequencies_hz, damping_ratios, **options)


def mass_effect(store: str | Path, masses_kg: Sequence[float] = MASS_EFFECT_MASSES_KG,
                frequencies_hz: Sequence[float] = MASS_EFFECT_FREQUENCIES_HZ,
                damping_ratios: Sequence[float] = MASS_EFFECT_DAMPING_RATIOS, **options: Any) -> MassEffect:
    """Fig. 4 on the sweep engine (options as :func:`design_sweep`)."""
    return MassEffect.run(store, masses_kg, frequencies_hz, damping_ratios, **options)
