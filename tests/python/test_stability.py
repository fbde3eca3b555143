import numpy as np
import pytest

import bogie
from bogie import PAPER_GAINS, BogieParameters, LinearModel
from bogie.linear import numpy_reference
from bogie.linear.numpy_reference import zeta_max_of_matrices
from bogie.linear.tracking import klingel_frequency_hz

FAULT = BogieParameters().with_yaw_damper_fault()


def test_batch_zeta_max_matches_numpy_on_the_same_closed_loops():
    rng = np.random.default_rng(1)
    gains = rng.uniform(-1e5, 1e5, size=(200, 4))
    model = LinearModel(FAULT, 350.0)
    reference = zeta_max_of_matrices(np.stack([model.closed_loop(k) for k in gains]))
    assert np.allclose(numpy_reference.zeta_max(model, gains), reference, rtol=0, atol=1e-12)
    assert np.allclose(bogie.zeta_max(FAULT, 350.0, gains), reference, rtol=0, atol=1e-9)
    assert np.array_equal(bogie.zeta_max(FAULT, 350.0, gains, threads=1), bogie.zeta_max(FAULT, 350.0, gains, threads=2))


def test_batch_over_speeds_and_parameter_sets():
    speeds = np.linspace(50, 500, 12)
    over_speeds = bogie.zeta_max(FAULT, speeds, PAPER_GAINS)
    assert over_speeds.shape == (12,)
    assert over_speeds[3] == pytest.approx(bogie.zeta_max(FAULT, speeds[3], PAPER_GAINS), abs=1e-12)
    params = [FAULT.replace(equivalent_conicity=c) for c in (0.05, 0.15, 0.3)]
    over_params = bogie.zeta_max(params, 300.0)
    assert over_params[1] == pytest.approx(bogie.zeta_max(FAULT, 300.0), abs=1e-12)
    values = bogie.eigenvalues(FAULT, speeds, configuration="passive")
    assert values.shape == (12, 12)


def test_zero_gains_give_the_open_loop():
    assert bogie.zeta_max(FAULT, 350.0, (0, 0, 0, 0)) == pytest.approx(bogie.zeta_max(FAULT, 350.0), abs=1e-12)


@pytest.mark.parametrize("speed", [0.0, -50.0, float("nan")])
def test_bad_speeds_are_rejected(speed):
    with pytest.raises(ValueError, match="speed_kmh"):
        bogie.zeta_max(FAULT, speed)


def test_bad_gain_shapes_and_values_are_rejected():
    with pytest.raises(ValueError, match=r"shape \(4,\) or \(n, 4\)"):
        bogie.zeta_max(FAULT, 350.0, np.zeros((3, 3)))
    with pytest.raises(ValueError, match="finite"):
        bogie.zeta_max(FAULT, 350.0, (1.0, np.nan, 0.0, 0.0))
    with pytest.raises(ValueError, match="broadcast"):
        bogie.zeta_max(FAULT, np.array([100.0, 200.0, 300.0]), np.zeros((2, 4)))
    with pytest.raises(ValueError, match="passive"):
        bogie.zeta_max(FAULT, 350.0, PAPER_GAINS, configuration="passive")
    with pytest.raises(ValueError, match="neutral_tolerance"):
        bogie.zeta_max(FAULT, 350.0, neutral_tolerance=-1.0)


def test_free_oscillator_is_neutral_not_a_division_by_zero():
    p = FAULT.replace(oscillator_frequency=0.0)
    gains = (1000.0, 20000.0, 1000.0, 20000.0)
    modes = bogie.modal_analysis(p, 200.0, gains=gains)
    neutral = [m for m in modes.modes if m.neutral]
    assert neutral and all(m.damping_ratio == 0.0 for m in neutral)
    assert np.isfinite(modes.zeta_max) and modes.zeta_max < 0
    # Counting the neutral modes (tolerance 0) puts zeta_max at their numerical noise, near 0 or above.
    assert bogie.zeta_max(p, 200.0, gains, neutral_tolerance=0.0) > modes.zeta_max


def test_paper_numbers_for_the_faulty_bogie():
    # Section 3.2: the uncontrolled faulty bogie is critically stable at 350 km/h.
    assert abs(bogie.zeta_max(FAULT, 350.0, configuration="passive")) < 0.03
    # Section 4.1: the paper's gains give zeta_max = -0.15 at 350 km/h (5 Hz, 0.5, 10 kg).
    # Tolerance 0.02: our default bogie is representative, not the paper's own table.
    assert bogie.zeta_max(FAULT, 350.0, PAPER_GAINS) == pytest.approx(-0.15, abs=0.02)
    # Fig. 9 (b): linear critical speed 520 km/h; 5 % for the same reason.
    assert bogie.critical_speed(FAULT, PAPER_GAINS).speed_kmh == pytest.approx(520.0, rel=0.05)


