"""Gradient of zeta_max by the four gains: bogie's exact sensitivities against what a user would
otherwise write, in one run on the same cases.

Run:  python bench/bench_sensitivity.py [--n 2000] [--repeat 3]
Ways compared, per case (one thread where a thread count applies):
- bogie.linear.sensitivity.mode_sensitivities (C++, left and right null vectors, modes=1);
- central differences of bogie.zeta_max (C++ batch, 8 more solves per gradient, step 1e-6 of each
  gain's scale): the cheapest derivative-free way, with the error it costs;
- NumPy: batched numpy.linalg.eig, left vectors from the inverse of the eigenvector matrix, and
  w^H dA v / w^H v on the least-damped mode (an exact gradient as a NumPy user would write it).
For a fair NumPy, run with OPENBLAS_CORETYPE and OPENBLAS_L2_SIZE unset (see the README).
"""

from __future__ import annotations

import argparse

import numpy as np
from _timing import best_time

import bogie
from bogie import BogieParameters, LinearModel
from bogie.linear.numpy_reference import NumpyModel, closed_loops
from bogie.linear.sensitivity import mode_sensitivities

SPEED_KMH = 350.0


def finite_differences(params, gains: np.ndarray) -> np.ndarray:
    """d zeta_max / dk by central differences: one batch of 8 n cases."""
    h = 1e-6 * np.maximum(np.abs(gains), 1e4)
    rows = np.concatenate([gains + s * h[:, j, None] * np.eye(4)[j] for j in range(4) for s in (1.0, -1.0)])
    zeta = bogie.zeta_max(params, SPEED_KMH, rows, threads=1).reshape(4, 2, -1)
    return ((zeta[:, 0] - zeta[:, 1]) / (2 * h.T)).T


def numpy_gradient(model: NumpyModel, gains: np.ndarray) -> np.ndarray:
    """The exact gradient in NumPy: eig, inverse of the eigenvectors, the least-damped mode's formula."""
    values, vectors = np.linalg.eig(closed_loops(model, gains))
    zeta = np.where(np.abs(values) > 1e-3, values.real / np.abs(values), -np.inf)
    j = np.argmax(zeta, axis=1)
    rows = np.arange(len(gains))
    lam, v = values[rows, j], vectors[rows, :, j]
    w_h = np.linalg.inv(vectors)[rows, j, :]  # row j of V^-1: the left vector, w^H v = 1
    wB, Cv = w_h @ model.B, np.einsum("ij,nj->ni", model.DT1, v)
    # dA/dk: -B E C with E the unit of K_c at (0, 0), (0, 2), (1, 1), (1, 3) for k1..k4.
    d_lam = -np.stack([wB[:, 0] * Cv[:, 0], wB[:, 0] * Cv[:, 2], wB[:, 1] * Cv[:, 1], wB[:, 1] * Cv[:, 3]], axis=1)
    x, y, r = lam.real, lam.imag, np.abs(lam)
    return ((y * y)[:, None] * d_lam.real - (x * y)[:, None] * d_lam.imag) / (r**3)[:, None]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--n", type=int, default=2000, help="gain vectors")
    parser.add_argument("--repeat", type=int, default=3, help="timing repeats (best is kept)")
    args = parser.parse_args()
    params = BogieParameters().with_yaw_damper_fault()
    gains = np.random.default_rng(0).uniform(-1e5, 1e5, size=(args.n, 4))
    model = NumpyModel.of(LinearModel(params, SPEED_KMH))

    exact = mode_sensitivities(params, SPEED_KMH, gains, modes=2, threads=1)
    simple = exact.zeta[:, 0] - exact.zeta[:, 1] > 1e-4  # where zeta_max has a gradient
    ours = exact.gradient[:, :4]

    def error(other: np.ndarray) -> float:
        diff = np.linalg.norm(other[simple] - ours[simple], axis=1) / np.linalg.norm(ours[simple], axis=1)
        return float(np.median(diff))

    timings = [
        ("bogie mode_sensitivities (C++, exact)", best_time(
            lambda: mode_sensitivities(params, SPEED_KMH, gains, modes=1, threads=1), args.repeat), 0.0),
        ("central differences of bogie.zeta_max (C++)", best_time(
            lambda: finite_differences(params, gains), args.repeat), error(finite_differences(params, gains))),
        ("NumPy eig + inverse, exact formula", best_time(
            lambda: numpy_gradient(model, gains), args.repeat), error(numpy_gradient(model, gains))),
    ]
    t_zeta = best_time(lambda: bogie.zeta_max(params, SPEED_KMH, gains, threads=1), args.repeat)
    print(f"gradient of zeta_max by k1..k4, {args.n} random gain vectors at {SPEED_KMH:g} km/h, one thread "
          f"({simple.sum()} with a simple least-damped mode)")
    print(f"{'method':<46}{'us/case':>9}{'vs bogie':>10}{'median rel. error':>19}")
    base = timings[0][1]
    for name, t, err in timings:
        print(f"{name:<46}{t / args.n * 1e6:>9.1f}{t / base:>9.2f}x{err:>19.1e}")
    print(f"(zeta_max alone: {t_zeta / args.n * 1e6:.1f} us/case)")


if __name__ == "__main__":
    main()
