"""Input checks shared by every entry point: one message per kind of bad value, always ``ValueError``.

The allowed ranges of speeds, delays, gains and CTA nodes are the C++ core's (it checks them again;
its constants are read here, not copied); here they are checked first so that a Python caller sees
the value in the unit it gave (km/h, s) and so that an empty batch returns an empty result instead
of reaching the core.
"""

from __future__ import annotations

import math
import numbers
from typing import Any

import numpy as np

from bogie import _core
from bogie._internal.units import kmh_to_ms

MIN_SPEED_KMH: float = _core.linear.MIN_SPEED_KMH
MAX_SPEED_KMH: float = _core.linear.MAX_SPEED_KMH
#: The largest |gain| [N/m or N s/m] the core accepts.
MAX_GAIN: float = _core.linear.MAX_GAIN
SPEED_RANGE_TEXT = f"[{MIN_SPEED_KMH:g}, {MAX_SPEED_KMH:g}] km/h"
#: The Chebyshev node counts N the CTA accepts.
MIN_NODES: int = _core.delay.MIN_NODES
MAX_NODES: int = _core.delay.MAX_NODES
#: The CTA's forms by the names the library takes (``form="reduced"``): the core's enum's members.
CTA_FORMS: dict[str, Any] = dict(_core.delay.CtaForm.__members__)


def check_speed_kmh(value: Any, name: str = "speed_kmh") -> float:
    """One speed [km/h] as a float; ``ValueError`` naming it outside the model's range."""
    speed = real(value, name)
    if not MIN_SPEED_KMH <= speed <= MAX_SPEED_KMH:
        raise ValueError(f"{name} = {speed:g} km/h is outside the allowed range {SPEED_RANGE_TEXT} (the creep "
                         "damping grows as 1/v: below 1 km/h no eigen-solver resolves the model)")
    return speed


def speeds_ms(speed_kmh: Any, name: str = "speed_kmh") -> np.ndarray:
    """Speeds [km/h] (a scalar or a 1-D array, possibly empty) as m/s; ``ValueError`` naming a bad one."""
    speeds = np.atleast_1d(_floats(speed_kmh, name))
    if speeds.ndim != 1:
        raise ValueError(f"{name} must be a scalar or a 1-D array, got shape {np.shape(speed_kmh)}")
    for value in speeds:
        check_speed_kmh(value, name)
    return kmh_to_ms(speeds)


def delays_s(delay_s: Any, name: str = "delay_s") -> np.ndarray:
    """Delays [s] as a non-empty 1-D array; ``ValueError`` naming a negative or non-finite one."""
    delays = np.atleast_1d(_floats(delay_s, name))
    if delays.ndim != 1 or delays.size == 0:
        raise ValueError(f"{name} must be a scalar or a non-empty 1-D array, got shape {np.shape(delay_s)}")
    bad = ~(np.isfinite(delays) & (delays >= 0))
    if bad.any():
        raise ValueError(f"{name} = {delays[bad][0]} s is outside the allowed range [0, inf) s")
    return delays


def _floats(values: Any, name: str) -> np.ndarray:
    """``values`` as a float array; ``ValueError`` naming them for text or integers beyond a float."""
    try:
        return np.asarray(values, dtype=float)
    except (OverflowError, TypeError, ValueError):
        raise ValueError(f"{name} must be numbers (floats), got {values!r}") from None


def band_rad_per_s(band_hz: Any) -> float:
    """The frequency band of the delayed index, Hz to rad/s; ``ValueError`` unless positive."""
    band = real(band_hz, "band_hz", allow_infinite=True)
    if not band > 0:
        raise ValueError(f"band_hz = {band} is outside the allowed range (0, inf] Hz")
    return 2 * np.pi * band


def real(value: Any, name: str, allow_infinite: bool = False) -> float:
    """A real number (Python or NumPy, integer or float) as a float; ``ValueError`` naming it otherwise."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real):
        raise ValueError(f"{name} must be a number, got {value!r}")
    try:
        number = float(value)
    except OverflowError:
        raise ValueError(f"{name} = {value} is too large for a floating-point number") from None
    if math.isnan(number) or (math.isinf(number) and not allow_infinite):
        raise ValueError(f"{name} = {number} must be finite")
    return number


def integer(value: Any, name: str, low: int, high: int | None = None) -> int:
    """An integer in ``[low, high]`` (Python or NumPy integers, or floats with an integral value);
    ``ValueError`` naming it otherwise: 2.5 nodes is refused, not rounded."""
    allowed = f"[{low}, {'inf' if high is None else high}]"
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real):
        raise ValueError(f"{name} must be an integer in {allowed}, got {value!r}")
    if isinstance(value, numbers.Integral):
        number = int(value)
    elif math.isfinite(float(value)) and float(value).is_integer():
        number = int(value)
    else:
        raise ValueError(f"{name} = {value} must be an integer in {allowed}")
    if number < low or (high is not None and number > high):
        raise ValueError(f"{name} = {number} is outside the allowed range {allowed}")
    return number


def cta_nodes(value: Any, name: str = "nodes") -> int:
    """A CTA node count in ``[MIN_NODES, MAX_NODES]``."""
    return integer(value, name, MIN_NODES, MAX_NODES)


def cta_form(form: Any) -> "_core.delay.CtaForm":
    """The core's ``CtaForm`` of a form's name (``"reduced"`` or ``"full"``); ``ValueError`` otherwise."""
    if not isinstance(form, str) or form not in CTA_FORMS:
        raise ValueError(f"form must be one of {tuple(CTA_FORMS)}, got {form!r}")
    return CTA_FORMS[form]


def threads(value: Any) -> int:
    """A thread count (0: all cores)."""
    return integer(value, "threads", 0, 4096)
