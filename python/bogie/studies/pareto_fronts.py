"""Fig. 3: the Pareto fronts of zeta_max and control effort (Eq. 12) and the Eq. 13 design, per oscillator mass."""

from __future__ import annotations

import dataclasses
import functools
import re
from pathlib import Path
from typing import Any, Mapping

from bogie._internal.result import Result, new_axes
from bogie.design.epsilon import epsilon_front
from bogie.design.optimize import (DEFAULT_GAIN_BOUND, PAPER_GENERATIONS, PAPER_POPULATION, PAPER_ZETA_LIMIT,
                                   ParetoFront, SelectedDesign, optimize_gains)
from bogie.linear.parameters import BogieParameters
from bogie.studies.settings import ProgressFactory, Settings, progress_or_silent
from bogie.sweep import Grid, run_sweep

FIGURE = "pareto_fronts.png"
#: The folder of the overlaid epsilon fronts (``method="both"``).
OTHERS = "epsilon"
#: The sweep store of the NSGA-II fronts of several masses, one process each (``out/``).
STORE = "fronts_store.jsonl"
METHODS = ("nsga2", "epsilon", "both")


@dataclasses.dataclass(frozen=True)
class ParetoFrontsSettings(Settings):
    """NSGA-II's settings and the masses of the fronts."""

    speed_kmh: float = 350.0  #: design speed [km/h]
    masses_kg: tuple[float, ...] | None = None  #: one front per oscillator mass [kg]; None: the parameters' mass
    population: int = PAPER_POPULATION
    generations: int = PAPER_GENERATIONS
    seed: int = 1
    bounds: tuple[float, float] = (-DEFAULT_GAIN_BOUND, DEFAULT_GAIN_BOUND)  #: every gain's box [N/m, N s/m]
    zeta_limit: float = PAPER_ZETA_LIMIT  #: the -0.15 of Eq. 13
    delays_s: tuple[float, ...] | None = None  #: design for these delays (the worst case over them) [s]
    driver: str = "pymoo"  #: "pymoo" or "pygmo"
    #: "nsga2" (the paper's), "epsilon" (the epsilon-constraint front, the same files), or "both"
    #: (NSGA-II's fronts, and the epsilon fronts overlaid in the figure and saved in ``epsilon/``)
    method: str = "nsga2"
    symmetric: bool = False  #: both actuators alike, k1 = k3 and k2 = k4 (two decision variables)

    @classmethod
    def quick(cls) -> "ParetoFrontsSettings":
        """Population 100 for 100 generations (the paper's 500 for 1000)."""
        return cls(population=100, generations=100)


def _tag(mass_kg: float) -> str:
    return f"m{mass_kg:g}kg"


def _front(mass_kg: float, options: Mapping[str, Any], out: Path, progress=None, threads: int = 0) -> ParetoFront:
    """The NSGA-II front at one mass, checkpointed in ``out`` (``options``: :func:`pareto_fronts`' settings)."""
    params = BogieParameters.from_dict(options["params"]).replace(oscillator_mass=mass_kg)
    return optimize_gains(params, options["speed_kmh"], tuple(options["bounds"]), options["population"],
                          options["generations"], options["seed"], progress=progress,
                          checkpoint=out / f"checkpoint_{_tag(mass_kg)}.npz", driver=options["driver"],
                          delays_s=options["delays_s"], symmetric=options["symmetric"], threads=threads)


def _front_task(point: Mapping[str, Any], options: Mapping[str, Any], folder: str) -> dict[str, Any]:
    """Sweep task: one mass's front, saved in ``folder`` (one thread: the masses share the cores)."""
    front = _front(point["oscillator_mass"], options, Path(folder), threads=1)
    front.save(folder)
    return {"file": front.file_name(), "designs": len(front.zeta_max)}


