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
from typing import Sequence

import numpy as np

from bogie import _core
from bogie._atomic import write_atomically
from bogie._convergence import CTA_SPREAD_TOLERANCE, CtaConvergenceWarning  # noqa: F401 - public here too
from bogie._convergence import MAX_NODES, check_nodes_for, warn_unconverged
from bogie._batch import core_params, is_empty_batch, is_scalar_call
from bogie._inputs import band_rad_per_s, delays_s, integer, real, speeds_ms, threads as thread_count
from bogie.model import LinearModel, gains_array
from bogie.parameters import BogieParameters
from bogie.stability import DEFAULT_NEUTRAL_TOLERANCE, hunting_index, plot_locus

DEFAULT_NODES: int = _core.DEFAULT_DELAY_NODES
DEFAULT_BAND_HZ: float = round(_core.DEFAULT_DELAY_BAND / (2 * np.pi), 9)  # 60 Hz, not 59.99999999999999
FORMS = ("reduced", "full")
#: Delays below this [s] are no delay for the linear analysis (the CTA cannot resolve them).
MIN_RESOLVED_DELAY_S: float = _core.MIN_RESOLVED_DELAY
@dataclasses.dataclass(frozen=True)
class DelayIndex:
    """Band-limited stability index of the delayed closed loop (scalars or arrays of cases)."""

    zeta_max: float | np.ndarray  #: [-]
    spectral_abscissa: float | np.ndarray  #: largest real part in the band [1/s]
    roots_in_band: int | np.ndarray
    #: |zeta_max(N) - zeta_max(N + 10)|, the CTA's convergence (None when not checked)
    node_spread: float | np.ndarray | None = None


def delayed_index(
    params: BogieParameters | Sequence[BogieParameters] | None = None,
    speed_kmh: float | np.ndarray = 350.0,
    gains: Sequence[float] | np.ndarray = (0.0, 0.0, 0.0, 0.0),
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
    """
    if form not in FORMS:
        raise ValueError(f"form must be one of {FORMS}, got {form!r}")
    nodes, band, threads = integer(nodes, "nodes", 2, MAX_NODES), band_rad_per_s(band_hz), thread_count(threads)
    neutral_tolerance = real(neutral_tolerance, "neutral_tolerance")
    if is_empty_batch(params, speed_kmh, gains, delay_s):
        return DelayIndex(np.empty(0), np.empty(0), np.empty(0, dtype=int), np.empty(0) if check else None)
    table = _core.delayed_index_batch(core_params(params), speeds_ms(speed_kmh), gains_array(gains), delays_s(delay_s),
                                      nodes, band, form, neutral_tolerance, threads, check_nodes_for(nodes) if check else 0)
    spread = table[:, 3] if check else None
    if check:
        warn_unconverged(spread, nodes, "delayed_index")
    if is_scalar_call(params, speed_kmh, gains) and gains is not None and np.ndim(delay_s) == 0:
        return DelayIndex(float(table[0, 0]), float(table[0, 1]), int(table[0, 2]),
                          float(spread[0]) if check else None)
    return DelayIndex(table[:, 0], table[:, 1], table[:, 2].astype(int), spread)


def delayed_zeta_max(*args, **kwargs) -> float | np.ndarray:
    """``delayed_index(...).zeta_max``."""
    return delayed_index(*args, **kwargs).zeta_max


def delayed_eigenvalues(
    params: BogieParameters | None = None,
    speed_kmh: float = 350.0,
    gains: Sequence[float] = (0.0, 0.0, 0.0, 0.0),
    delay_s: float = 0.015,
    nodes: int = DEFAULT_NODES,
    form: str = "reduced",
) -> np.ndarray:
    """Every eigenvalue [rad/s] of the CTA matrix of one case (only the rightmost approximate roots)."""
    matrix = delay_matrix(params, speed_kmh, gains, delay_s, nodes, form)
    return _core.eigenvalues(matrix)


def delay_matrix(params=None, speed_kmh=350.0, gains=(0.0, 0.0, 0.0, 0.0), delay_s=0.015, nodes=DEFAULT_NODES,
                 form="reduced") -> np.ndarray:
    """The CTA matrix of one case (the undelayed closed loop for ``delay_s = 0``)."""
    if form not in FORMS:
        raise ValueError(f"form must be one of {FORMS}, got {form!r}")
    return _core.delayed_system_matrix(core_params(params), speeds_ms(speed_kmh), gains_array(gains),
                                       delays_s(delay_s), 0, integer(nodes, "nodes", 2, MAX_NODES),
                                       _core.DEFAULT_DELAY_BAND, form)


@dataclasses.dataclass(frozen=True)
class DelayedRootLocus:
    """The CTA roots inside the band at each speed, and the hunting root (see :func:`delayed_root_locus`)."""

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
        """The paper's Fig. 9 (c)-(f) view; returns the axes."""
        return plot_locus(self.speeds_kmh, self.roots, self.hunting, ax, max_frequency_hz,
                          title if title is not None else self.label)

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
    gains: Sequence[float] = (0.0, 0.0, 0.0, 0.0),
    delay_s: float = 0.015,
    nodes: int = DEFAULT_NODES,
    band_hz: float = DEFAULT_BAND_HZ,
    label: str = "",
) -> DelayedRootLocus:
    """Roots of the delayed closed loop inside the band over a speed sweep (one C++ batch). The
    hunting root at each speed follows the rule of the undelayed analysis, applied to the state part
    of the CTA eigenvectors. Branches are not tracked (the number of roots in the band changes)."""
    params = params or BogieParameters()
    speeds = np.sort(np.asarray(speeds_kmh, dtype=float))
    roots, hunting = [], []
    for values, vectors, index in _modes_in_band(params, speeds, gains, delay_s, nodes, band_hz):
        roots.append(values)
        hunting.append(values[index].conjugate() if values[index].imag < 0 else values[index])
    return DelayedRootLocus(speeds, roots, np.array(hunting), float(delay_s), label)


