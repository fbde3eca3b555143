import concurrent.futures as cf
import functools
import json
import os
import sys
from pathlib import Path

import pytest

from bogie.sweep import Grid, SweepInterrupted, dask_executor, run_sweep

HERE = str(Path(__file__).resolve().parent)
sys.path.insert(0, HERE)
import sweep_tasks  # noqa: E402

GRID = Grid({"a": [0, 1, 2], "b": [0, 1, 2, 3]})


@pytest.fixture(autouse=True)
def importable_tasks(monkeypatch):
    # Worker processes started by spawn or forkserver import the tasks module by name.
    monkeypatch.setenv("PYTHONPATH", HERE + os.pathsep + os.environ.get("PYTHONPATH", ""))


def calls_per_point(log_dir):
    return {p.stem: len(p.read_text().splitlines()) for p in Path(log_dir).glob("*.log")}


def test_grid_validation():
    assert len(GRID) == 12 and GRID.shape == (3, 4)
    assert GRID.points()[1] == {"a": 0, "b": 1}
    with pytest.raises(ValueError, match="no points"):
        Grid({"a": [1, 2], "b": []})
    with pytest.raises(ValueError, match="at least one axis"):
        Grid({})
    with pytest.raises(ValueError, match=r"unknown parameter name\(s\) \['c'\]"):
        Grid({"a": [1], "c": [2]}).validate_names(["a", "b"])


def test_sweep_runs_in_parallel_processes_and_keeps_grid_order(tmp_path):
    task = functools.partial(sweep_tasks.counting_task, log_dir=tmp_path)
    result = run_sweep(task, GRID, tmp_path / "store.jsonl", max_workers=2)
    assert result.computed == 12
    assert result.array("value").tolist() == [[0, 1, 2, 3], [10, 11, 12, 13], [20, 21, 22, 23]]
    again = run_sweep(task, GRID, tmp_path / "store.jsonl", max_workers=2)
    assert again.computed == 0 and again.results == result.results
    assert set(calls_per_point(tmp_path).values()) == {1}


def test_interrupted_sweep_resumes_and_computes_every_point_exactly_once(tmp_path):
    logs = tmp_path / "logs"
    logs.mkdir()
    task = functools.partial(sweep_tasks.counting_task, log_dir=logs, seconds=0.1)
    store = tmp_path / "store.jsonl"

    def interrupt_after_five(done, total):
        if done >= 5:
            raise KeyboardInterrupt

    with pytest.raises(SweepInterrupted, match="run again to resume"):
        run_sweep(task, GRID, store, max_workers=2, progress=interrupt_after_five)
    saved = len(store.read_text().splitlines()) - 1
    assert 5 <= saved < 12
    resumed = run_sweep(task, GRID, store, max_workers=2)
    assert resumed.computed == 12 - saved
    assert calls_per_point(logs) == {name: 1 for name in calls_per_point(logs)} and len(calls_per_point(logs)) == 12
    reference_logs = tmp_path / "reference"
    reference_logs.mkdir()
    reference = run_sweep(functools.partial(sweep_tasks.counting_task, log_dir=reference_logs), GRID,
                          tmp_path / "reference.jsonl", max_workers=2)
    assert [r["value"] for r in resumed.results] == [r["value"] for r in reference.results]


def test_killed_worker_loses_no_finished_point(tmp_path):
    (tmp_path / "crash").touch()
    task = functools.partial(sweep_tasks.crashing_task, log_dir=tmp_path)
    store = tmp_path / "store.jsonl"
    with pytest.raises(SweepInterrupted, match="worker process died"):
        run_sweep(task, GRID, store, max_workers=2)
    finished = [json.loads(line)["point"] for line in store.read_text().splitlines()[1:]]
    (tmp_path / "crash").unlink()
    result = run_sweep(task, GRID, store, max_workers=2)
    assert result.computed == 12 - len(finished)
    assert result.array("value")[1, 1] == 11


def test_a_line_cut_by_a_crash_is_recomputed(tmp_path):
    task = functools.partial(sweep_tasks.counting_task, log_dir=tmp_path)
    store = tmp_path / "store.jsonl"
    run_sweep(task, GRID, store, executor=cf.ThreadPoolExecutor(2))
    lines = store.read_text().splitlines()
    store.write_text("\n".join(lines[:-1]) + "\n" + lines[-1][: len(lines[-1]) // 2])
    result = run_sweep(task, GRID, store, executor=cf.ThreadPoolExecutor(2))
    assert result.computed == 1 and len(result.results) == 12


def test_a_store_of_another_sweep_is_refused(tmp_path):
    store = tmp_path / "store.jsonl"
    run_sweep(functools.partial(sweep_tasks.counting_task, log_dir=tmp_path), GRID, store,
              executor=cf.ThreadPoolExecutor(1))
    with pytest.raises(ValueError, match="another sweep"):
        run_sweep(functools.partial(sweep_tasks.counting_task, log_dir=tmp_path), Grid({"a": [5], "b": [1]}), store,
                  executor=cf.ThreadPoolExecutor(1))


def test_sweep_on_a_dask_local_cluster_matches_local_processes(tmp_path):
    distributed = pytest.importorskip("distributed")
    (tmp_path / "dask").mkdir()
    (tmp_path / "local").mkdir()
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with dask_executor(cluster.scheduler_address) as executor:
            on_dask = run_sweep(functools.partial(sweep_tasks.counting_task, log_dir=tmp_path / "dask"), GRID,
                                tmp_path / "dask.jsonl", executor=executor)
    local = run_sweep(functools.partial(sweep_tasks.counting_task, log_dir=tmp_path / "local"), GRID,
                      tmp_path / "local.jsonl", max_workers=2)
    assert on_dask.array("value").tolist() == local.array("value").tolist()
    assert set(calls_per_point(tmp_path / "dask").values()) == {1}


def test_a_task_error_reaches_the_caller_on_any_executor(tmp_path):
    # In a fresh interpreter (where no process pool has been imported yet), a task's own error
    # comes out of a thread-pool sweep unchanged, not as an error of the sweep's bookkeeping.
    import subprocess
    import sys

    code = (
        "import concurrent.futures as cf, sys\n"
        "from bogie.sweep import Grid, run_sweep\n"
        "def task(point):\n"
        "    raise ValueError('bad point ' + str(point['a']))\n"
        "try:\n"
        f"    run_sweep(task, Grid({{'a': [1]}}), {str(tmp_path / 's.jsonl')!r}, executor=cf.ThreadPoolExecutor(1))\n"
        "except ValueError as error:\n"
        "    print('ValueError:', error)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert "ValueError: bad point 1" in out.stdout, out.stderr
