"""
The delayed control: the CTA, its band-limited index and critical speed.
"""
from __future__ import annotations
import bogie._core.linear
import collections.abc
import numpy
import numpy.typing
import typing
__all__: list[str] = ['CtaForm', 'DEFAULT_BAND', 'DEFAULT_NODES', 'DelayIndex', 'MAX_NODES', 'MIN_NODES', 'MIN_RESOLVED_DELAY', 'RefinedRoot', 'band_limited_index', 'chebyshev_differentiation', 'critical_speed_delayed', 'cta_full', 'cta_reduced', 'delayed_index_batch', 'delayed_mode_sensitivities_batch', 'delayed_modes_batch', 'delayed_system_matrix', 'refine_delayed_root']
class CtaForm:
    """
    How the CTA meshes the delay: the delayed signal only, or the whole state.
    
    Members:
    
      reduced
    
      full
    """
    __members__: typing.ClassVar[dict[str, CtaForm]]
    full: typing.ClassVar[CtaForm]
    reduced: typing.ClassVar[CtaForm]
    @typing.overload
    def __eq__(self, other: CtaForm) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: CtaForm) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class DelayIndex:
    """
    Band-limited stability index of the roots of a delay system.
    """
    @property
    def roots_in_band(self) -> int:
        ...
    @property
    def spectral_abscissa(self) -> float:
        """
        [1/s]
        """
    @property
    def zeta_max(self) -> float:
        ...
class RefinedRoot:
    """
    A root of det(lambda I - A0 - A1 exp(-lambda tau)) = 0 by Newton.
    """
    @property
    def converged(self) -> bool:
        ...
    @property
    def iterations(self) -> int:
        ...
    @property
    def left(self) -> typing.Annotated[numpy.typing.NDArray[numpy.complex128], "[m, 1]"]:
        ...
    @property
    def residual(self) -> float:
        """
        |M v| / |M|_F
        """
    @property
    def right(self) -> typing.Annotated[numpy.typing.NDArray[numpy.complex128], "[m, 1]"]:
        ...
    @property
    def value(self) -> complex:
        """
        [rad/s]
        """
def band_limited_index(eigenvalues: typing.Annotated[numpy.typing.ArrayLike, numpy.complex128, "[m, 1]"], band: typing.SupportsFloat | typing.SupportsIndex, neutral_tolerance: typing.SupportsFloat | typing.SupportsIndex = 0.001) -> DelayIndex:
    ...
def chebyshev_differentiation(N: typing.SupportsInt | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
    ...
def critical_speed_delayed(params: bogie._core.linear.BogieParameters, gains: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], delay: typing.SupportsFloat | typing.SupportsIndex, nodes: typing.SupportsInt | typing.SupportsIndex, band: typing.SupportsFloat | typing.SupportsIndex, form: CtaForm, lowest: typing.SupportsFloat | typing.SupportsIndex, highest: typing.SupportsFloat | typing.SupportsIndex, grid_points: typing.SupportsInt | typing.SupportsIndex, speed_tolerance: typing.SupportsFloat | typing.SupportsIndex, threads: typing.SupportsInt | typing.SupportsIndex = 0, check_nodes: typing.SupportsInt | typing.SupportsIndex = 0) -> bogie._core.linear.CriticalSpeedResult:
    ...
def cta_full(A0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], A1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], tau: typing.SupportsFloat | typing.SupportsIndex, N: typing.SupportsInt | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
    ...
def cta_reduced(A0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], Bd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], Cd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], tau: typing.SupportsFloat | typing.SupportsIndex, N: typing.SupportsInt | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
    ...
def delayed_index_batch(params: collections.abc.Sequence[bogie._core.linear.BogieParameters], speeds: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], gains: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], delays: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], nodes: typing.SupportsInt | typing.SupportsIndex, band: typing.SupportsFloat | typing.SupportsIndex, form: CtaForm, neutral_tolerance: typing.SupportsFloat | typing.SupportsIndex = 0.001, threads: typing.SupportsInt | typing.SupportsIndex = 0, check_nodes: typing.SupportsInt | typing.SupportsIndex = 0) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
    """
    Columns: zeta_max in the band, spectral abscissa in the band [1/s], roots in the band, and the index's spread against check_nodes nodes (NaN when check_nodes = 0).
    """
def delayed_mode_sensitivities_batch(params: collections.abc.Sequence[bogie._core.linear.BogieParameters], speeds: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], gains: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], delays: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], nodes: typing.SupportsInt | typing.SupportsIndex, band: typing.SupportsFloat | typing.SupportsIndex, form: CtaForm, modes: typing.SupportsInt | typing.SupportsIndex, parameters: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex], neutral_tolerance: typing.SupportsFloat | typing.SupportsIndex = 0.001, threads: typing.SupportsInt | typing.SupportsIndex = 0) -> tuple:
    """
    Exact roots of the delayed loop (CTA roots refined by Newton): (eigenvalues (n, modes) [rad/s], zeta (n, modes), d_eigenvalues (n, modes, variables), d_zeta (n, modes, variables), residuals (n, modes)); modes by zeta, decreasing, NaN where a case has fewer; variables: k1..k4, then the parameters by index, then the delay [s]
    """
def delayed_modes_batch(params: collections.abc.Sequence[bogie._core.linear.BogieParameters], speeds: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], gains: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], delays: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], nodes: typing.SupportsInt | typing.SupportsIndex, band: typing.SupportsFloat | typing.SupportsIndex, form: CtaForm, threads: typing.SupportsInt | typing.SupportsIndex = 0) -> list[bogie._core.linear.Modes]:
    """
    Per case: the eigenvalues and the state part of the eigenvectors (columns).
    """
def delayed_system_matrix(params: collections.abc.Sequence[bogie._core.linear.BogieParameters], speeds: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], gains: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], delays: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], index: typing.SupportsInt | typing.SupportsIndex, nodes: typing.SupportsInt | typing.SupportsIndex, band: typing.SupportsFloat | typing.SupportsIndex, form: CtaForm) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
    ...
def refine_delayed_root(A0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], A1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], tau: typing.SupportsFloat | typing.SupportsIndex, guess: complex | typing.SupportsComplex | typing.SupportsFloat | typing.SupportsIndex, tolerance: typing.SupportsFloat | typing.SupportsIndex = 1e-13, max_iterations: typing.SupportsInt | typing.SupportsIndex = 30) -> RefinedRoot:
    ...
DEFAULT_BAND: float = 376.99111843077515
DEFAULT_NODES: int = 20
MAX_NODES: int = 400
MIN_NODES: int = 2
MIN_RESOLVED_DELAY: float = 1e-06