def _modes_in_band(params: BogieParameters, speeds: np.ndarray, gains, delay_s: float, nodes: int, band_hz: float):
    """Per speed: the CTA roots in the band, the state parts of their eigenvectors and the hunting
    root's index (the rule of the undelayed analysis), from one C++ batch."""
    band = band_rad_per_s(band_hz)
    cases = _core.delayed_modes_batch(core_params(params), speeds_ms(speeds), gains_array(gains), delays_s(delay_s),
                                      integer(nodes, "nodes", 2, MAX_NODES), band, "reduced", 0)
    for speed, (values, vectors) in zip(speeds, cases):
        inside = (np.abs(values.imag) <= band) & (np.abs(values) > DEFAULT_NEUTRAL_TOLERANCE)
        values, vectors = values[inside], vectors[:, inside]
        yield values, vectors, hunting_index(params, speed, values, vectors, "with_oscillators")


def delayed_hunting_mode(params: BogieParameters | None = None, speed_kmh: float = 350.0,
                         gains: Sequence[float] = (0.0, 0.0, 0.0, 0.0), delay_s: float = 0.015,
                         nodes: int = DEFAULT_NODES, band_hz: float = DEFAULT_BAND_HZ) -> tuple[complex, np.ndarray]:
    """The hunting root of the delayed loop (upper conjugate) [rad/s] and the state part of its
    eigenvector, scaled so that its ``y_w1`` entry is 1: ``Re(A v e^(lambda t))`` is the linear
    hunting motion with ``y_w1`` amplitude ``A`` (the state at ``t``; before 0, the history)."""
    params = params or BogieParameters()
    values, vectors, index = next(_modes_in_band(params, np.array([float(speed_kmh)]), gains, delay_s, nodes, band_hz))
    lam, vector = values[index], vectors[:, index]
    if lam.imag < 0:
        lam, vector = lam.conjugate(), vector.conjugate()
    return complex(lam), vector / vector[0]


