"""The linear bogie model (paper Eq. 1-10) as NumPy arrays with named degrees of freedom."""

from __future__ import annotations

from typing import Literal, Sequence

import numpy as np

from bogie import _core
from bogie._internal.inputs import MAX_GAIN, check_speed_kmh
from bogie._internal.units import kmh_to_ms
from bogie.linear.parameters import BogieParameters

#: Degrees of freedom of the model with oscillators, in matrix order (the passive bogie: first six).
DOF_NAMES: tuple[str, ...] = ("y_w1", "phi_w1", "y_w2", "phi_w2", "y_f", "phi_f", "y_o1", "y_o2")
DOF_UNITS: tuple[str, ...] = ("m", "rad", "m", "rad", "m", "rad", "m", "m")
#: Outputs z of Eq. 9: oscillator displacement relative to its mount, and its absolute velocity.
OUTPUT_NAMES: tuple[str, ...] = ("z_rel_o1", "z_rel_o2", "v_o1", "v_o2")
INPUT_NAMES: tuple[str, ...] = ("u1", "u2")
#: The paper's gains at 350 km/h, 5 Hz, 0.5, 10 kg: [k1, k2, k3, k4] = [1858 N/m, 40630 N s/m] on
#: both actuators (k1, k3 on the relative displacement, k2, k4 on the absolute velocity).
PAPER_GAINS: tuple[float, float, float, float] = (1858.0, 40630.0, 1858.0, 40630.0)

Configuration = Literal["with_oscillators", "passive"]
_CONFIG = dict(_core.linear.Configuration.__members__)  # "with_oscillators", "passive"


def core_configuration(configuration: str) -> "_core.linear.Configuration":
    """The compiled enum for a configuration name; ``ValueError`` for an unknown one."""
    try:
        return _CONFIG[configuration]
    except KeyError:
        raise ValueError(f"configuration must be one of {sorted(_CONFIG)}, got {configuration!r}") from None


def state_names(configuration: str) -> tuple[str, ...]:
    """Names of the states ``x = [y; dy/dt]`` (Eq. 3) of a configuration.

    Parameters
    ----------
    configuration : {"with_oscillators", "passive"}
        ``"with_oscillators"``: the 8 DOF of ``DOF_NAMES``; ``"passive"``: the first 6 (no oscillators).

    Returns
    -------
    tuple of str
        The DOF names, then their rates (``"dy_w1/dt"``, ...): 16 names, or 12 for ``"passive"``.

    Raises
    ------
    ValueError
        An unknown configuration.

    Examples
    --------
    >>> names = state_names("passive")
    >>> len(names), names[0], names[6]
    (12, 'y_w1', 'dy_w1/dt')
    """
    core_configuration(configuration)  # validates the name
    dofs = DOF_NAMES[:6] if configuration == "passive" else DOF_NAMES
    return dofs + tuple(f"d{name}/dt" for name in dofs)


def gains_array(gains: Sequence[float] | np.ndarray | None) -> np.ndarray:
    """Gains as an ``(n, 4)`` float array (``(0, 4)`` for none); ``ValueError`` for other shapes."""
    if gains is None:
        return np.zeros((0, 4))
    array = np.asarray(gains, dtype=float)
    if array.ndim == 1:
        array = array[np.newaxis, :]
    if array.ndim != 2 or array.shape[1] != 4:
        raise ValueError(f"gains must have shape (4,) or (n, 4) [k1, k2, k3, k4], got {np.shape(gains)}")
    bad = ~(np.abs(array) <= MAX_GAIN)  # also NaN
    if bad.any():
        raise ValueError(f"gains = {array[bad][0]:g} is outside the allowed range [-{MAX_GAIN:g}, {MAX_GAIN:g}] "
                         "N/m (k1, k3) or N s/m (k2, k4) and must be finite")
    return array


