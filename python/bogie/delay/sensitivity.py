"""Exact first derivatives of the delayed loop's least-damped roots.

The roots are the exact ones of ``det(lambda I - A0 - A1 exp(-lambda tau)) = 0``: the CTA's roots
in the band, refined by Newton's method (so the index here differs from the CTA's
:func:`bogie.delay.delayed_index` by the CTA's error, below 1e-6 at 20 nodes for the default
bogie). Their derivatives, by the gains, the parameters named and the delay itself, are
``d lambda = w^H (dA0 + e dA1 - lambda e A1 dtau) v / w^H (I + tau e A1) v``,
``e = exp(-lambda tau)`` (docs/optimization.md).
"""

from __future__ import annotations

from typing import Sequence

import numpy as np

from bogie import _core
from bogie._internal.inputs import band_rad_per_s, cta_form, cta_nodes, delays_s, integer, real, speeds_ms
from bogie._internal.inputs import threads as thread_count
from bogie.delay.cta import DEFAULT_BAND_HZ, DEFAULT_NODES
from bogie.linear.batch import core_params, is_scalar_call
from bogie.linear.model import gains_array
from bogie.linear.parameters import BogieParameters
from bogie.linear.sensitivity import DEFAULT_MODES, ModeSensitivities, from_arrays, parameter_indices
from bogie.linear.stability import DEFAULT_NEUTRAL_TOLERANCE


def delayed_mode_sensitivities(
    params: BogieParameters | Sequence[BogieParameters] | None = None,
    speed_kmh: float | np.ndarray = 350.0,
    gains: Sequence[float] | np.ndarray | None = None,
    delay_s: float | np.ndarray = 0.015,
    parameters: Sequence[str] = (),
    modes: int = DEFAULT_MODES,
    nodes: int = DEFAULT_NODES,
    band_hz: float = DEFAULT_BAND_HZ,
    form: str = "reduced",
    neutral_tolerance: float = DEFAULT_NEUTRAL_TOLERANCE,
    threads: int = 0,
) -> ModeSensitivities:
    """The least-damped exact roots of the delayed loop in the band, and their exact derivatives.

    Parameters
    ----------
    params : BogieParameters or sequence of BogieParameters, optional
        The bogie (default: the default bogie), or one per case.
    speed_kmh : float or ndarray
        Speed [km/h], or one per case.
    gains : array_like
        ``[k1, k2, k3, k4]`` (k1, k3 [N/m], k2, k4 [N s/m]) or ``(n, 4)``; a delay acts in the
        feedback, so ``None`` is refused (the rule of :mod:`bogie.linear.control`).
    delay_s : float or ndarray
        The feedback's delay [s], or one per case; below 1 us, the undelayed loop.
    parameters : sequence of str
        Names of the parameter table to differentiate by, after the gains; the delay comes last.
    modes : int
        Roots reported per case (1 to 1000), the least damped first.
    nodes : int
        Chebyshev nodes of the CTA whose roots start Newton's method.
    band_hz : float
        Only roots with ``|Im lambda| / 2 pi`` up to this [Hz], as the band-limited index.
    form : {"reduced", "full"}
        The CTA's form (the same roots).
    neutral_tolerance : float
        Roots with ``|lambda|`` at or below this [rad/s] are left out.
    threads : int
        Worker threads (0: all cores); the GIL is released.

    Returns
    -------
    ModeSensitivities
        Roots [rad/s], damping ratios and their derivatives (variables ``k1..k4``, the parameters,
        ``delay_s``); ``residuals`` near 1e-16 where Newton's method converged.

    Raises
    ------
    ValueError
        Inputs out of their ranges (parameters, speed, gains, delay, nodes, band, modes) or an
        unknown parameter name.

    Examples
    --------
    >>> from bogie import PAPER_GAINS, BogieParameters
    >>> s = delayed_mode_sensitivities(BogieParameters().with_yaw_damper_fault(), 350.0, PAPER_GAINS, 0.015)
    >>> round(s.zeta_max, 4), round(float(s.derivative("delay_s")[0]), 3)
    (-0.0607, 6.952)
    """
    indices = parameter_indices(parameters)
    arrays = _core.delay.delayed_mode_sensitivities_batch(
        core_params(params if params is not None else BogieParameters()), speeds_ms(speed_kmh), gains_array(gains),
        delays_s(delay_s), cta_nodes(nodes), band_rad_per_s(band_hz), cta_form(form), integer(modes, "modes", 1, 1000),
        indices, real(neutral_tolerance, "neutral_tolerance"), thread_count(threads))
    scalar = is_scalar_call(params, speed_kmh, gains) and np.ndim(delay_s) == 0
    return from_arrays(arrays, parameters, True, scalar)


__all__ = ["delayed_mode_sensitivities"]