def delay_system(params: BogieParameters | None, speed_kmh: float, gains: Sequence[float]) -> tuple[np.ndarray, np.ndarray]:
    """``(A0, A1)`` of ``x' = A0 x(t) + A1 x(t - tau)`` for the bogie with delayed feedback."""
    model = LinearModel(params, speed_kmh)
    A1 = model.closed_loop(gains) - model.A  # -B K_c D T_1
    return model.A, A1


@dataclasses.dataclass(frozen=True)
class RefinedRoots:
    """Roots of the characteristic equation refined by Newton's method."""

    roots: np.ndarray  #: [rad/s]
    residuals: np.ndarray  #: smallest singular value of M(lambda) relative to |M(lambda)|
    iterations: np.ndarray
    converged: np.ndarray


def refine_roots(A0: np.ndarray, A1: np.ndarray, tau: float, guesses: Sequence[complex],
                 tolerance: float = 1e-12, max_iterations: int = 30) -> RefinedRoots:
    """Newton's method on ``M(lambda) v = 0, c^H v = 1`` with ``M(lambda) = lambda I - A0 - A1 e^{-lambda tau}``.

    Each guess (e.g. a CTA root) starts from the singular vector of ``M`` at the guess. The residual
    is ``sigma_min(M(lambda)) / |M(lambda)|_2``: near machine precision at a true root.
    """
    n = A0.shape[0]
    identity = np.eye(n)
    roots, residuals, iterations, converged = [], [], [], []

    def M(lam):
        return lam * identity - A0 - A1 * np.exp(-lam * tau)

    for guess in np.atleast_1d(np.asarray(guesses, dtype=complex)):
        lam = complex(guess)
        v = np.linalg.svd(M(lam))[2][-1].conj()
        c = v / np.vdot(v, v)
        done, k = False, 0
        for k in range(1, max_iterations + 1):
            Ml = M(lam)
            dM = identity + tau * A1 * np.exp(-lam * tau)
            J = np.zeros((n + 1, n + 1), dtype=complex)
            J[:n, :n], J[:n, n], J[n, :n] = Ml, dM @ v, c.conj()
            F = np.concatenate([Ml @ v, [np.vdot(c, v) - 1.0]])
            step = np.linalg.solve(J, -F)
            v, lam = v + step[:n], lam + step[n]
            if abs(step[n]) <= tolerance * max(1.0, abs(lam)):
                done = True
                break
        singular = np.linalg.svd(M(lam), compute_uv=False)
        roots.append(lam)
        residuals.append(singular[-1] / singular[0])
        iterations.append(k)
        converged.append(done)
    return RefinedRoots(np.array(roots), np.array(residuals), np.array(iterations), np.array(converged))


def scalar_delay_roots(a: float, b: float, tau: float, branches: Sequence[int] = range(-5, 6)) -> np.ndarray:
    """Exact roots of ``x' = a x(t) + b x(t - tau)``: ``lambda = a + W_k(b tau e^{-a tau}) / tau``
    on the Lambert W branches ``k`` (the closed-form reference for the CTA tests)."""
    from scipy.special import lambertw

    return np.array([a + lambertw(b * tau * np.exp(-a * tau), k) / tau for k in branches])


