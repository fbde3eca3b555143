"""Which gains? The paper gives one pair of gains (5 Hz / 0.5) and none for its other oscillators;
this study makes the choice a visible assumption with a spread.

For each oscillator it designs four sets of gains at the design speed without delay (the Eq. 13
least effort and the minimum-zeta_max end of the front, with free gains and with both actuators
alike, ``k1 = k3``, ``k2 = k4``, as the paper's single pair implies), takes the paper's own pair
too, and computes for each what the paper's gain-dependent statements need:
zeta_max at the design speed with and without the delay, the linear critical speeds with and
without it, and the largest zeta_max from 20 to 350 km/h with the delay (Fig. 9 e, f). It also
measures whether k1 matters at all: zeta_max of the paper's pair against the same pair with
k1 = k3 = 0.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np

from bogie._internal.result import Result, new_axes
from bogie.delay.cta import delayed_index
from bogie.design.eq13 import select_gains
from bogie.linear.model import PAPER_GAINS
from bogie.linear.parameters import BogieParameters, check_conditions
from bogie.linear.stability import PAPER_ROOT_LOCUS_SPEEDS_KMH, critical_speed, zeta_max
from bogie.studies.settings import Settings

#: The gain choices, in the order the report shows them.
CHOICES = ("paper's gains", "least effort", "least zeta_max", "symmetric", "symmetric least zeta_max")
#: Where the paper names an oscillator whose gains it does not give: 9 Hz / 0.9 (Figs. 9 e-f, 10 c),
#: 7 and 9 Hz / 0.5 (Fig. 11 e-f, text and caption).
PAPER_OSCILLATORS = ((5.0, 0.5), (9.0, 0.9), (7.0, 0.5), (9.0, 0.5))


@dataclasses.dataclass(frozen=True)
class GainChoicesSettings(Settings):
    """The oscillators, the design speed and the delay of the comparison."""

    oscillators: tuple[tuple[float, float], ...] = PAPER_OSCILLATORS  #: (f_o [Hz], xi_o [-]) pairs
    speed_kmh: float = 350.0  #: the design speed [km/h]
    delay_s: float = 0.015  #: the delay of the delayed figures [s]
    low_speeds_kmh: tuple[float, ...] = tuple(s for s in PAPER_ROOT_LOCUS_SPEEDS_KMH if s <= 350.0)  #: [km/h]


@dataclasses.dataclass(frozen=True)
class GainChoice:
    """One set of gains for one oscillator and what it gives."""

    frequency_hz: float  #: f_o [Hz]
    damping_ratio: float  #: xi_o [-]
    choice: str  #: one of :data:`CHOICES`
    gains: tuple[float, float, float, float]  #: k1, k3 [N/m]; k2, k4 [N s/m]
    zeta_max: float  #: at the design speed, no delay [-]
    zeta_max_delayed: float  #: at the design speed, with the delay [-]
    critical_kmh: float | None  #: linear critical speed without delay (None: stable up to 800 km/h)
    critical_delayed_kmh: float | None  #: with the delay
    worst_low_speed_delayed: float  #: the largest zeta_max over the low speeds, with the delay [-]

    @property
    def oscillator(self) -> str:
        """``"9hz-0.9"``."""
        return f"{self.frequency_hz:g}hz-{self.damping_ratio:g}"


@dataclasses.dataclass(frozen=True)
class GainChoices(Result):
    """Every gain choice of every oscillator (``gain_choices.json``, ``.png``)."""

    FILE = "gain_choices.json"
    FIGURE = "gain_choices.png"

    speed_kmh: float
    delay_s: float
    choices: tuple[GainChoice, ...]
    #: zeta_max of the paper's pair minus that of (0, 40,630, 0, 40,630), 5 Hz / 0.5, design speed [-]
    k1_influence: float

    def choice(self, oscillator: str, choice: str) -> GainChoice:
        """One oscillator's (``"9hz-0.9"``) choice; ``ValueError`` naming what there is."""
        for row in self.choices:
            if row.oscillator == oscillator and row.choice == choice:
                return row
        raise ValueError(f"no choice {choice!r} for {oscillator}; have "
                         f"{sorted({(r.oscillator, r.choice) for r in self.choices})}")

    def plot(self, ax=None):
        """Critical speeds without and with the delay, a group per oscillator; returns the figure."""
        fig, axes = new_axes(ax, 1, 2, size=(6.5, 4))
        oscillators = list(dict.fromkeys(r.oscillator for r in self.choices))
        for panel, delayed in zip(axes[0], (False, True)):
            for k, choice in enumerate(CHOICES):
                rows = [r for r in self.choices if r.choice == choice]
                x = [oscillators.index(r.oscillator) + 0.16 * (k - 2) for r in rows]
                y = [(r.critical_delayed_kmh if delayed else r.critical_kmh) or 800.0 for r in rows]
                panel.bar(x, y, width=0.16, label=choice)
            panel.set_xticks(range(len(oscillators)), oscillators)
            panel.set_ylabel("linear critical speed [km/h] (800: stable throughout)")
            panel.set_title(f"{self.delay_s * 1e3:g} ms" if delayed else "no delay")
            panel.legend(fontsize=7)
        fig.suptitle(f"Gain choices designed at {self.speed_kmh:g} km/h without delay")
        fig.tight_layout()
        return fig

    def rows(self) -> list[tuple[str, str]]:
        return [(f"{r.oscillator}, {r.choice}", f"gains {[round(g) for g in r.gains]}, zeta_max {r.zeta_max:.4f}, "
                 f"critical {r.critical_kmh} / {r.critical_delayed_kmh} km/h") for r in self.choices]


