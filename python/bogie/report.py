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

from bogie._json import dumps
from bogie._atomic import save_figure, write_atomically
from bogie.model import PAPER_GAINS
from bogie.parameters import BogieParameters
from bogie.stability import critical_speed, modal_analysis, root_locus, zeta_max

#: What the paper states that these cases can be compared with (see docs/paper-comparison.md).
PAPER_VALUES = {
    ("fault", "controlled"): "critical speed 520 km/h (Fig. 9 b); zeta_max -0.15 at 350 km/h (section 4.1)",
    ("fault", "passive"): "critically stable at 350 km/h (section 3.2)",
}
OPERATING_SPEED_KMH = 350.0


@dataclasses.dataclass(frozen=True)
class Case:
    """One of the report's four cases: design or faulty yaw damping, passive or with the paper's gains."""

    name: str
    fault: bool
    controlled: bool

    @property
    def key(self) -> tuple[str, str]:
        return ("fault" if self.fault else "design", "controlled" if self.controlled else "passive")

    def arguments(self, params: BogieParameters) -> dict[str, Any]:
        """The keyword arguments of the stability functions for this case."""
        p = params.with_yaw_damper_fault(self.fault)
        if self.controlled:
            return {"params": p, "gains": PAPER_GAINS, "configuration": "with_oscillators"}
        return {"params": p, "gains": None, "configuration": "passive"}


CASES = (
    Case("design, passive", fault=False, controlled=False),
    Case("fault, passive", fault=True, controlled=False),
    Case("design, paper gains", fault=False, controlled=True),
    Case("fault, paper gains", fault=True, controlled=True),
)


def linear_report(
    params: BogieParameters | None = None,
    out_dir: str | Path = "bogie-report",
    progress: Callable[[str], None] | None = None,
) -> dict[str, Any]:
    """Run the four cases, write figures, ``summary.json`` and ``summary.md`` to ``out_dir``.

    Returns the summary dictionary. ``progress`` receives a line per step.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    params = params or BogieParameters()
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    say = progress or (lambda line: None)
    speeds = np.linspace(20.0, 600.0, 117)
    rows = []
    loci = []
    curves = []
    for case in CASES:
        say(f"{case.name}: critical speed, modes at {OPERATING_SPEED_KMH:g} km/h, root locus")
        args = case.arguments(params)
        crit = critical_speed(**args)
        modes = modal_analysis(speed_kmh=OPERATING_SPEED_KMH, **args)
        locus = root_locus(label=case.name, **args)
        locus.to_csv(out / f"root_locus_{_slug(case.name)}.csv")
        loci.append(locus)
        curves.append(zeta_max(speed_kmh=speeds, **args))
        rows.append({
            "case": case.name, "fault": case.fault, "controlled": case.controlled,
            "gains": list(PAPER_GAINS) if case.controlled else None,
            "critical_speed_kmh": crit.speed_kmh, "critical_speed_status": crit.status,
            "critical_speed_text": str(crit),
            "zeta_max_350": modes.zeta_max, "hunting_frequency_350_hz": modes.hunting.frequency_hz,
            "hunting_damping_ratio_350": modes.hunting.damping_ratio,
            "paper": PAPER_VALUES.get(case.key, ""),
        })

    fig, axes = plt.subplots(2, 2, figsize=(11, 8.5), sharex=True, sharey=True)
    for ax, locus in zip(axes.flat, loci):
        locus.plot(ax=ax, max_frequency_hz=40.0)
    fig.suptitle("Root loci, 30 speeds 20-600 km/h (cf. the paper's Fig. 9)")
    fig.tight_layout()
    save_figure(fig, out / "root_loci.png", dpi=120)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(7, 4.5))
    for case, curve in zip(CASES, curves):
        ax.plot(speeds, curve, label=case.name)
    ax.axhline(0.0, color="k", linewidth=0.8)
    ax.set_xlabel("speed [km/h]")
    ax.set_ylabel("zeta_max [-]")
    ax.set_title("Stability index against speed")
    ax.legend()
    fig.tight_layout()
    save_figure(fig, out / "zeta_max_vs_speed.png", dpi=120)
    plt.close(fig)

    summary = {"parameters": params.to_dict(), "operating_speed_kmh": OPERATING_SPEED_KMH, "cases": rows,
               "figures": ["root_loci.png", "zeta_max_vs_speed.png"]}
    write_atomically(out / "summary.json", dumps(summary, indent=2))
    write_atomically(out / "summary.md", summary_table(summary) + "\n")
    write_atomically(out / "parameters.toml", params.to_toml())
    return summary


def summary_table(summary: dict[str, Any]) -> str:
    """The summary as a Markdown table."""
    lines = [
        "| case | linear critical speed | zeta_max at 350 km/h | hunting at 350 km/h | the paper |",
        "|---|---|---|---|---|",
    ]
    for row in summary["cases"]:
        lines.append(f"| {row['case']} | {row['critical_speed_text']} | {row['zeta_max_350']:.4f} | "
                     f"{row['hunting_frequency_350_hz']:.2f} Hz, {row['hunting_damping_ratio_350']:.4f} | {row['paper'] or '-'} |")
    return "\n".join(lines)


def _slug(name: str) -> str:
    return "".join(c if c.isalnum() else "_" for c in name).strip("_").replace("__", "_")
