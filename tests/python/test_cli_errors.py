"""The command line's promise for bad input: one line naming the file, value or extra, a non-zero
exit, no traceback; only a real bug shows one (and says so)."""

import os
import signal
import subprocess
import sys
import time

import pytest

import bogie.cli.linear
from bogie.cli import build_parser, main
from bogie.sweep import SweepInterrupted


def run(capsys, *argv):
    """(exit code, stdout, stderr) of ``bogie argv`` in this process."""
    try:
        code = main(list(argv))
    except SystemExit as stop:  # argparse's errors
        code = stop.code
    out, err = capsys.readouterr()
    return code, out, err


def assert_one_line_error(code, err, *fragments):
    assert code == 2, err
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert "Traceback" not in err
    for fragment in fragments:
        assert fragment in lines[0], lines[0]


@pytest.mark.parametrize("argv, fragments", [
    (["critical-speed", "--paper-gains", "--range-kmh", "1e-9", "800"], ["speed_range_kmh = 1e-09 km/h", "[1, 1500]"]),
    (["stability", "--speed-kmh", "1e-300"], ["speed_kmh = 1e-300 km/h", "[1, 1500] km/h"]),
    (["stability", "--set", "primary_lateral_stiffness=1e300"], ["primary_lateral_stiffness = 1e+300", "[0, 1e+13]"]),
    (["stability", "--set", "semi_wheelbase=1e300"], ["semi_wheelbase = 1e+300", "[0.1, 5]"]),
    (["simulate", "--cases", "passive-fault", "--duration-s", "1", "--step-ms", "1000"], ["step"]),
    (["simulate", "--cases", "passive-fault", "--duration-s", "1", "--step-ms", "500"], ["step_s = 0.5 s is too large"]),
    (["params", "--params", "no-such-file.toml"], ["parameter file no-such-file.toml does not exist"]),
    (["stability", "--params", "."], ["parameter file . is a folder"]),
    (["stability", "--gains", "-1e4", "x", "1", "1"], ["--gains", "invalid float value: 'x'"]),
    (["optimize", "--quick", "--seed", "-1", "--out", "unused"], ["seed = -1", "[0, 4294967295]"]),
])
def test_bad_input_is_one_line_and_exit_2(capsys, tmp_path, monkeypatch, argv, fragments):
    monkeypatch.chdir(tmp_path)
    code, _, err = run(capsys, *argv)
    assert_one_line_error(code, err, *fragments)


def test_a_json_of_an_out_of_range_parameter_is_not_written(capsys, tmp_path):
    # The probe: --set kalker_lateral=1e300 --json k.json wrote 32 NaN (invalid JSON).
    code, _, err = run(capsys, "stability", "--set", "kalker_lateral=1e300", "--json", str(tmp_path / "k.json"))
    assert_one_line_error(code, err, "kalker_lateral = 1e+300")
    assert not (tmp_path / "k.json").exists()


def test_non_utf8_parameter_file_is_named(capsys, tmp_path):
    path = tmp_path / "latin1.toml"
    path.write_bytes("frame_mass = 2400 # \xe9\n".encode("latin-1"))
    code, _, err = run(capsys, "params", "--params", str(path))
    assert_one_line_error(code, err, str(path), "not UTF-8")


def test_outputs_that_cannot_be_written_are_named(capsys, tmp_path):
    existing = tmp_path / "a-file"
    existing.write_text("x")
    code, _, err = run(capsys, "root-locus", "--out", str(existing))
    assert_one_line_error(code, err, "a-file exists and is not a folder")
    code, _, err = run(capsys, "stability", "--json", str(tmp_path))  # a folder where a file goes
    assert_one_line_error(code, err, "is a folder, not a file")
    code, _, err = run(capsys, "params", "--write", str(existing / "under-a-file.toml"))
    assert_one_line_error(code, err, "File exists", "a-file")  # a file where a folder of the path goes


