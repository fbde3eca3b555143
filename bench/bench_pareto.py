"""The Pareto front of Eq. 12 (10 kg and 850 kg, 350 km/h, faulty bogie), three ways in one run:

- bogie's epsilon-constraint method (bogie.design.epsilon.epsilon_front: the compiled SQP on exact
  sensitivities, continued level to level);
- bogie's NSGA-II at the paper's budget (population 500, 1000 generations, pymoo + C++ batch);
- what a user could write: SciPy's SLSQP over a NumPy model with finite-difference gradients of
  zeta_max (numpy.linalg.eigvals), 29 levels of zeta_set from the least zeta_max to 0, four starts
  per level (the previous level's design and three quasi-random ones).
Printed: time, designs, hypervolume (the package's measure, docs/optimization.md).
Run:  python bench/bench_pareto.py [--skip-nsga2]
For a fair NumPy, run with OPENBLAS_CORETYPE and OPENBLAS_L2_SIZE unset (see the README).
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from scipy.optimize import minimize
from scipy.stats import qmc

from bogie import BogieParameters, LinearModel
from bogie.design.epsilon import epsilon_front
from bogie.design.optimize import ParetoFront, max_effort, optimize_gains
from bogie.linear.numpy_reference import NumpyModel, closed_loops, zeta_max_of_matrices

SPEED_KMH, BOUND, LEVELS = 350.0, 1e5, 29


def numpy_peer(params: BogieParameters) -> tuple[ParetoFront, float]:
    """SLSQP with finite differences over a NumPy model: the front and its time [s]."""
    start = time.perf_counter()
    model = NumpyModel.of(LinearModel(params, SPEED_KMH))

    def zeta(k):
        return float(zeta_max_of_matrices(closed_loops(model, k[np.newaxis]))[0])

    box = [(-BOUND, BOUND)] * 4
    randoms = (qmc.Sobol(4, seed=1).random(4)[:3] * 2 - 1) * BOUND
    first = min((minimize(zeta, x0, method="SLSQP", bounds=box, options={"ftol": 1e-10}) for x0 in randoms),
                key=lambda r: r.fun)
    designs, previous = [first.x], first.x
    for level in np.linspace(first.fun, 0.0, LEVELS)[1:]:
        constraint = {"type": "ineq", "fun": lambda k, level=level: level - zeta(k)}
        ends = [minimize(lambda k: float(k @ k) / BOUND**2, x0, method="SLSQP", bounds=box,
                         constraints=[constraint], options={"ftol": 1e-12}) for x0 in (previous, *randoms)]
        feasible = [r.x for r in ends if zeta(r.x) <= level + 1e-6]
        previous = min(feasible, key=lambda k: k @ k) if feasible else previous
        designs.append(previous)
    gains = np.array(designs)
    zetas = zeta_max_of_matrices(closed_loops(model, gains))
    settings = {"params": params.to_dict(), "speed_kmh": SPEED_KMH, "max_effort": max_effort(np.full(4, -BOUND),
                                                                                           np.full(4, BOUND))}
    return ParetoFront(gains, zetas, np.sum(gains**2, axis=1), settings), time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--skip-nsga2", action="store_true", help="leave out the 30-40 s NSGA-II runs")
    args = parser.parse_args()
    epsilon_front(BogieParameters().with_yaw_damper_fault(), SPEED_KMH, levels=3)  # imports, first calls
    print(f"Pareto fronts at {SPEED_KMH:g} km/h, faulty bogie, gains in [-1e5, 1e5]")
    print(f"{'mass':>6} {'method':<44}{'time [s]':>9}{'designs':>9}{'hypervolume':>13}")
    for mass in (10.0, 850.0):
        params = BogieParameters(oscillator_mass=mass).with_yaw_damper_fault()
        rows = []
        start = time.perf_counter()
        front = epsilon_front(params, SPEED_KMH)
        rows.append(("bogie epsilon-constraint (exact sensitivities)", time.perf_counter() - start, front))
        if not args.skip_nsga2:
            start = time.perf_counter()
            nsga = optimize_gains(params, SPEED_KMH, seed=1)
            rows.append(("bogie NSGA-II 500 x 1000 (pymoo + C++)", time.perf_counter() - start, nsga))
        peer, seconds = numpy_peer(params)
        rows.append((f"SciPy SLSQP + NumPy finite differences, {LEVELS} levels", seconds, peer))
        for name, seconds, result in rows:
            print(f"{mass:>4g}kg {name:<44}{seconds:>9.2f}{len(result.zeta_max):>9}{result.hypervolume():>13.6f}")


if __name__ == "__main__":
    main()
