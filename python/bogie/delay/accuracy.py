"""The CTA checked against the exact delayed loop: Newton-refined roots of its characteristic
equation, the closed-form roots of a scalar delay equation, and the CTA's error by number of nodes."""

from __future__ import annotations

import dataclasses
from typing import Sequence

import numpy as np

from bogie import _core
from bogie._internal.atomic import write_atomically
from bogie._internal.inputs import band_rad_per_s, real
from bogie._internal.result import Result, new_axes
from bogie.delay.cta import DEFAULT_BAND_HZ, FORMS, delayed_eigenvalues
from bogie.linear.model import LinearModel
from bogie.linear.parameters import BogieParameters
from bogie.linear.stability import DEFAULT_NEUTRAL_TOLERANCE


def delay_system(params: BogieParameters | None, speed_kmh: float, gains: Sequence[float]) -> tuple[np.ndarray, np.ndarray]:
    """``(A0, A1)`` of ``x' = A0 x(t) + A1 x(t - tau)`` for the bogie with delayed feedback.

    Parameters
    ----------
    params : BogieParameters or None
        The bogie (``None``: the built-in one, design state), with its oscillators.
    speed_kmh : float
        Vehicle speed [km/h], in [1, 1500] km/h.
    gains : sequence of 4 float
        ``[k1, k2, k3, k4]``: k1, k3 [N/m] on the relative displacement, k2, k4 [N s/m] on the
        absolute velocity (required: ``A1`` is the delayed feedback ``-B K_c D T_1``).

    Returns
    -------
    tuple of 2 ndarray
        ``A0`` (the open loop's state matrix) and ``A1``, each ``(16, 16)`` [SI units].

    Raises
    ------
    ValueError
        A speed outside [1, 1500] km/h; gains that are not one finite vector of 4 within +-1e9
        (``None`` included).

    Examples
    --------
    >>> from bogie import PAPER_GAINS
    >>> A0, A1 = delay_system(None, 350.0, PAPER_GAINS)
    >>> A0.shape, A1.shape
    ((16, 16), (16, 16))
    """
    model = LinearModel(params, speed_kmh)
    A1 = model.closed_loop(gains) - model.A  # -B K_c D T_1
    return model.A, A1


@dataclasses.dataclass(frozen=True)
class RefinedRoots(Result):
    """Roots of the characteristic equation refined by Newton's method (``refined_roots.json``:
    the complex roots as [re, im] pairs)."""

    FILE = "refined_roots.json"
    COMPLEX = ("roots",)

    roots: np.ndarray  #: [rad/s]
    residuals: np.ndarray  #: smallest singular value of M(lambda) relative to |M(lambda)|
    iterations: np.ndarray
    converged: np.ndarray

    def plot(self, ax=None):
        """The roots in the complex plane, the unconverged ones marked; returns the figure."""
        figure, axes = new_axes(ax, size=(5, 4))
        ax = axes[0, 0]
        done = self.converged.astype(bool)
        ax.plot(self.roots.real[done], self.roots.imag[done] / (2 * np.pi), "o", label="converged")
        if not done.all():
            ax.plot(self.roots.real[~done], self.roots.imag[~done] / (2 * np.pi), "x", color="tab:red",
                    label="not converged")
        ax.set_xlabel("Re(lambda) [1/s]")
        ax.set_ylabel("Im(lambda) / 2 pi [Hz]")
        ax.legend(fontsize=8)
        return figure


