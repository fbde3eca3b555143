"""Figs. 5-8 as studies: their settings with the presets, and one function per figure.

The sweeps themselves (tasks, stores, results) are in :mod:`bogie.studies.delay_sweeps`; here each
figure's grid is chosen (the paper's, ``quick`` or ``smoke``) and its files are written: the sweep
store ``<tag>_store.jsonl`` (an interrupted run resumes), ``<tag>.json`` and ``<tag>.png``.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np

from bogie.design.optimize import DEFAULT_GAIN_BOUND
from bogie.linear.parameters import BogieParameters
from bogie.studies import delay_sweeps as sweeps
from bogie.studies.delay_sweeps import DelayMap, DelayStudy, Robustness
from bogie.studies.settings import ProgressFactory, Settings, progress_or_silent

#: The quick presets' delays of Figs. 5 and 6 [s]: 0 to 100 ms in steps of 10.
QUICK_DELAYS_S = tuple(np.linspace(0.0, 0.1, 11))


@dataclasses.dataclass(frozen=True)
class MassDelaySettings(Settings):
    """Fig. 5: zeta_max against the delay for several oscillator masses (5 Hz / 0.5)."""

    speeds_kmh: tuple[float, ...] = sweeps.PAPER_SPEEDS_KMH  #: [km/h]
    delays_s: tuple[float, ...] = sweeps.PAPER_DELAYS_S  #: [s]
    masses_kg: tuple[float, ...] = sweeps.FIG5_MASSES_KG  #: [kg]
    gains: str = "per-delay"  #: "per-delay" (Eq. 13 at each delay) or "undelayed" (once, without delay)
    method: str = "gradient"  #: how the Eq. 13 designs are made: "gradient" or "de"
    bounds: tuple[float, float] = (-DEFAULT_GAIN_BOUND, DEFAULT_GAIN_BOUND)  #: every gain's box [N/m, N s/m]

    @classmethod
    def quick(cls) -> "MassDelaySettings":
        """11 delays, 10 and 850 kg."""
        return cls(delays_s=QUICK_DELAYS_S, masses_kg=(10.0, 850.0))


@dataclasses.dataclass(frozen=True)
class SuspensionDelaySettings(Settings):
    """Fig. 6: zeta_max against the delay for several oscillator suspensions (10 kg)."""

    speeds_kmh: tuple[float, ...] = sweeps.PAPER_SPEEDS_KMH  #: [km/h]
    delays_s: tuple[float, ...] = sweeps.PAPER_DELAYS_S  #: [s]
    frequencies_hz: tuple[float, ...] = sweeps.FIG6_FREQUENCIES_HZ  #: f_o [Hz]
    damping_ratios: tuple[float, ...] = sweeps.FIG6_DAMPING_RATIOS  #: xi_o [-]
    gains: str = "per-delay"  #: as :class:`MassDelaySettings`
    method: str = "gradient"  #: as :class:`MassDelaySettings`
    bounds: tuple[float, float] = (-DEFAULT_GAIN_BOUND, DEFAULT_GAIN_BOUND)  #: as :class:`MassDelaySettings`

    @classmethod
    def quick(cls) -> "SuspensionDelaySettings":
        """11 delays, f_o 3, 5, 9 Hz at xi_o 0.5."""
        return cls(delays_s=QUICK_DELAYS_S, frequencies_hz=(3.0, 5.0, 9.0), damping_ratios=(0.5,))


@dataclasses.dataclass(frozen=True)
class DelayMapSettings(Settings):
    """Fig. 7: zeta_max maps over f_o and xi_o at 0 and 15 ms, Eq. 13 gains at every point."""

    speeds_kmh: tuple[float, ...] = sweeps.PAPER_SPEEDS_KMH  #: [km/h]
    delays_s: tuple[float, ...] = (0.0, 0.015)  #: [s]
    frequencies_hz: tuple[float, ...] = tuple(np.linspace(0.5, 10.0, 20))  #: f_o [Hz]
    damping_ratios: tuple[float, ...] = tuple(np.linspace(0.05, 1.0, 20))  #: xi_o [-]
    method: str = "gradient"  #: as :class:`MassDelaySettings`

    @classmethod
    def quick(cls) -> "DelayMapSettings":
        """A 6 x 3 map."""
        return cls(frequencies_hz=tuple(np.linspace(1.0, 10.0, 6)), damping_ratios=(0.2, 0.5, 0.8))


@dataclasses.dataclass(frozen=True)
class RobustnessSettings(Settings):
    """Fig. 8: designs made at the nominal speed, then zeta_max as one parameter varies."""

    parameter: str = "speed_kmh"  #: speed_kmh, equivalent_conicity or yaw_damping
    every: int = 1  #: every n-th value of the parameter's grid (``bogie.studies.delay_sweeps.ROBUSTNESS_PARAMETERS``)
    frequencies_hz: tuple[float, ...] = (3.0, 5.0, 7.0, 9.0)  #: f_o [Hz]
    delays_s: tuple[float, ...] = (0.0, 0.010)  #: [s]
    nominal_speed_kmh: float = 350.0  #: where the designs are made [km/h]
    method: str = "gradient"  #: as :class:`MassDelaySettings`

    @classmethod
    def quick(cls) -> "RobustnessSettings":
        """f_o 3, 5, 9 Hz, every second value."""
        return cls(frequencies_hz=(3.0, 5.0, 9.0), every=2)

    @property
    def values(self) -> tuple[float, ...]:
        """The varied parameter's values (in its unit: km/h, -, N s/m)."""
        if self.parameter not in sweeps.ROBUSTNESS_PARAMETERS:
            raise ValueError(f"parameter must be one of {sorted(sweeps.ROBUSTNESS_PARAMETERS)}, got {self.parameter!r}")
        return sweeps.ROBUSTNESS_PARAMETERS[self.parameter][:: self.every]


