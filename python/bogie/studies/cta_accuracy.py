"""The CTA's accuracy: its roots against Newton-refined roots of the delayed loop, by number of nodes."""

from __future__ import annotations

import dataclasses
from pathlib import Path

from bogie.delay.accuracy import CtaAccuracy, cta_accuracy
from bogie.linear.control import Control
from bogie.linear.model import PAPER_GAINS
from bogie.linear.parameters import BogieParameters
from bogie.studies.settings import Settings


@dataclasses.dataclass(frozen=True)
class CtaAccuracySettings(Settings):
    """The condition of the accuracy study: speed and the delayed control."""

    speed_kmh: float = 350.0  #: [km/h]
    control: Control = Control.feedback(PAPER_GAINS, 0.015)  #: the gains and the delay (> 0) [s]


def cta_accuracy_study(params: BogieParameters, settings: CtaAccuracySettings | None = None,
                       out: str | Path | None = None) -> CtaAccuracy:
    """The CTA's root error against Newton-refined roots, by number of nodes and form.

    Parameters
    ----------
    params : BogieParameters
        The bogie (the paper's study: the faulty one).
    settings : CtaAccuracySettings, optional
        The speed [km/h] and the delayed control (gains, delay > 0 s).
    out : str or Path, optional
        Folder for ``cta_accuracy.json``, ``cta_accuracy.csv`` and ``cta_accuracy.png``.

    Returns
    -------
    CtaAccuracy
        The largest relative root error of each form at each number of nodes.

    Raises
    ------
    ValueError
        No gains, or a delay that is not positive.
    """
    settings = settings or CtaAccuracySettings()
    if not settings.control.controlled:
        raise ValueError("the CTA's accuracy needs a delayed feedback: give gains and a delay")
    result = cta_accuracy(params, settings.speed_kmh, settings.control.gains, settings.control.delay_s)
    if out is not None:
        result.save(out)
    return result
