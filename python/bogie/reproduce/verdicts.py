"""How a headline row decides: agrees, differs, or not testable.

A comparison is only as good as what it compares. Three rules, applied by the readers of
:mod:`bogie.reproduce.numbers`:

- **Noise.** A value whose size is below the noise of what produced it decides nothing: a sign
  test (``< 0``, ``> 0``) or a curve's variation below :data:`DESIGN_NOISE` (values of optimised
  designs) or :data:`FIXED_NOISE` (values of fixed gains) is "not testable", with the measured value.
- **Intervals.** The argmin or argmax of a curve or map is reported as the interval of grid values
  within :data:`BAND` of the best, widened by half a grid step each side; it agrees when the paper's
  value (or range) meets it. An interval that spans the whole grid distinguishes nothing: "not
  testable".
- **Readings.** Where the paper is ambiguous (which gains a figure uses), each reading gives its
  own verdict; the row's verdict uses the one that :func:`chosen_reading` picks by a rule that
  never looks at the verdicts.
"""

from __future__ import annotations

from typing import Sequence

import numpy as np

from bogie._internal.convergence import CTA_SPREAD_TOLERANCE
from bogie.reproduce.summary import Reading

#: zeta_max of designs made by the optimiser scatters by this much between methods and starts:
#: the SQP's least zeta_max lies within 1e-3 of differential evolution's at all 50 random
#: conditions of bench/bench_eq13.py, the two worst 9.8e-4 and 8.3e-4 above it (docs/optimization.md).
DESIGN_NOISE = 1e-3
#: zeta_max of fixed gains: the band-limited index is accepted as converged in the CTA's nodes
#: to this (the delayed index's node check, bogie._internal.convergence).
FIXED_NOISE = CTA_SPREAD_TOLERANCE
#: Grid values whose zeta_max is within this of the best are read as equally good: a choice, five
#: times DESIGN_NOISE, below which a contour plot such as the paper's Fig. 7 tells no difference.
BAND = 0.005


def sign_verdict(value: float, expected: str, noise: float) -> tuple[str, str]:
    """``expected`` is ``"< 0"`` or ``"> 0"``; a value smaller than ``noise`` is not testable."""
    if expected not in ("< 0", "> 0"):
        raise ValueError(f"expected must be '< 0' or '> 0', got {expected!r}")
    if not np.isfinite(value):
        return "not testable", "not measured"
    if abs(value) < noise:
        return "not testable", f"|{value:.3g}| is below the noise {noise:g}"
    holds = value < 0 if expected == "< 0" else value > 0
    return ("agrees" if holds else "differs"), f"{value:.3g}"


def spread_verdict(values: np.ndarray, limit: float) -> tuple[float, str, str]:
    """A "no effect" statement: the spread (max - min) of ``values`` within ``limit`` agrees.

    The spread of values forced to one number (designs capped at zeta_set) is not a test: the
    caller says so (:func:`by_construction`)."""
    values = np.asarray(values, float)
    spread = float(np.ptp(values))
    return spread, ("agrees" if spread <= limit else "differs"), f"spread {spread:.3g} (limit {limit:g})"


def best_interval(grid: Sequence[float], values: Sequence[float], band: float = BAND,
                  maximise: bool = False) -> tuple[float, float, float, bool]:
    """The argmin (or argmax) of ``values`` over ``grid``: (best grid value, low, high, whole).

    ``low``-``high`` is the hull of the grid values within ``band`` of the best, widened by half a
    grid step each side (the grid's resolution); ``whole`` says it spans the whole grid."""
    grid, values = np.asarray(grid, float), np.asarray(values, float)
    if grid.shape != values.shape or grid.size == 0:
        raise ValueError(f"grid and values must have one shape, got {grid.shape} and {values.shape}")
    score = -values if maximise else values
    best = int(np.nanargmin(score))
    near = grid[score <= score[best] + band]
    step = float(np.min(np.diff(np.unique(grid)))) / 2 if grid.size > 1 else 0.0
    whole = bool(np.all(score <= score[best] + band))
    return float(grid[best]), float(near.min() - step), float(near.max() + step), whole


def interval_verdict(low: float, high: float, whole: bool, paper_low: float, paper_high: float | None = None,
                     spread: float | None = None, noise: float = 0.0) -> tuple[str, str]:
    """Agrees when the paper's value (``paper_low``, or the range to ``paper_high``) meets
    [``low``, ``high``]; not testable when the interval is the whole grid or the curve's
    ``spread`` is below ``noise``."""
    paper_high = paper_low if paper_high is None else paper_high
    shown = f"[{low:.4g}, {high:.4g}]"
    if spread is not None and spread < noise:
        return "not testable", f"the curve varies by {spread:.3g}, below the noise {noise:g}"
    if whole:
        return "not testable", f"every grid value is within {BAND:g} of the best: {shown}"
    meets = paper_low <= high and paper_high >= low
    return ("agrees" if meets else "differs"), f"as good as the best within {BAND:g}: {shown}"


def by_construction(why: str) -> tuple[str, str]:
    """The verdict of a statement that its reading makes true whatever the bogie."""
    return "not testable", f"holds by construction: {why}"


def chosen_reading(readings: Sequence[Sequence[Reading]]) -> int:
    """The reading a figure's rows use: the one under which the most of them are testable, the
    first among equals (the readers list the paper's own words first). ``readings[r][k]``: row
    ``r`` under reading ``k``. The verdicts themselves never enter."""
    counts = [sum(row[k].verdict != "not testable" for row in readings) for k in range(len(readings[0]))]
    return int(np.argmax(counts))  # argmax returns the first of equal counts