def mass_delay(params: BogieParameters, settings: MassDelaySettings, out: str | Path, executor=None,
               progress: ProgressFactory | None = None) -> DelayStudy:
    """Fig. 5: zeta_max against the control delay for several oscillator masses (5 Hz / 0.5).

    Parameters
    ----------
    params : BogieParameters
        The bogie (the paper's delay studies use the faulty one).
    settings : MassDelaySettings
        Speeds [km/h], delays [s], oscillator masses [kg], how the gains follow Eq. 13, their box.
    out : str or Path
        Folder of the sweep store ``fig5_store.jsonl`` (an interrupted run resumes from it), of
        ``fig5.json`` and ``fig5.png``.
    executor : concurrent.futures.Executor, optional
        Where the rows run (default: local processes on all cores).
    progress : ProgressFactory, optional
        Makes the progress callback of the sweep.

    Returns
    -------
    DelayStudy
        zeta_max (speeds, masses, delays), Eq. 13 gains at each point.

    Raises
    ------
    ValueError
        A grid value or setting out of its range, or a store of other settings in ``out``.
    """
    return _run("5", out, progress, lambda store, callback: sweeps.delay_study(
        store, "5", settings.speeds_kmh, settings.delays_s, masses_kg=settings.masses_kg, params=params,
        gains=settings.gains, executor=executor, progress=callback, method=settings.method, bounds=settings.bounds))


