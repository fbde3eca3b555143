"""The optimiser's checkpoint: plain data (never unpickled), identified by its settings, refused by
name when damaged or foreign; the resumed run ends with the uninterrupted run's front."""

import json
import os
import pickle
import subprocess
import sys
import zipfile

import numpy as np
import pytest

from bogie import BogieParameters
from bogie.design.optimize import CHECKPOINT_FORMAT, optimize_gains

FAULT = BogieParameters().with_yaw_damper_fault()
RUN = {"population": 12, "generations": 12, "seed": 4, "checkpoint_every": 3}


def _interrupted(checkpoint, at=8, **options):
    def stop(generation, generations, best):
        if generation == at:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        optimize_gains(FAULT, **{**RUN, **options}, progress=stop, checkpoint=checkpoint)


class Planted:
    """A pickle that, if ever loaded, leaves a file behind: the proof that it ran."""

    def __init__(self, marker):
        self.marker = str(marker)

    def __reduce__(self):
        return (open, (self.marker, "w"))


def test_the_checkpoint_is_plain_arrays_and_json(tmp_path):
    checkpoint = tmp_path / "run.npz"
    _interrupted(checkpoint)
    with zipfile.ZipFile(checkpoint) as archive:
        assert sorted(archive.namelist()) == ["F.npy", "X.npy", "crowding.npy", "rank.npy", "state.npy"]
    with np.load(checkpoint, allow_pickle=False) as saved:  # nothing in it needs pickle
        state = json.loads(str(saved["state"]))
        assert saved["X"].shape == (12, 4) and saved["F"].shape == (12, 2)
    assert state["format"] == CHECKPOINT_FORMAT and state["generation"] == 6
    assert state["settings"]["seed"] == 4 and state["random"]["bit_generator"] == "PCG64"
    assert state["evaluations"] == 12 * 6


def test_a_resumed_run_ends_with_the_uninterrupted_front_and_evaluation_count(tmp_path):
    reference = optimize_gains(FAULT, **RUN)
    checkpoint = tmp_path / "run.npz"
    _interrupted(checkpoint)
    resumed = optimize_gains(FAULT, **RUN, checkpoint=checkpoint)
    assert np.array_equal(resumed.gains, reference.gains) and np.array_equal(resumed.zeta_max, reference.zeta_max)
    assert resumed.settings["evaluations"] == reference.settings["evaluations"] == 12 * 12
    assert not checkpoint.exists() and os.listdir(tmp_path) == []  # checkpoint and lock removed


def test_a_planted_pickle_is_never_loaded(tmp_path):
    marker = tmp_path / "ran"
    checkpoint = tmp_path / "run.npz"
    checkpoint.write_bytes(pickle.dumps(Planted(marker)))
    with pytest.raises(ValueError, match=rf"checkpoint {checkpoint} cannot be used .*not a bogie checkpoint"):
        optimize_gains(FAULT, **RUN, checkpoint=checkpoint)
    assert not marker.exists()
    # A pickle inside an NPZ (an object array) is refused as well.
    np.savez(checkpoint, X=np.array([Planted(marker)], dtype=object))
    with pytest.raises(ValueError, match="cannot be used"):
        optimize_gains(FAULT, **RUN, checkpoint=checkpoint)
    assert not marker.exists()


@pytest.mark.parametrize("damage", ["truncated", "empty", "foreign", "other format", "bad shapes", "bad random state"])
def test_a_damaged_or_foreign_checkpoint_is_refused_by_name(tmp_path, damage):
    checkpoint = tmp_path / "run.npz"
    _interrupted(checkpoint)
    data = checkpoint.read_bytes()
    with np.load(checkpoint, allow_pickle=False) as saved:
        arrays = dict(saved)
    if damage == "truncated":
        checkpoint.write_bytes(data[: len(data) // 2])
    elif damage == "empty":
        checkpoint.write_bytes(b"")
    elif damage == "foreign":
        np.savez(checkpoint, weights=np.zeros(3))
    elif damage in ("other format", "bad random state"):
        state = json.loads(str(arrays["state"]))
        state.update({"format": "other"} if damage == "other format" else {"random": {"state": "?"}})
        np.savez(checkpoint, **{**arrays, "state": np.array(json.dumps(state))})
    else:
        np.savez(checkpoint, **{**arrays, "X": arrays["X"][:, :3]})
    with pytest.raises(ValueError, match=rf"checkpoint {checkpoint} cannot be used .*remove it to start afresh"):
        optimize_gains(FAULT, **RUN, checkpoint=checkpoint)


def test_a_checkpoint_of_other_settings_is_refused(tmp_path):
    checkpoint = tmp_path / "run.npz"
    _interrupted(checkpoint)
    with pytest.raises(ValueError, match="other settings"):
        optimize_gains(FAULT, **{**RUN, "seed": 5}, checkpoint=checkpoint)


@pytest.mark.parametrize("every", [0, -1, 2.5])
def test_checkpoint_every_must_be_a_whole_number_of_generations(every):
    with pytest.raises(ValueError, match=rf"checkpoint_every = {every} (is outside the allowed range|must be an integer)"):
        optimize_gains(FAULT, **{**RUN, "checkpoint_every": every})


def test_the_pygmo_checkpoint_resumes_to_the_same_front(tmp_path):
    pytest.importorskip("pygmo")
    options = {"population": 12, "generations": 12, "seed": 4, "checkpoint_every": 4, "driver": "pygmo"}
    reference = optimize_gains(FAULT, **options)
    checkpoint = tmp_path / "run.npz"
    _interrupted(checkpoint, at=8, **options)
    with np.load(checkpoint, allow_pickle=False) as saved:
        assert json.loads(str(saved["state"]))["generation"] == 4 and saved["X"].shape == (12, 4)
    resumed = optimize_gains(FAULT, **options, checkpoint=checkpoint)
    assert np.array_equal(resumed.gains, reference.gains)
    assert resumed.settings["evaluations"] == reference.settings["evaluations"]


def test_bogie_optimize_never_loads_an_old_pickle_checkpoint(tmp_path):
    marker = tmp_path / "ran"
    out = tmp_path / "out"
    out.mkdir()
    (out / "checkpoint_m10kg.pkl").write_bytes(pickle.dumps(Planted(marker)))
    done = subprocess.run([sys.executable, "-m", "bogie.cli", "optimize", "--population", "8", "--generations", "2",
                           "--out", str(out)], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert not marker.exists()
    assert "checkpoint_m10kg.pkl is a checkpoint of an older bogie" in done.stderr