def refine_roots(A0: np.ndarray, A1: np.ndarray, tau: float, guesses: Sequence[complex],
                 tolerance: float = 1e-12, max_iterations: int = 30) -> RefinedRoots:
    """Newton's method on ``M(lambda) v = 0, c^H v = 1`` with ``M(lambda) = lambda I - A0 - A1 e^{-lambda tau}``.

    Each guess (e.g. a CTA root) starts from the singular vector of ``M`` at the guess. The residual
    is ``sigma_min(M(lambda)) / |M(lambda)|_2``: near machine precision at a true root.

    Parameters
    ----------
    A0, A1 : ndarray
        The square matrices of ``x' = A0 x(t) + A1 x(t - tau)`` (see :func:`delay_system`).
    tau : float
        The delay [s].
    guesses : sequence of complex
        Starting roots [rad/s], one per root to refine.
    tolerance : float
        Newton stops when its step in lambda is at most ``tolerance * max(1, |lambda|)``.
    max_iterations : int
        The most Newton steps per root.

    Returns
    -------
    RefinedRoots
        Per guess: the root [rad/s], its residual [-], the iterations and whether it converged.

    Raises
    ------
    numpy.linalg.LinAlgError
        A singular Newton system (the inputs are not validated). A guess that does not converge is
        no error: it comes back with ``converged = False``.

    Examples
    --------
    >>> from bogie import PAPER_GAINS, BogieParameters
    >>> A0, A1 = delay_system(BogieParameters().with_yaw_damper_fault(), 350.0, PAPER_GAINS)
    >>> refined = refine_roots(A0, A1, 0.015, [-2.0 + 42.0j])
    >>> refined.converged, refined.roots.round(3)
    (array([ True]), array([-2.599+42.762j]))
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
    """Exact roots of ``x' = a x(t) + b x(t - tau)`` (the closed-form reference for the CTA tests).

    ``lambda = a + W_k(b tau e^{-a tau}) / tau`` on the Lambert W branches ``k``.

    Parameters
    ----------
    a, b : float
        The coefficients of the undelayed and the delayed term [1/s].
    tau : float
        The delay [s], > 0.
    branches : sequence of int
        The Lambert W branches ``k`` (default -5 to 5).

    Returns
    -------
    ndarray of complex
        One root [rad/s] per branch.

    Examples
    --------
    >>> scalar_delay_roots(-1.0, -2.0, 1.0, branches=[0]).round(4)
    array([-0.0925+1.9973j])
    """
    from scipy.special import lambertw

    if not real(tau, "tau") > 0.0:
        raise ValueError(f"tau = {tau:g} s is outside the allowed range (0, inf) s (the Lambert W form divides by it)")
    return np.array([a + lambertw(b * tau * np.exp(-a * tau), k) / tau for k in branches])


@dataclasses.dataclass(frozen=True)
class NodeConvergence(Result):
    """The band-limited index and the unrestricted zeta_max of the CTA against its number of nodes."""

    FILE = "node_convergence.json"

    nodes: np.ndarray  #: (k,) N
    band_limited: np.ndarray  #: (k,) zeta_max over the roots in the band [-]
    unrestricted: np.ndarray  #: (k,) zeta_max over every root of the CTA matrix [-]

    def plot(self, ax=None):
        """Both indices against N; returns the figure."""
        figure, axes = new_axes(ax, size=(6, 4.2))
        axes[0, 0].plot(self.nodes, self.band_limited, "o-", label="band-limited")
        axes[0, 0].plot(self.nodes, self.unrestricted, "s--", label="unrestricted")
        axes[0, 0].set_xlabel("Chebyshev nodes N")
        axes[0, 0].set_ylabel("zeta_max [-]")
        axes[0, 0].legend()
        return figure


def node_convergence(params: BogieParameters | None = None, speed_kmh: float = 350.0,
                     gains: Sequence[float] | None = None, delay_s: float = 0.015,
                     nodes: Sequence[int] = (5, 10, 15, 20, 30, 40), band_hz: float = DEFAULT_BAND_HZ,
                     form: str = "reduced") -> NodeConvergence:
    """The band-limited index and the unrestricted zeta_max against the number of nodes N.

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
    nodes : sequence of int
        The node counts N, each in [2, 400].
    band_hz : float
        The band [Hz] of the band-limited index, > 0.
    form : {"reduced", "full"}
        The CTA's form.

    Returns
    -------
    NodeConvergence
        Per N: the band-limited and the unrestricted zeta_max [-].

    Raises
    ------
    ValueError
        As :func:`delay_matrix`, for any N; ``band_hz`` not > 0.

    Examples
    --------
    >>> from bogie import PAPER_GAINS, BogieParameters
    >>> fault = BogieParameters().with_yaw_damper_fault()
    >>> node_convergence(fault, 350.0, PAPER_GAINS, 0.015, nodes=(5, 10, 20)).band_limited.round(4)
    array([-0.0607, -0.0607, -0.0607])
    """
    # One eigen-solve per N; the two indices are two filters of the same roots.
    limited, unrestricted = [], []
    for n in nodes:
        values = delayed_eigenvalues(params, speed_kmh, gains, delay_s, n, form)
        band = band_rad_per_s(band_hz)
        limited.append(_core.delay.band_limited_index(values, band, DEFAULT_NEUTRAL_TOLERANCE).zeta_max)
        unrestricted.append(_core.delay.band_limited_index(values, np.inf, DEFAULT_NEUTRAL_TOLERANCE).zeta_max)
    return NodeConvergence(np.asarray(nodes), np.asarray(limited), np.asarray(unrestricted))


@dataclasses.dataclass(frozen=True)
class CtaAccuracy(Result):
    """Error of the CTA roots against Newton-refined roots, by number of nodes N (``cta_accuracy.json``,
    ``cta_accuracy.csv``, ``cta_accuracy.png``)."""

    FILE = "cta_accuracy.json"
    FIGURE = "cta_accuracy.png"
    FIGURE_DPI = 120
    COMPLEX = ("reference",)

    nodes: np.ndarray  #: (k,)
    reference: np.ndarray  #: the refined roots (upper conjugates) [rad/s]
    residuals: np.ndarray  #: their residuals sigma_min(M) / |M|
    errors: dict[str, np.ndarray]  #: form -> (k,) largest relative error over the reference roots

    def write_files(self, folder) -> None:
        """``cta_accuracy.csv``: the errors by N."""
        self.to_csv(folder / "cta_accuracy.csv")

    def rows(self) -> list[tuple[str, str]]:
        return [(f"N = {n}", ", ".join(f"{form} {self.errors[form][i]:.2e}" for form in self.errors))
                for i, n in enumerate(self.nodes)]

    def plot(self, ax=None):
        """Root error against the number of nodes per CTA form (log scale); returns the figure."""
        figure, axes = new_axes(ax, size=(6, 4.2))
        ax = axes[0, 0]
        for form, error in self.errors.items():
            ax.semilogy(self.nodes, np.maximum(error, 1e-17), "o-", label=f"{form} form")
        ax.set_xlabel("Chebyshev nodes N")
        ax.set_ylabel("largest relative root error [-]")
        ax.set_title(f"CTA against Newton-refined roots ({self.reference.size} least-damped)")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend()
        figure.tight_layout()
        return figure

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
    """The CTA's convergence in N: each form's largest root error against Newton-refined roots.

    The ``roots`` least-damped roots in the band are refined by Newton's method from the N = 60
    approximation, then each form's largest error is measured.

    Parameters
    ----------
    params : BogieParameters, optional
        The bogie (default: the built-in one with the yaw-damper fault, unlike the other functions).
    speed_kmh : float
        Vehicle speed [km/h], in [1, 1500] km/h.
    gains : sequence of 4 float
        ``[k1, k2, k3, k4]``: k1, k3 [N/m] on the relative displacement, k2, k4 [N s/m] on the
        absolute velocity (default: the paper's; required, ``None`` is refused).
    delay_s : float
        The feedback's delay [s], > 0.
    nodes : sequence of int
        The node counts N compared, each in [2, 400].
    roots : int
        How many least-damped roots in the band (upper conjugates) are the reference.
    band_hz : float
        The band [Hz] the reference roots are taken from, > 0.

    Returns
    -------
    CtaAccuracy
        The node counts, the refined reference roots [rad/s] with their residuals, and per form the
        largest relative root error [-] at each N.

    Raises
    ------
    ValueError
        ``delay_s`` not > 0; ``band_hz`` not > 0; a speed outside [1, 1500] km/h; gains that are not
        one vector of 4 (``None`` included); ``nodes`` outside [2, 400].

    Examples
    --------
    >>> accuracy = cta_accuracy(nodes=(4, 8, 14))
    >>> accuracy.reference.shape, bool(accuracy.errors["reduced"][-1] < 1e-12)
    ((6,), True)
    """
    params = params if params is not None else BogieParameters().with_yaw_damper_fault()
    if not delay_s > 0:
        raise ValueError(f"delay_s = {delay_s} must be > 0 s for an accuracy study")
    band = band_rad_per_s(band_hz)
    A0, A1 = delay_system(params, speed_kmh, gains)
    start = delayed_eigenvalues(params, speed_kmh, gains, delay_s, nodes=60)
    start = start[(np.abs(start.imag) <= band) & (start.imag >= 0)]
    start = start[np.argsort(-start.real / np.abs(start))][:roots]
    if start.size == 0:
        raise ValueError(f"band_hz = {band_hz:g} Hz holds no root of the delayed loop: nothing to measure the CTA "
                         "against (the default band is 60 Hz)")
    refined = refine_roots(A0, A1, delay_s, start)
    errors = {form: np.empty(len(nodes)) for form in FORMS}
    for form in FORMS:
        for i, n in enumerate(nodes):  # one eigen-solve per (form, N); its size changes with N
            values = delayed_eigenvalues(params, speed_kmh, gains, delay_s, n, form)
            distance = np.abs(values[np.newaxis, :] - refined.roots[:, np.newaxis]).min(axis=1)
            errors[form][i] = np.max(distance / np.abs(refined.roots))
    return CtaAccuracy(np.asarray(nodes), refined.roots, refined.residuals, errors)