@dataclasses.dataclass(frozen=True)
class ParetoFronts(Result):
    """One front per mass (``pareto_front_m<mass>kg.npz|csv|json``) and their figure."""

    FIGURE = FIGURE
    FIGURE_DPI = 120

    masses_kg: tuple[float, ...]
    fronts: tuple[ParetoFront, ...]
    zeta_limit: float
    #: With ``method="both"``: the epsilon-constraint front of each mass, overlaid (``epsilon/``).
    others: tuple[ParetoFront, ...] = ()

    def designs(self) -> tuple[SelectedDesign, ...]:
        """The Eq. 13 design of each front."""
        return tuple(front.select(self.zeta_limit) for front in self.fronts)

    def save(self, folder: str | Path) -> Path:
        folder = Path(folder)
        folder.mkdir(parents=True, exist_ok=True)
        for front in self.fronts:
            front.save(folder)
        for other in self.others:
            other.save(folder / OTHERS)
        self.save_figure(folder / FIGURE)
        return folder / FIGURE

    @classmethod
    def load(cls, folder: str | Path, name: str | None = None, zeta_limit: float = PAPER_ZETA_LIMIT) -> "ParetoFronts":
        """Every front saved in ``folder`` whose file matches ``name`` (a pattern; default every
        ``pareto_front_m*kg.json``), by increasing mass."""
        found = []
        for path in Path(folder).glob(name or "pareto_front_m*kg.json"):
            match = re.fullmatch(r"pareto_front_m(.+)kg\.json", path.name)
            found.append((float(match.group(1)), ParetoFront.load(folder, path.name)))
        if not found:
            raise ValueError(f"{folder} holds no Pareto front (pareto_front_m<mass>kg.json)")
        found.sort(key=lambda item: item[0])
        masses, fronts = tuple(m for m, _ in found), tuple(f for _, f in found)
        others = ()
        if (Path(folder) / OTHERS).is_dir():
            others = cls.load(Path(folder) / OTHERS, name, zeta_limit).fronts
        return cls(masses, fronts, zeta_limit, others)

    def front(self, mass_kg: float) -> ParetoFront:
        """The front of one mass; ``ValueError`` naming the masses if there is none."""
        for mass, front in zip(self.masses_kg, self.fronts):
            if mass == mass_kg:
                return front
        raise ValueError(f"no front for {mass_kg:g} kg; masses: {', '.join(f'{m:g}' for m in self.masses_kg)}")

    def plot(self, ax=None):
        """A panel per mass: effort against zeta_max, the Eq. 13 design marked; returns the figure."""
        figure, axes = new_axes(ax, 1, len(self.fronts), size=(6.5, 4.5))
        for i, (panel, mass, front) in enumerate(zip(axes[0], self.masses_kg, self.fronts)):
            front.plot(ax=panel, zeta_limit=self.zeta_limit, label=front.settings.get("algorithm"))
            if self.others:
                other = self.others[i]
                panel.plot(other.zeta_max, other.effort, "-", color="tab:green", lw=1.2,
                           label=f"epsilon-constraint (hypervolume {other.hypervolume():.5f} against "
                                 f"{front.hypervolume():.5f})")
                panel.legend(fontsize=7)
            panel.set_title(f"Pareto front, {front.settings['speed_kmh']:g} km/h, m_o = {mass:g} kg")
        figure.tight_layout()
        return figure

    def rows(self) -> list[tuple[str, str]]:
        return [(f"m_o = {mass:g} kg", f"{len(front.zeta_max)} designs, min zeta_max {front.zeta_max.min():.4f}, "
                 f"Eq. 13 zeta_max {design.zeta_max:.4f}")
                for mass, front, design in zip(self.masses_kg, self.fronts, self.designs())]


def pareto_fronts(
    params: BogieParameters,
    settings: ParetoFrontsSettings,
    out: str | Path,
    progress: ProgressFactory | None = None,
) -> ParetoFronts:
    """Fig. 3: the Pareto front of zeta_max and effort (Eq. 12) at each mass, and its Eq. 13 design.

    Parameters
    ----------
    params : BogieParameters
        The bogie; each front replaces its oscillator mass.
    settings : ParetoFrontsSettings
        Speed [km/h], masses [kg], NSGA-II's population, generations, seed and driver, the gain box,
        the zeta limit of Eq. 13, delays [s], the method, symmetric gains.
    out : str or Path
        Folder of the fronts (``pareto_front_m<mass>kg.npz|csv|json``), the figure, and while it runs
        a checkpoint per mass (an interrupted run resumes from it).
    progress : ProgressFactory, optional
        Makes a progress callback per front.

    Returns
    -------
    ParetoFronts
        The fronts by mass; ``designs()`` gives their Eq. 13 designs.

    Raises
    ------
    ValueError
        A setting out of its range, or a checkpoint of other settings.
    """
    if settings.method not in METHODS:
        raise ValueError(f"method must be one of {METHODS}, got {settings.method!r}")
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    bar = progress_or_silent(progress)
    masses = settings.masses_kg or (params.oscillator_mass,)
    delays = list(settings.delays_s) if settings.delays_s else None
    epsilon = tuple(epsilon_front(params.replace(oscillator_mass=mass), settings.speed_kmh, settings.bounds,
                                  seed=settings.seed, delays_s=delays, symmetric=settings.symmetric)
                    for mass in masses) if settings.method != "nsga2" else ()
    if settings.method == "epsilon":
        result = ParetoFronts(tuple(float(m) for m in masses), epsilon, float(settings.zeta_limit))
        result.save(out)
        return result
    options = {"params": params.to_dict(), "speed_kmh": settings.speed_kmh, "bounds": list(settings.bounds),
               "population": settings.population, "generations": settings.generations, "seed": settings.seed,
               "driver": settings.driver, "delays_s": delays, "symmetric": settings.symmetric}
    if len(masses) == 1:  # one run: in this process, with a bar over its generations
        with bar(f"NSGA-II, m_o = {masses[0]:g} kg") as callback:
            fronts = [_front(float(masses[0]), options, out, callback)]
    else:
        # One run per mass, in parallel on the sweep engine (pymoo's own work is serial, 80 % of a
        # run): a mass's front is saved as it ends, and a killed run resumes from the masses'
        # checkpoints and the store. Ctrl-C lets the runs in progress finish (the sweep's rule).
        if len(set(_tag(m) for m in masses)) < len(masses):
            raise ValueError(f"the masses must differ (masses_kg = {', '.join(f'{m:g}' for m in masses)} kg)")
        store = out / STORE
        with bar("NSGA-II fronts (one mass per process)") as callback:
            runs = run_sweep(functools.partial(_front_task, options=options, folder=str(out)),
                             Grid({"oscillator_mass": [float(m) for m in masses]}), store,
                             header={"task": "bogie.pareto_fronts.front", **options}, progress=callback)
        fronts = [ParetoFront.load(out, run["file"]) for run in runs.results]
        # Finished: nothing to resume, as the checkpoints (a rerun with other settings starts afresh).
        store.unlink()
    result = ParetoFronts(tuple(float(m) for m in masses), tuple(fronts), float(settings.zeta_limit), epsilon)
    result.save(out)
    return result

