"""Time delay in the control (paper section 4): u(t) = -K_c z(t - tau).

The delay system ``x'(t) = A x(t) - B G x(t - tau)`` (``G = K_c D T_1``) has infinitely many
roots. The continuous time approximation (CTA) replaces it by a finite matrix whose rightmost
eigenvalues converge to them: the paper's form meshes the whole state on N + 1 Chebyshev nodes
(size ``16 (N + 1)``); the reduced form meshes only the delayed signal ``G x`` (size ``16 + 2 N``),
with the same rightmost roots at a small fraction of the cost (the default).

The stability index with delay is ``zeta_max`` over the roots with ``|Im| <= band`` (default
``2 pi * 60 Hz``): the exact spectrum has chains of roots whose ``Re/|lambda|`` tends to 0 from
below at high frequency, and the discretisation adds roots whose ratio drifts towards 0 as N grows,
so the unrestricted ``zeta_max`` is not a property of the bogie (see docs/delay.md). The spectral
abscissa over the same band is reported beside it. ``refine_roots`` gives an independent reference:
Newton's method on ``det(lambda I - A0 - A1 exp(-lambda tau)) = 0``.
"""

from __future__ import annotations

import dataclasses
from typing import Any, Sequence

import numpy as np

from bogie import _core
from bogie._internal.atomic import write_atomically
from bogie._internal.result import Result, complex_pairs, from_pairs
from bogie._internal.convergence import check_nodes_for, warn_unconverged
from bogie.linear.batch import core_params, is_empty_batch, is_scalar_call
from bogie._internal.inputs import (CTA_FORMS, band_rad_per_s, cta_form, cta_nodes, delays_s, real, speeds_ms,
                                    threads as thread_count)
from bogie.linear.model import gains_array
from bogie.linear.parameters import BogieParameters
from bogie.linear.stability import DEFAULT_NEUTRAL_TOLERANCE, hunting_index, plot_locus

DEFAULT_NODES: int = _core.delay.DEFAULT_NODES
DEFAULT_BAND_HZ: float = round(_core.delay.DEFAULT_BAND / (2 * np.pi), 9)  # 60 Hz, not 59.99999999999999
FORMS: tuple[str, ...] = tuple(CTA_FORMS)  # ("reduced", "full")
#: Delays below this [s] are no delay for the linear analysis (the CTA cannot resolve them).
MIN_RESOLVED_DELAY_S: float = _core.delay.MIN_RESOLVED_DELAY


@dataclasses.dataclass(frozen=True)
class DelayIndex(Result):
    """Band-limited stability index of the delayed closed loop (scalars or arrays of cases;
    ``delay_index.json``)."""

    FILE = "delay_index.json"

    zeta_max: float | np.ndarray  #: [-]
    spectral_abscissa: float | np.ndarray  #: largest real part in the band [1/s]
    roots_in_band: int | np.ndarray
    #: |zeta_max(N) - zeta_max(N + 10)|, the CTA's convergence (None when not checked)
    node_spread: float | np.ndarray | None = None

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> "DelayIndex":
        """A list (a batch) becomes an array again, a number stays one."""
        def value(x):
            return np.asarray(x) if isinstance(x, list) else x

        return cls(value(data["zeta_max"]), value(data["spectral_abscissa"]), value(data["roots_in_band"]),
                   value(data.get("node_spread")))


