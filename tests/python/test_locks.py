"""One command per output: a second copy is refused by name, a dead owner's lock is taken over."""

import json
import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

from bogie._internal.lock import FolderInUseError, StaleLockWarning, folder_lock

HERE = str(Path(__file__).resolve().parent)


def _wait_for(condition, seconds=60.0):
    deadline = time.monotonic() + seconds
    while not condition():
        assert time.monotonic() < deadline, "timed out"
        time.sleep(0.05)


def _holder(path):
    """The record of a lock file once its owner has written it."""
    try:
        return json.loads(path.read_text())
    except (OSError, ValueError):
        return None


def test_a_second_copy_of_a_command_is_refused_naming_the_folder_pid_and_command(tmp_path):
    out = tmp_path / "reproduction"
    command = [sys.executable, "-m", "bogie.cli", "reproduce", "--smoke", "--out", str(out)]
    first = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        lock = out / ".bogie.lock"
        _wait_for(lambda: _holder(lock) is not None)
        second = subprocess.run(command, capture_output=True, text=True, timeout=120)
        assert second.returncode == 2
        message = second.stderr.strip()
        assert message.count("\n") == 0, message  # one line, no traceback
        assert f"{out} is in use by pid {first.pid} on {socket.gethostname()}" in message
        assert f"reproduce --smoke --out {out} (bogie reproduce)" in message
    finally:
        first.send_signal(signal.SIGKILL)
        first.wait()
    # The killed copy left its lock file: the next run takes it over, with a message.
    assert _holder(lock)["pid"] == first.pid
    with pytest.warns(StaleLockWarning, match=f"left by pid {first.pid} .*reproduce --smoke"):
        _wait_for(lambda: _take(out, ".bogie.lock"), 10.0)  # once the killed copy's workers are gone
    assert not lock.exists()


def _take(folder, name):
    try:
        with folder_lock(folder, "test", name=name):
            return True
    except FolderInUseError:
        return False


def test_a_planted_lock_of_a_dead_process_is_taken_over(tmp_path):
    dead = subprocess.Popen(["true"])
    dead.wait()
    record = {"pid": dead.pid, "host": socket.gethostname(), "command": "bogie reproduce --out x", "purpose": "p"}
    (tmp_path / ".bogie.lock").write_text(json.dumps(record))
    with pytest.warns(StaleLockWarning, match=rf"left by pid {dead.pid} on .*\(bogie reproduce --out x\)"):
        with folder_lock(tmp_path, "bogie reproduce") as lock:
            held = json.loads(lock.read_text())
    assert held["pid"] == os.getpid() and held["purpose"] == "bogie reproduce"
    assert not (tmp_path / ".bogie.lock").exists()


def test_a_lock_is_refused_while_held_and_free_after(tmp_path):
    with folder_lock(tmp_path, "first"):
        with pytest.raises(FolderInUseError, match=rf"{tmp_path} is in use by pid {os.getpid()} .*\(first\)"):
            with folder_lock(tmp_path, "second"):
                pass
        with folder_lock(tmp_path, "another file", name="store.jsonl.lock"):  # other locks are independent
            pass
    with folder_lock(tmp_path, "third"):
        pass
    assert issubclass(FolderInUseError, ValueError)  # the command line prints it as one line, status 2


def test_a_lock_file_that_is_a_symbolic_link_is_refused(tmp_path):
    victim = tmp_path / "victim"
    victim.write_text("precious")
    (tmp_path / ".bogie.lock").symlink_to(victim)
    with pytest.raises(ValueError, match="is a symbolic link"):
        with folder_lock(tmp_path, "test"):
            pass
    assert victim.read_text() == "precious"


def test_the_sweep_the_optimiser_and_the_reproduction_take_their_locks(tmp_path):
    import concurrent.futures as cf

    from bogie import BogieParameters
    from bogie.design.optimize import optimize_gains
    from bogie.reproduce import reproduce
    from bogie.sweep import Grid, run_sweep

    with folder_lock(tmp_path, "held", name="store.jsonl.lock"):
        with pytest.raises(FolderInUseError, match="in use"):
            run_sweep(abs, Grid({"a": [1]}), tmp_path / "store.jsonl", executor=cf.ThreadPoolExecutor(1))
    assert not (tmp_path / "store.jsonl").exists()  # refused before the store is touched
    with folder_lock(tmp_path, "held", name="run.npz.lock"):
        with pytest.raises(FolderInUseError, match="in use"):
            optimize_gains(BogieParameters(), population=8, generations=2, checkpoint=tmp_path / "run.npz")
    seen = []

    def command(step, params, folder):  # each step's study runs while the reproduction holds its folder
        seen.append(json.loads((tmp_path / "r" / ".bogie.lock").read_text())["purpose"])
        raise ValueError("refused")

    reproduce(tmp_path / "r", level="smoke", only=["linear"], runner=command)
    assert seen == ["bogie reproduce"] and not (tmp_path / "r" / ".bogie.lock").exists()
    with folder_lock(tmp_path / "r", "held"):
        with pytest.raises(FolderInUseError):
            reproduce(tmp_path / "r", level="smoke", only=["linear"], runner=command)