class LinearModel:
    """The linear bogie at one speed.

    Parameters
    ----------
    params : BogieParameters, optional
        The bogie (default: the built-in one, design state).
    speed_kmh : float
        Running speed [km/h], > 0.
    configuration : {"with_oscillators", "passive"}
        ``"with_oscillators"``: 8 DOF ``DOF_NAMES``, 16 states ``x = [y; dy/dt]``;
        ``"passive"``: the bogie without oscillators, the first 6 DOF, 12 states.

    All matrices are NumPy arrays in SI units, in the DOF order of :attr:`dof_names`.
    """

    def __init__(
        self,
        params: BogieParameters | None = None,
        speed_kmh: float = 350.0,
        configuration: Configuration = "with_oscillators",
    ) -> None:
        self.params = params or BogieParameters()
        self.speed_kmh = check_speed_kmh(speed_kmh)
        self.configuration = configuration
        self._second = _core.linear.assemble(self.params._core, float(kmh_to_ms(speed_kmh)),
                                             core_configuration(configuration))
        self._ss = _core.linear.state_space(self._second)

    # -- Eq. 1 ------------------------------------------------------------------------------------
    @property
    def dof_names(self) -> tuple[str, ...]:
        return DOF_NAMES[: self.M.shape[0]]

    @property
    def state_names(self) -> tuple[str, ...]:
        """Names of the states x = [y; dy/dt] (Eq. 3)."""
        return state_names(self.configuration)

    @property
    def M(self) -> np.ndarray:
        """Mass matrix M_b (diagonal) [kg, kg m^2]."""
        return self._second.mass

    @property
    def K_b(self) -> np.ndarray:
        """Suspension stiffness (symmetric, from the potential energy)."""
        return self._second.suspension_stiffness

    @property
    def C_b(self) -> np.ndarray:
        """Suspension damping (symmetric, from the dissipation function)."""
        return self._second.suspension_damping

    @property
    def K_r(self) -> np.ndarray:
        """Wheel-rail stiffness (creep coupling of lateral and yaw; not symmetric)."""
        return self._second.wheel_rail_stiffness

    @property
    def C_r(self) -> np.ndarray:
        """Wheel-rail damping (diagonal, proportional to 1/v)."""
        return self._second.wheel_rail_damping

    @property
    def K(self) -> np.ndarray:
        """K = K_b + K_r."""
        return self.K_b + self.K_r

    @property
    def C(self) -> np.ndarray:
        """C = C_b + C_r."""
        return self.C_b + self.C_r

    @property
    def E(self) -> np.ndarray:
        """Control influence matrix (n_dof x 2): actuator forces on the frame, arms +l_e and -l_e."""
        return self._second.control_input

    @property
    def w(self) -> np.ndarray:
        """Disturbance influence vector [k_py, 0, k_py, 0, 0, ...] (d(t) is a displacement) [N/m]."""
        return self._second.disturbance_input

    # -- Eq. 2-10 ---------------------------------------------------------------------------------
    @property
    def A(self) -> np.ndarray:
        return self._ss.A

    @property
    def B(self) -> np.ndarray:
        return self._ss.B

    @property
    def F(self) -> np.ndarray:
        return self._ss.F

    def _require_oscillators(self, what: str) -> None:
        if self.configuration != "with_oscillators":
            raise ValueError(f"{what} needs configuration='with_oscillators'; this model is passive")

    @property
    def T(self) -> np.ndarray:
        """Reordering of Eq. 6-7, x_N = T x (permutation, T^-1 = T^T)."""
        self._require_oscillators("T")
        return _core.linear.reorder_matrix()

    @property
    def D(self) -> np.ndarray:
        """Output matrix of Eq. 9 on the subsystem states x_N1 (4 x 8)."""
        self._require_oscillators("D")
        return _core.linear.output_matrix(self.params._core)

    def subsystem(self) -> dict[str, np.ndarray]:
        """A_N11, A_N12, A_N21, A_N22, B_N1 and F_N2 of Eq. 7-8."""
        T = self.T
        AN, BN, FN = T @ self.A @ T.T, T @ self.B, T @ self.F
        return {
            "A_N11": AN[:8, :8], "A_N12": AN[:8, 8:], "A_N21": AN[8:, :8], "A_N22": AN[8:, 8:],
            "B_N1": BN[:8], "F_N2": FN[8:],
        }

    def closed_loop(self, gains: Sequence[float], reordered: bool = False) -> np.ndarray:
        """A_cl for u = -K_c z (Eq. 10); original state order unless ``reordered`` (x_N order)."""
        self._require_oscillators("the closed loop")
        k = gains_array(gains)
        if k.shape[0] != 1:
            raise ValueError(f"closed_loop takes one gain vector of 4 entries, got shape {np.shape(gains)}")
        build = _core.linear.closed_loop_reordered if reordered else _core.linear.closed_loop
        return build(self._ss, self.params._core, k[0])

    def control_force_matrix(self, gains: Sequence[float]) -> np.ndarray:
        """``-K_c D T_1`` (2 x 16): the actuator forces ``u = -K_c z`` [N] of a state ``x``."""
        self._require_oscillators("the control force")
        k = gains_array(gains)
        if k.shape[0] != 1:
            raise ValueError(f"control_force_matrix takes one gain vector of 4 entries, got shape {np.shape(gains)}")
        return -_core.linear.gain_matrix(k[0]) @ _core.linear.output_matrix_full_state(self.params._core)

    def to_control(self, gains: Sequence[float] | None = None):
        """A ``control.StateSpace`` (python-control, optional extra ``bogie[control]``).

        Open loop (``gains=None``): inputs ``u1, u2, d``; closed loop: input ``d``. Outputs are z of
        Eq. 9 (and ``u1, u2`` in closed loop) with the oscillators, the DOF displacements without.
        """
        try:
            import control
        except ImportError as error:  # pragma: no cover - depends on the environment
            raise ImportError("to_control needs python-control: pip install 'bogie[control]'") from error
        n = self.A.shape[0]
        if self.configuration == "passive":
            if gains is not None:
                raise ValueError("gains need configuration='with_oscillators'; this model is passive")
            C = np.eye(n)[: n // 2]
            outputs = list(self.dof_names)
        else:
            C = _core.linear.output_matrix_full_state(self.params._core)
            outputs = list(OUTPUT_NAMES)
        if gains is None:
            B = np.column_stack([self.B, self.F])
            inputs = [*INPUT_NAMES, "d"]
            Dff = np.zeros((C.shape[0], 3))
            A = self.A
        else:
            A = self.closed_loop(gains)
            B = self.F[:, np.newaxis]
            C = np.vstack([C, self.control_force_matrix(gains)])
            outputs += list(INPUT_NAMES)
            inputs = ["d"]
            Dff = np.zeros((C.shape[0], 1))
        return control.ss(A, B, C, Dff, inputs=inputs, outputs=outputs, states=list(self.state_names),
                          name=f"bogie_{self.configuration}_{self.speed_kmh:g}kmh")