def delayed_index(
    params: BogieParameters | Sequence[BogieParameters] | None = None,
    speed_kmh: float | np.ndarray = 350.0,
    gains: Sequence[float] | np.ndarray | None = None,
    delay_s: float | np.ndarray = 0.015,
    nodes: int = DEFAULT_NODES,
    band_hz: float = DEFAULT_BAND_HZ,
    form: str = "reduced",
    neutral_tolerance: float = DEFAULT_NEUTRAL_TOLERANCE,
    threads: int = 0,
    check: bool = True,
) -> DelayIndex:
    """The band-limited index of one case or of a batch (params, speeds, gains, delays broadcast).

    ``delay_s`` below ``MIN_RESOLVED_DELAY_S`` (1 us) is no delay: the undelayed closed loop with
    the same index definition. With ``check`` (the default) every case is also solved with
    :func:`check_nodes_for` nodes; ``node_spread`` holds the difference, and a
    :class:`CtaConvergenceWarning` names the cases above ``CTA_SPREAD_TOLERANCE``. Optimisers that
    evaluate thousands of candidates pass ``check=False`` and check the design they report.
    One C++ call, all cores; an empty batch gives empty arrays.

    Parameters
    ----------
    params : BogieParameters or sequence of BogieParameters, optional
        The bogie, or one per case (default: the built-in one, design state).
    speed_kmh : float or ndarray
        Vehicle speed [km/h], or a 1-D array of them; in [1, 1500] km/h.
    gains : sequence of 4 float or ndarray, optional
        ``[k1, k2, k3, k4]``: k1, k3 [N/m] on the relative displacement, k2, k4 [N s/m] on the
        absolute velocity; ``(n, 4)`` for one row per case. A delay acts in the feedback: ``None``
        (no feedback) is refused, as everywhere (:mod:`bogie.linear.control`). The CTA always has
        the oscillators: no ``configuration``.
    delay_s : float or ndarray
        The feedback's delay [s], or a 1-D array of them; >= 0.
    nodes : int
        Chebyshev nodes N of the CTA, in [2, 400].
    band_hz : float
        The band [Hz] of the roots the index is taken over (``|Im(lambda)| <= 2 pi band_hz``), > 0;
        ``inf``: every root.
    form : {"reduced", "full"}
        The CTA's form: ``"reduced"`` (default, size ``16 + 2 N``) or the paper's ``"full"``
        (``16 (N + 1)``).
    neutral_tolerance : float
        Roots with ``|lambda|`` at or below this [rad/s] are neutral and left out.
    threads : int
        Threads of the C++ batch; 0 (default): all cores.
    check : bool
        Solve every case again with another node count and report ``node_spread``.

    Returns
    -------
    DelayIndex
        ``zeta_max`` [-], ``spectral_abscissa`` [1/s] (the largest real part in the band),
        ``roots_in_band`` and ``node_spread`` [-] (``None`` without ``check``): scalars for a single
        case, else arrays ``(n,)``.

    Raises
    ------
    ValueError
        ``params`` that are not ``BogieParameters``; a speed outside [1, 1500] km/h; bad gains (not
        ``(4,)`` or ``(n, 4)``, not finite within +-1e9); a negative or non-finite delay; batch sizes
        that do not broadcast; ``nodes`` not an integer in [2, 400]; ``band_hz`` not > 0; an unknown
        ``form``; a negative or non-finite ``neutral_tolerance``; a band or tolerance that leaves no
        root; ``threads`` outside [0, 4096].

    Warns
    -----
    CtaConvergenceWarning
        With ``check``: a case whose index moves by more than ``CTA_SPREAD_TOLERANCE`` with the nodes.

    Examples
    --------
    >>> from bogie import PAPER_GAINS, BogieParameters
    >>> fault = BogieParameters().with_yaw_damper_fault()
    >>> index = delayed_index(fault, 350.0, PAPER_GAINS, 0.015)
    >>> round(index.zeta_max, 4), round(index.spectral_abscissa, 2), index.roots_in_band
    (-0.0607, -2.6, 20)
    >>> delayed_index(fault, 350.0, PAPER_GAINS, [0.0, 0.015, 0.03]).zeta_max.round(4)
    array([-0.1577, -0.0607,  0.0322])
    """
    core_form = cta_form(form)
    nodes, band, threads = cta_nodes(nodes), band_rad_per_s(band_hz), thread_count(threads)
    neutral_tolerance = real(neutral_tolerance, "neutral_tolerance")
    if is_empty_batch(params, speed_kmh, gains, delay_s):
        return DelayIndex(np.empty(0), np.empty(0), np.empty(0, dtype=int), np.empty(0) if check else None)
    table = _core.delay.delayed_index_batch(core_params(params), speeds_ms(speed_kmh), gains_array(gains),
                                            delays_s(delay_s), nodes, band, core_form, neutral_tolerance, threads,
                                            check_nodes_for(nodes) if check else 0)
    spread = table[:, 3] if check else None
    if check:
        warn_unconverged(spread, nodes, "delayed_index")
    if is_scalar_call(params, speed_kmh, gains) and np.ndim(delay_s) == 0:
        return DelayIndex(float(table[0, 0]), float(table[0, 1]), int(table[0, 2]),
                          float(spread[0]) if check else None)
    return DelayIndex(table[:, 0], table[:, 1], table[:, 2].astype(int), spread)


