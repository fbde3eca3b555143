"""The main job: the linear analyses of a bogie, with figures and a short summary.

Four cases: the bogie in its design state and with the yaw-damper fault, each passive (no
oscillators) and controlled with the paper's gains (1858 N/m, 40,630 N s/m on both actuators).
For each: the linear critical speed, zeta_max and the hunting mode at 350 km/h, and the root locus
over the paper's 30 speeds (20-600 km/h).
"""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any, Callable

import numpy as np

from bogie._internal.atomic import save_figure, write_atomically
from bogie._internal.result import Result, new_axes, unsaved
from bogie.linear.control import Control
from bogie.linear.model import PAPER_GAINS
from bogie.linear.parameters import BogieParameters
from bogie.linear.stability import PAPER_ROOT_LOCUS_SPEEDS_KMH, RootLocus, critical_speed, modal_analysis, root_locus, zeta_max
from bogie.studies.settings import Settings

#: What the paper states that these cases can be compared with (see docs/paper-comparison.md).
PAPER_VALUES = {
    ("fault", "controlled"): "critical speed 520 km/h (Fig. 9 b); zeta_max -0.15 at 350 km/h (section 4.1)",
    ("fault", "passive"): "critically stable at 350 km/h (section 3.2)",
}


@dataclasses.dataclass(frozen=True)
class LinearReportSettings(Settings):
    """The speeds of the linear report (the same at every preset: it takes seconds)."""

    operating_speed_kmh: float = 350.0  #: the modes and zeta_max of each case here [km/h]
    curve_speeds_kmh: tuple[float, ...] = tuple(np.linspace(20.0, 600.0, 117))  #: zeta_max against speed [km/h]
    root_locus_speeds_kmh: tuple[float, ...] = tuple(PAPER_ROOT_LOCUS_SPEEDS_KMH)  #: the paper's 30 speeds [km/h]


@dataclasses.dataclass(frozen=True)
class Case:
    """One of the report's four cases: design or faulty yaw damping, passive or with the paper's gains."""

    name: str
    fault: bool
    controlled: bool

    @property
    def key(self) -> tuple[str, str]:
        return ("fault" if self.fault else "design", "controlled" if self.controlled else "passive")

    @property
    def control(self) -> Control:
        """The paper's gains without delay, or the passive bogie (no oscillators)."""
        return Control.feedback(PAPER_GAINS) if self.controlled else Control.passive()


CASES = (
    Case("design, passive", fault=False, controlled=False),
    Case("fault, passive", fault=True, controlled=False),
    Case("design, paper gains", fault=False, controlled=True),
    Case("fault, paper gains", fault=True, controlled=True),
)


@dataclasses.dataclass(frozen=True)
class CaseSummary:
    """One case of the report: critical speed, zeta_max and the hunting mode at the operating speed."""

    case: str
    fault: bool
    controlled: bool
    gains: tuple[float, ...] | None
    critical_speed_kmh: float | None  #: None unless found in the range [km/h]
    critical_speed_status: str
    critical_speed_text: str
    zeta_max_350: float  #: at the operating speed [-]
    hunting_frequency_350_hz: float  #: [Hz]
    hunting_damping_ratio_350: float  #: [-]
    paper: str  #: what the paper states for the case


