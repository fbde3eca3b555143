"""
Gain designs (least zeta_max, Eq. 13) by the SQP on the modes' sensitivities.
"""
from __future__ import annotations
import bogie._core.delay
import bogie._core.linear
import collections.abc
import numpy
import numpy.typing
import typing
__all__: list[str] = ['BACK_OFF_WINDOW', 'FEASIBILITY', 'GainCondition', 'least_effort_solutions', 'least_zeta_solutions', 'mode_set']
class GainCondition:
    """
    One design condition: the bogie, speed [m/s], design delays [s] (empty: none), the delayed roots' CTA (nodes, band [rad/s], form), the gain box, the modes per delay and whether both actuators have the same gains (k1 = k3, k2 = k4).
    """
    def __init__(self, params: bogie._core.linear.BogieParameters, speed: typing.SupportsFloat | typing.SupportsIndex, delays: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], nodes: typing.SupportsInt | typing.SupportsIndex, band: typing.SupportsFloat | typing.SupportsIndex, form: bogie._core.delay.CtaForm, neutral_tolerance: typing.SupportsFloat | typing.SupportsIndex, low: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[4, 1]"], high: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[4, 1]"], modes: typing.SupportsInt | typing.SupportsIndex, symmetric: bool = False) -> None:
        ...
    @property
    def guess_nodes(self) -> int:
        """
        Chebyshev nodes of the CTA that starts the exact delayed roots (and ranks screened starts): ceil(longest delay * band) + 2, at least 8 (or the index's nodes, if fewer), at most the index's nodes.
        """
def least_effort_solutions(condition: GainCondition, zeta_set: typing.SupportsFloat | typing.SupportsIndex, starts: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], max_iterations: typing.SupportsInt | typing.SupportsIndex, threads: typing.SupportsInt | typing.SupportsIndex = 0) -> tuple:
    """
    Eq. 13 from each start: min sum k_j^2 s.t. zeta_i(k) <= zeta_set, by the SQP. Returns (gains (n, 4), zeta_max (n,), SQP iterations (n,), mode-set evaluations (n,), converged (n,)), one end per start.
    """
def least_zeta_solutions(condition: GainCondition, starts: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], max_iterations: typing.SupportsInt | typing.SupportsIndex, threads: typing.SupportsInt | typing.SupportsIndex = 0) -> tuple:
    """
    The least zeta_max from each start: min t s.t. zeta_i(k) <= t, by the SQP. Returns (gains (n, 4), zeta_max (n,), SQP iterations (n,), mode-set evaluations (n,), converged (n,)), one end per start.
    """
def mode_set(condition: GainCondition, gains: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[4, 1]"]) -> tuple[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]]:
    """
    The condition's mode set at gains: (zeta (m,), d zeta / dk (m, 4)), every design delay's modes.
    """
BACK_OFF_WINDOW: float = 0.005
FEASIBILITY: float = 1e-06