def delayed_zeta_max(*args, **kwargs) -> float | np.ndarray:
    """``delayed_index(...).zeta_max``.

    Parameters
    ----------
    *args, **kwargs
        The arguments of :func:`delayed_index` (params, speed [km/h], gains ``[k1, k2, k3, k4]``
        [N/m, N s/m], delay [s], nodes, band [Hz], ...).

    Returns
    -------
    float or ndarray
        The band-limited ``zeta_max`` [-]: a float for a single case, else ``(n,)``.

    Raises
    ------
    ValueError
        As :func:`delayed_index`.

    Examples
    --------
    >>> from bogie import PAPER_GAINS, BogieParameters
    >>> round(delayed_zeta_max(BogieParameters().with_yaw_damper_fault(), 350.0, PAPER_GAINS, 0.015), 4)
    -0.0607
    """
    return delayed_index(*args, **kwargs).zeta_max


def delayed_eigenvalues(
    params: BogieParameters | None = None,
    speed_kmh: float = 350.0,
    gains: Sequence[float] | None = None,
    delay_s: float = 0.015,
    nodes: int = DEFAULT_NODES,
    form: str = "reduced",
) -> np.ndarray:
    """Every eigenvalue [rad/s] of the CTA matrix of one case (only the rightmost approximate roots).

    Parameters
    ----------
    params : BogieParameters, optional
        The bogie (default: the built-in one, design state).
    speed_kmh : float
        Vehicle speed [km/h], in [1, 1500] km/h.
    gains : sequence of 4 float, optional
        ``[k1, k2, k3, k4]``: k1, k3 [N/m] on the relative displacement, k2, k4 [N s/m] on the
        absolute velocity. A delay acts in the feedback: ``None`` (no
        feedback) is refused, as everywhere (:mod:`bogie.linear.control`). The CTA always has the
        oscillators.
    delay_s : float
        The feedback's delay [s], >= 0; below 1 us: the undelayed closed loop.
    nodes : int
        Chebyshev nodes N of the CTA, in [2, 400].
    form : {"reduced", "full"}
        The CTA's form: ``"reduced"`` (default) or the paper's ``"full"``.

    Returns
    -------
    ndarray of complex
        The eigenvalues [rad/s]: ``16 + 2 N`` of them (reduced form), ``16 (N + 1)`` (full form), 16
        without delay.

    Raises
    ------
    ValueError
        As :func:`delay_matrix`.

    Examples
    --------
    >>> from bogie import PAPER_GAINS
    >>> delayed_eigenvalues(None, 350.0, PAPER_GAINS, 0.015).shape
    (56,)
    >>> delayed_eigenvalues(None, 350.0, PAPER_GAINS, 0.015, nodes=10, form="full").shape
    (176,)
    """
    matrix = delay_matrix(params, speed_kmh, gains, delay_s, nodes, form)
    return _core.linear.eigenvalues(matrix)


