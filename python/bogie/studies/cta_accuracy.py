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
    """:func:`bogie.delay.accuracy.cta_accuracy` at the settings' condition (saved in ``out`` if given)."""
    settings = settings or CtaAccuracySettings()
    if not settings.control.controlled:
        raise ValueError("the CTA's accuracy needs a delayed feedback: give gains and a delay")
    result = cta_accuracy(params, settings.speed_kmh, settings.control.gains, settings.control.delay_s)
    if out is not None:
        result.save(out)
    return result
