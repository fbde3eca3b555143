"""Sweep stores and atomic writes: nothing lost, nothing counted twice, damage refused by name."""

import concurrent.futures as cf
import json
import os
import random
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from bogie._internal import atomic as _atomic
from bogie._internal.atomic import write_atomically
from bogie.sweep import Grid, run_sweep

HERE = str(Path(__file__).resolve().parent)
sys.path.insert(0, HERE)
import sweep_tasks  # noqa: E402

GRID = Grid({"a": [0, 1, 2], "b": [0, 1, 2, 3]})


def _sweep(store, grid=GRID):
    return run_sweep(sweep_tasks.value_task, grid, store, executor=cf.ThreadPoolExecutor(2))


def _records(store):
    """The points of the complete records of a store, in file order (a cut last line left out)."""
    points = []
    for line in Path(store).read_bytes().split(b"\n")[1:]:
        try:
            points.append(json.dumps(json.loads(line)["point"], sort_keys=True))
        except (ValueError, KeyError, TypeError):
            pass
    return points


# --- atomic writes ---------------------------------------------------------------------------------

def test_an_atomic_write_syncs_the_file_before_the_move_and_the_folder_after(tmp_path, monkeypatch):
    calls = []
    real_fsync, real_replace = os.fsync, os.replace

    def fsync(handle):
        calls.append("fsync folder" if os.path.isdir(f"/proc/self/fd/{handle}") else "fsync file")
        real_fsync(handle)

    def replace(source, target):
        calls.append("replace")
        real_replace(source, target)

    monkeypatch.setattr(os, "fsync", fsync)
    monkeypatch.setattr(os, "replace", replace)
    write_atomically(tmp_path / "a.json", "{}")
    assert calls == ["fsync file", "replace", "fsync folder"]
    assert (tmp_path / "a.json").read_text() == "{}" and os.listdir(tmp_path) == ["a.json"]


def test_an_atomic_write_replaces_a_planted_link_not_its_target(tmp_path):
    victim = tmp_path / "victim.txt"
    victim.write_text("precious")
    (tmp_path / "out").mkdir()
    (tmp_path / "out" / "report.html").symlink_to(victim)
    write_atomically(tmp_path / "out" / "report.html", "<html>")
    assert victim.read_text() == "precious"
    assert not (tmp_path / "out" / "report.html").is_symlink()
    assert (tmp_path / "out" / "report.html").read_text() == "<html>"
    # Same permissions as a file written plainly (the umask's), not a temporary file's 0600.
    (tmp_path / "plain").write_text("x")
    assert (tmp_path / "out" / "report.html").stat().st_mode == (tmp_path / "plain").stat().st_mode


def test_a_failed_atomic_write_keeps_the_previous_file_and_leaves_nothing(tmp_path, monkeypatch):
    target = tmp_path / "summary.json"
    target.write_text("old")

    def full_disk(*_):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(os, "replace", full_disk)
    with pytest.raises(OSError, match="No space"):
        write_atomically(target, "new")
    assert target.read_text() == "old" and os.listdir(tmp_path) == ["summary.json"]


def test_an_atomic_write_never_opens_through_a_planted_partial_link(tmp_path, monkeypatch):
    # Even a link planted at the very name of the partial file is not written through.
    victim = tmp_path / "victim"
    victim.write_text("precious")
    monkeypatch.setattr(_atomic.secrets, "token_hex", lambda n: "guessed")
    (tmp_path / ".x.json.guessed.partial").symlink_to(victim)
    with pytest.raises(FileExistsError):
        write_atomically(tmp_path / "x.json", "new")
    assert victim.read_text() == "precious" and not (tmp_path / "x.json").exists()


def test_save_figure_writes_a_png_atomically(tmp_path):
    matplotlib = pytest.importorskip("matplotlib")
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    victim = tmp_path / "victim"
    victim.write_text("precious")
    (tmp_path / "fig.png").symlink_to(victim)
    fig, ax = plt.subplots()
    ax.plot([0, 1])
    _atomic.save_figure(fig, tmp_path / "fig.png", dpi=50)
    plt.close(fig)
    assert victim.read_text() == "precious" and (tmp_path / "fig.png").read_bytes()[:4] == b"\x89PNG"


# --- reading a store -------------------------------------------------------------------------------

def test_a_last_record_without_its_newline_is_kept_and_the_next_starts_a_new_line(tmp_path):
    store = tmp_path / "store.jsonl"
    _sweep(store)
    lines = store.read_text().splitlines()
    store.write_text("\n".join(lines[:-2]))  # two points missing, and the last line lacks its newline
    resumed = _sweep(store)
    assert resumed.computed == 2
    assert sorted(_records(store)) == sorted(set(_records(store))) and len(_records(store)) == 12
    assert all(json.loads(line) for line in store.read_text().splitlines())  # every line a record
    assert _sweep(store).computed == 0


