"""
Compiled core of bogie: model assembly and batch eigen-analysis (SI units).
"""
from __future__ import annotations
import collections.abc
import numpy
import numpy.typing
import typing
__all__: list[str] = ['BogieParameters', 'Configuration', 'ContactGeometry', 'CriticalSpeedResult', 'CriticalSpeedStatus', 'DEFAULT_DELAY_BAND', 'DEFAULT_DELAY_NODES', 'DEFAULT_NEUTRAL_TOLERANCE', 'Disturbance', 'DisturbanceKind', 'MAX_GAIN', 'MAX_SPEED_KMH', 'MIN_RESOLVED_DELAY', 'MIN_SPEED_KMH', 'SecondOrderModel', 'SimulationOptions', 'StateSpace', 'assemble', 'band_limited_index', 'chebyshev_differentiation', 'closed_loop', 'closed_loop_reordered', 'critical_speed', 'critical_speed_delayed', 'cta_full', 'cta_reduced', 'damping_ratio', 'delayed_index_batch', 'delayed_modes_batch', 'delayed_system_matrix', 'effective_yaw_damping', 'eigenvalues', 'eigenvalues_batch', 'flange_force', 'gain_matrix', 'history_nodes', 'modes_batch', 'nonlinear_derivative', 'oscillator_damping', 'oscillator_stiffness', 'output_matrix', 'output_matrix_full_state', 'parameter_specs', 'reorder_matrix', 'saturation_factor', 'simulate_batch', 'state_space', 'validate', 'zeta_max', 'zeta_max_batch']
class BogieParameters:
    """
    Numeric bogie parameters (SI), validated in C++.
    """
    yaw_damper_fault: bool
    def __init__(self, **kwargs) -> None:
        """
        Build from keyword values (unspecified ones take the defaults); raises ValueError.
        """
    @property
    def actuator_arm(self) -> float:
        """
        longitudinal distance from frame centre to each actuator (front +, rear -)
        """
    @actuator_arm.setter
    def actuator_arm(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def axle_load(self) -> float:
        """
        axle load (nonlinear model); each wheel carries W / 2 in the saturation law
        """
    @axle_load.setter
    def axle_load(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def conicity_quadratic(self) -> float:
        """
        conicity growth (nonlinear model): lambda(y) = lambda_e + lambda_2 y^2, half rolling-radius difference lambda(y) y
        """
    @conicity_quadratic.setter
    def conicity_quadratic(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def contact_semispacing(self) -> float:
        """
        half the distance between the wheel-rail contact points
        """
    @contact_semispacing.setter
    def contact_semispacing(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def equivalent_conicity(self) -> float:
        """
        wheel-rail equivalent conicity (linear model)
        """
    @equivalent_conicity.setter
    def equivalent_conicity(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def flange_clearance(self) -> float:
        """
        wheelset lateral dead band before flange contact (nonlinear model)
        """
    @flange_clearance.setter
    def flange_clearance(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def flange_stiffness(self) -> float:
        """
        lateral flange contact stiffness beyond the clearance (nonlinear model; 0: no flange)
        """
    @flange_stiffness.setter
    def flange_stiffness(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def frame_mass(self) -> float:
        """
        mass of the bogie frame
        """
    @frame_mass.setter
    def frame_mass(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def frame_yaw_inertia(self) -> float:
        """
        yaw moment of inertia of the bogie frame
        """
    @frame_yaw_inertia.setter
    def frame_yaw_inertia(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def friction_coefficient(self) -> float:
        """
        wheel-rail friction coefficient (nonlinear model); values above 1 are not physical and switch the saturation off in effect (the linear limit of the checks)
        """
    @friction_coefficient.setter
    def friction_coefficient(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def gravitational_lateral_stiffness(self) -> float:
        """
        gravitational lateral stiffness per wheelset (0: neglected)
        """
    @gravitational_lateral_stiffness.setter
    def gravitational_lateral_stiffness(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def gravitational_yaw_stiffness(self) -> float:
        """
        gravitational yaw stiffness per wheelset (0: neglected)
        """
    @gravitational_yaw_stiffness.setter
    def gravitational_yaw_stiffness(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def kalker_lateral(self) -> float:
        """
        Kalker lateral creep coefficient, per wheel
        """
    @kalker_lateral.setter
    def kalker_lateral(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def kalker_longitudinal(self) -> float:
        """
        Kalker longitudinal creep coefficient, per wheel
        """
    @kalker_longitudinal.setter
    def kalker_longitudinal(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def oscillator_arm(self) -> float:
        """
        longitudinal distance from frame centre to each oscillator mount (front +, rear -)
        """
    @oscillator_arm.setter
    def oscillator_arm(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def oscillator_damping_ratio(self) -> float:
        """
        oscillator suspension damping ratio (Eq. 11)
        """
    @oscillator_damping_ratio.setter
    def oscillator_damping_ratio(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def oscillator_frequency(self) -> float:
        """
        oscillator suspension natural frequency (Eq. 11)
        """
    @oscillator_frequency.setter
    def oscillator_frequency(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def oscillator_mass(self) -> float:
        """
        mass of each of the two additional oscillators
        """
    @oscillator_mass.setter
    def oscillator_mass(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def primary_lateral_semispacing(self) -> float:
        """
        half the lateral spacing of the primary longitudinal springs
        """
    @primary_lateral_semispacing.setter
    def primary_lateral_semispacing(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def primary_lateral_stiffness(self) -> float:
        """
        primary lateral stiffness per wheelset, both sides together
        """
    @primary_lateral_stiffness.setter
    def primary_lateral_stiffness(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def primary_longitudinal_stiffness(self) -> float:
        """
        primary longitudinal stiffness per wheelset, both sides together
        """
    @primary_longitudinal_stiffness.setter
    def primary_longitudinal_stiffness(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def secondary_lateral_damping(self) -> float:
        """
        secondary lateral damping per bogie
        """
    @secondary_lateral_damping.setter
    def secondary_lateral_damping(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def secondary_lateral_stiffness(self) -> float:
        """
        secondary lateral stiffness per bogie
        """
    @secondary_lateral_stiffness.setter
    def secondary_lateral_stiffness(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def secondary_longitudinal_stiffness(self) -> float:
        """
        secondary longitudinal stiffness per bogie, both sides together
        """
    @secondary_longitudinal_stiffness.setter
    def secondary_longitudinal_stiffness(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def semi_wheelbase(self) -> float:
        """
        half the wheelbase; wheelset 1 at +b (front), wheelset 2 at -b
        """
    @semi_wheelbase.setter
    def semi_wheelbase(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def wheel_radius(self) -> float:
        """
        nominal rolling radius
        """
    @wheel_radius.setter
    def wheel_radius(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def wheelset_mass(self) -> float:
        """
        mass of one wheelset
        """
    @wheelset_mass.setter
    def wheelset_mass(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def wheelset_yaw_inertia(self) -> float:
        """
        yaw moment of inertia of one wheelset
        """
    @wheelset_yaw_inertia.setter
    def wheelset_yaw_inertia(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def yaw_damper_fault_factor(self) -> float:
        """
        factor on c_sx in the faulty state (the paper: one fourth)
        """
    @yaw_damper_fault_factor.setter
    def yaw_damper_fault_factor(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def yaw_damper_semispacing(self) -> float:
        """
        half the lateral spacing of the yaw dampers and secondary longitudinal springs
        """
    @yaw_damper_semispacing.setter
    def yaw_damper_semispacing(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def yaw_damping(self) -> float:
        """
        yaw damping, design value, both yaw dampers together
        """
    @yaw_damping.setter
    def yaw_damping(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class Configuration:
    """
    Members:
    
      with_oscillators
    
      passive
    """
    __members__: typing.ClassVar[dict[str, Configuration]]
    passive: typing.ClassVar[Configuration]
    with_oscillators: typing.ClassVar[Configuration]
    @typing.overload
    def __eq__(self, other: Configuration) -> bool:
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
    def __ne__(self, other: Configuration) -> bool:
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
class SecondOrderModel:
    @property
    def control_input(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def disturbance_input(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def mass(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def suspension_damping(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def suspension_stiffness(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def wheel_rail_damping(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def wheel_rail_stiffness(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
class StateSpace:
    @property
    def A(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def B(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def F(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
class CriticalSpeedStatus:
    """
    Members:
    
      found
    
      stable_throughout
    
      unstable_at_lowest_speed
    """
    __members__: typing.ClassVar[dict[str, CriticalSpeedStatus]]
    found: typing.ClassVar[CriticalSpeedStatus]
    stable_throughout: typing.ClassVar[CriticalSpeedStatus]
    unstable_at_lowest_speed: typing.ClassVar[CriticalSpeedStatus]
    @typing.overload
    def __eq__(self, other: CriticalSpeedStatus) -> bool:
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
    def __ne__(self, other: CriticalSpeedStatus) -> bool:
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
class CriticalSpeedResult:
    @property
    def evaluations(self) -> int:
        ...
    @property
    def lower_speed(self) -> float:
        ...
    @property
    def node_spread(self) -> float:
        ...
    @property
    def speed(self) -> float:
        ...
    @property
    def status(self) -> CriticalSpeedStatus:
        ...
    @property
    def upper_speed(self) -> float:
        ...
class ContactGeometry:
    """
    Half rolling-radius difference rho(y) of a wheelset [m].
    """
    @staticmethod
    def from_parameters(params: BogieParameters) -> ContactGeometry:
        ...
    @staticmethod
    def polynomial(conicity_coefficients: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex]) -> ContactGeometry:
        ...
    @staticmethod
    def table(y: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], radius_difference: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"]) -> ContactGeometry:
        ...
    def conicity_at_centre(self) -> float:
        ...
    def half_radius_difference(self, y: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Any:
        ...
class DisturbanceKind:
    """
    Members:
    
      none
    
      impulse
    
      sine
    
      sampled
    """
    __members__: typing.ClassVar[dict[str, DisturbanceKind]]
    impulse: typing.ClassVar[DisturbanceKind]
    none: typing.ClassVar[DisturbanceKind]
    sampled: typing.ClassVar[DisturbanceKind]
    sine: typing.ClassVar[DisturbanceKind]
    @typing.overload
    def __eq__(self, other: DisturbanceKind) -> bool:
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
    def __ne__(self, other: DisturbanceKind) -> bool:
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
class Disturbance:
    kind: DisturbanceKind
    def __init__(self) -> None:
        ...
    def value(self, t: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Any:
        ...
    @property
    def amplitude(self) -> float:
        ...
    @amplitude.setter
    def amplitude(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def duration(self) -> float:
        ...
    @duration.setter
    def duration(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def frequency(self) -> float:
        ...
    @frequency.setter
    def frequency(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def sample_interval(self) -> float:
        ...
    @sample_interval.setter
    def sample_interval(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def samples(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @samples.setter
    def samples(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"]) -> None:
        ...
    @property
    def start(self) -> float:
        ...
    @start.setter
    def start(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class SimulationOptions:
    def __init__(self) -> None:
        ...
    @property
    def decimation(self) -> int:
        ...
    @decimation.setter
    def decimation(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def divergence_limit(self) -> float:
        ...
    @divergence_limit.setter
    def divergence_limit(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def duration(self) -> float:
        ...
    @duration.setter
    def duration(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def flange_margin(self) -> float:
        ...
    @flange_margin.setter
    def flange_margin(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def speed_rate(self) -> float:
        ...
    @speed_rate.setter
    def speed_rate(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def step(self) -> float:
        ...
    @step.setter
    def step(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def window(self) -> float:
        ...
    @window.setter
    def window(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
def assemble(params: BogieParameters, speed: typing.SupportsFloat | typing.SupportsIndex, config: Configuration) -> SecondOrderModel:
    ...
def band_limited_index(eigenvalues: typing.Annotated[numpy.typing.ArrayLike, numpy.complex128, "[m, 1]"], band: typing.SupportsFloat | typing.SupportsIndex, neutral_tolerance: typing.SupportsFloat | typing.SupportsIndex = 0.001) -> tuple[float, float, int]:
    ...
def chebyshev_differentiation(N: typing.SupportsInt | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
    ...
def closed_loop(state_space: StateSpace, params: BogieParameters, gains: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
    ...
def closed_loop_reordered(state_space: StateSpace, params: BogieParameters, gains: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
    ...
def critical_speed(params: BogieParameters, gains: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], config: Configuration, lowest: typing.SupportsFloat | typing.SupportsIndex, highest: typing.SupportsFloat | typing.SupportsIndex, grid_points: typing.SupportsInt | typing.SupportsIndex, speed_tolerance: typing.SupportsFloat | typing.SupportsIndex, neutral_tolerance: typing.SupportsFloat | typing.SupportsIndex = 0.001, threads: typing.SupportsInt | typing.SupportsIndex = 0) -> CriticalSpeedResult:
    ...
def critical_speed_delayed(params: BogieParameters, gains: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], delay: typing.SupportsFloat | typing.SupportsIndex, nodes: typing.SupportsInt | typing.SupportsIndex, band: typing.SupportsFloat | typing.SupportsIndex, form: str, lowest: typing.SupportsFloat | typing.SupportsIndex, highest: typing.SupportsFloat | typing.SupportsIndex, grid_points: typing.SupportsInt | typing.SupportsIndex, speed_tolerance: typing.SupportsFloat | typing.SupportsIndex, threads: typing.SupportsInt | typing.SupportsIndex = 0, check_nodes: typing.SupportsInt | typing.SupportsIndex = 0) -> CriticalSpeedResult:
    ...
def cta_full(A0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], A1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], tau: typing.SupportsFloat | typing.SupportsIndex, N: typing.SupportsInt | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
    ...
def cta_reduced(A0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], Bd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], Cd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], tau: typing.SupportsFloat | typing.SupportsIndex, N: typing.SupportsInt | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
    ...
def damping_ratio(eigenvalue: complex | typing.SupportsComplex | typing.SupportsFloat | typing.SupportsIndex) -> float:
    ...
def delayed_index_batch(params: collections.abc.Sequence[BogieParameters], speeds: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], gains: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], delays: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], nodes: typing.SupportsInt | typing.SupportsIndex, band: typing.SupportsFloat | typing.SupportsIndex, form: str, neutral_tolerance: typing.SupportsFloat | typing.SupportsIndex = 0.001, threads: typing.SupportsInt | typing.SupportsIndex = 0, check_nodes: typing.SupportsInt | typing.SupportsIndex = 0) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
    """
    Columns: zeta_max in the band, spectral abscissa in the band [1/s], roots in the band, and the index's spread against check_nodes nodes (NaN when check_nodes = 0).
    """
def delayed_modes_batch(params: collections.abc.Sequence[BogieParameters], speeds: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], gains: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], delays: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], nodes: typing.SupportsInt | typing.SupportsIndex, band: typing.SupportsFloat | typing.SupportsIndex, form: str, threads: typing.SupportsInt | typing.SupportsIndex = 0) -> list:
    """
    Per case: (eigenvalues, state part of the eigenvectors as columns).
    """
def delayed_system_matrix(params: collections.abc.Sequence[BogieParameters], speeds: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], gains: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], delays: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], index: typing.SupportsInt | typing.SupportsIndex, nodes: typing.SupportsInt | typing.SupportsIndex, band: typing.SupportsFloat | typing.SupportsIndex, form: str) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
    ...
def effective_yaw_damping(params: BogieParameters) -> float:
    """
    c_sx in use, with the fault factor applied when faulty [N s/m].
    """
def eigenvalues(A: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"]) -> typing.Annotated[numpy.typing.NDArray[numpy.complex128], "[m, 1]"]:
    ...
def eigenvalues_batch(params: collections.abc.Sequence[BogieParameters], speeds: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], gains: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], config: Configuration, threads: typing.SupportsInt | typing.SupportsIndex = 0) -> typing.Annotated[numpy.typing.NDArray[numpy.complex128], "[m, n]"]:
    ...
def flange_force(y: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], clearance: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], stiffness: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Any:
    ...
def gain_matrix(gains: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
    ...
def history_nodes(delay: typing.SupportsFloat | typing.SupportsIndex, count: typing.SupportsInt | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
    """
    The Chebyshev points theta_j on [-delay, 0] of a control history, from 0 down to -delay [s].
    """
def modes_batch(params: collections.abc.Sequence[BogieParameters], speeds: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], gains: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], config: Configuration, threads: typing.SupportsInt | typing.SupportsIndex = 0) -> tuple[numpy.typing.NDArray[numpy.complex128], numpy.typing.NDArray[numpy.complex128]]:
    """
    (eigenvalues (n, s), eigenvectors (n, s, s) with vectors[i][:, j] for eigenvalue j).
    """
def nonlinear_derivative(params: BogieParameters, config: Configuration, geometry: ContactGeometry, gains: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], delay: typing.SupportsFloat | typing.SupportsIndex, x: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], speed: typing.SupportsFloat | typing.SupportsIndex, u_delayed: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"], d: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
    """
    x' of the nonlinear model at one state.
    """
def oscillator_damping(params: BogieParameters) -> float:
    """
    c_o of Eq. 11 [N s/m].
    """
def oscillator_stiffness(params: BogieParameters) -> float:
    """
    k_o of Eq. 11 [N/m].
    """
def output_matrix(params: BogieParameters) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
    ...
def output_matrix_full_state(params: BogieParameters) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
    ...
def parameter_specs() -> list:
    """
    Name, symbol, unit, meaning, default and allowed range of every numeric parameter.
    """
def reorder_matrix() -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
    ...
def saturation_factor(force: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], limit: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Any:
    ...
def simulate_batch(params: collections.abc.Sequence[BogieParameters], speeds: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], gains: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], config: Configuration, delays: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], initial_states: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], geometry: ContactGeometry | None, disturbance: Disturbance, options: SimulationOptions, threads: typing.SupportsInt | typing.SupportsIndex = 0, initial_histories: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"] = ...) -> list:
    """
    RK4 runs of the nonlinear model, one per case; GIL released.
    """
def state_space(model: SecondOrderModel) -> StateSpace:
    ...
@typing.overload
def validate(params: BogieParameters) -> None:
    """
    Raise ValueError naming the first bad parameter.
    """
@typing.overload
def validate(options: SimulationOptions) -> None:
    """
    ValueError naming the first integration setting out of its range.
    """
@typing.overload
def validate(disturbance: Disturbance) -> None:
    """
    ValueError naming the first disturbance field out of its range.
    """
def zeta_max(eigenvalues: typing.Annotated[numpy.typing.ArrayLike, numpy.complex128, "[m, 1]"], neutral_tolerance: typing.SupportsFloat | typing.SupportsIndex = 0.001) -> float:
    ...
def zeta_max_batch(params: collections.abc.Sequence[BogieParameters], speeds: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], gains: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], config: Configuration, neutral_tolerance: typing.SupportsFloat | typing.SupportsIndex = 0.001, threads: typing.SupportsInt | typing.SupportsIndex = 0) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
    """
    zeta_max of every case (params, speeds [m/s], gains (n, 4) or (0, 4)), broadcasting size-1 inputs.
    """
DEFAULT_DELAY_BAND: float = 376.99111843077515
DEFAULT_DELAY_NODES: int = 20
DEFAULT_NEUTRAL_TOLERANCE: float = 0.001
MAX_GAIN: float = 1000000000.0
MAX_SPEED_KMH: float = 1500.0
MIN_RESOLVED_DELAY: float = 1e-06
MIN_SPEED_KMH: float = 1.0
