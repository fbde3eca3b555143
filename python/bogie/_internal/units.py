"""Units at the interface: the core works in m/s, users speak km/h (``speed_kmh``); lengths in
messages name millimetres beside metres, as the command options take mm."""

from __future__ import annotations

import numpy as np

KMH_PER_MS = 3.6


def kmh_to_ms(speed_kmh):
    """Speed in km/h to m/s (scalars or arrays)."""
    return np.asarray(speed_kmh, dtype=float) / KMH_PER_MS


def ms_to_kmh(speed):
    """Speed in m/s to km/h (scalars or arrays)."""
    return np.asarray(speed, dtype=float) * KMH_PER_MS


def metres_and_mm(value) -> str:
    """A length [m] as a message names it: ``0.003 m (3 mm)``."""
    return f"{value!r} m ({value * 1e3:g} mm)"