def _speed(result) -> float | None:
    return result.speed_kmh if result.status == "found" else None


def _evaluate(params: BogieParameters, frequency: float, ratio: float, choice: str, gains,
              settings: GainChoicesSettings) -> GainChoice:
    tau = settings.delay_s
    gains = tuple(float(g) for g in gains)
    low = delayed_index(params, np.asarray(settings.low_speeds_kmh), gains, tau, threads=1).zeta_max
    return GainChoice(
        frequency, ratio, choice, gains,
        float(zeta_max(params, settings.speed_kmh, gains)),
        float(delayed_index(params, settings.speed_kmh, gains, tau, threads=1).zeta_max),
        _speed(critical_speed(params, gains)), _speed(critical_speed(params, gains, delay_s=tau)),
        float(np.max(low)))


def gain_choices(params: BogieParameters, settings: GainChoicesSettings | None = None,
                 out: str | Path | None = None) -> GainChoices:
    """The paper's gain-dependent numbers under each gain choice, for each oscillator.

    Parameters
    ----------
    params : BogieParameters
        The bogie (the paper's designs use the faulty one); each oscillator replaces its f_o, xi_o.
    settings : GainChoicesSettings, optional
        The oscillators, design speed [km/h], delay [s] and low speeds [km/h].
    out : str or Path, optional
        Folder for ``gain_choices.json`` and ``gain_choices.png``.

    Returns
    -------
    GainChoices
        One row per (oscillator, choice), and k1's influence at the paper's condition.

    Raises
    ------
    ValueError
        An oscillator, speed or delay out of its range.
    """
    settings = settings or GainChoicesSettings()
    if not settings.delay_s > 0:
        raise ValueError(f"delay_s must be > 0 s, got {settings.delay_s!r}")
    cases = [params.replace(oscillator_frequency=f, oscillator_damping_ratio=r) for f, r in settings.oscillators]
    check_conditions(params, [{"oscillator_frequency": f, "oscillator_damping_ratio": r, "speed_kmh": s}
                              for f, r in settings.oscillators for s in (settings.speed_kmh, *settings.low_speeds_kmh)])
    rows = []
    for case, (frequency, ratio) in zip(cases, settings.oscillators):
        free = select_gains(case, settings.speed_kmh, method="gradient", threads=1)
        alike = select_gains(case, settings.speed_kmh, method="gradient", threads=1, symmetric=True)
        designs = {"paper's gains": PAPER_GAINS, "least effort": free.gains, "least zeta_max": free.gains_min,
                   "symmetric": alike.gains, "symmetric least zeta_max": alike.gains_min}
        rows += [_evaluate(case, frequency, ratio, name, designs[name], settings) for name in CHOICES]
    paper = params.replace(oscillator_frequency=5.0, oscillator_damping_ratio=0.5)
    without_k1 = (0.0, PAPER_GAINS[1], 0.0, PAPER_GAINS[3])
    influence = float(zeta_max(paper, settings.speed_kmh, PAPER_GAINS) - zeta_max(paper, settings.speed_kmh, without_k1))
    result = GainChoices(float(settings.speed_kmh), float(settings.delay_s), tuple(rows), influence)
    if out is not None:
        result.save(out)
    return result
