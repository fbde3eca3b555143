"""The continuation of every case's hunting branch on the sweep engine (one task per case)."""

from __future__ import annotations

import dataclasses
import functools
from pathlib import Path
from typing import Any, Mapping, Sequence

from bogie.nonlinear.bifurcation import HUNTING_START_FACTOR, linear_critical_kmh
from bogie.nonlinear.continuation import Branch, continue_branch
from bogie.nonlinear.cases import NonlinearCase
from bogie.linear.parameters import BogieParameters
from bogie.sweep import Grid, Progress, run_sweep


@dataclasses.dataclass(frozen=True)
class NoBranch:
    """A case without a branch, and why (no Hopf point in the range, no cycle to start from)."""

    case: str
    reason: str


def _case(data: Mapping[str, Any]) -> NonlinearCase:
    return NonlinearCase(**{**data, "oscillator": tuple(data["oscillator"]) if data["oscillator"] else None,
                            "gains": tuple(data["gains"]) if data["gains"] else None})


def _branch_task(point: Mapping[str, Any], settings: Mapping[str, Any]) -> dict[str, Any]:
    """Sweep task: one case's branch from a stable cycle above its linear critical speed."""
    case = _case(settings["cases"][point["case"]])
    base = BogieParameters.from_dict(settings["base"])
    highest = settings["speed_range_kmh"][1]
    try:
        linear = linear_critical_kmh(case, base, highest)
        branch = continue_branch(case, base, start_speed_kmh=min(HUNTING_START_FACTOR * linear, 0.98 * highest),
                                 speed_range_kmh=tuple(settings["speed_range_kmh"]),
                                 steps_per_period=settings["steps_per_period"], linear_critical_kmh=linear)
    except ValueError as error:  # no Hopf point or no cycle to start from: reported, not raised
        return {"error": str(error)}
    return branch.to_dict()


def continuation_study(
    cases: Sequence[NonlinearCase],
    store: str | Path,
    base: BogieParameters | None = None,
    speed_range_kmh: tuple[float, float] = (100.0, 900.0),
    steps_per_period: int = 400,
    executor=None,
    progress: Progress | None = None,
) -> tuple[Branch | NoBranch, ...]:
    """Each case's branch (a :class:`Branch`), or why there is none (a :class:`NoBranch`), in the
    order of ``cases``."""
    base = base if base is not None else BogieParameters()
    settings = {"cases": {c.name: dataclasses.asdict(c) for c in cases}, "base": base.to_dict(),
                "speed_range_kmh": [float(v) for v in speed_range_kmh], "steps_per_period": int(steps_per_period)}
    result = run_sweep(functools.partial(_branch_task, settings=settings), Grid({"case": [c.name for c in cases]}),
                       store, header={"task": "bogie.continuation_study.branch", **settings}, executor=executor,
                       progress=progress)
    return tuple(NoBranch(case.name, data["error"]) if "error" in data else Branch.from_dict(data)
                 for case, data in zip(cases, result.results))
