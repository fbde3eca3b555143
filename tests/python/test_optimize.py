import numpy as np
import pytest
from pymoo.algorithms.moo.nsga2 import NSGA2
from pymoo.optimize import minimize

import bogie
from bogie import PAPER_GAINS, BogieParameters, LinearModel
from bogie.linear.numpy_reference import NumpyGainProblem
from bogie.design.optimize import ParetoFront, optimize_gains, select_design

FAULT = BogieParameters().with_yaw_damper_fault()


def test_selection_rule_of_eq_13():
    gains = np.arange(20.0).reshape(5, 4)
    zeta = np.array([-0.20, -0.16, -0.151, -0.149, -0.10])
    effort = np.array([50.0, 40.0, 30.0, 20.0, 10.0])
    chosen = select_design(gains, zeta, effort)
    assert chosen.zeta_set == -0.15 and chosen.zeta_max == -0.151 and chosen.gains == (8.0, 9.0, 10.0, 11.0)
    # A front that never reaches -0.15: zeta_set is its own minimum, and that point is chosen.
    weak = select_design(gains, zeta + 0.1, effort)
    assert weak.zeta_set == pytest.approx(-0.10) and weak.zeta_max == pytest.approx(-0.10)
    with pytest.raises(ValueError, match="empty"):
        select_design(np.zeros((0, 4)), np.zeros(0), np.zeros(0))


def test_runs_are_reproducible_by_seed():
    a = optimize_gains(FAULT, population=20, generations=10, seed=5)
    b = optimize_gains(FAULT, population=20, generations=10, seed=5)
    c = optimize_gains(FAULT, population=20, generations=10, seed=6)
    assert np.array_equal(a.gains, b.gains) and not np.array_equal(a.gains, c.gains)
    assert a.settings["evaluations"] == 200


def test_the_front_is_that_of_pymoo_over_a_numpy_model():
    # Same NSGA-II, same seed, the objective by the C++ batch or by NumPy's eigvals: the fronts agree
    # (a wrong or biased C++ index, or gains passed in another order, would change them).
    front = optimize_gains(FAULT, population=40, generations=40, seed=2)
    res = minimize(NumpyGainProblem(LinearModel(FAULT, 350.0)), NSGA2(pop_size=40), ("n_gen", 40), seed=2,
                   verbose=False)
    order = np.lexsort((res.F[:, 1], res.F[:, 0]))
    ours = np.lexsort((front.effort, front.zeta_max))
    np.testing.assert_allclose(front.zeta_max[ours], res.F[order, 0], atol=1e-10)
    np.testing.assert_allclose(front.gains[ours], res.X[order], rtol=1e-9)
    assert front.hypervolume() > 0


def test_selected_design_at_350_kmh_meets_the_limit_with_least_effort():
    front = optimize_gains(FAULT, population=100, generations=100, seed=1)
    chosen = front.select()
    assert chosen.zeta_max <= -0.15
    # Recomputed independently, the design keeps its index.
    assert bogie.zeta_max(FAULT, 350.0, chosen.gains) == pytest.approx(chosen.zeta_max, abs=1e-12)
    # The paper's gains also meet -0.15 here (zeta_max -0.158); the optimiser needs less effort.
    assert bogie.zeta_max(FAULT, 350.0, PAPER_GAINS) <= -0.15
    assert chosen.effort < float(np.sum(np.square(PAPER_GAINS)))
    # The paper: minimum zeta_max on the 10 kg front about -0.16.
    assert front.zeta_max.min() == pytest.approx(-0.16, abs=0.01)