def test_a_cut_last_line_is_dropped_and_its_point_computed_again(tmp_path):
    store = tmp_path / "store.jsonl"
    _sweep(store)
    text = store.read_text()
    store.write_text(text[: len(text) - 9])  # a kill in the middle of the last append
    assert _sweep(store).computed == 1
    assert len(_records(store)) == 12 == len(set(_records(store)))
    assert store.read_text().endswith("\n")


BAD_LINES = {
    "another object": (b'{"foo": 1}', "not a record of a point and its result"),
    "null": (b"null", "not a record"),
    "a list": (b"[1, 2, 3]", "not a record"),
    "no result": (b'{"point": {"a": 0, "b": 0}}', "not a record"),
    "no point": (b'{"result": {"value": 1}}', "not a record"),
    "invalid UTF-8": (b'{"point": {"a": "\xff\xfe"}, "result": {}}', "not UTF-8 text"),
    "cut": (b'{"point": {"a": 0, "b"', "not JSON"),
    "two records on a line": (b'{"point": {"a": 0, "b": 0}, "result": {}}{"point": {}}', "not JSON"),
}


@pytest.mark.parametrize("name", BAD_LINES)
def test_a_damaged_line_in_the_middle_is_refused_naming_the_file_and_line(tmp_path, name):
    bad, what = BAD_LINES[name]
    store = tmp_path / "store.jsonl"
    _sweep(store)
    lines = store.read_bytes().split(b"\n")
    lines[3] = bad
    store.write_bytes(b"\n".join(lines))
    before = store.read_bytes()
    with pytest.raises(ValueError, match=rf"store {store}, line 4: {what}.*delete that line .* or the file"):
        _sweep(store)
    assert store.read_bytes() == before  # refused, not repaired


@pytest.mark.parametrize("tail, refused", [(b"null", True), (b'[1, 2, 3]', True), (b'{"point": {"a": 1', False),
                                           (b'{"point": {"a": "\xe2\x82', False)])
def test_a_last_line_without_newline_is_dropped_only_if_it_is_cut(tmp_path, tail, refused):
    # A cut line is a crash artefact; valid JSON that is not a record was not written by a sweep.
    store = tmp_path / "store.jsonl"
    _sweep(store)
    store.write_bytes(store.read_bytes() + tail)
    if refused:
        with pytest.raises(ValueError, match=r"line 14: not a record"):
            _sweep(store)
    else:
        assert _sweep(store).computed == 0 and not store.read_bytes().endswith(tail)


def test_a_store_that_is_a_symbolic_link_is_refused(tmp_path):
    elsewhere = tmp_path / "elsewhere.jsonl"
    (tmp_path / "store.jsonl").symlink_to(elsewhere)
    with pytest.raises(ValueError, match="is a symbolic link"):
        _sweep(tmp_path / "store.jsonl")
    assert not elsewhere.exists()


# --- kills at random moments -----------------------------------------------------------------------

FORKER = """
import os, sys, traceback
sys.path.insert(0, {here!r})
{setup}
for line in sys.stdin:
    if line == "wait\\n":  # reaped only now: until then the child's pid cannot be another process's
        print(os.waitpid(child, 0)[1], flush=True)
        continue
    child = os.fork()
    if child == 0:
        try:
            run()
        except BaseException:
            traceback.print_exc()
            os._exit(1)
        os._exit(0)
    print(child, flush=True)
"""


class Forker:
    """A process that imports bogie once, then forks a child per run, so that a run can be killed at
    any moment of its work without paying the interpreter's start-up each time."""

    def __init__(self, setup, log):
        self.process = subprocess.Popen([sys.executable, "-c", FORKER.format(here=HERE, setup=setup)],
                                        stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=log, text=True)

    def run(self, kill_after=None):
        """One run, SIGKILLed after ``kill_after`` seconds; whether it ended by itself, successfully."""
        self.process.stdin.write("go\n")
        self.process.stdin.flush()
        child = int(self.process.stdout.readline())
        if kill_after is not None:
            time.sleep(kill_after)
            os.kill(child, signal.SIGKILL)
        self.process.stdin.write("wait\n")
        self.process.stdin.flush()
        status = int(self.process.stdout.readline())
        return os.WIFEXITED(status) and os.WEXITSTATUS(status) == 0

    def close(self):
        self.process.stdin.close()
        self.process.wait(timeout=10)


