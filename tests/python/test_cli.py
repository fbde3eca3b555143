import json

import pytest

from bogie import BogieParameters, critical_speed
from bogie.cli import main


def test_params_writes_a_file_that_reads_back(tmp_path, capsys):
    path = tmp_path / "p.toml"
    assert main(["params", "--set", "equivalent_conicity=0.2", "--fault", "--write", str(path)]) == 0
    assert "equivalent_conicity" in capsys.readouterr().out
    assert BogieParameters.from_toml(path) == BogieParameters(equivalent_conicity=0.2, yaw_damper_fault=True)


def test_stability_prints_modes_and_writes_json(tmp_path, capsys):
    out = tmp_path / "modes.json"
    assert main(["stability", "--speed-kmh", "300", "--fault", "--paper-gains", "--json", str(out)]) == 0
    assert "hunting" in capsys.readouterr().out
    data = json.loads(out.read_text())
    assert data["speed_kmh"] == 300.0 and data["gains"] == [1858.0, 40630.0, 1858.0, 40630.0]


def test_critical_speed_table_with_and_without_fault(tmp_path, capsys):
    params = tmp_path / "p.toml"
    BogieParameters(yaw_damping=400e3).to_toml(params)
    out = tmp_path / "crit.json"
    assert main(["critical-speed", "--params", str(params), "--gains", "1858", "40630", "1858", "40630",
                 "--json", str(out), "--csv", str(tmp_path / "crit.csv")]) == 0
    rows = json.loads(out.read_text())["cases"]
    assert [r["yaw_damper"] for r in rows] == ["design"] * 3 + ["fault"] * 3
    expected = critical_speed(BogieParameters(yaw_damping=400e3, yaw_damper_fault=True), configuration="passive")
    assert rows[3]["critical_speed_kmh"] == pytest.approx(expected.speed_kmh)
    assert (tmp_path / "crit.csv").read_text().startswith("yaw_damper,case,status,critical_speed_kmh")


def test_root_locus_writes_data_and_figure(tmp_path):
    assert main(["root-locus", "--fault", "--paper-gains", "--speeds-kmh", "20", "600", "12",
                 "--out", str(tmp_path)]) == 0
    assert (tmp_path / "root_locus.png").stat().st_size > 10_000
    assert len((tmp_path / "root_locus.csv").read_text().splitlines()) == 1 + 12 * 16


def test_report_writes_summary_and_figures(tmp_path):
    assert main(["report", "--out", str(tmp_path)]) == 0
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert [c["case"] for c in summary["cases"]] == ["design, passive", "fault, passive", "design, paper gains",
                                                    "fault, paper gains"]
    for name in summary["figures"]:
        assert (tmp_path / name).stat().st_size > 10_000
    assert BogieParameters.from_toml(tmp_path / "parameters.toml") == BogieParameters()


def test_bad_input_exits_with_a_message(capsys):
    assert main(["stability", "--set", "frame_mass=-1"]) == 2
    assert "frame_mass" in capsys.readouterr().err
    assert main(["stability", "--passive", "--paper-gains"]) == 2
    assert main(["critical-speed", "--set", "no_such=1"]) == 2
    with pytest.raises(SystemExit):
        main(["stability", "--set", "frame_mass"])


def test_delay_options_of_critical_speed_and_root_locus(tmp_path, capsys):
    out = tmp_path / "crit.json"
    assert main(["critical-speed", "--fault", "--paper-gains", "--delay-ms", "15", "--json", str(out)]) == 0
    rows = json.loads(out.read_text())["cases"]
    expected = critical_speed(BogieParameters(yaw_damper_fault=True), (1858.0, 40630.0, 1858.0, 40630.0),
                              delay_s=0.015)
    assert rows[-1]["critical_speed_kmh"] == pytest.approx(expected.speed_kmh) and "15 ms" in rows[-1]["case"]
    assert main(["root-locus", "--fault", "--paper-gains", "--delay-ms", "15", "--speeds-kmh", "20", "600", "8",
                 "--out", str(tmp_path)]) == 0
    assert (tmp_path / "root_locus.png").stat().st_size > 10_000
    assert main(["critical-speed", "--delay-ms", "15"]) == 2
    assert "give --gains" in capsys.readouterr().err
