import math
import pickle

import pytest

from bogie import PARAMETER_SPECS, SCENARIOS, BogieParameters, _core, scenario
from bogie.linear.parameters import field_names


def test_fields_are_the_core_specs_plus_the_fault_flag():
    assert field_names() == tuple(s["name"] for s in PARAMETER_SPECS) + ("yaw_damper_fault",)
    p = BogieParameters()
    for spec in PARAMETER_SPECS:
        assert getattr(p, spec["name"]) == spec["default"]
        assert spec["unit"] and spec["meaning"] and spec["symbol"]


def test_default_bogie_is_the_documented_one():
    p = BogieParameters.default()
    assert p.wheelset_mass == 1900.0
    assert p.primary_lateral_stiffness == 10.0e6
    assert p.contact_semispacing == 0.7465
    assert p.yaw_damper_fault is False


def test_eq_11_oscillator_suspension():
    p = BogieParameters(oscillator_mass=10.0, oscillator_frequency=5.0, oscillator_damping_ratio=0.5)
    omega = 2 * math.pi * 5.0
    assert p.oscillator_stiffness == pytest.approx(omega**2 * 10.0, rel=1e-14)
    assert p.oscillator_damping == pytest.approx(2 * 0.5 * 10.0 * omega, rel=1e-14)


def test_fault_scenario_quarters_the_yaw_damping():
    design, fault = scenario("design"), scenario("yaw-damper-fault")
    assert set(SCENARIOS) == {"design", "yaw-damper-fault"}
    assert fault.effective_yaw_damping == pytest.approx(0.25 * design.effective_yaw_damping)
    assert fault.yaw_damping == design.yaw_damping  # the design value is kept; the flag applies the factor
    with pytest.raises(ValueError, match="unknown scenario"):
        scenario("no-such")


@pytest.mark.parametrize(
    "name, value, expected",
    [
        ("wheelset_mass", 0.0, r"wheelset_mass .*\[10, 10000\]"),
        ("frame_mass", -2400.0, r"frame_mass .*\[10, 20000\]"),
        ("primary_lateral_stiffness", -1.0, r"primary_lateral_stiffness .*\[0, 1e\+13\]"),
        ("yaw_damping", -10.0, r"yaw_damping .*\[0, 1e\+08\]"),
        ("kalker_lateral", 1e300, r"kalker_lateral .*\[1000, 1e\+09\]"),
        ("semi_wheelbase", 1e300, r"semi_wheelbase .*\[0.1, 5\]"),
        ("primary_lateral_stiffness", 1e300, r"primary_lateral_stiffness .*\[0, 1e\+13\]"),
        ("oscillator_damping_ratio", 1.2, r"oscillator_damping_ratio .*\[0, 1\]"),
        ("yaw_damper_fault_factor", -0.1, r"yaw_damper_fault_factor .*\[0, 1\]"),
        ("kalker_lateral", float("nan"), r"kalker_lateral"),
        ("wheel_radius", float("inf"), r"wheel_radius"),
    ],
)
def test_bad_values_name_the_parameter_and_range(name, value, expected):
    with pytest.raises(ValueError, match=expected):
        BogieParameters(**{name: value})
    with pytest.raises(ValueError, match=expected):  # the same check when entering through C++
        _core.linear.BogieParameters(**{name: value})


def test_non_numbers_and_unknown_names_are_rejected():
    with pytest.raises(ValueError, match="wheelset_mass must be a number"):
        BogieParameters(wheelset_mass="heavy")
    with pytest.raises(ValueError, match="must be a number"):
        BogieParameters(frame_mass=True)
    with pytest.raises(ValueError, match="yaw_damper_fault must be true or false"):
        BogieParameters(yaw_damper_fault="yes")
    with pytest.raises(ValueError, match="unknown parameter name.*wheel_mass"):
        BogieParameters().replace(wheel_mass=1.0)
    with pytest.raises(ValueError, match="unknown parameter name 'wheel_mass'"):
        _core.linear.BogieParameters(wheel_mass=1.0)


def test_toml_round_trip(tmp_path):
    p = BogieParameters(equivalent_conicity=0.2, yaw_damping=321e3, gravitational_yaw_stiffness=-1.5e5,
                        yaw_damper_fault=True)
    path = tmp_path / "bogie.toml"
    p.to_toml(path)
    assert BogieParameters.from_toml(path) == p


def test_toml_partial_file_keeps_defaults_and_bad_files_raise(tmp_path):
    path = tmp_path / "partial.toml"
    path.write_text("equivalent_conicity = 0.3\n")
    p = BogieParameters.from_toml(path)
    assert p.equivalent_conicity == 0.3 and p.frame_mass == BogieParameters().frame_mass
    path.write_text("equivalent_conicity = 0.3\nconicity = 1\n")
    with pytest.raises(ValueError, match="unknown parameter name.*conicity"):
        BogieParameters.from_toml(path)
    path.write_text("equivalent_conicity = = 0.3\n")
    with pytest.raises(ValueError, match="partial.toml"):
        BogieParameters.from_toml(path)
    path.write_text("frame_mass = -3.0\n")
    with pytest.raises(ValueError, match="frame_mass"):
        BogieParameters.from_toml(path)


def test_parameters_pickle_for_worker_processes():
    p = BogieParameters(frame_mass=2500.0, yaw_damper_fault=True)
    q = pickle.loads(pickle.dumps(p))
    assert q == p and q.effective_yaw_damping == p.effective_yaw_damping


def test_table_lists_every_parameter_with_its_unit():
    text = BogieParameters().table()
    for spec in PARAMETER_SPECS:
        assert spec["name"] in text
    assert "N s/m" in text and "kg m^2" in text
