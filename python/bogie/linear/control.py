"""What acts on the bogie besides its suspension: the oscillators and their feedback.

"No control" has one meaning everywhere. Every entry point of the library that takes gains
follows one rule:

- ``gains``: the feedback gains ``[k1, k2, k3, k4]`` (or a batch of them); ``None`` is no
  feedback, the same loop as zero gains;
- ``configuration``: whether the two oscillators are attached: ``"with_oscillators"`` (the
  default everywhere, linear and nonlinear) or ``"passive"``, the bogie of 6 DOF without them,
  which takes no gains (``ValueError``);
- ``delay_s``: the feedback's delay [s], which needs gains (every function of :mod:`bogie.delay`
  refuses ``gains=None``, as :func:`bogie.nonlinear.simulate` refuses a delay without gains).

Nothing infers the configuration from the gains: the passive bogie is always asked for by name.
:class:`Control` bundles the three for one case, checks them together and derives the
configuration (:attr:`Control.configuration`); the studies hold a ``Control`` and pass its
``gains``, ``configuration`` and ``delay_s`` to the entry points:

- :meth:`Control.passive`: the bogie without the oscillators (the model of 6 DOF);
- :meth:`Control.open_loop`: the oscillators attached, no feedback (8 DOF, ``K_c = 0``);
- :meth:`Control.feedback`: the oscillators with the gains ``[k1, k2, k3, k4]`` and a delay.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Sequence

from bogie.linear.model import Configuration


@dataclasses.dataclass(frozen=True)
class Control:
    """The oscillators (attached or not), the feedback gains (``None``: none) and the control delay [s].

    Parameters
    ----------
    gains : tuple of 4 float, optional
        ``[k1, k2, k3, k4]``: k1, k3 on the relative displacement [N/m], k2, k4 on the absolute
        velocity [N s/m]; ``None``: no feedback.
    delay_s : float
        The feedback's delay [s], 0 without feedback.
    oscillators : bool
        The two oscillators attached (``False``: the passive bogie, which takes no gains).

    Raises
    ------
    ValueError
        Gains that are not 4 finite numbers, gains without oscillators, a negative or non-finite
        delay, a delay without gains.

    Examples
    --------
    >>> Control.passive().configuration, Control.open_loop().configuration
    ('passive', 'with_oscillators')
    >>> Control.feedback((1858, 40630, 1858, 40630), delay_s=0.015).describe()
    'gains [1858, 40630, 1858, 40630], delay 15 ms'
    >>> Control(delay_s=0.015)
    Traceback (most recent call last):
    ...
    ValueError: a delay of 0.015 s acts in the feedback: give gains
    """

    gains: tuple[float, float, float, float] | None = None  #: k1, k3 [N/m]; k2, k4 [N s/m]
    delay_s: float = 0.0  #: the feedback's delay [s]; 0 without feedback
    oscillators: bool = True  #: the two oscillators attached

    def __post_init__(self) -> None:
        if self.gains is not None:
            gains = tuple(float(g) for g in self.gains)
            if len(gains) != 4 or not all(math.isfinite(g) for g in gains):
                raise ValueError(f"gains must be 4 finite numbers [k1, k2, k3, k4], got {self.gains}")
            if not self.oscillators:
                raise ValueError("the passive bogie has no oscillators to feed back: gains need the oscillators")
            object.__setattr__(self, "gains", gains)
        delay = float(self.delay_s)
        if not (math.isfinite(delay) and delay >= 0.0):
            raise ValueError(f"delay_s = {self.delay_s} is outside the allowed range [0, inf) s")
        if delay > 0.0 and self.gains is None:
            raise ValueError(f"a delay of {delay:g} s acts in the feedback: give gains")
        object.__setattr__(self, "delay_s", delay)

    @classmethod
    def passive(cls) -> "Control":
        """The bogie without the oscillators and without control."""
        return cls(None, 0.0, False)

    @classmethod
    def open_loop(cls) -> "Control":
        """The oscillators attached, no feedback."""
        return cls(None, 0.0, True)

    @classmethod
    def feedback(cls, gains: Sequence[float], delay_s: float = 0.0) -> "Control":
        """The oscillators fed back with ``gains`` after ``delay_s`` [s]."""
        return cls(tuple(gains), delay_s, True)

    @property
    def configuration(self) -> Configuration:
        """The model: ``"with_oscillators"`` or ``"passive"``."""
        return "with_oscillators" if self.oscillators else "passive"

    @property
    def controlled(self) -> bool:
        """True with feedback gains."""
        return self.gains is not None

    def describe(self) -> str:
        """``"passive"``, ``"no control"`` or ``"gains [...]"`` with the delay."""
        if not self.oscillators:
            return "passive"
        if self.gains is None:
            return "no control"
        delay = f", delay {self.delay_s * 1e3:g} ms" if self.delay_s else ""
        return f"gains {[round(g) for g in self.gains]}{delay}"
