"""Fig. 9: the root locus over speed, without delay (the eigenvalues) or with it (the CTA's roots in the band)."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np

from bogie._internal.result import Result, new_axes, unsaved
from bogie.delay.cta import DelayedRootLocus, delayed_root_locus
from bogie.linear.control import Control
from bogie.linear.parameters import BogieParameters
from bogie.linear.stability import PAPER_ROOT_LOCUS_SPEEDS_KMH, RootLocus, root_locus
from bogie.nonlinear.cases import DESIGN_SPEED_KMH
from bogie.studies.settings import Settings


@dataclasses.dataclass(frozen=True)
class RootLocusSettings(Settings):
    """The speeds, the control and the two views of the figure."""

    speeds_kmh: tuple[float, ...] = tuple(PAPER_ROOT_LOCUS_SPEEDS_KMH)  #: the paper's 30 speeds [km/h]
    gains: tuple[float, float, float, float] | None = None  #: the feedback (None: none)
    design_gains: bool = False  #: gains by Eq. 13 at 350 km/h without delay (Fig. 9 e, f) instead
    delay_s: float = 0.0  #: the feedback's delay [s] (the roots of the CTA in the band)
    passive: bool = False  #: the bogie without the oscillators
    max_frequency_hz: float = 40.0  #: frequency limit of the full view [Hz]
    zoom_frequency_hz: float = 10.0  #: frequency limit of the enlarged view [Hz]

    def control(self, params: BogieParameters) -> Control:
        """The control of the locus (the Eq. 13 gains designed for ``params`` with ``design_gains``)."""
        if self.design_gains:
            from bogie.design.eq13 import select_gains

            if self.gains is not None:
                raise ValueError("design_gains chooses the gains: give no gains")
            return Control.feedback(select_gains(params, DESIGN_SPEED_KMH, method="gradient").gains, self.delay_s)
        return Control(self.gains, self.delay_s, not self.passive)


@dataclasses.dataclass(frozen=True)
class RootLocusStudy(Result):
    """The locus with its hunting branch (``root_locus.json``; every root in ``root_locus.csv``)."""

    FILE = "root_locus.json"
    FIGURE = "root_locus.png"
    FIGURE_DPI = 120

    label: str
    gains: tuple[float, ...] | None
    delay_ms: float | None  #: the control delay [ms], None without
    speeds_kmh: np.ndarray  #: [km/h]
    hunting_frequency_hz: np.ndarray  #: [Hz]
    hunting_damping_ratio: np.ndarray  #: [-]
    zeta_max: np.ndarray | None  #: with a delay: the band-limited index at each speed [-]
    max_frequency_hz: float = 40.0
    zoom_frequency_hz: float = 10.0
    locus: RootLocus | DelayedRootLocus | None = unsaved(None)

    def write_files(self, folder: Path) -> None:
        """``root_locus.csv``: every root (every eigenvalue without delay) at every speed."""
        self.locus.to_csv(folder / "root_locus.csv")

    def plot(self, ax=None):
        """The full view and the low-frequency view side by side; returns the figure."""
        figure, axes = new_axes(ax, 1, 2, size=(5.5, 4.5))
        self.locus.plot(ax=axes[0, 0], max_frequency_hz=self.max_frequency_hz)
        self.locus.plot(ax=axes[0, 1], max_frequency_hz=self.zoom_frequency_hz, title="low-frequency modes")
        figure.tight_layout()
        return figure

    def rows(self) -> list[tuple[str, str]]:
        return [(f"{v:.1f} km/h", f"hunting {f:.3f} Hz, damping ratio {z:.4f}")
                for v, f, z in zip(self.speeds_kmh, self.hunting_frequency_hz, self.hunting_damping_ratio)]


def root_loci(params: BogieParameters, settings: RootLocusSettings, out: str | Path | None = None) -> RootLocusStudy:
    """Fig. 9: the root locus over speed, with its hunting branch.

    Parameters
    ----------
    params : BogieParameters
        The bogie (with its fault state and oscillator).
    settings : RootLocusSettings
        Speeds [km/h], the control (gains or the Eq. 13 design, delay [s], passive) and the views.
    out : str or Path, optional
        Folder for ``root_locus.json``, ``root_locus.csv`` and ``root_locus.png``.

    Returns
    -------
    RootLocusStudy
        The hunting frequency [Hz] and damping ratio at each speed; with a delay, the band-limited
        zeta_max of the CTA.

    Raises
    ------
    ValueError
        A speed or gain out of its range, a delay without gains, gains with ``design_gains``.
    """
    control = settings.control(params)
    gains = control.gains
    label = f"{'fault' if params.yaw_damper_fault else 'design'}, " \
            f"{'gains ' + str([round(g) for g in gains]) if gains else 'no control'}"
    speeds = np.asarray(settings.speeds_kmh, dtype=float)
    delay_ms = control.delay_s * 1e3 if control.delay_s else None
    if delay_ms is not None:
        locus = delayed_root_locus(params, speeds, gains, control.delay_s, label=f"{label}, delay {delay_ms:g} ms")
    else:
        locus = root_locus(params, speeds, gains, control.configuration, label=label)
    h = locus.hunting
    result = RootLocusStudy(label, gains, delay_ms, locus.speeds_kmh, h.imag / (2 * np.pi), h.real / np.abs(h),
                            locus.zeta_max if delay_ms is not None else None, settings.max_frequency_hz,
                            settings.zoom_frequency_hz, locus)
    if out is not None:
        result.save(out)
    return result
