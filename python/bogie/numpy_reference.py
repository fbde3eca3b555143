"""NumPy implementations of the batch stability index: an independent reference for the C++ core,
and the "obvious alternative" a user would write, for the benchmarks and tests."""

from __future__ import annotations

import dataclasses

import numpy as np

from bogie.model import LinearModel
from bogie.stability import DEFAULT_NEUTRAL_TOLERANCE


@dataclasses.dataclass(frozen=True)
class NumpyModel:
    """The open loop as plain arrays (picklable): A, B and the output on the full state, D T_1."""

    A: np.ndarray
    B: np.ndarray
    DT1: np.ndarray

    @classmethod
    def of(cls, model: LinearModel) -> "NumpyModel":
        return cls(model.A.copy(), model.B.copy(), model.D @ model.T[:8])


def closed_loops(model: LinearModel | NumpyModel, gains: np.ndarray) -> np.ndarray:
    """A_cl = A - B K_c D T_1 for every gain vector ``(n, 4)``, vectorised: shape ``(n, 16, 16)``."""
    arrays = model if isinstance(model, NumpyModel) else NumpyModel.of(model)
    gains = np.atleast_2d(np.asarray(gains, dtype=float))
    Kc = np.zeros((gains.shape[0], 2, 4))
    Kc[:, 0, 0], Kc[:, 0, 2], Kc[:, 1, 1], Kc[:, 1, 3] = gains.T
    return arrays.A[np.newaxis] - arrays.B[np.newaxis] @ (Kc @ arrays.DT1[np.newaxis])


def zeta_max_of_matrices(matrices: np.ndarray, neutral_tolerance: float = DEFAULT_NEUTRAL_TOLERANCE) -> np.ndarray:
    """zeta_max of a stack of system matrices by ``numpy.linalg.eigvals``."""
    values = np.linalg.eigvals(matrices)
    modulus = np.abs(values)
    ratio = np.where(modulus > neutral_tolerance, values.real / np.maximum(modulus, 1e-300), -np.inf)
    return ratio.max(axis=-1)


def zeta_max(model: LinearModel | NumpyModel, gains: np.ndarray) -> np.ndarray:
    """zeta_max of the closed loops of ``model`` for gains ``(n, 4)``, all in NumPy."""
    return zeta_max_of_matrices(closed_loops(model, gains))
