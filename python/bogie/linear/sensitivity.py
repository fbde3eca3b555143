"""Exact first derivatives of the least-damped modes: what a gradient-based design or a calibration
needs of the stability index.

For each case the C++ core reports the ``modes`` least-damped modes (one of each conjugate pair,
by damping ratio, decreasing: the first is ``zeta_max``'s mode), and the derivatives of each
eigenvalue and damping ratio with respect to the gains ``k1..k4`` and to any parameters named, from
the right and left eigenvectors, ``d lambda = w^H dA v / w^H v`` (docs/optimization.md). Where two
modes share ``zeta_max`` the index has no gradient, but each mode has its own: an optimiser takes
each reported mode as a constraint of its own.
"""

from __future__ import annotations

import dataclasses
from typing import Sequence

import numpy as np

from bogie import _core
from bogie._internal.inputs import band_rad_per_s, integer, real, speeds_ms, threads as thread_count
from bogie._internal.result import Result
from bogie.linear.batch import core_params, is_scalar_call
from bogie.linear.model import Configuration, core_configuration, gains_array
from bogie.linear.parameters import PARAMETER_SPECS, BogieParameters
from bogie.linear.stability import DEFAULT_NEUTRAL_TOLERANCE

#: The gains as variables of the derivatives, with their units.
GAIN_VARIABLES: tuple[str, ...] = ("k1", "k2", "k3", "k4")
GAIN_UNITS: tuple[str, ...] = ("N/m", "N s/m", "N/m", "N s/m")
#: Modes reported per case by default: the least-damped few, enough for the active set of a design.
DEFAULT_MODES = 4


@dataclasses.dataclass(frozen=True)
class ModeSensitivities(Result):
    """The least-damped modes of one case (arrays without the first axis) or of a batch, and their
    derivatives (``sensitivities.json``; no figure).

    Modes run by damping ratio, decreasing; a case with fewer modes in the band has NaN in the rest.
    The derivatives are per unit of each variable: ``d_zeta[..., j, v]`` is d zeta_j / d variable v
    [1 / unit of v].
    """

    FILE = "sensitivities.json"
    COMPLEX = ("eigenvalues", "d_eigenvalues")

    variables: tuple[str, ...]  #: "k1".."k4", the parameters named, and "delay_s" for the delayed loop
    units: tuple[str, ...]      #: the unit of each variable
    eigenvalues: np.ndarray     #: (..., modes) [rad/s], Im >= 0
    zeta: np.ndarray            #: (..., modes) Re / |lambda| [-]
    d_eigenvalues: np.ndarray   #: (..., modes, variables) [rad/s per unit]
    d_zeta: np.ndarray          #: (..., modes, variables) [1 per unit]
    residuals: np.ndarray       #: (..., modes) |M(lambda) v| / |M(lambda)|_F: near 1e-16 at a root

    @property
    def zeta_max(self) -> float | np.ndarray:
        """The damping ratio of the least-damped mode [-]."""
        value = self.zeta[..., 0]
        return float(value) if np.ndim(value) == 0 else value

    @property
    def gradient(self) -> np.ndarray:
        """d zeta / d variable of the least-damped mode (``(..., variables)``): the gradient of
        ``zeta_max`` where that mode is the only one at the maximum."""
        return self.d_zeta[..., 0, :]

    def derivative(self, variable: str) -> np.ndarray:
        """d zeta / d ``variable`` of every reported mode (``(..., modes)``); ``ValueError`` naming the
        variables for an unknown one."""
        if variable not in self.variables:
            raise ValueError(f"no variable {variable!r}; variables: {', '.join(self.variables)}")
        return self.d_zeta[..., self.variables.index(variable)]

    def rows(self) -> list[tuple[str, str]]:
        zeta = np.atleast_2d(self.zeta)
        return [("cases", str(zeta.shape[0])), ("modes", str(zeta.shape[1])), ("variables", ", ".join(self.variables)),
                ("zeta_max", np.array2string(zeta[:, 0], precision=4, threshold=6))]


def parameter_indices(parameters: Sequence[str]) -> list[int]:
    """The indices in the parameter table of ``parameters`` (names); ``ValueError`` for an unknown one
    or one named twice."""
    names = [spec["name"] for spec in PARAMETER_SPECS]
    unknown = [p for p in parameters if p not in names]
    if unknown:
        raise ValueError(f"unknown parameter(s) {unknown}; parameters: {', '.join(names)}")
    if len(set(parameters)) != len(parameters):
        raise ValueError(f"parameters named twice: {list(parameters)}")
    return [names.index(p) for p in parameters]


