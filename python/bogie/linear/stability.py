"""Stability of the linear bogie: modes, zeta_max, the hunting mode, critical speed, root loci.

The stability index of a mode is ``zeta = Re(lambda) / |lambda|`` (negative: stable) and
``zeta_max`` is the largest over all modes (Eq. 12). Eigenvalues with ``|lambda|`` at or below
``neutral_tolerance`` [rad/s] are neutral rigid-body modes (for example the free oscillator of
``f_o = 0``): their ratio is undefined, they are left out of ``zeta_max`` and counted apart.
All eigen-solves run in the C++ core, in batches spread over all cores.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any, Sequence

import numpy as np

from bogie import _core
from bogie._internal.atomic import write_atomically
from bogie._internal.result import Result
from bogie._internal.convergence import check_nodes_for, warn_unconverged
from bogie.linear.batch import core_params, is_empty_batch, is_scalar_call
from bogie._internal.inputs import (band_rad_per_s, check_speed_kmh, cta_nodes, delays_s, integer, real, speeds_ms,
                                    threads as thread_count)
from bogie._internal.units import kmh_to_ms, ms_to_kmh
from bogie.linear.model import DOF_NAMES, Configuration, core_configuration, gains_array
from bogie.linear.parameters import BogieParameters
from bogie.linear.tracking import describe, find_hunting, klingel_frequency_hz, participation, track

DEFAULT_NEUTRAL_TOLERANCE: float = _core.linear.DEFAULT_NEUTRAL_TOLERANCE
#: The paper's root-locus speeds (Fig. 9): 30 speeds from 20 to 600 km/h.
PAPER_ROOT_LOCUS_SPEEDS_KMH = np.linspace(20.0, 600.0, 30)


def _batch_args(params, speed_kmh, gains, configuration):
    return core_params(params), speeds_ms(speed_kmh), gains_array(gains), core_configuration(configuration)


def zeta_max(
    params: BogieParameters | Sequence[BogieParameters] | None = None,
    speed_kmh: float | np.ndarray = 350.0,
    gains: Sequence[float] | np.ndarray | None = None,
    configuration: Configuration = "with_oscillators",
    neutral_tolerance: float = DEFAULT_NEUTRAL_TOLERANCE,
    threads: int = 0,
) -> float | np.ndarray:
    """``zeta_max`` [-] of one case or of a batch.

    Any of ``params`` (a sequence), ``speed_kmh`` (an array) and ``gains`` (shape ``(n, 4)``) may
    hold n cases; size-1 inputs broadcast. One C++ call, all cores (``threads=0``), GIL released.
    ``gains=None`` is no feedback; ``configuration`` says whether the oscillators are attached (the
    rule of :mod:`bogie.linear.control`).

    Parameters
    ----------
    params : BogieParameters or sequence of BogieParameters, optional
        The bogie, or one per case (default: the built-in one, design state).
    speed_kmh : float or ndarray
        Vehicle speed [km/h], or a 1-D array of them; in [1, 1500] km/h.
    gains : sequence of 4 float or ndarray, optional
        ``[k1, k2, k3, k4]``: k1, k3 [N/m] on the relative displacement, k2, k4 [N s/m] on the
        absolute velocity; ``(n, 4)`` for one row per case. ``None`` (default): no feedback, the same
        loop as zero gains.
    configuration : {"with_oscillators", "passive"}
        ``"with_oscillators"`` (default): the two oscillators attached; ``"passive"``: the bogie of 6
        DOF without them, which takes no gains. The rule of :mod:`bogie.linear.control`.
    neutral_tolerance : float
        Eigenvalues with ``|lambda|`` at or below this [rad/s] are neutral and left out.
    threads : int
        Threads of the C++ batch; 0 (default): all cores.

    Returns
    -------
    float or ndarray
        ``zeta_max`` [-] (negative: stable): a float for a single case, else an array of shape
        ``(n,)`` (empty when any batch input is empty).

    Raises
    ------
    ValueError
        ``params`` that are not ``BogieParameters``; a speed outside [1, 1500] km/h or not a scalar or
        1-D array; gains not of shape ``(4,)`` or ``(n, 4)``, beyond +-1e9 or not finite; batch sizes
        that do not broadcast; an unknown configuration, or gains with ``"passive"``; a negative or NaN
        ``neutral_tolerance``; ``threads`` outside [0, 4096].

    Examples
    --------
    >>> from bogie import PAPER_GAINS, BogieParameters
    >>> fault = BogieParameters().with_yaw_damper_fault()
    >>> round(zeta_max(fault, 350.0), 4), round(zeta_max(fault, 350.0, PAPER_GAINS), 4)
    (0.0157, -0.1577)
    >>> zeta_max(fault, [200.0, 350.0, 500.0], PAPER_GAINS).round(4)
    array([-0.2057, -0.1577, -0.0113])
    """
    if is_empty_batch(params, speed_kmh, gains):
        return np.empty(0)
    result = _core.linear.zeta_max_batch(*_batch_args(params, speed_kmh, gains, configuration), neutral_tolerance,
                                         thread_count(threads))
    return float(result[0]) if is_scalar_call(params, speed_kmh, gains) else result


def eigenvalues(
    params: BogieParameters | Sequence[BogieParameters] | None = None,
    speed_kmh: float | np.ndarray = 350.0,
    gains: Sequence[float] | np.ndarray | None = None,
    configuration: Configuration = "with_oscillators",
    threads: int = 0,
) -> np.ndarray:
    """Eigenvalues [rad/s] of one case ``(s,)`` or of a batch ``(n, s)`` (broadcast as :func:`zeta_max`).

    Parameters
    ----------
    params : BogieParameters or sequence of BogieParameters, optional
        The bogie, or one per case (default: the built-in one, design state).
    speed_kmh : float or ndarray
        Vehicle speed [km/h], or a 1-D array of them; in [1, 1500] km/h.
    gains : sequence of 4 float or ndarray, optional
        ``[k1, k2, k3, k4]``: k1, k3 [N/m] on the relative displacement, k2, k4 [N s/m] on the
        absolute velocity; ``(n, 4)`` for one row per case. ``None`` (default): no feedback, the same
        loop as zero gains.
    configuration : {"with_oscillators", "passive"}
        ``"with_oscillators"`` (default): the two oscillators attached, 16 eigenvalues; ``"passive"``:
        the bogie of 6 DOF without them (12 eigenvalues), which takes no gains. The rule of
        :mod:`bogie.linear.control`.
    threads : int
        Threads of the C++ batch; 0 (default): all cores.

    Returns
    -------
    ndarray of complex
        The eigenvalues [rad/s]: ``(s,)`` for a single case, else ``(n, s)`` (``(0, s)`` when any
        batch input is empty); ``s`` is 16, or 12 for ``"passive"``.

    Raises
    ------
    ValueError
        As :func:`zeta_max`: bad ``params``, a speed outside [1, 1500] km/h, bad gains, batch sizes
        that do not broadcast, an unknown configuration or gains with ``"passive"``, bad ``threads``.

    Examples
    --------
    >>> eigenvalues(None, 350.0).shape, eigenvalues(None, [200.0, 350.0], configuration="passive").shape
    ((16,), (2, 12))
    """
    if is_empty_batch(params, speed_kmh, gains):
        return np.empty((0, 2 * (6 if configuration == "passive" else 8)), dtype=complex)
    result = _core.linear.eigenvalues_batch(*_batch_args(params, speed_kmh, gains, configuration),
                                            thread_count(threads))
    return result[0] if is_scalar_call(params, speed_kmh, gains) else result


def _masses(params: BogieParameters, configuration: str) -> np.ndarray:
    m = np.array([params.wheelset_mass, params.wheelset_yaw_inertia] * 2
                 + [params.frame_mass, params.frame_yaw_inertia] + [params.oscillator_mass] * 2)
    return m[:6] if configuration == "passive" else m


def hunting_index(params: BogieParameters, speed_kmh: float, values, vectors, configuration: str) -> int:
    """The index of the hunting mode among ``values`` (eigenvalues) with their ``vectors`` (columns)."""
    kinematic_hz = klingel_frequency_hz(float(kmh_to_ms(speed_kmh)), params.wheel_radius,
                                        params.contact_semispacing, max(params.equivalent_conicity, 1e-12))
    return find_hunting(values, vectors, _masses(params, configuration), kinematic_hz)


@dataclasses.dataclass(frozen=True)
class Mode:
    """One mode (one of each complex-conjugate pair)."""

    eigenvalue: complex  #: [rad/s]
    frequency_hz: float  #: damped frequency |Im(lambda)| / 2 pi [Hz]
    damping_ratio: float  #: Re(lambda) / |lambda| [-], 0 for a neutral mode
    description: str  #: its dominant DOF, or "hunting"
    shares: dict[str, float]  #: mass-weighted share of each DOF [-]
    neutral: bool  #: |lambda| <= neutral_tolerance


@dataclasses.dataclass(frozen=True)
class ModalAnalysis(Result):
    """Modes of the bogie at one speed, sorted by frequency (see :func:`modal_analysis`; ``modes.json``)."""

    FILE = "modes.json"

    speed_kmh: float
    configuration: str
    gains: tuple[float, ...] | None
    modes: tuple[Mode, ...]
    zeta_max: float
    hunting: Mode

    @property
    def stable(self) -> bool:
        return self.zeta_max < 0.0

    def table(self) -> str:
        """A readable table of the modes."""
        head = f"{'mode':<22}{'frequency [Hz]':>15}{'damping ratio':>15}{'Re [1/s]':>12}{'Im [rad/s]':>12}"
        lines = [head, "-" * len(head)]
        for mode in self.modes:
            lines.append(
                f"{mode.description:<22}{mode.frequency_hz:>15.3f}{mode.damping_ratio:>15.4f}"
                f"{mode.eigenvalue.real:>12.3f}{mode.eigenvalue.imag:>12.3f}"
            )
        verdict = "stable" if self.stable else "UNSTABLE"
        lines.append(f"zeta_max = {self.zeta_max:.4f} ({verdict}); hunting: {self.hunting.frequency_hz:.3f} Hz, "
                     f"damping ratio {self.hunting.damping_ratio:.4f}")
        return "\n".join(lines)

    def to_dict(self) -> dict[str, Any]:
        """Every field, JSON-ready (each eigenvalue as its [re, im] pair)."""
        def mode_dict(mode: Mode) -> dict[str, Any]:
            return {**dataclasses.asdict(mode), "eigenvalue": [mode.eigenvalue.real, mode.eigenvalue.imag]}

        return {
            "speed_kmh": self.speed_kmh, "configuration": self.configuration,
            "gains": list(self.gains) if self.gains else None, "zeta_max": self.zeta_max,
            "hunting": mode_dict(self.hunting), "modes": [mode_dict(m) for m in self.modes],
        }

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> "ModalAnalysis":
        def mode(values: dict[str, Any]) -> Mode:
            return Mode(**{**values, "eigenvalue": complex(*values["eigenvalue"])})

        return cls(float(data["speed_kmh"]), data["configuration"], tuple(data["gains"]) if data["gains"] else None,
                   tuple(mode(m) for m in data["modes"]), float(data["zeta_max"]), mode(data["hunting"]))

    def rows(self) -> list[tuple[str, str]]:
        return [(m.description, f"{m.frequency_hz:.3f} Hz, damping ratio {m.damping_ratio:.4f}") for m in self.modes]


def modal_analysis(
    params: BogieParameters | None = None,
    speed_kmh: float = 350.0,
    gains: Sequence[float] | None = None,
    configuration: Configuration = "with_oscillators",
    neutral_tolerance: float = DEFAULT_NEUTRAL_TOLERANCE,
) -> ModalAnalysis:
    """Every mode at ``speed_kmh``: frequency, damping ratio, dominant DOF, and the hunting mode.

    The hunting mode is the least-damped oscillation dominated by the wheelsets at a kinematic
    frequency (see :func:`bogie.linear.tracking.find_hunting`).

    Parameters
    ----------
    params : BogieParameters, optional
        The bogie (default: the built-in one, design state).
    speed_kmh : float
        Vehicle speed [km/h], in [1, 1500] km/h.
    gains : sequence of 4 float, optional
        ``[k1, k2, k3, k4]``: k1, k3 [N/m] on the relative displacement, k2, k4 [N s/m] on the
        absolute velocity. ``None`` (default): no feedback, the same loop as zero gains.
    configuration : {"with_oscillators", "passive"}
        ``"with_oscillators"`` (default): the two oscillators attached; ``"passive"``: the bogie of 6
        DOF without them, which takes no gains. The rule of :mod:`bogie.linear.control`.
    neutral_tolerance : float
        Modes with ``|lambda|`` at or below this [rad/s] are neutral (damping ratio 0) and left out of
        ``zeta_max``.

    Returns
    -------
    ModalAnalysis
        One :class:`Mode` per complex-conjugate pair (eigenvalue [rad/s], frequency [Hz], damping
        ratio [-], DOF shares), sorted by frequency; ``zeta_max`` [-] and the hunting mode.

    Raises
    ------
    ValueError
        A speed outside [1, 1500] km/h, bad gains, an unknown configuration or gains with
        ``"passive"``, a negative ``neutral_tolerance`` or one that leaves no eigenvalue.

    Examples
    --------
    >>> from bogie import PAPER_GAINS, BogieParameters
    >>> modes = modal_analysis(BogieParameters().with_yaw_damper_fault(), 350.0, PAPER_GAINS)
    >>> round(modes.zeta_max, 4), round(modes.hunting.frequency_hz, 2), modes.stable
    (-0.1577, 6.46, True)
    """
    params = params or BogieParameters()
    if not real(neutral_tolerance, "neutral_tolerance") >= 0.0:
        raise ValueError(f"neutral_tolerance = {neutral_tolerance:g} is outside the allowed range [0, inf) rad/s")
    if not isinstance(params, BogieParameters) or np.ndim(speed_kmh) != 0 or (gains is not None and np.ndim(gains) != 1):
        raise ValueError("modal_analysis is one case: params one BogieParameters, speed_kmh a number, gains one set "
                         f"[k1, k2, k3, k4] (got {type(params).__name__}, shapes {np.shape(speed_kmh)}, "
                         f"{np.shape(gains)}); eigenvalues() and zeta_max() take batches")
    values, vectors = _core.linear.modes_batch(*_batch_args(params, speed_kmh, gains, configuration), 1)
    values, vectors = values[0], vectors[0]
    hunting_j = hunting_index(params, speed_kmh, values, vectors, configuration)
    shares = participation(vectors, _masses(params, configuration))
    names = DOF_NAMES[: shares.shape[0]]
    modes = []
    hunting = None
    for j in range(values.size):
        lam = complex(values[j])
        if lam.imag < 0.0:
            continue
        neutral = abs(lam) <= neutral_tolerance
        mode = Mode(
            eigenvalue=lam, frequency_hz=abs(lam.imag) / (2 * np.pi),
            damping_ratio=0.0 if neutral else lam.real / abs(lam),
            description="hunting" if j == hunting_j else describe(shares[:, j]),
            shares={name: float(share) for name, share in zip(names, shares[:, j])}, neutral=neutral,
        )
        modes.append(mode)
        if j == hunting_j:
            hunting = mode
    modes.sort(key=lambda m: (m.frequency_hz, m.damping_ratio))
    return ModalAnalysis(
        speed_kmh=float(speed_kmh), configuration=configuration,
        gains=tuple(float(g) for g in gains) if gains is not None else None,
        modes=tuple(modes), zeta_max=float(_core.linear.zeta_max(values, neutral_tolerance)), hunting=hunting,
    )


def hunting_mode_shape(
    params: BogieParameters | None = None,
    speed_kmh: float = 350.0,
    gains: Sequence[float] | None = None,
    configuration: Configuration = "with_oscillators",
) -> np.ndarray:
    """The hunting mode's eigenvector (undelayed linear model), scaled so that its ``y_w1`` entry
    is 1: ``amplitude * shape.real`` is a state of the hunting motion with ``y_w1 = amplitude``."""
    params = params or BogieParameters()
    values, vectors = _core.linear.modes_batch(*_batch_args(params, speed_kmh, gains, configuration), 1)
    values, vectors = values[0], vectors[0]
    vector = vectors[:, hunting_index(params, speed_kmh, values, vectors, configuration)]
    return vector / vector[0]


@dataclasses.dataclass(frozen=True)
class CriticalSpeed(Result):
    """Result of :func:`critical_speed` (``critical_speed.json``). ``speed_kmh`` is ``None`` unless
    ``status == "found"``."""

    FILE = "critical_speed.json"

    status: str  #: "found", "stable_throughout" or "unstable_at_lowest_speed"
    speed_kmh: float | None
    bracket_kmh: tuple[float, float]
    speed_range_kmh: tuple[float, float]
    evaluations: int
    node_spread: float | None = None  #: with a delay: the CTA's index spread at the answer (N vs N + 10)

    def __str__(self) -> str:
        lo, hi = self.speed_range_kmh
        if self.status == "found":
            return f"{self.speed_kmh:.1f} km/h"
        if self.status == "stable_throughout":
            return f"stable up to {hi:g} km/h"
        return f"unstable already at {lo:g} km/h"


def critical_speed(
    params: BogieParameters | None = None,
    gains: Sequence[float] | None = None,
    configuration: Configuration = "with_oscillators",
    speed_range_kmh: tuple[float, float] = (20.0, 800.0),
    grid_points: int = 80,
    tolerance_kmh: float = 0.01,
    neutral_tolerance: float = DEFAULT_NEUTRAL_TOLERANCE,
    delay_s: float | None = None,
    nodes: int = _core.delay.DEFAULT_NODES,
    band_hz: float = _core.delay.DEFAULT_BAND / (2 * np.pi),
) -> CriticalSpeed:
    """Linear critical speed: the lowest speed in ``speed_range_kmh`` at which any mode reaches zeta = 0.

    ``zeta_max`` on ``grid_points`` speeds (one batch), then bisection of the first bracket to
    ``tolerance_kmh``. A crossing and recrossing inside one grid interval would be missed: the grid
    spacing (10 km/h by default) is far below the width of any stability window of this model.
    With ``delay_s`` [s] (needs gains), the index is the band-limited one of the delayed loop's CTA
    (``nodes``, ``band_hz``; see :mod:`bogie.delay`).

    Parameters
    ----------
    params : BogieParameters, optional
        The bogie (default: the built-in one, design state).
    gains : sequence of 4 float, optional
        ``[k1, k2, k3, k4]``: k1, k3 [N/m] on the relative displacement, k2, k4 [N s/m] on the
        absolute velocity. ``None`` (default): no feedback, the same loop as zero gains.
    configuration : {"with_oscillators", "passive"}
        ``"with_oscillators"`` (default): the two oscillators attached; ``"passive"``: the bogie of 6
        DOF without them, which takes no gains. The rule of :mod:`bogie.linear.control`.
    speed_range_kmh : tuple of 2 float
        The lowest and highest speed searched [km/h], each in [1, 1500] km/h.
    grid_points : int
        Speeds of the first grid, in [2, 100000].
    tolerance_kmh : float
        Width of the final bracket [km/h], > 0.
    neutral_tolerance : float
        Eigenvalues with ``|lambda|`` at or below this [rad/s] are neutral and left out (undelayed
        loop only).
    delay_s : float, optional
        The feedback's delay [s], which needs gains (and the oscillators); ``None`` (default): no delay.
    nodes : int
        Chebyshev nodes N of the CTA, in [2, 400] (with ``delay_s`` only).
    band_hz : float
        The band of the delayed index [Hz], > 0 (with ``delay_s`` only).

    Returns
    -------
    CriticalSpeed
        ``status`` ("found", "stable_throughout" or "unstable_at_lowest_speed"), the speed [km/h] when
        found, the last bracket [km/h], the number of evaluations; with a delay the CTA's
        ``node_spread`` [-].

    Raises
    ------
    ValueError
        A speed range outside [1, 1500] km/h or not increasing; ``tolerance_kmh`` not > 0;
        ``grid_points`` outside [2, 100000]; more than one gain vector or bad gains; an unknown
        configuration or gains with ``"passive"``; a negative or NaN ``neutral_tolerance`` (no delay); a
        ``delay_s`` without gains, with ``"passive"``, not one number, negative or not finite;
        ``nodes`` outside [2, 400]; ``band_hz`` not > 0.

    Warns
    -----
    CtaConvergenceWarning
        With ``delay_s``: the delayed index at the answer changes by more than
        ``CTA_SPREAD_TOLERANCE`` between N and N + 10 nodes.

    Examples
    --------
    >>> from bogie import PAPER_GAINS, BogieParameters
    >>> fault = BogieParameters().with_yaw_damper_fault()
    >>> str(critical_speed(fault, configuration="passive")), str(critical_speed(fault, PAPER_GAINS))
    ('333.2 km/h', '517.0 km/h')
    >>> str(critical_speed(fault, PAPER_GAINS, delay_s=0.015))
    '401.5 km/h'
    """
    lo, hi = (check_speed_kmh(v, "speed_range_kmh") for v in speed_range_kmh)
    if not lo < hi:
        raise ValueError(f"speed_range_kmh must satisfy lowest < highest, got {speed_range_kmh}")
    tolerance = real(tolerance_kmh, "tolerance_kmh")
    if not tolerance > 0:
        raise ValueError(f"tolerance_kmh = {tolerance_kmh} is outside the allowed range (0, inf) km/h")
    if gains is not None and gains_array(gains).shape[0] != 1:
        raise ValueError(f"critical_speed takes one gain vector [k1, k2, k3, k4] or None, got shape {np.shape(gains)}")
    core_params = (params or BogieParameters())._core
    search = (float(kmh_to_ms(lo)), float(kmh_to_ms(hi)), integer(grid_points, "grid_points", 2, 100000),
              float(kmh_to_ms(tolerance)))
    spread = None
    if delay_s is None:
        result = _core.linear.critical_speed(core_params, gains_array(gains), core_configuration(configuration),
                                             *search, neutral_tolerance, 0)
    else:
        if gains is None or configuration != "with_oscillators":
            raise ValueError("delay_s acts in the feedback: give gains (configuration 'with_oscillators')")
        if np.ndim(delay_s) != 0:
            raise ValueError(f"delay_s must be one delay [s], got shape {np.shape(delay_s)}")
        nodes = cta_nodes(nodes)
        result = _core.delay.critical_speed_delayed(core_params, gains_array(gains), float(delays_s(delay_s)[0]),
                                                    nodes, band_rad_per_s(band_hz), _core.delay.CtaForm.reduced,
                                                    *search, 0, check_nodes_for(nodes))
        spread = float(result.node_spread)
        warn_unconverged(spread, nodes, f"critical speed with delay {float(delay_s):g} s")
    status = result.status.name
    return CriticalSpeed(
        status=status, speed_kmh=float(ms_to_kmh(result.speed)) if status == "found" else None,
        bracket_kmh=(float(ms_to_kmh(result.lower_speed)), float(ms_to_kmh(result.upper_speed))),
        speed_range_kmh=(lo, hi), evaluations=int(result.evaluations), node_spread=spread,
    )


@dataclasses.dataclass(frozen=True)
class RootLocus(Result):
    """Eigenvalues over a speed sweep, each column one continuous branch (see :func:`root_locus`;
    ``locus.json``, ``locus.csv``, ``locus.png``)."""

    FILE = "locus.json"
    FIGURE = "locus.png"

    speeds_kmh: np.ndarray  #: (m,)
    eigenvalues: np.ndarray  #: (m, s) [rad/s], tracked
    hunting_branch: int
    label: str = ""

    @property
    def damping_ratio(self) -> np.ndarray:
        """Re / |lambda| per eigenvalue, (m, s)."""
        modulus = np.abs(self.eigenvalues)
        return np.divide(self.eigenvalues.real, modulus, out=np.zeros_like(modulus), where=modulus > 0)

    @property
    def frequency_hz(self) -> np.ndarray:
        """Damped frequency Im / 2 pi [Hz], (m, s) (negative for the lower conjugates)."""
        return self.eigenvalues.imag / (2 * np.pi)

    @property
    def hunting(self) -> np.ndarray:
        """The hunting branch's eigenvalues (m,), upper conjugate."""
        lam = self.eigenvalues[:, self.hunting_branch]
        return np.where(lam.imag < 0, lam.conj(), lam)

    def to_csv(self, path: str | Path) -> None:
        """One row per eigenvalue: speed, branch, real, imaginary, damping ratio, frequency, hunting."""
        m, s = self.eigenvalues.shape
        rows = ["speed_kmh,branch,real_per_s,imag_rad_per_s,damping_ratio,frequency_hz,hunting"]
        zeta, freq = self.damping_ratio, self.frequency_hz
        for i in range(m):
            for j in range(s):
                lam = self.eigenvalues[i, j]
                rows.append(f"{self.speeds_kmh[i]:.6g},{j},{lam.real:.10g},{lam.imag:.10g},{zeta[i, j]:.10g},"
                            f"{freq[i, j]:.10g},{int(j == self.hunting_branch)}")
        write_atomically(path, "\n".join(rows) + "\n")

    def plot(self, ax=None, max_frequency_hz: float | None = None, title: str | None = None):
        """The paper's Fig. 9 view: damping ratio against damped frequency, '+' growing with speed.

        Only the upper conjugates are drawn; the hunting branch is highlighted. Returns the figure.
        """
        return plot_locus(self.speeds_kmh, list(self.eigenvalues), self.hunting, ax, max_frequency_hz,
                          title if title is not None else self.label)

    def to_dict(self) -> dict[str, Any]:
        """Label, speeds, the hunting branch and the eigenvalues (real and imaginary parts), JSON-ready."""
        return {
            "label": self.label, "speeds_kmh": self.speeds_kmh.tolist(),
            "hunting_branch": self.hunting_branch,
            "eigenvalues_real": self.eigenvalues.real.tolist(), "eigenvalues_imag": self.eigenvalues.imag.tolist(),
        }

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> "RootLocus":
        eigenvalues = np.asarray(data["eigenvalues_real"]) + 1j * np.asarray(data["eigenvalues_imag"])
        return cls(np.asarray(data["speeds_kmh"], dtype=float), eigenvalues, int(data["hunting_branch"]), data["label"])

    def write_files(self, folder: Path) -> None:
        """``locus.csv``: every eigenvalue at every speed."""
        self.to_csv(folder / "locus.csv")

    def rows(self) -> list[tuple[str, str]]:
        h = self.hunting
        return [(f"{v:.1f} km/h", f"hunting {lam.imag / (2 * np.pi):.3f} Hz, damping ratio {lam.real / abs(lam):.4f}")
                for v, lam in zip(self.speeds_kmh, h)]