def test_outputs_into_missing_folders_are_made(capsys, tmp_path):
    # The probe: --csv/--json/--write into a missing folder gave a traceback.
    code, _, err = run(capsys, "critical-speed", "--fault", "--csv", str(tmp_path / "new" / "a.csv"),
                       "--json", str(tmp_path / "other" / "a.json"))
    assert code == 0, err
    code, _, err = run(capsys, "params", "--write", str(tmp_path / "third" / "p.toml"))
    assert code == 0, err
    assert (tmp_path / "new" / "a.csv").read_text().startswith("yaw_damper,case,status")
    assert (tmp_path / "third" / "p.toml").exists() and (tmp_path / "other" / "a.json").exists()


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes into read-only folders")
def test_a_read_only_output_folder_is_named(capsys, tmp_path):
    folder = tmp_path / "read-only"
    folder.mkdir()
    folder.chmod(0o500)
    code, _, err = run(capsys, "root-locus", "--out", str(folder / "sub"))
    assert_one_line_error(code, err, "Permission denied", "read-only")


@pytest.mark.parametrize("argv, module, extra", [
    (["design-map", "--quick", "--dask", "tcp://127.0.0.1:1"], "distributed", "bogie[dask]"),
    (["optimize", "--quick", "--driver", "pygmo"], "pygmo", "bogie[pygmo]"),
])
def test_a_missing_extra_is_named(capsys, tmp_path, monkeypatch, argv, module, extra):
    monkeypatch.chdir(tmp_path)
    monkeypatch.setitem(sys.modules, module, None)  # as if not installed: import raises ImportError
    code, _, err = run(capsys, *argv)
    assert_one_line_error(code, err, extra)


def test_negative_numbers_in_scientific_notation_are_values():
    # The probe: "--gains -1e4 1 1 1" failed with "expected 4 arguments", so did "--bounds -2e5 2e5".
    args = build_parser().parse_args(["stability", "--gains", "-1e4", "-2.5E+05", "-.5", "-3"])
    assert args.gains == [-1e4, -2.5e5, -0.5, -3.0]
    args = build_parser().parse_args(["optimize", "--bounds", "-2e5", "2e5"])
    assert args.bounds == [-2e5, 2e5]


def test_interruptions_say_what_to_do_once(capsys, monkeypatch):
    # The probes: "bogie optimize: ; rerun ..." (an empty message) and a sweep message said twice.
    def interrupted(args):
        raise KeyboardInterrupt

    def sweep_interrupted(args):
        raise SweepInterrupted("interrupted: 3 of 9 points are saved in s.jsonl; run again to resume")

    monkeypatch.setattr(bogie.cli.linear, "cmd_params", interrupted)
    code, _, err = run(capsys, "params")
    assert code == 130 and err == "bogie params: interrupted; rerun the same command to resume\n"
    monkeypatch.setattr(bogie.cli.linear, "cmd_params", sweep_interrupted)
    code, _, err = run(capsys, "params")
    assert code == 130 and err.count("resume") == 1 and "3 of 9 points are saved" in err


def test_a_bug_shows_its_traceback_and_says_so(capsys, monkeypatch):
    def broken(args):
        raise ZeroDivisionError("a bug")

    monkeypatch.setattr(bogie.cli.linear, "cmd_params", broken)
    code, _, err = run(capsys, "params")
    assert code == 1 and "Traceback" in err and "ZeroDivisionError: a bug" in err
    assert "internal error (a bug in bogie, not in your input)" in err


def test_sigint_of_optimize_names_what_to_do(tmp_path):
    # A real Ctrl-C in a real process: exit 130 and a message that is not empty.
    process = subprocess.Popen([sys.executable, "-m", "bogie.cli", "optimize", "--quick", "--out", str(tmp_path)],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 60
    while not list(tmp_path.glob("checkpoint_*.npz")) and time.time() < deadline and process.poll() is None:
        time.sleep(0.05)
    process.send_signal(signal.SIGINT)
    _, err = process.communicate(timeout=60)
    assert process.returncode == 130, err
    assert "bogie optimize: interrupted; rerun the same command to resume" in err
    assert "Traceback" not in err
