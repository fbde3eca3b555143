"""Figs. 2 and 4: the least zeta_max any gains reach, over the oscillator's frequency, damping and mass."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np

from bogie._internal.result import Result
from bogie.design import maps
from bogie.design.maps import DesignMap, MassEffect
from bogie.linear.parameters import BogieParameters
from bogie.studies.settings import ProgressFactory, Settings, progress_or_silent


@dataclasses.dataclass(frozen=True)
class DesignMapsSettings(Settings):
    """The grids of Figs. 2 and 4 and the optimiser's budget at each point."""

    speed_kmh: float = 350.0  #: [km/h]
    masses_kg: tuple[float, ...] = maps.PAPER_MASSES_KG  #: Fig. 2's oscillator masses [kg]
    frequencies_hz: tuple[float, ...] = tuple(maps.PAPER_FREQUENCIES_HZ)  #: Fig. 2's f_o [Hz]
    damping_ratios: tuple[float, ...] = tuple(maps.PAPER_DAMPING_RATIOS)  #: Fig. 2's xi_o [-]
    mass_effect_masses_kg: tuple[float, ...] = maps.MASS_EFFECT_MASSES_KG  #: Fig. 4's masses [kg]
    method: str = "gradient"  #: "gradient" (SQP on exact sensitivities), "de" (differential evolution) or "nsga2"
    symmetric: bool = False  #: both actuators alike, k1 = k3 and k2 = k4 (gradient or de)
    population: int = 60
    generations: int = 300

    @classmethod
    def quick(cls) -> "DesignMapsSettings":
        """A 6 x 6 map, 3 masses for Fig. 4, a smaller budget."""
        return cls(frequencies_hz=tuple(np.linspace(0, 10, 6)), damping_ratios=tuple(np.linspace(0, 1, 6)),
                   mass_effect_masses_kg=(10.0, 200.0, 850.0), population=40, generations=150)


@dataclasses.dataclass(frozen=True)
class DesignMaps(Result):
    """Fig. 2 (``fig2_design_map.json``) and Fig. 4 (``fig4_mass_effect.json``)."""

    FILE = "fig2_design_map.json"
    FIGURE = "fig2_design_map.png"
    FIGURE_DPI = 120

    design_map: DesignMap
    mass_effect: MassEffect

    def to_json(self) -> str:
        return self.design_map.to_json()

    @classmethod
    def load(cls, folder: str | Path, name: str | None = None) -> "DesignMaps":
        """Fig. 2 from ``name`` (default ``fig2_design_map.json``) and Fig. 4 from its own file."""
        folder = Path(folder)
        return cls(DesignMap.load(folder, name), MassEffect.load(folder))

    def write_files(self, folder: Path) -> None:
        """Fig. 4's JSON file and figure."""
        self.mass_effect.save(folder)

    def plot(self, ax=None):
        """Fig. 2 (a panel per mass); Fig. 4 is :meth:`MassEffect.plot` of ``mass_effect``."""
        return self.design_map.plot(ax)

    def rows(self) -> list[tuple[str, str]]:
        return self.design_map.rows()

    def best(self) -> list[tuple[float, float, float, float]]:
        """Per Fig. 2 mass: (mass [kg], least zeta_max, its f_o [Hz], its xi_o)."""
        out = []
        for mass, zeta in zip(self.design_map.masses_kg, self.design_map.zeta_max):
            i, j = np.unravel_index(np.argmin(zeta), zeta.shape)
            out.append((float(mass), float(zeta.min()), float(self.design_map.frequencies_hz[i]),
                        float(self.design_map.damping_ratios[j])))
        return out


def design_maps(
    params: BogieParameters,
    settings: DesignMapsSettings,
    out: str | Path,
    executor=None,
    progress: ProgressFactory | None = None,
) -> DesignMaps:
    """Figs. 2 and 4: the least zeta_max any gains reach, over f_o, xi_o and the oscillator mass.

    Parameters
    ----------
    params : BogieParameters
        The bogie (the paper's design studies use the faulty one).
    settings : DesignMapsSettings
        The grids and the optimiser's budget (``DesignMapsSettings.quick()`` for a first look).
    out : str or Path
        Folder of the sweep stores ``fig2_store.jsonl``, ``fig4_store.jsonl`` (an interrupted run
        resumes from them) and of the results and figures.
    executor : concurrent.futures.Executor, optional
        Where the grid points run (default: local processes on all cores).
    progress : ProgressFactory, optional
        Makes a progress callback per sweep.

    Returns
    -------
    DesignMaps
        Fig. 2 (``design_map``) and Fig. 4 (``mass_effect``).

    Raises
    ------
    ValueError
        A grid value or setting out of its range, or stores of other settings in ``out``.
    """
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    bar = progress_or_silent(progress)
    options = dict(params=params, speed_kmh=settings.speed_kmh, method=settings.method, executor=executor,
                   population=settings.population, generations=settings.generations, symmetric=settings.symmetric)
    with bar("Fig. 2 points") as callback:
        fig2 = maps.design_map(out / "fig2_store.jsonl", masses_kg=settings.masses_kg,
                               frequencies_hz=np.asarray(settings.frequencies_hz),
                               damping_ratios=np.asarray(settings.damping_ratios), progress=callback, **options)
    with bar("Fig. 4 points") as callback:
        fig4 = maps.mass_effect(out / "fig4_store.jsonl", masses_kg=settings.mass_effect_masses_kg, progress=callback,
                                **options)
    result = DesignMaps(fig2, fig4)
    result.save(out)
    return result

