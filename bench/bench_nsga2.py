"""The paper-scale NSGA-II run (population 500, 1000 generations) against the peers a user would
pick: pymoo's NSGA-II over a NumPy model, and pygmo's NSGA-II with a NumPy fitness.

Run:  python bench/bench_nsga2.py [--population 500] [--generations 1000] [--seed 1]
Prints wall time, the share of it spent evaluating, hypervolume, and the ratios, from one run.
"""

from __future__ import annotations

import argparse
import time

import numpy as np
import pygmo as pg
from pymoo.algorithms.moo.nsga2 import NSGA2
from pymoo.optimize import minimize

from bogie import BogieParameters, LinearModel, numpy_reference
from bogie.design.optimize import ParetoFront, optimize_gains
from bogie.linear.numpy_reference import NumpyGainProblem, NumpyModel


class NumpyPygmoProblem:
    """pygmo user problem: NumPy fitness per individual, and a batch form for pygmo's bfe."""

    def __init__(self, model: NumpyModel) -> None:
        self.model, self.seconds = model, 0.0

    def fitness(self, x):
        return self.batch_fitness(x)

    def batch_fitness(self, dvs):
        start = time.perf_counter()
        X = np.asarray(dvs, dtype=float).reshape(-1, 4)
        F = np.column_stack([numpy_reference.zeta_max(self.model, X), np.sum(X**2, axis=1)]).ravel()
        self.seconds += time.perf_counter() - start
        return F

    def get_bounds(self):
        return ([-1e5] * 4, [1e5] * 4)

    def get_nobj(self):
        return 2


def run_pygmo_numpy(model, population, generations, seed, batch):
    start = time.perf_counter()
    nsga2 = pg.nsga2(gen=generations, seed=seed)
    bfe = pg.bfe(pg.member_bfe()) if batch else None
    if batch:
        nsga2.set_bfe(bfe)
    algorithm = pg.algorithm(nsga2)
    pop = pg.population(pg.problem(NumpyPygmoProblem(model)), size=population, seed=seed, **({"b": bfe} if batch else {}))
    pop = algorithm.evolve(pop)
    seconds = time.perf_counter() - start
    F = pop.get_f()
    front = pg.non_dominated_front_2d(F)
    evaluation = pop.problem.extract(NumpyPygmoProblem).seconds
    return pop.get_x()[front], F[front], seconds, evaluation


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--population", type=int, default=500)
    parser.add_argument("--generations", type=int, default=1000)
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()
    params = BogieParameters().with_yaw_damper_fault()
    model = numpy_reference.NumpyModel.of(LinearModel(params, 350.0))
    n, g, seed = args.population, args.generations, args.seed

    rows = []
    for driver in ("pymoo", "pygmo"):
        front = optimize_gains(params, 350.0, population=n, generations=g, seed=seed, driver=driver,
                               checkpoint_every=g)
        rows.append((f"bogie ({driver} NSGA-II + C++ batch)", front.settings["seconds"],
                     front.settings["evaluation_seconds"], front))
    settings = rows[0][3].settings

    start = time.perf_counter()
    problem = NumpyGainProblem(model)
    res = minimize(problem, NSGA2(pop_size=n), ("n_gen", g), seed=seed, verbose=False)
    rows.append(("pymoo NSGA-II + NumPy model", time.perf_counter() - start, problem.seconds,
                 ParetoFront(res.X, res.F[:, 0], res.F[:, 1], settings)))
    for batch, name in ((True, "pygmo NSGA-II + NumPy batch fitness"), (False, "pygmo NSGA-II + NumPy fitness")):
        X, F, seconds, evaluation = run_pygmo_numpy(model, n, g, seed, batch)
        rows.append((name, seconds, evaluation, ParetoFront(X, F[:, 0], F[:, 1], settings)))

    print(f"NSGA-II, population {n}, {g} generations, seed {seed}, 350 km/h, faulty bogie, 10 kg / 5 Hz / 0.5")
    print(f"{'run':<40}{'time [s]':>10}{'evaluating':>12}{'optimiser':>11}{'hypervolume':>13}{'min zeta':>10}")
    for name, seconds, evaluation, front in rows:
        print(f"{name:<40}{seconds:>10.2f}{evaluation / seconds:>11.0%}{1 - evaluation / seconds:>11.0%}"
              f"{front.hypervolume():>13.6f}{front.zeta_max.min():>10.4f}")
    ours = {name: seconds for name, seconds, _, _ in rows[:2]}
    for name, seconds, _, _ in rows[2:]:
        print(f"speed-up against {name}: " + ", ".join(f"{k.split('(')[1].split(' ')[0]} {seconds / v:.2f}x"
                                                        for k, v in ours.items()))


if __name__ == "__main__":
    main()