def plot_locus(speeds_kmh: np.ndarray, roots: Sequence[np.ndarray], hunting: np.ndarray, ax=None,
               max_frequency_hz: float | None = None, title: str = ""):
    """Scatter ``roots`` (one array per speed) as damping ratio against damped frequency [Hz], the
    '+' growing with speed, the ``hunting`` roots (one per speed) in red. Returns the figure."""
    import matplotlib.pyplot as plt

    ax = ax if ax is not None else plt.subplots(figsize=(6, 4.5))[1]
    speeds_kmh = np.asarray(speeds_kmh, dtype=float)
    sizes = np.interp(speeds_kmh, (speeds_kmh.min(), speeds_kmh.max() + 1e-9), (8, 80))
    limit = max_frequency_hz if max_frequency_hz is not None else np.inf
    zeta, freq, size = [], [], []
    for lam, s in zip(roots, sizes):
        lam = np.asarray(lam)
        keep = (lam.imag >= 0) & (lam.imag / (2 * np.pi) <= limit)
        modulus = np.abs(lam[keep])
        zeta.append(np.divide(lam[keep].real, modulus, out=np.zeros_like(modulus), where=modulus > 0))
        freq.append(lam[keep].imag / (2 * np.pi))
        size.append(np.full(keep.sum(), s))
    ax.scatter(np.concatenate(zeta), np.concatenate(freq), s=np.concatenate(size), marker="+", color="0.35",
               linewidths=0.8, label="modes")
    h = np.asarray(hunting)
    hz, hf = h.real / np.abs(h), h.imag / (2 * np.pi)
    keep = hf <= limit
    ax.scatter(hz[keep], hf[keep], s=sizes[keep], marker="+", color="tab:red", linewidths=1.2, label="hunting")
    ax.axvline(0.0, color="k", linewidth=0.8)
    ax.set_xlabel("damping ratio Re/|lambda| [-]")
    ax.set_ylabel("damped frequency [Hz]")
    ax.set_title(title)
    ax.legend(loc="best", fontsize=8)
    return ax.figure