@dataclasses.dataclass(frozen=True)
class LinearReport(Result):
    """The four cases, zeta_max against speed and the root loci (``summary.json``; the loci are
    also in ``root_locus_*.csv``)."""

    FILE = "summary.json"
    FIGURE = "zeta_max_vs_speed.png"
    FIGURE_DPI = 120

    parameters: dict[str, Any]
    operating_speed_kmh: float
    cases: tuple[CaseSummary, ...]
    figures: tuple[str, ...]
    curve_speeds_kmh: np.ndarray  #: (m,) [km/h]
    curves: np.ndarray  #: (cases, m) zeta_max [-]
    loci: tuple[RootLocus, ...] = unsaved()

    def table(self) -> str:
        """The summary as a Markdown table."""
        lines = ["| case | linear critical speed | zeta_max at 350 km/h | hunting at 350 km/h | the paper |",
                 "|---|---|---|---|---|"]
        for row in self.cases:
            lines.append(f"| {row.case} | {row.critical_speed_text} | {row.zeta_max_350:.4f} | "
                         f"{row.hunting_frequency_350_hz:.2f} Hz, {row.hunting_damping_ratio_350:.4f} | "
                         f"{row.paper or '-'} |")
        return "\n".join(lines)

    def rows(self) -> list[tuple[str, str]]:
        return [(row.case, f"critical {row.critical_speed_text}, zeta_max {row.zeta_max_350:.4f}") for row in self.cases]

    def plot(self, ax=None):
        """zeta_max against speed, a line per case; returns the figure."""
        figure, axes = new_axes(ax, size=(7, 4.5))
        ax = axes[0, 0]
        for case, curve in zip(self.cases, self.curves):
            ax.plot(self.curve_speeds_kmh, curve, label=case.case)
        ax.axhline(0.0, color="k", linewidth=0.8)
        ax.set_xlabel("speed [km/h]")
        ax.set_ylabel("zeta_max [-]")
        ax.set_title("Stability index against speed")
        ax.legend()
        figure.tight_layout()
        return figure

    def plot_root_loci(self, ax=None):
        """The four root loci (the paper's Fig. 9 view), a panel per case; returns the figure."""
        figure, axes = new_axes(ax, 2, 2, size=(5.5, 4.25))
        for panel, locus in zip(axes.flat, self.loci):
            locus.plot(ax=panel, max_frequency_hz=40.0)
        figure.suptitle("Root loci, 30 speeds 20-600 km/h (cf. the paper's Fig. 9)")
        figure.tight_layout()
        return figure

    def write_files(self, folder: Path) -> None:
        """``summary.md``, ``parameters.toml``, the root-locus CSVs and ``root_loci.png``."""
        import matplotlib.pyplot as plt

        write_atomically(folder / "summary.md", self.table() + "\n")
        write_atomically(folder / "parameters.toml", BogieParameters.from_dict(self.parameters).to_toml())
        for locus in self.loci:
            locus.to_csv(folder / f"root_locus_{_slug(locus.label)}.csv")
        if self.loci:
            figure = self.plot_root_loci()
            save_figure(figure, folder / "root_loci.png", dpi=120)
            plt.close(figure)


def linear_report(
    params: BogieParameters | None = None,
    settings: LinearReportSettings | None = None,
    out: str | Path | None = None,
    progress: Callable[[str], None] | None = None,
) -> LinearReport:
    """The linear analyses of four cases: design or faulty yaw damping, passive or with the paper's gains.

    Parameters
    ----------
    params : BogieParameters, optional
        The bogie (default: the built-in one); each case sets its own fault state.
    settings : LinearReportSettings, optional
        The operating speed [km/h] and the speed grids [km/h] of the curves and the root loci.
    out : str or Path, optional
        Folder for ``summary.json``, ``summary.md``, the root-locus CSVs and the figures.
    progress : callable, optional
        Receives one line per case.

    Returns
    -------
    LinearReport
        Per case the linear critical speed [km/h], zeta_max and the hunting mode at the operating
        speed; zeta_max against speed; the root loci.

    Raises
    ------
    ValueError
        A parameter or speed out of its range (the message names it and the range).

    Examples
    --------
    >>> report = linear_report()
    >>> [c.critical_speed_text for c in report.cases]
    ['631.1 km/h', '333.2 km/h', 'stable up to 800 km/h', '517.0 km/h']
    """
    params = params or BogieParameters()
    settings = settings or LinearReportSettings()
    say = progress or (lambda line: None)
    rows, loci, curves = [], [], []
    for case in CASES:
        say(f"{case.name}: critical speed, modes at {settings.operating_speed_kmh:g} km/h, root locus")
        p = params.with_yaw_damper_fault(case.fault)
        gains, configuration = case.control.gains, case.control.configuration
        crit = critical_speed(p, gains, configuration)
        modes = modal_analysis(p, settings.operating_speed_kmh, gains, configuration)
        loci.append(root_locus(p, np.asarray(settings.root_locus_speeds_kmh), gains, configuration, label=case.name))
        curves.append(zeta_max(p, np.asarray(settings.curve_speeds_kmh), gains, configuration))
        rows.append(CaseSummary(
            case=case.name, fault=case.fault, controlled=case.controlled, gains=gains,
            critical_speed_kmh=crit.speed_kmh, critical_speed_status=crit.status, critical_speed_text=str(crit),
            zeta_max_350=modes.zeta_max, hunting_frequency_350_hz=modes.hunting.frequency_hz,
            hunting_damping_ratio_350=modes.hunting.damping_ratio, paper=PAPER_VALUES.get(case.key, "")))
    report = LinearReport(params.to_dict(), float(settings.operating_speed_kmh), tuple(rows),
                          ("root_loci.png", "zeta_max_vs_speed.png"), np.asarray(settings.curve_speeds_kmh),
                          np.array(curves), tuple(loci))
    if out is not None:
        report.save(out)
    return report


def _slug(name: str) -> str:
    return "".join(c if c.isalnum() else "_" for c in name).strip("_").replace("__", "_")
