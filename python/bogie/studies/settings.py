"""Settings of the paper's studies and their named presets.

Every study has a frozen settings dataclass deriving from :class:`Settings`. Its field defaults
are the paper's settings; :meth:`Settings.quick` (reduced grids and budgets, for a first look in
minutes) and :meth:`Settings.smoke` (the smallest grids that still give every headline number:
a check of the pipeline) are the other presets, :meth:`Settings.preset` picks one by name.
The presets live here, in the library: the command line and ``bogie reproduce`` only choose one.
"""

from __future__ import annotations

import dataclasses
from typing import Any, Callable, ContextManager, Protocol

from bogie.sweep import Progress

#: The named presets, from the paper's settings to the smallest.
LEVELS = ("paper", "quick", "smoke")


def check_level(level: str) -> str:
    """``level`` if it names a preset, else ``ValueError`` naming the presets."""
    if level not in LEVELS:
        raise ValueError(f"level must be one of {', '.join(LEVELS)}, got {level!r}")
    return level


class Settings:
    """Mixin of the studies' settings dataclasses: the presets and ``replace``.

    Examples
    --------
    >>> from bogie.studies.delay_figures import MassDelaySettings
    >>> MassDelaySettings.preset("quick").masses_kg, len(MassDelaySettings.paper().delays_s)
    ((10.0, 850.0), 21)
    >>> MassDelaySettings.quick().replace(masses_kg=(300.0,), gains=None).masses_kg
    (300.0,)
    >>> MassDelaySettings.preset("fast")
    Traceback (most recent call last):
    ...
    ValueError: level must be one of paper, quick, smoke, got 'fast'
    """

    @classmethod
    def paper(cls):
        """The paper's settings (the field defaults)."""
        return cls()

    @classmethod
    def quick(cls):
        """Reduced grids and budgets (the paper's unless a study reduces them)."""
        return cls.paper()

    @classmethod
    def smoke(cls):
        """The smallest settings that give every number (``quick`` unless a study reduces more)."""
        return cls.quick()

    @classmethod
    def preset(cls, level: str):
        """The preset named ``level`` (:data:`LEVELS`)."""
        return getattr(cls, check_level(level))()

    def replace(self, **changes: Any):
        """A copy with ``changes``; ``None`` values keep the current setting (as options left out)."""
        return dataclasses.replace(self, **{k: v for k, v in changes.items() if v is not None})


class ProgressFactory(Protocol):
    """Makes the progress callback of one named part of a study (a context manager that closes it)."""

    def __call__(self, description: str) -> ContextManager[Progress]: ...


class _Silent:
    def __init__(self, description: str) -> None:
        del description

    def __call__(self, done: int, total: int, best: float | None = None) -> None:
        pass

    def __enter__(self) -> "_Silent":
        return self

    def __exit__(self, *exc: object) -> None:
        pass


def progress_or_silent(progress: ProgressFactory | None) -> Callable[[str], ContextManager[Progress]]:
    """``progress``, or a factory of callbacks that say nothing."""
    return progress if progress is not None else _Silent
