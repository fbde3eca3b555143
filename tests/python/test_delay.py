import numpy as np
import pytest

import bogie
from bogie import PAPER_GAINS, BogieParameters, _core
from bogie import delay

FAULT = BogieParameters().with_yaw_damper_fault()


def rightmost(values, count):
    return values[np.argsort(-values.real)][:count]


def nearest_distance(values, targets):
    return np.array([np.min(np.abs(values - t)) for t in targets])


@pytest.mark.parametrize("form", ["full", "reduced"])
def test_scalar_delay_equation_against_lambert_w(form):
    # x' = -x(t) - 2 x(t - 1): exact roots on the Lambert W branches. Chebyshev collocation
    # converges spectrally: the principal pair to 1e-10 at N = 10, the next pair from 6e-4 at N = 10
    # to 5e-13 at N = 20 (the bounds below leave a factor of 10).
    a, b, tau = -1.0, -2.0, 1.0
    exact = rightmost(delay.scalar_delay_roots(a, b, tau, branches=range(-3, 4)), 6)
    A0, A1 = np.array([[a]]), np.array([[b]])

    def errors(nodes):
        if form == "full":
            matrix = _core.delay.cta_full(A0, A1, tau, nodes)
        else:
            matrix = _core.delay.cta_reduced(A0, np.array([[b]]), np.array([[1.0]]), tau, nodes)
        return nearest_distance(np.linalg.eigvals(matrix), exact)

    coarse, fine = errors(10), errors(20)
    assert coarse[:2].max() < 1e-9 and coarse[2:4].max() < 1e-2
    assert fine[:4].max() < 5e-12 and fine[4:].max() < 1e-6


def test_newton_refinement_converges_and_cta_converges_to_it():
    A0, A1 = delay.delay_system(FAULT, 350.0, PAPER_GAINS)
    tau = 0.015
    roots = delay.delayed_eigenvalues(FAULT, 350.0, PAPER_GAINS, tau, nodes=40)
    in_band = roots[np.abs(roots.imag) <= 2 * np.pi * 60]
    guesses = in_band[np.argsort(-in_band.real / np.abs(in_band))][:6]
    refined = delay.refine_roots(A0, A1, tau, guesses)
    assert refined.converged.all() and refined.residuals.max() < 1e-14
    assert refined.iterations.max() <= 2  # from the N = 40 CTA, already accurate (measured: 1 step)
    errors = {}
    for nodes in (4, 8, 20):
        cta = delay.delayed_eigenvalues(FAULT, 350.0, PAPER_GAINS, tau, nodes=nodes)
        errors[nodes] = nearest_distance(cta, refined.roots).max() / np.abs(refined.roots).max()
    assert errors[4] > errors[8] > errors[20] or errors[8] < 1e-12
    assert errors[20] < 1e-10


def test_reduced_and_full_forms_agree_and_zero_delay_is_undelayed():
    reduced = delay.delayed_index(FAULT, 350.0, PAPER_GAINS, 0.015)
    full = delay.delayed_index(FAULT, 350.0, PAPER_GAINS, 0.015, form="full")
    assert reduced.zeta_max == pytest.approx(full.zeta_max, abs=1e-10)
    assert reduced.spectral_abscissa == pytest.approx(full.spectral_abscissa, abs=1e-8)
    assert delay.delayed_zeta_max(FAULT, 350.0, PAPER_GAINS, 0.0) == pytest.approx(
        bogie.zeta_max(FAULT, 350.0, PAPER_GAINS), abs=1e-14)
    assert delay.delayed_zeta_max(FAULT, 350.0, PAPER_GAINS, 1e-7) == pytest.approx(
        bogie.zeta_max(FAULT, 350.0, PAPER_GAINS), abs=1e-5)


def test_band_limited_index_has_converged_at_the_default_nodes():
    for speed, tau in ((200.0, 0.015), (350.0, 0.03), (500.0, 0.1)):
        at_default = delay.delayed_zeta_max(FAULT, speed, PAPER_GAINS, tau)
        finer = delay.delayed_zeta_max(FAULT, speed, PAPER_GAINS, tau, nodes=60)
        assert at_default == pytest.approx(finer, abs=1e-6), (speed, tau)


def test_batch_over_delays_matches_single_calls():
    delays = np.linspace(0.0, 0.1, 11)
    batch = delay.delayed_index(FAULT, 200.0, PAPER_GAINS, delays)
    assert batch.zeta_max.shape == (11,)
    assert batch.zeta_max[4] == pytest.approx(delay.delayed_zeta_max(FAULT, 200.0, PAPER_GAINS, delays[4]), abs=1e-14)
    speeds = np.array([200.0, 350.0, 500.0])
    over_speeds = delay.delayed_index(FAULT, speeds, PAPER_GAINS, 0.015, threads=1)
    assert over_speeds.zeta_max[2] == pytest.approx(delay.delayed_zeta_max(FAULT, 500.0, PAPER_GAINS, 0.015))