def root_locus(
    params: BogieParameters | None = None,
    speeds_kmh: Sequence[float] | np.ndarray = PAPER_ROOT_LOCUS_SPEEDS_KMH,
    gains: Sequence[float] | None = None,
    configuration: Configuration = "with_oscillators",
    label: str = "",
) -> RootLocus:
    """Eigenvalues over ``speeds_kmh``, each column a branch followed by eigenvector continuity.

    The hunting branch is the branch of the hunting mode at the highest speed (the mode that sets the
    critical speed), followed back by continuity. Without control it starts as the kinematic mode; with
    control it may start as an oscillator mode, because the kinematic and oscillator modes veer where
    their frequencies meet.

    Parameters
    ----------
    params : BogieParameters, optional
        The bogie (default: the built-in one, design state).
    speeds_kmh : sequence of float or ndarray
        At least two speeds [km/h], each in [1, 1500] km/h (sorted here); default: the paper's 30
        speeds, 20-600 km/h.
    gains : sequence of 4 float, optional
        ``[k1, k2, k3, k4]``: k1, k3 [N/m] on the relative displacement, k2, k4 [N s/m] on the
        absolute velocity. ``None`` (default): no feedback, the same loop as zero gains.
    configuration : {"with_oscillators", "passive"}
        ``"with_oscillators"`` (default): the two oscillators attached; ``"passive"``: the bogie of 6
        DOF without them, which takes no gains. The rule of :mod:`bogie.linear.control`.
    label : str
        The locus's name (its figure's title).

    Returns
    -------
    RootLocus
        The sorted speeds [km/h], the tracked eigenvalues ``(m, s)`` [rad/s] and the hunting branch's
        column.

    Raises
    ------
    ValueError
        Fewer than two speeds or not a 1-D sequence; a speed outside [1, 1500] km/h; bad gains; an
        unknown configuration or gains with ``"passive"``.

    Examples
    --------
    >>> from bogie import PAPER_GAINS, BogieParameters
    >>> locus = root_locus(BogieParameters().with_yaw_damper_fault(), [100.0, 300.0, 500.0], PAPER_GAINS)
    >>> locus.eigenvalues.shape, locus.damping_ratio.max(axis=1).round(3)
    ((3, 16), array([-0.188, -0.176, -0.011]))
    """
    speeds = np.sort(np.asarray(speeds_kmh, dtype=float))
    if speeds.ndim != 1 or speeds.size < 2:
        raise ValueError("speeds_kmh must hold at least two speeds")
    params = params or BogieParameters()
    values, vectors = _core.linear.modes_batch(*_batch_args(params, speeds, gains, configuration), 0)
    order = track(values, vectors)
    values = np.take_along_axis(values, order, axis=1)
    vectors = np.take_along_axis(vectors, order[:, np.newaxis, :], axis=2)
    hunting = hunting_index(params, speeds[-1], values[-1], vectors[-1], configuration)
    return RootLocus(speeds_kmh=speeds, eigenvalues=values, hunting_branch=hunting, label=label)