def test_critical_speed_fault_lower_and_precise():
    design = bogie.critical_speed(BogieParameters(), configuration="passive")
    fault = bogie.critical_speed(FAULT, configuration="passive")
    assert fault.status == design.status == "found"
    assert fault.speed_kmh < design.speed_kmh
    lo, hi = fault.bracket_kmh
    assert hi - lo <= 0.01 and lo <= fault.speed_kmh <= hi
    assert bogie.zeta_max(FAULT, lo, configuration="passive") < 0 <= bogie.zeta_max(FAULT, hi, configuration="passive")
    assert str(fault) == f"{fault.speed_kmh:.1f} km/h"


def test_critical_speed_outside_the_range_is_reported_not_invented():
    stable = bogie.critical_speed(FAULT, configuration="passive", speed_range_kmh=(20, 100))
    assert stable.status == "stable_throughout" and stable.speed_kmh is None
    unstable = bogie.critical_speed(FAULT, configuration="passive", speed_range_kmh=(500, 600))
    assert unstable.status == "unstable_at_lowest_speed" and unstable.speed_kmh is None
    with pytest.raises(ValueError, match="speed_range_kmh"):
        bogie.critical_speed(FAULT, speed_range_kmh=(300, 200))


def test_hunting_mode_is_kinematic_at_low_speed_and_neutral_at_the_critical_speed():
    speed = 30.0
    modes = bogie.modal_analysis(FAULT, speed, configuration="passive")
    p = FAULT
    free = klingel_frequency_hz(speed / 3.6, p.wheel_radius, p.contact_semispacing, p.equivalent_conicity)
    ratio = p.kalker_lateral / p.kalker_longitudinal
    rigid = free / np.sqrt(1 + ratio * p.semi_wheelbase**2 / p.contact_semispacing**2)
    # A flexibly suspended bogie hunts between the rigid-bogie and the free-wheelset frequencies.
    assert rigid < modes.hunting.frequency_hz < free
    crit = bogie.critical_speed(FAULT, configuration="passive")
    at_crit = bogie.modal_analysis(FAULT, crit.speed_kmh, configuration="passive")
    assert at_crit.hunting.damping_ratio == pytest.approx(0.0, abs=1e-4)
    assert at_crit.hunting.damping_ratio == pytest.approx(at_crit.zeta_max, abs=1e-12)


def test_root_locus_branches_are_continuous_and_hunting_crosses_at_the_critical_speed(tmp_path):
    locus = bogie.root_locus(FAULT, np.linspace(20, 600, 59), configuration="passive")
    assert locus.eigenvalues.shape == (59, 12)
    jumps = np.abs(np.diff(locus.eigenvalues, axis=0)) / (np.abs(locus.eigenvalues[:-1]) + 1.0)
    assert jumps.max() < 0.5  # 10 km/h steps never move a tracked eigenvalue by half its size
    zeta = locus.hunting.real / np.abs(locus.hunting)
    crossing = np.interp(0.0, zeta, locus.speeds_kmh)
    assert crossing == pytest.approx(bogie.critical_speed(FAULT, configuration="passive").speed_kmh, abs=5.0)
    locus.to_csv(tmp_path / "locus.csv")
    lines = (tmp_path / "locus.csv").read_text().splitlines()
    assert len(lines) == 1 + 59 * 12 and lines[0].startswith("speed_kmh,branch")


def test_root_locus_plot_returns_its_axes():
    matplotlib = pytest.importorskip("matplotlib")
    matplotlib.use("Agg")
    locus = bogie.root_locus(FAULT, gains=PAPER_GAINS, label="controlled")
    ax = locus.plot(max_frequency_hz=40.0).axes[0]
    assert ax.get_title() == "controlled" and len(ax.collections) == 2


def test_modal_analysis_table_and_json():
    modes = bogie.modal_analysis(FAULT, 350.0, PAPER_GAINS)
    assert "hunting" in modes.table() and "zeta_max" in modes.table()
    data = modes.to_dict()
    assert data["zeta_max"] == modes.zeta_max and len(data["modes"]) == len(modes.modes)
    assert modes.zeta_max == pytest.approx(bogie.zeta_max(FAULT, 350.0, PAPER_GAINS), abs=1e-12)