def delay_matrix(params: BogieParameters | None = None, speed_kmh: float = 350.0, gains: Sequence[float] | None = None,
                 delay_s: float = 0.015, nodes: int = DEFAULT_NODES, form: str = "reduced") -> np.ndarray:
    """The CTA matrix of one case (the undelayed closed loop for ``delay_s = 0``).

    Parameters
    ----------
    params : BogieParameters, optional
        The bogie (default: the built-in one, design state).
    speed_kmh : float
        Vehicle speed [km/h], in [1, 1500] km/h.
    gains : sequence of 4 float, optional
        ``[k1, k2, k3, k4]``: k1, k3 [N/m] on the relative displacement, k2, k4 [N s/m] on the
        absolute velocity. A delay acts in the feedback: ``None`` (no
        feedback) is refused, as everywhere (:mod:`bogie.linear.control`). The CTA always has the
        oscillators.
    delay_s : float
        The feedback's delay [s], >= 0; below 1 us: the undelayed closed loop.
    nodes : int
        Chebyshev nodes N of the CTA, in [2, 400].
    form : {"reduced", "full"}
        The CTA's form: ``"reduced"`` (default, size ``16 + 2 N``) or the paper's ``"full"``
        (``16 (N + 1)``).

    Returns
    -------
    ndarray
        The square CTA matrix (its eigenvalues in [rad/s]); ``(16, 16)`` without delay.

    Raises
    ------
    ValueError
        ``params`` that are not ``BogieParameters``; a speed outside [1, 1500] km/h; bad gains; a
        negative or non-finite delay; ``nodes`` not an integer in [2, 400]; an unknown ``form``.

    Examples
    --------
    >>> from bogie import PAPER_GAINS
    >>> delay_matrix(None, 350.0, PAPER_GAINS, 0.015).shape, delay_matrix(None, 350.0, PAPER_GAINS, 0.0).shape
    ((56, 56), (16, 16))
    """
    core_form = cta_form(form)
    # One case: a batch of parameter sets, speeds, gains or delays is refused, not cut to its first.
    if params is not None and not isinstance(params, BogieParameters):
        raise ValueError(f"params must be one BogieParameters (one case), got {type(params).__name__}")
    if np.ndim(speed_kmh) != 0 or np.ndim(delay_s) != 0 or (gains is not None and np.ndim(gains) != 1):
        raise ValueError(f"delay_matrix is one case: speed_kmh and delay_s numbers, gains one set [k1, k2, k3, k4] "
                         f"(got shapes {np.shape(speed_kmh)}, {np.shape(delay_s)}, {np.shape(gains)})")
    return _core.delay.delayed_system_matrix(core_params(params), speeds_ms(speed_kmh), gains_array(gains),
                                             delays_s(delay_s), 0, cta_nodes(nodes), _core.delay.DEFAULT_BAND,
                                             core_form)


