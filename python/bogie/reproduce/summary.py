"""What ``bogie reproduce`` found: one row per number the paper states, one record per step, and
the whole (``summary.json``)."""

from __future__ import annotations

import dataclasses
from typing import Any

from bogie._internal.result import Result


@dataclasses.dataclass(frozen=True)
class HeadlineRow:
    """A number (or statement) of the paper against ours, and whether they agree."""

    key: str  #: a short stable name of the row
    where: str  #: where the paper states it
    claim: str
    unit: str
    paper: float | None  #: the paper's value, None for a statement
    paper_text: str  #: the paper's value or statement as shown
    ours: float | None  #: None when it could not be measured
    difference: float | None  #: ours - paper
    tolerance: float | None  #: |difference| within this agrees
    agrees: bool
    reason: str  #: why they differ ("" when they agree)


@dataclasses.dataclass(frozen=True)
class StepRecord:
    """One step: its command, what its settings change, its figures, time, and its numbers or the error."""

    name: str
    title: str
    command: str  #: the equivalent ``bogie`` command, as typed in the output folder
    differs: str  #: what its settings change against the paper's
    figures: tuple[str, ...]
    seconds: float  #: computing time [s]
    numbers: tuple[HeadlineRow, ...] = ()
    error: str | None = None  #: why it failed (None: it did not)

    @property
    def failed(self) -> bool:
        return self.error is not None

    def to_dict(self) -> dict[str, Any]:
        """The fields, without ``error`` when it did not fail (as ``summary.json`` has it)."""
        data = {f.name: getattr(self, f.name) for f in dataclasses.fields(self)}
        data["numbers"] = [dataclasses.asdict(row) for row in self.numbers]
        data["figures"] = list(self.figures)
        if self.error is None:
            del data["error"]
        return data


@dataclasses.dataclass(frozen=True)
class Reproduction(Result):
    """The steps of a reproduction and every headline row (``summary.json``)."""

    FILE = "summary.json"

    level: str  #: "paper", "quick" or "smoke"
    parameters: dict[str, Any]  #: the bogie, SI
    steps: tuple[StepRecord, ...]
    headline: tuple[HeadlineRow, ...]
    seconds: float  #: computing time of the steps [s]

    @property
    def failed(self) -> list[str]:
        """The names of the steps that failed."""
        return [step.name for step in self.steps if step.failed]

    @property
    def agreeing(self) -> int:
        """How many headline rows agree."""
        return sum(row.agrees for row in self.headline)

    def rows(self) -> list[tuple[str, str]]:
        return [(row.claim, f"paper {row.paper_text}, ours {row.ours}: {'agrees' if row.agrees else 'differs'}")
                for row in self.headline]