def suspension_delay(params: BogieParameters, settings: SuspensionDelaySettings, out: str | Path, executor=None,
                     progress: ProgressFactory | None = None) -> DelayStudy:
    """Fig. 6: zeta_max against the control delay for several oscillator suspensions (10 kg).

    Parameters
    ----------
    params : BogieParameters
        The bogie (the paper's delay studies use the faulty one).
    settings : SuspensionDelaySettings
        Speeds [km/h], delays [s], f_o [Hz] and xi_o, how the gains follow Eq. 13, their box.
    out : str or Path
        Folder of the sweep store ``fig6_store.jsonl`` (an interrupted run resumes from it), of
        ``fig6.json`` and ``fig6.png``.
    executor : concurrent.futures.Executor, optional
        Where the rows run (default: local processes on all cores).
    progress : ProgressFactory, optional
        Makes the progress callback of the sweep.

    Returns
    -------
    DelayStudy
        zeta_max (speeds, frequencies, damping ratios, delays).

    Raises
    ------
    ValueError
        A grid value or setting out of its range, or a store of other settings in ``out``.
    """
    return _run("6", out, progress, lambda store, callback: sweeps.delay_study(
        store, "6", settings.speeds_kmh, settings.delays_s, frequencies_hz=settings.frequencies_hz,
        damping_ratios=settings.damping_ratios, params=params, gains=settings.gains, method=settings.method,
        executor=executor, progress=callback, bounds=settings.bounds))


def delay_map(params: BogieParameters, settings: DelayMapSettings, out: str | Path, executor=None,
              progress: ProgressFactory | None = None) -> DelayMap:
    """Fig. 7: maps of zeta_max over f_o and xi_o at each delay, Eq. 13 gains at every point.

    Parameters
    ----------
    params : BogieParameters
        The bogie (the paper's delay studies use the faulty one).
    settings : DelayMapSettings
        Speeds [km/h], delays [s], f_o [Hz] and xi_o of the maps.
    out : str or Path
        Folder of the sweep store ``fig7_store.jsonl`` (an interrupted run resumes from it), of
        ``fig7.json`` and ``fig7.png``.
    executor : concurrent.futures.Executor, optional
        Where the rows run (default: local processes on all cores).
    progress : ProgressFactory, optional
        Makes the progress callback of the sweep.

    Returns
    -------
    DelayMap
        zeta_max (speeds, delays, damping ratios, frequencies), Eq. 13 gains at every point.

    Raises
    ------
    ValueError
        A grid value or setting out of its range, or a store of other settings in ``out``.
    """
    return _run("7", out, progress, lambda store, callback: sweeps.delay_map(
        store, settings.speeds_kmh, settings.delays_s, settings.frequencies_hz, settings.damping_ratios, params,
        executor=executor, progress=callback, method=settings.method))


def robustness(params: BogieParameters, settings: RobustnessSettings, out: str | Path, executor=None,
               progress: ProgressFactory | None = None) -> Robustness:
    """Fig. 8: the robustness of designs made at 350 km/h as one parameter varies.

    Parameters
    ----------
    params : BogieParameters
        The bogie (the paper's delay studies use the faulty one).
    settings : RobustnessSettings
        The varied parameter and its values, f_o [Hz], delays [s], the design speed [km/h].
    out : str or Path
        Folder of the sweep store ``fig8_<parameter>_store.jsonl`` (an interrupted run resumes from it), of
        ``fig8_<parameter>.json`` and ``fig8_<parameter>.png``.
    executor : concurrent.futures.Executor, optional
        Where the rows run (default: local processes on all cores).
    progress : ProgressFactory, optional
        Makes the progress callback of the sweep.

    Returns
    -------
    Robustness
        zeta_max (delays, frequencies, values) of designs made at the nominal speed.

    Raises
    ------
    ValueError
        A grid value or setting out of its range, or a store of other settings in ``out``.
    """
    return _run("8", out, progress, lambda store, callback: sweeps.robustness(
        store, settings.parameter, settings.values, settings.frequencies_hz, settings.delays_s,
        settings.nominal_speed_kmh, params, executor=executor, progress=callback, method=settings.method),
        f"fig8_{settings.parameter}")


def _run(figure: str, out: str | Path, progress: ProgressFactory | None, sweep, tag: str | None = None):
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    with progress_or_silent(progress)(f"Fig. {figure} rows") as callback:
        result = sweep(out / f"{tag or 'fig' + figure}_store.jsonl", callback)
    result.save(out)
    return result