@dataclasses.dataclass(frozen=True)
class DelayedRootLocus(Result):
    """The CTA roots inside the band at each speed, and the hunting root (see :func:`delayed_root_locus`;
    ``delayed_locus.json``, ``.csv``, ``.png``)."""

    FILE = "delayed_locus.json"
    FIGURE = "delayed_locus.png"

    speeds_kmh: np.ndarray  #: (m,)
    roots: list[np.ndarray]  #: per speed, the roots with |Im| <= band [rad/s]
    hunting: np.ndarray  #: (m,) the hunting root at each speed (upper conjugate)
    delay_s: float
    label: str = ""

    @property
    def zeta_max(self) -> np.ndarray:
        """The band-limited index at each speed."""
        return np.array([np.max(r.real / np.abs(r)) for r in self.roots])

    def plot(self, ax=None, max_frequency_hz: float | None = None, title: str | None = None):
        """The paper's Fig. 9 (c)-(f) view; returns the figure."""
        return plot_locus(self.speeds_kmh, self.roots, self.hunting, ax, max_frequency_hz,
                          title if title is not None else self.label)

    def to_dict(self) -> dict[str, Any]:
        """Every field, JSON-ready (complex roots as [re, im] pairs; a list of roots per speed)."""
        return {"speeds_kmh": self.speeds_kmh.tolist(), "roots": [complex_pairs(r) for r in self.roots],
                "hunting": complex_pairs(self.hunting), "delay_s": self.delay_s, "label": self.label}

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> "DelayedRootLocus":
        return cls(np.asarray(data["speeds_kmh"], dtype=float),
                   [from_pairs(r).reshape(-1) for r in data["roots"]], from_pairs(data["hunting"]).reshape(-1),
                   float(data["delay_s"]), data["label"])

    def write_files(self, folder) -> None:
        """``delayed_locus.csv``: every root in the band at every speed."""
        self.to_csv(folder / "delayed_locus.csv")

    def to_csv(self, path) -> None:
        """One row per root: speed, real, imaginary, damping ratio, frequency, hunting flag."""

        rows = ["speed_kmh,real_per_s,imag_rad_per_s,damping_ratio,frequency_hz,hunting"]
        for speed, roots, h in zip(self.speeds_kmh, self.roots, self.hunting):
            for lam in roots:
                rows.append(f"{speed:.6g},{lam.real:.10g},{lam.imag:.10g},{lam.real / abs(lam):.10g},"
                            f"{lam.imag / (2 * np.pi):.10g},{int(lam == h)}")
        write_atomically(path, "\n".join(rows) + "\n")


def delayed_root_locus(
    params: BogieParameters | None = None,
    speeds_kmh: Sequence[float] = np.linspace(20.0, 600.0, 30),
    gains: Sequence[float] | None = None,
    delay_s: float = 0.015,
    nodes: int = DEFAULT_NODES,
    band_hz: float = DEFAULT_BAND_HZ,
    label: str = "",
) -> DelayedRootLocus:
    """Roots of the delayed closed loop inside the band over a speed sweep (one C++ batch).

    The hunting root at each speed follows the rule of the undelayed analysis, applied to the state
    part of the CTA eigenvectors. Branches are not tracked (the number of roots in the band changes).

    Parameters
    ----------
    params : BogieParameters, optional
        The bogie (default: the built-in one, design state).
    speeds_kmh : sequence of float
        Speeds [km/h] (at least one; sorted here), each in [1, 1500] km/h.
    gains : sequence of 4 float, optional
        ``[k1, k2, k3, k4]``: k1, k3 [N/m] on the relative displacement, k2, k4 [N s/m] on the
        absolute velocity. A delay acts in the feedback: ``None`` (no
        feedback) is refused, as everywhere (:mod:`bogie.linear.control`). The CTA always has the
        oscillators.
    delay_s : float
        The feedback's delay [s], >= 0.
    nodes : int
        Chebyshev nodes N of the CTA (reduced form), in [2, 400].
    band_hz : float
        The band [Hz]: the roots with ``|Im(lambda)| <= 2 pi band_hz``, > 0.
    label : str
        The locus's name (its figure's title).

    Returns
    -------
    DelayedRootLocus
        The sorted speeds [km/h], per speed the roots in the band [rad/s], and the hunting root
        (upper conjugate) [rad/s] at each speed.

    Raises
    ------
    ValueError
        No speed, or a speed outside [1, 1500] km/h; bad gains; a negative or non-finite delay;
        ``nodes`` not an integer in [2, 400]; ``band_hz`` not > 0.

    Examples
    --------
    >>> from bogie import PAPER_GAINS, BogieParameters
    >>> locus = delayed_root_locus(BogieParameters().with_yaw_damper_fault(), [200.0, 350.0, 500.0], PAPER_GAINS)
    >>> locus.zeta_max.round(4)
    array([-0.1708, -0.0607,  0.0782])
    """
    params = params or BogieParameters()
    speeds = np.sort(np.atleast_1d(np.asarray(speeds_kmh, dtype=float)))
    if speeds.ndim != 1 or speeds.size == 0:
        raise ValueError(f"speeds_kmh must be a sequence of speeds [km/h], got shape {np.shape(speeds_kmh)}")
    roots, hunting = [], []
    for values, vectors, index in _modes_in_band(params, speeds, gains, delay_s, nodes, band_hz):
        roots.append(values)
        hunting.append(values[index].conjugate() if values[index].imag < 0 else values[index])
    return DelayedRootLocus(speeds, roots, np.array(hunting), float(delay_s), label)


