"""Batches of cases: the parameter sets of a call, and whether it asked for one case or none.

Shared by the batch entry points (:mod:`bogie.linear.stability`, :mod:`bogie.delay.cta`,
:mod:`bogie.nonlinear.simulation`).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from bogie.linear.parameters import BogieParameters


def core_params(params: Any) -> list:
    """The C++ parameter sets of ``params``: ``None`` (the default bogie), one set or a sequence."""
    if params is None:
        return [BogieParameters()._core]
    if isinstance(params, BogieParameters):
        return [params._core]
    items = list(params)
    if not all(isinstance(p, BogieParameters) for p in items):
        raise ValueError("params must be a BogieParameters or a sequence of them")
    return [p._core for p in items]


def is_scalar_call(params: Any, speed_kmh: Any, gains: Any) -> bool:
    """True when one case was asked for (one parameter set, one speed, one gain vector or none)."""
    return ((params is None or isinstance(params, BogieParameters)) and np.ndim(speed_kmh) == 0
            and (gains is None or np.ndim(gains) == 1))


def is_empty_batch(params: Any, speed_kmh: Any, gains: Any = None, delays: Any = None) -> bool:
    """True when any input given as a batch holds no case: the call returns an empty result
    (``gains=None`` is no gains, not an empty batch)."""
    empty_params = (params is not None and not isinstance(params, BogieParameters) and hasattr(params, "__len__")
                    and len(params) == 0)  # an iterator is left whole for core_params
    empty_gains = gains is not None and np.ndim(gains) == 2 and np.shape(gains)[0] == 0
    return (empty_params or np.size(speed_kmh) == 0 or empty_gains
            or (delays is not None and np.ndim(delays) > 0 and np.size(delays) == 0))
