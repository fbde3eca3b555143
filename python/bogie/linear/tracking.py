"""Following eigenmodes across a parameter sweep by continuity, and finding the hunting mode."""

from __future__ import annotations

import numpy as np

from bogie.linear.model import DOF_NAMES

#: A wheelset-dominated mode has at least this share of its mass-weighted amplitude in the wheelsets.
WHEELSET_SHARE_FOR_HUNTING = 0.5


def participation(vectors: np.ndarray, masses: np.ndarray) -> np.ndarray:
    """Share of each DOF in each mode: ``m_j |q_j|^2`` normalised per mode (kinetic-energy-like).

    ``vectors`` has shape ``(..., 2 n, s)`` (columns are modes, positions first); returns
    ``(..., n, s)``.
    """
    n = masses.shape[-1]
    weighted = masses[..., :, np.newaxis] * np.abs(vectors[..., :n, :]) ** 2
    return weighted / np.maximum(weighted.sum(axis=-2, keepdims=True), np.finfo(float).tiny)


def match_modes(previous_values, previous_vectors, values, vectors) -> np.ndarray:
    """Permutation ``p`` such that mode ``p[j]`` of the new set continues mode ``j`` of the previous.

    Cost: one minus the modal assurance criterion of the eigenvectors plus the relative eigenvalue
    distance (which separates complex conjugates), minimised by the Hungarian algorithm.
    """
    overlap = np.abs(previous_vectors.conj().T @ vectors) ** 2
    norms = np.outer(np.sum(np.abs(previous_vectors) ** 2, axis=0), np.sum(np.abs(vectors) ** 2, axis=0))
    mac = overlap / np.maximum(norms, np.finfo(float).tiny)
    from scipy.optimize import linear_sum_assignment  # imported here: scipy.optimize is slow to import

    distance = np.abs(previous_values[:, np.newaxis] - values[np.newaxis, :])
    scale = np.abs(previous_values)[:, np.newaxis] + np.abs(values)[np.newaxis, :] + 1e-12
    _, columns = linear_sum_assignment((1.0 - mac) + distance / scale)
    return columns


def track(values: np.ndarray, vectors: np.ndarray) -> np.ndarray:
    """Order the modes of each step of a sweep so that column j is one continuous branch.

    ``values`` has shape ``(m, s)`` and ``vectors`` ``(m, s, s)`` (columns are modes). Returns
    ``order`` of shape ``(m, s)``: ``values[i, order[i, j]]`` is branch j at step i.
    """
    m, s = values.shape
    order = np.empty((m, s), dtype=int)
    order[0] = np.arange(s)
    for i in range(1, m):
        prev = order[i - 1]
        order[i] = match_modes(values[i - 1, prev], vectors[i - 1][:, prev], values[i], vectors[i])
    return order


def klingel_frequency_hz(speed: float, wheel_radius: float, contact_semispacing: float, conicity: float) -> float:
    """Kinematic hunting frequency of a free wheelset [Hz]: v / (2 pi sqrt(r0 l0 / lambda_e)) (Klingel)."""
    return speed / (2 * np.pi * np.sqrt(wheel_radius * contact_semispacing / conicity))


def find_hunting(values: np.ndarray, vectors: np.ndarray, masses: np.ndarray, kinematic_hz: float) -> int:
    """Index of the hunting mode among the modes of one speed.

    The hunting mode is an oscillation dominated by the wheelsets (mass-weighted share >= 0.5) at a
    kinematic frequency, of the order of Klingel's ``kinematic_hz`` (a bogie's kinematic modes lie
    between the rigid-bogie value, about half of it, and the free-wheelset value; the cut is at
    twice it). Among those modes the least damped is the one that hunts. If no mode qualifies, the
    least-damped oscillatory mode is taken.
    """
    share = participation(vectors, masses)[:4].sum(axis=0)
    oscillatory = values.imag > 1e-9 * np.maximum(np.abs(values), 1.0)
    kinematic = values.imag / (2 * np.pi) <= 2.0 * kinematic_hz
    candidates = np.flatnonzero(oscillatory & kinematic & (share >= WHEELSET_SHARE_FOR_HUNTING))
    pool = candidates if candidates.size else (np.flatnonzero(oscillatory) if oscillatory.any() else np.arange(values.size))
    modulus = np.abs(values[pool])  # a zero eigenvalue (a free rigid-body mode) has the ratio 0
    ratio = np.divide(values.real[pool], modulus, out=np.zeros(pool.size), where=modulus > 0)
    return int(pool[np.argmax(ratio)])


#: Mode names by the group of DOFs that carries most of the mode (the two wheelsets, or the two
#: oscillators, move together in most modes).
_GROUPS = {
    "wheelset lateral": ("y_w1", "y_w2"), "wheelset yaw": ("phi_w1", "phi_w2"),
    "frame lateral": ("y_f",), "frame yaw": ("phi_f",), "oscillators": ("y_o1", "y_o2"),
}


def describe(shares: np.ndarray) -> str:
    """A short name for a mode from its DOF shares ``(n_dof,)``: the group carrying most of it."""
    index = {name: i for i, name in enumerate(DOF_NAMES[: shares.shape[0]])}
    totals = {group: sum(shares[index[d]] for d in dofs if d in index) for group, dofs in _GROUPS.items()}
    return max(totals, key=totals.get)