def test_interrupted_run_resumes_from_its_checkpoint_to_the_same_front(tmp_path):
    checkpoint = tmp_path / "run.pkl"
    reference = optimize_gains(FAULT, population=24, generations=30, seed=4)

    def stop_at_17(generation, generations, best):
        if generation == 17:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        optimize_gains(FAULT, population=24, generations=30, seed=4, progress=stop_at_17, checkpoint=checkpoint,
                       checkpoint_every=5)
    assert checkpoint.exists()
    resumed = optimize_gains(FAULT, population=24, generations=30, seed=4, checkpoint=checkpoint, checkpoint_every=5)
    assert np.array_equal(resumed.gains, reference.gains)
    assert not checkpoint.exists()
    with pytest.raises(KeyboardInterrupt):
        optimize_gains(FAULT, population=24, generations=30, seed=4, progress=stop_at_17, checkpoint=checkpoint,
                       checkpoint_every=5)
    with pytest.raises(ValueError, match="other settings"):
        optimize_gains(FAULT, population=24, generations=30, seed=9, checkpoint=checkpoint)


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"bounds": (1e5, -1e5)}, "infeasible gain bounds"),
        ({"bounds": ((0, 0, 0, 0), (1, 1, 0, 1))}, "infeasible gain bounds"),
        ({"bounds": (-np.inf, 1e5)}, "finite"),
        ({"population": 3}, "population = 3"),
        ({"population": 10.5}, "population"),
        ({"generations": 0}, "generations"),
        ({"speed_kmh": 0.0}, "speed_kmh"),
    ],
)
def test_bad_settings_fail_before_any_work(kwargs, message):
    with pytest.raises(ValueError, match=message):
        optimize_gains(FAULT, **kwargs)


def test_front_saves_loads_and_plots(tmp_path):
    matplotlib = pytest.importorskip("matplotlib")
    matplotlib.use("Agg")
    front = optimize_gains(FAULT, population=20, generations=5, seed=2)
    saved = front.save(tmp_path)
    loaded = ParetoFront.load(tmp_path, saved.name)
    assert np.array_equal(loaded.gains, front.gains) and loaded.settings["seed"] == 2
    assert (tmp_path / f"{front.stem}.csv").read_text().startswith("k1_N_per_m,k2_Ns_per_m")
    ax = front.plot().axes[0]
    assert ax.get_yscale() == "log" and len(ax.lines) == 2


def test_pygmo_driver_reaches_the_same_front_quality_and_resumes(tmp_path):
    pytest.importorskip("pygmo")
    reference = optimize_gains(FAULT, population=40, generations=40, seed=3, driver="pygmo", checkpoint_every=10)
    pymoo_front = optimize_gains(FAULT, population=40, generations=40, seed=3)
    assert reference.settings["evaluations"] == 40 * 41
    assert reference.hypervolume() == pytest.approx(pymoo_front.hypervolume(), rel=0.02)
    checkpoint = tmp_path / "pygmo.pkl"

    def stop_at_20(generation, generations, best):
        if generation == 20:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        optimize_gains(FAULT, population=40, generations=40, seed=3, driver="pygmo", checkpoint_every=10,
                       progress=stop_at_20, checkpoint=checkpoint)
    resumed = optimize_gains(FAULT, population=40, generations=40, seed=3, driver="pygmo", checkpoint_every=10,
                             checkpoint=checkpoint)
    assert np.array_equal(resumed.gains, reference.gains)
    with pytest.raises(ValueError, match="multiple of 4"):
        optimize_gains(FAULT, population=42, driver="pygmo")
    with pytest.raises(ValueError, match="driver"):
        optimize_gains(FAULT, driver="scipy")


def test_delay_aware_design_tolerates_the_delay_it_was_designed_for():
    from bogie import delay
    from bogie.design.optimize import stability_index

    tau = 0.015
    aware = optimize_gains(FAULT, population=60, generations=60, seed=1, delays_s=tau).select()
    blind = optimize_gains(FAULT, population=60, generations=60, seed=1).select()
    assert aware.zeta_max == pytest.approx(delay.delayed_zeta_max(FAULT, 350.0, aware.gains, tau), abs=1e-12)
    # Designed without the delay, the gains lose most of their margin at 15 ms; designed with it, not.
    assert aware.zeta_max < delay.delayed_zeta_max(FAULT, 350.0, blind.gains, tau) - 0.03
    gains = np.array([blind.gains, aware.gains])
    worst = stability_index(FAULT, 350.0, gains, (0.0, 0.01, 0.02))
    each = [[delay.delayed_zeta_max(FAULT, 350.0, g, d) for d in (0.0, 0.01, 0.02)] for g in gains]
    assert np.allclose(worst, np.max(each, axis=1), atol=1e-12)
    with pytest.raises(ValueError, match="delays_s"):
        optimize_gains(FAULT, delays_s=-0.01)