def test_bad_delay_inputs():
    with pytest.raises(ValueError, match="delay_s"):
        delay.delayed_index(FAULT, 350.0, PAPER_GAINS, -0.01)
    with pytest.raises(ValueError, match="nodes"):
        delay.delayed_index(FAULT, 350.0, PAPER_GAINS, 0.01, nodes=1)
    with pytest.raises(ValueError, match="band_hz"):
        delay.delayed_index(FAULT, 350.0, PAPER_GAINS, 0.01, band_hz=0.0)
    with pytest.raises(ValueError, match="form"):
        delay.delayed_index(FAULT, 350.0, PAPER_GAINS, 0.01, form="half")
    with pytest.raises(ValueError, match="excludes every root"):
        _core.delay.band_limited_index(np.array([-1 + 5j, -1 - 5j]), 1.0)


def test_critical_speed_with_delay_is_where_the_delayed_index_crosses_zero():
    crit = bogie.critical_speed(FAULT, PAPER_GAINS, delay_s=0.015)
    assert crit.status == "found"
    lo, hi = crit.bracket_kmh
    assert delay.delayed_zeta_max(FAULT, lo, PAPER_GAINS, 0.015) < 0 <= delay.delayed_zeta_max(FAULT, hi, PAPER_GAINS, 0.015)
    # Zero delay is the undelayed critical speed; the 15 ms delay lowers it (paper: 520 -> 460 km/h).
    assert bogie.critical_speed(FAULT, PAPER_GAINS, delay_s=0.0).speed_kmh == pytest.approx(
        bogie.critical_speed(FAULT, PAPER_GAINS).speed_kmh, abs=0.02)
    assert crit.speed_kmh < bogie.critical_speed(FAULT, PAPER_GAINS).speed_kmh - 50
    with pytest.raises(ValueError, match="give gains"):
        bogie.critical_speed(FAULT, None, delay_s=0.01)


def test_delayed_root_locus_roots_and_hunting(tmp_path):
    matplotlib = pytest.importorskip("matplotlib")
    matplotlib.use("Agg")
    speeds = np.linspace(20, 600, 12)
    locus = delay.delayed_root_locus(FAULT, speeds, PAPER_GAINS, 0.015, label="15 ms")
    assert len(locus.roots) == 12 and locus.hunting.shape == (12,)
    assert np.allclose(locus.zeta_max, delay.delayed_index(FAULT, speeds, PAPER_GAINS, 0.015).zeta_max, atol=1e-9)
    assert all(np.any(np.isclose(r, h)) for r, h in zip(locus.roots, locus.hunting))
    assert np.all(locus.hunting.imag > 0)
    locus.to_csv(tmp_path / "locus.csv")
    assert sum(len(r) for r in locus.roots) + 1 == len((tmp_path / "locus.csv").read_text().splitlines())
    assert locus.plot(max_frequency_hz=40).axes[0].get_title() == "15 ms"


def test_cta_accuracy_figure_data_converges_spectrally(tmp_path):
    from bogie.cli import main

    result = delay.cta_accuracy(FAULT, nodes=(4, 8, 16, 24))
    assert result.residuals.max() < 1e-13
    for form, error in result.errors.items():
        assert error[0] > 1e-4, form  # N = 4 is far too coarse for 15 ms at these frequencies (2e-3)
        assert error[-1] < 1e-10, form
    assert main(["delay-accuracy", "--out", str(tmp_path)]) == 0
    assert (tmp_path / "cta_accuracy.png").stat().st_size > 10_000
    assert len((tmp_path / "cta_accuracy.csv").read_text().splitlines()) == 10


def test_the_docs_node_convergence_table():
    # docs/delay.md: the band-limited index stays at -0.060666 from N = 10 to 160, the unrestricted
    # one drifts onto spurious kHz roots from N = 80 on.
    result = delay.node_convergence(FAULT, 350.0, PAPER_GAINS, 0.015, nodes=(10, 20, 40, 80, 120, 160))
    np.testing.assert_allclose(result.band_limited, -0.060666, atol=5e-7)
    np.testing.assert_allclose(result.unrestricted, [-0.060666, -0.060666, -0.060666, -0.038997, -0.028279,
                                                        -0.021859], atol=5e-7)


def test_the_delayed_hunting_mode_solves_the_characteristic_equation():
    # The CTA's hunting root and the state part of its eigenvector, checked against the delay
    # equation itself: (lambda I - A0 - A1 e^(-lambda tau)) v = 0 (measured 4.7e-14 of |lambda| |v|
    # at the CTA's 20 nodes; bound 1e-10); the root is the root locus' hunting root.
    lam, v = delay.delayed_hunting_mode(FAULT, 400.0, PAPER_GAINS, 0.015)
    A0, A1 = delay.delay_system(FAULT, 400.0, PAPER_GAINS)
    residual = (lam * np.eye(16) - A0 - A1 * np.exp(-lam * 0.015)) @ v
    assert np.linalg.norm(residual) <= 1e-10 * abs(lam) * np.linalg.norm(v)
    assert v[0] == 1 and lam.imag > 0
    assert lam == delay.delayed_root_locus(FAULT, [400.0], PAPER_GAINS, 0.015).hunting[0]
