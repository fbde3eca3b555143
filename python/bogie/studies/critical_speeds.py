"""Linear critical speeds with and without the yaw-damper fault: passive, open loop and controlled."""

from __future__ import annotations

import dataclasses
from pathlib import Path

from bogie._internal.result import Result
from bogie.linear.control import Control
from bogie.linear.parameters import BogieParameters
from bogie.linear.stability import critical_speed
from bogie.studies.settings import Settings


@dataclasses.dataclass(frozen=True)
class CriticalSpeedSettings(Settings):
    """The speed range, the controlled case (if any) and which yaw-damper states to analyse."""

    speed_range_kmh: tuple[float, float] = (20.0, 800.0)  #: searched [km/h]
    control: Control | None = None  #: the controlled case (gains and delay); None: passive and open loop only
    fault_only: bool = False  #: only the faulty yaw damper (else the design state, then the fault)


@dataclasses.dataclass(frozen=True)
class CriticalSpeedRow:
    """One case: its yaw-damper state, what controls it, and its critical speed."""

    yaw_damper: str  #: "design" or "fault"
    case: str
    status: str  #: "found", "stable_throughout" or "unstable_at_lowest_speed"
    critical_speed_kmh: float | None  #: [km/h], None unless found
    text: str  #: the speed, or what was found instead


@dataclasses.dataclass(frozen=True)
class CriticalSpeeds(Result):
    """The critical speed of every case (``result.json``)."""

    cases: tuple[CriticalSpeedRow, ...]

    def controlled(self) -> CriticalSpeedRow:
        """The first controlled case; ``ValueError`` when there is none."""
        for row in self.cases:
            if row.case.startswith("controlled"):
                return row
        raise ValueError("these critical speeds have no controlled case")

    def rows(self) -> list[tuple[str, str]]:
        return [(f"{row.yaw_damper}, {row.case}", row.text) for row in self.cases]

    def table(self) -> str:
        """The cases as a text table."""
        width = max(len(r.case) for r in self.cases)
        lines = [f"{'yaw damper':<12}{'case':<{width + 2}}linear critical speed"]
        lines += [f"{r.yaw_damper:<12}{r.case:<{width + 2}}{r.text}" for r in self.cases]
        return "\n".join(lines)


def critical_speeds(params: BogieParameters, settings: CriticalSpeedSettings | None = None,
                    out: str | Path | None = None) -> CriticalSpeeds:
    """The linear critical speeds of the passive bogie, the open loop and the controlled one.

    Parameters
    ----------
    params : BogieParameters
        The bogie; each row sets the yaw damper's state (design, fault).
    settings : CriticalSpeedSettings, optional
        The speed range [km/h], the controlled case (gains and delay [s]) and the fault states.
    out : str or Path, optional
        Folder for ``result.json``.

    Returns
    -------
    CriticalSpeeds
        One row per case: the critical speed [km/h] or what was found instead.

    Raises
    ------
    ValueError
        A speed range or gain out of its range.

    Examples
    --------
    >>> from bogie import PAPER_GAINS, BogieParameters
    >>> from bogie.linear.control import Control
    >>> settings = CriticalSpeedSettings(control=Control.feedback(PAPER_GAINS, 0.015), fault_only=True)
    >>> critical_speeds(BogieParameters(), settings).controlled().text
    '401.5 km/h'
    """
    settings = settings or CriticalSpeedSettings()
    cases = [("passive bogie (no oscillators)", Control.passive()), ("oscillators, no control", Control.open_loop())]
    control = settings.control
    if control is not None and control.controlled:
        delay = f", delay {control.delay_s * 1e3:g} ms" if control.delay_s else ""
        cases.append((f"controlled, gains {list(control.gains)}{delay}", control))
    rows = []
    for fault in ([True] if settings.fault_only else [False, True]):
        for label, case in cases:
            result = critical_speed(params.with_yaw_damper_fault(fault), case.gains, case.configuration,
                                    tuple(settings.speed_range_kmh), delay_s=case.delay_s or None)
            rows.append(CriticalSpeedRow("fault" if fault else "design", label, result.status, result.speed_kmh,
                                         str(result)))
    speeds = CriticalSpeeds(tuple(rows))
    if out is not None:
        speeds.save(out)
    return speeds