def node_convergence(params=None, speed_kmh=350.0, gains=(0.0, 0.0, 0.0, 0.0), delay_s=0.015,
                     nodes: Sequence[int] = (5, 10, 15, 20, 30, 40), band_hz: float = DEFAULT_BAND_HZ,
                     form: str = "reduced") -> dict[str, np.ndarray]:
    """The band-limited index and the unrestricted zeta_max against the number of nodes N."""
    # One eigen-solve per N; the two indices are two filters of the same roots.
    limited, unrestricted = [], []
    for n in nodes:
        values = delayed_eigenvalues(params, speed_kmh, gains, delay_s, n, form)
        limited.append(_core.band_limited_index(values, band_rad_per_s(band_hz), DEFAULT_NEUTRAL_TOLERANCE)[0])
        unrestricted.append(_core.band_limited_index(values, np.inf, DEFAULT_NEUTRAL_TOLERANCE)[0])
    return {"nodes": np.asarray(nodes), "band_limited": np.asarray(limited), "unrestricted": np.asarray(unrestricted)}


@dataclasses.dataclass(frozen=True)
class CtaAccuracy:
    """Error of the CTA roots against Newton-refined roots, by number of nodes N."""

    nodes: np.ndarray  #: (k,)
    reference: np.ndarray  #: the refined roots (upper conjugates) [rad/s]
    residuals: np.ndarray  #: their residuals sigma_min(M) / |M|
    errors: dict[str, np.ndarray]  #: form -> (k,) largest relative error over the reference roots

    def plot(self, ax=None):
        """Root error against the number of nodes per CTA form (log scale); returns the axes."""
        import matplotlib.pyplot as plt

        ax = ax if ax is not None else plt.subplots(figsize=(6, 4.2))[1]
        for form, error in self.errors.items():
            ax.semilogy(self.nodes, np.maximum(error, 1e-17), "o-", label=f"{form} form")
        ax.set_xlabel("Chebyshev nodes N")
        ax.set_ylabel("largest relative root error [-]")
        ax.set_title(f"CTA against Newton-refined roots ({self.reference.size} least-damped)")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend()
        return ax

    def to_csv(self, path) -> None:
        """One row per number of nodes: the largest relative root error of each form."""

        forms = list(self.errors)
        rows = ["nodes," + ",".join(f"{f}_relative_error" for f in forms)]
        rows += [f"{n}," + ",".join(f"{self.errors[f][i]:.6e}" for f in forms) for i, n in enumerate(self.nodes)]
        write_atomically(path, "\n".join(rows) + "\n")


def cta_accuracy(params: BogieParameters | None = None, speed_kmh: float = 350.0,
                 gains: Sequence[float] = (1858.0, 40630.0, 1858.0, 40630.0), delay_s: float = 0.015,
                 nodes: Sequence[int] = (2, 4, 6, 8, 10, 14, 20, 30, 40), roots: int = 6,
                 band_hz: float = DEFAULT_BAND_HZ) -> CtaAccuracy:
    """The CTA's convergence in N: the ``roots`` least-damped roots in the band are refined by
    Newton's method from the N = 60 approximation, then each form's largest error is measured."""
    params = params if params is not None else BogieParameters().with_yaw_damper_fault()
    if not delay_s > 0:
        raise ValueError(f"delay_s = {delay_s} must be > 0 s for an accuracy study")
    band = band_rad_per_s(band_hz)
    A0, A1 = delay_system(params, speed_kmh, gains)
    start = delayed_eigenvalues(params, speed_kmh, gains, delay_s, nodes=60)
    start = start[(np.abs(start.imag) <= band) & (start.imag >= 0)]
    start = start[np.argsort(-start.real / np.abs(start))][:roots]
    refined = refine_roots(A0, A1, delay_s, start)
    errors = {form: np.empty(len(nodes)) for form in FORMS}
    for form in FORMS:
        for i, n in enumerate(nodes):  # one eigen-solve per (form, N); its size changes with N
            values = delayed_eigenvalues(params, speed_kmh, gains, delay_s, n, form)
            distance = np.abs(values[np.newaxis, :] - refined.roots[:, np.newaxis]).min(axis=1)
            errors[form][i] = np.max(distance / np.abs(refined.roots))
    return CtaAccuracy(np.asarray(nodes), refined.roots, refined.residuals, errors)
