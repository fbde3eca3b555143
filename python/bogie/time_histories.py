"""Time histories of the nonlinear bogie at one speed (paper Fig. 10)."""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any, Sequence

import numpy as np

from bogie._atomic import write_atomically
from bogie._json import dumps
from bogie.nonlinear import ContactGeometry, Disturbance, Simulation, SimulationSettings, initial_state, simulate_many
from bogie.nonlinear_cases import NonlinearCase, require_gains
from bogie.parameters import BogieParameters

DEFAULT_SETTINGS = SimulationSettings(step_s=5e-4, duration_s=10.0, decimation=4, window_s=1.0)


@dataclasses.dataclass(frozen=True)
class TimeHistories:
    """One run per case from a lateral displacement of the front wheelset."""

    speed_kmh: float
    initial_m: float
    cases: tuple[NonlinearCase, ...]
    runs: tuple[Simulation, ...]
    window_s: float

    def summary(self) -> list[dict[str, Any]]:
        """Per case: how the run ended, the final amplitude and the envelope's growth rate. A run that
        stopped at a limit (diverged, flange exceeded) has neither (None) but the time and the state
        that crossed (``limit``); a growth rate is also None when a window's amplitude is exactly 0
        (the motion died out; JSON has no infinity)."""
        rows = []
        for case, run in zip(self.cases, self.runs):
            measured = run.completed and run.amplitude_m > 0 and run.previous_amplitude_m > 0
            grows = float(np.log(run.amplitude_m / run.previous_amplitude_m) / self.window_s) if measured else None
            rows.append({"case": case.name, "title": case.title, "gains": case.gains, "delay_s": case.delay_s,
                         "status": run.status, "end_time_s": run.end_time_s, "end": run.describe_end(),
                         "limit": run.limit.to_dict() if run.limit else None,
                         "final_amplitude_m": run.amplitude_m if run.completed else None,
                         "growth_rate_per_s": grows})
        return rows

    def save(self, folder: str | Path) -> None:
        """One CSV per case (time and every state, SI) and ``fig10.json`` (the summary)."""
        folder = Path(folder)
        folder.mkdir(parents=True, exist_ok=True)
        for case, run in zip(self.cases, self.runs):
            run.save_csv(folder / f"fig10_{case.name}.csv")
        write_atomically(folder / "fig10.json", dumps({"speed_kmh": self.speed_kmh, "initial_m": self.initial_m,
                                                       "cases": self.summary()}))

    def plot(self):
        """Fig. 10: y_w1 against time, one panel per group of cases; returns the figure."""
        import matplotlib.pyplot as plt

        panels = sorted({case.title.split(")")[0] + ")" for case in self.cases})
        fig, axes = plt.subplots(len(panels), 1, figsize=(7, 2.6 * len(panels)), squeeze=False)
        for case, run in zip(self.cases, self.runs):
            ax = axes[panels.index(case.title.split(")")[0] + ")"), 0]
            label = case.title.split(") ", 1)[-1] + ("" if run.completed else f" [{run.describe_end()}]")
            line, = ax.plot(run.times_s, run.state("y_w1") * 1e3, lw=0.8, label=label)
            if not run.completed:  # where it stopped: the run's last kept sample
                ax.plot(run.times_s[-1:], run.state("y_w1")[-1:] * 1e3, "x", color=line.get_color())
        for ax, panel in zip(axes[:, 0], panels):
            ax.set_ylabel("y_w1 [mm]")
            ax.set_title(f"{panel} {self.speed_kmh:g} km/h", fontsize=9, loc="left")
            ax.legend(fontsize=7, loc="upper right")
        axes[-1, 0].set_xlabel("time [s]")
        fig.tight_layout()
        return fig


def time_histories(
    cases: Sequence[NonlinearCase],
    base: BogieParameters | None = None,
    speed_kmh: float = 350.0,
    initial_m: float = 0.003,
    settings: SimulationSettings = DEFAULT_SETTINGS,
    disturbance: Disturbance | None = None,
    geometry: ContactGeometry | None = None,
) -> TimeHistories:
    """Fig. 10: every case at ``speed_kmh`` from ``y_w1 = initial_m`` (the rest at rest)."""
    base = base if base is not None else BogieParameters()
    runs = []
    require_gains(cases)
    for case in cases:
        runs.extend(simulate_many(case.params(base), speed_kmh, initial_state(case.configuration, initial_m), case.gains,
                                  case.delay_s, geometry=geometry, disturbance=disturbance, settings=settings))
    return TimeHistories(float(speed_kmh), float(initial_m), tuple(cases), tuple(runs), settings.window_s)