SWEEP = """
import concurrent.futures as cf, functools
import sweep_tasks
from bogie.sweep import Grid, run_sweep

def run():
    run_sweep(functools.partial(sweep_tasks.value_task, seconds=0.005), Grid({{"a": list(range(20)),
              "b": list(range(20))}}), {store!r}, executor=cf.ThreadPoolExecutor(2))
"""


def _damage(store, rng):
    """What a power cut mid-append leaves: the last record cut anywhere, or only its newline lost."""
    data = store.read_bytes()
    start = data.rstrip(b"\n").rfind(b"\n") + 1
    if start > data.index(b"\n") + 1:  # a record to cut, not the header
        store.write_bytes(data[: rng.randrange(start, len(data))])


def test_kills_at_random_moments_of_resumes_lose_nothing_and_count_nothing_twice(tmp_path):
    rng = random.Random(12)
    store = tmp_path / "store.jsonl"
    with open(tmp_path / "log", "w") as log:
        forker = Forker(SWEEP.format(store=str(store)), log)
        for _ in range(40):
            if store.exists() and rng.random() < 0.3:
                _damage(store, rng)
            before = len(_records(store)) if store.exists() else 0
            assert not forker.run(kill_after=rng.uniform(0.0, 0.04))  # the sweep needs a second at least
            # A kill before the sweep made its store (a loaded machine) leaves none: nothing was saved yet.
            assert store.exists() or before == 0, "a kill removed the store"
            records = _records(store) if store.exists() else []
            assert len(records) == len(set(records)), "a point was saved twice"
            assert len(records) >= before, "a kill lost saved points"
        assert len(records) < 400  # every kill landed before the sweep's end
        assert forker.run()  # the clean rerun
        forker.close()
    reference = tmp_path / "reference.jsonl"
    _sweep(reference, Grid({"a": list(range(20)), "b": list(range(20))}))

    def contents(path):
        lines = path.read_text().splitlines()
        return lines[0], {json.dumps(e["point"], sort_keys=True): e["result"] for e in map(json.loads, lines[1:])}

    assert len(store.read_text().splitlines()) == 1 + 400 == 1 + len(set(_records(store)))
    assert contents(store) == contents(reference)


KILL_AT = """
import concurrent.futures as cf, signal, sweep_tasks
from bogie.sweep import Grid, run_sweep

def run():
    # SIGKILL at the {{target}}-th call into the operating system's layer (os, io), just before it
    # runs; a target of 0 only counts them.
    calls = 0

    def hook(frame, event, function):
        nonlocal calls
        module = getattr(function, "__module__", None) or type(getattr(function, "__self__", None)).__module__
        if event == "c_call" and module in ("posix", "_io"):
            calls += 1
            if calls == target:
                os.kill(os.getpid(), signal.SIGKILL)

    target = int(open({order!r}).read())
    sys.setprofile(hook)
    run_sweep(sweep_tasks.value_task, Grid({{"a": [0, 1, 2], "b": [0, 1, 2, 3]}}), {store!r},
              executor=cf.ThreadPoolExecutor(2))
    sys.setprofile(None)
    print("calls", calls, file=sys.stderr)
"""


def test_a_kill_at_every_file_operation_of_a_repairing_resume_loses_nothing(tmp_path):
    # A resume of a store with a cut last line repairs it, then appends: killed just before each of
    # its calls into the file system in turn (every one, so the moments between the truncation and
    # the writing of a plain rewrite are among them), then run to its end.
    reference, store, order = tmp_path / "reference.jsonl", tmp_path / "store.jsonl", tmp_path / "target"
    _sweep(reference)
    lines = reference.read_bytes().split(b"\n")
    damaged = b"\n".join(lines[:9]) + b"\n" + lines[9][:25]  # 8 records kept, one cut, 3 missing
    with open(tmp_path / "log", "w+") as log:
        forker = Forker(KILL_AT.format(store=str(store), order=str(order)), log)
        store.write_bytes(damaged)
        order.write_text("0")
        assert forker.run()
        log.seek(0)
        calls = int(log.read().split()[-1])
        for target in range(1, calls + 1):
            store.write_bytes(damaged)
            order.write_text(str(target))
            assert not forker.run(), f"not killed at call {target}"
            records = _records(store)
            assert len(records) == len(set(records)) >= 8, f"killed at call {target} of {calls}"
            order.write_text("0")
            assert forker.run()
            assert sorted(Path(store).read_bytes().split(b"\n")) == sorted(reference.read_bytes().split(b"\n"))
        forker.close()
    assert calls > 20