def variables_of(parameters: Sequence[str], delayed: bool) -> tuple[tuple[str, ...], tuple[str, ...]]:
    """The variables and their units: the gains, ``parameters``, and the delay when ``delayed``."""
    units = {spec["name"]: spec["unit"] for spec in PARAMETER_SPECS}
    names = GAIN_VARIABLES + tuple(parameters) + (("delay_s",) if delayed else ())
    return names, GAIN_UNITS + tuple(units[p] for p in parameters) + (("s",) if delayed else ())


def from_arrays(arrays: tuple, parameters: Sequence[str], delayed: bool, scalar: bool) -> ModeSensitivities:
    """The result of the C++ batch's arrays (the first axis dropped for a single case)."""
    pick = (lambda a: a[0]) if scalar else (lambda a: a)  # noqa: E731 - one case or a batch
    values, zeta, d_values, d_zeta, residuals = (pick(np.asarray(a)) for a in arrays)
    variables, units = variables_of(parameters, delayed)
    return ModeSensitivities(variables, units, values, zeta, d_values, d_zeta, residuals)


def mode_sensitivities(
    params: BogieParameters | Sequence[BogieParameters] | None = None,
    speed_kmh: float | np.ndarray = 350.0,
    gains: Sequence[float] | np.ndarray | None = None,
    configuration: Configuration = "with_oscillators",
    parameters: Sequence[str] = (),
    modes: int = DEFAULT_MODES,
    band_hz: float | None = None,
    neutral_tolerance: float = DEFAULT_NEUTRAL_TOLERANCE,
    threads: int = 0,
) -> ModeSensitivities:
    """The least-damped modes of the undelayed loop and their exact derivatives.

    Parameters
    ----------
    params : BogieParameters or sequence of BogieParameters, optional
        The bogie (default: the default bogie), or one per case.
    speed_kmh : float or ndarray
        Speed [km/h], or one per case.
    gains : array_like, optional
        ``[k1, k2, k3, k4]`` (k1, k3 [N/m], k2, k4 [N s/m]) or ``(n, 4)``; ``None``: no feedback
        (the derivatives are then those at zero gains), the rule of :mod:`bogie.linear.control`.
    configuration : {"with_oscillators", "passive"}
        The oscillators attached or not; the passive bogie has zero derivatives by the gains.
    parameters : sequence of str
        Names of the parameter table (:data:`bogie.PARAMETER_SPECS`) to differentiate by, after
        the gains, per SI unit of each.
    modes : int
        Modes reported per case (1 to 1000), the least damped first.
    band_hz : float, optional
        Only modes with ``|Im lambda| / 2 pi`` up to this [Hz]; ``None``: all.
    neutral_tolerance : float
        Modes with ``|lambda|`` at or below this [rad/s] are left out, as in :func:`zeta_max`.
    threads : int
        Worker threads (0: all cores); the GIL is released.

    Returns
    -------
    ModeSensitivities
        Eigenvalues [rad/s], damping ratios and their derivatives; one case without the first axis.

    Raises
    ------
    ValueError
        Inputs out of their ranges (parameters, speed, gains, modes, band), an unknown parameter
        name, gains for the passive bogie.

    Examples
    --------
    >>> from bogie import PAPER_GAINS, BogieParameters
    >>> s = mode_sensitivities(BogieParameters().with_yaw_damper_fault(), 350.0, PAPER_GAINS,
    ...                        parameters=("equivalent_conicity",))
    >>> round(s.zeta_max, 4), s.variables[-1], round(float(s.derivative("equivalent_conicity")[0]), 4)
    (-0.1577, 'equivalent_conicity', 0.2215)
    """
    indices = parameter_indices(parameters)
    band = np.inf if band_hz is None else band_rad_per_s(band_hz)
    arrays = _core.linear.mode_sensitivities_batch(
        core_params(params if params is not None else BogieParameters()), speeds_ms(speed_kmh), gains_array(gains),
        core_configuration(configuration), integer(modes, "modes", 1, 1000), indices,
        real(neutral_tolerance, "neutral_tolerance"), band, thread_count(threads))
    return from_arrays(arrays, parameters, False, is_scalar_call(params, speed_kmh, gains))


__all__ = ["DEFAULT_MODES", "GAIN_UNITS", "GAIN_VARIABLES", "ModeSensitivities", "mode_sensitivities",
           "parameter_indices"]