def _modes_in_band(params: BogieParameters, speeds: np.ndarray, gains, delay_s: float, nodes: int, band_hz: float):
    """Per speed: the CTA roots in the band, the state parts of their eigenvectors and the hunting
    root's index (the rule of the undelayed analysis), from one C++ batch."""
    band = band_rad_per_s(band_hz)
    cases = _core.delay.delayed_modes_batch(core_params(params), speeds_ms(speeds), gains_array(gains),
                                            delays_s(delay_s), cta_nodes(nodes), band, _core.delay.CtaForm.reduced, 0)
    for speed, modes in zip(speeds, cases):
        inside = (np.abs(modes.values.imag) <= band) & (np.abs(modes.values) > DEFAULT_NEUTRAL_TOLERANCE)
        values, vectors = modes.values[inside], modes.vectors[:, inside]
        yield values, vectors, hunting_index(params, speed, values, vectors, "with_oscillators")


def delayed_hunting_mode(params: BogieParameters | None = None, speed_kmh: float = 350.0,
                         gains: Sequence[float] | None = None, delay_s: float = 0.015,
                         nodes: int = DEFAULT_NODES, band_hz: float = DEFAULT_BAND_HZ) -> tuple[complex, np.ndarray]:
    """The hunting root of the delayed loop (upper conjugate) [rad/s] and the state part of its eigenvector.

    The eigenvector is scaled so that its ``y_w1`` entry is 1: ``Re(A v e^(lambda t))`` is the linear
    hunting motion with ``y_w1`` amplitude ``A`` (the state at ``t``; before 0, the history).

    Parameters
    ----------
    params : BogieParameters, optional
        The bogie (default: the built-in one, design state).
    speed_kmh : float
        Vehicle speed [km/h], in [1, 1500] km/h.
    gains : sequence of 4 float, optional
        ``[k1, k2, k3, k4]``: k1, k3 [N/m] on the relative displacement, k2, k4 [N s/m] on the
        absolute velocity. A delay acts in the feedback: ``None`` (no
        feedback) is refused, as everywhere (:mod:`bogie.linear.control`). The CTA always has the
        oscillators.
    delay_s : float
        The feedback's delay [s], >= 0.
    nodes : int
        Chebyshev nodes N of the CTA (reduced form), in [2, 400].
    band_hz : float
        The band [Hz] the hunting root is looked for in, > 0.

    Returns
    -------
    tuple of (complex, ndarray)
        The hunting root [rad/s] and its eigenvector's 16 state entries (``y_w1`` entry 1).

    Raises
    ------
    ValueError
        A speed outside [1, 1500] km/h; bad gains; a negative or non-finite delay; ``nodes`` not an
        integer in [2, 400]; ``band_hz`` not > 0.

    Examples
    --------
    >>> import numpy as np
    >>> from bogie import PAPER_GAINS, BogieParameters
    >>> root, shape = delayed_hunting_mode(BogieParameters().with_yaw_damper_fault(), 350.0, PAPER_GAINS, 0.015)
    >>> round(root.real, 3), round(root.imag / (2 * np.pi), 3), shape.shape
    (-2.599, 6.806, (16,))
    """
    params = params or BogieParameters()
    values, vectors, index = next(_modes_in_band(params, np.array([float(speed_kmh)]), gains, delay_s, nodes, band_hz))
    lam, vector = values[index], vectors[:, index]
    if lam.imag < 0:
        lam, vector = lam.conjugate(), vector.conjugate()
    return complex(lam), vector / vector[0]
