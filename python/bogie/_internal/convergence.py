"""The CTA's convergence check: a reported delayed index is solved at two node counts.

Shared by :mod:`bogie.linear.stability` (the delayed critical speed) and :mod:`bogie.delay`.
"""

from __future__ import annotations

import warnings

import numpy as np

from bogie._internal.inputs import MAX_NODES

#: A reported delayed index is also computed with this many more nodes (fewer at the top of the range).
CHECK_EXTRA_NODES = 10
#: The largest spread of zeta_max [-] between the two node counts taken as converged. Measured on the
#: faulty bogie at 350 km/h with the paper's gains: 4e-14 at 15 ms, 1e-8 at 0.5 s, 5e-4 at 1 s, 5e-2
#: at 2 s (N = 20 against 30): the roots the band holds outnumber what N nodes resolve once the
#: delay is long. 1e-6 is far below every difference the studies show and far above rounding.
CTA_SPREAD_TOLERANCE = 1e-6


class CtaConvergenceWarning(UserWarning):
    """A delayed index that changes with the number of CTA nodes by more than ``CTA_SPREAD_TOLERANCE``."""


def check_nodes_for(nodes: int) -> int:
    """The node count a result at ``nodes`` is checked against."""
    return nodes + CHECK_EXTRA_NODES if nodes + CHECK_EXTRA_NODES <= MAX_NODES else nodes - CHECK_EXTRA_NODES


def warn_unconverged(spread, nodes: int, where: str) -> None:
    """One :class:`CtaConvergenceWarning` naming the worst spread when any exceeds the tolerance."""
    spread = np.atleast_1d(np.asarray(spread, dtype=float))
    bad = spread > CTA_SPREAD_TOLERANCE
    if bad.any():
        warnings.warn(CtaConvergenceWarning(
            f"{where}: the delayed index is not converged in the CTA's nodes at {int(bad.sum())} of {spread.size} "
            f"case(s): zeta_max moves by up to {spread[bad].max():.2e} between N = {nodes} and "
            f"{check_nodes_for(nodes)} (tolerance {CTA_SPREAD_TOLERANCE:g}); long delays hold more roots in the "
            f"band than N nodes resolve: raise nodes (at most {MAX_NODES}) or shorten the delay"), stacklevel=3)
