"""A sweep killed by SIGKILL leaves no worker process running."""

import signal
import subprocess
import sys
import time
from pathlib import Path

HERE = str(Path(__file__).resolve().parent)


def _running(pid):
    """Whether ``pid`` is a live process (a zombie, dead but not yet reaped, is not)."""
    try:
        status = Path(f"/proc/{pid}/status").read_text()
    except FileNotFoundError:
        return False
    return "\nState:\tZ" not in status


def _gone_within(pids, seconds):
    deadline = time.monotonic() + seconds
    while any(_running(p) for p in pids):
        if time.monotonic() > deadline:
            return False
        time.sleep(0.05)
    return True


def _wait_for_files(paths, seconds=60.0):
    deadline = time.monotonic() + seconds
    while not all(p.exists() and p.read_text() for p in paths):
        assert time.monotonic() < deadline, "the workers did not start"
        time.sleep(0.05)


SWEEP = """
import functools, sys
sys.path.insert(0, {here!r})
import sweep_tasks
from bogie.sweep import Grid, run_sweep
run_sweep(functools.partial(sweep_tasks.sleeping_task, log_dir={logs!r}, seconds=120), Grid({{"a": [0, 1, 2, 3]}}),
          {store!r}, max_workers=2)
"""


def test_the_workers_of_a_killed_sweep_end_with_it(tmp_path):
    code = SWEEP.format(here=HERE, logs=str(tmp_path), store=str(tmp_path / "store.jsonl"))
    sweep = subprocess.Popen([sys.executable, "-c", code])
    pid_files = [tmp_path / "pid_0", tmp_path / "pid_1"]
    _wait_for_files(pid_files)
    workers = [int(p.read_text()) for p in pid_files]
    assert all(_running(p) for p in workers)
    sweep.send_signal(signal.SIGKILL)
    sweep.wait()
    assert _gone_within(workers, 3.0), [p for p in workers if _running(p)]


ORPHAN = """
import os, threading, time
from bogie.sweep import _watch_parent
parent = os.getpid()  # before the fork: the child may first run after this process is killed
child = os.fork()
if child == 0:  # the fallback alone, without the kernel's parent-death signal
    threading.Thread(target=_watch_parent, args=(parent,), daemon=True).start()
    time.sleep(120)
    os._exit(0)
print(child, flush=True)
time.sleep(120)
"""


def test_the_watchdog_alone_ends_an_orphaned_worker(tmp_path):
    parent = subprocess.Popen([sys.executable, "-c", ORPHAN], stdout=subprocess.PIPE, text=True)
    child = int(parent.stdout.readline())
    assert _running(child)
    parent.send_signal(signal.SIGKILL)
    parent.wait()
    assert _gone_within([child], 3.0)  # checked once a second
