"""``bogie reproduce``: every study of the founding paper in one run, on one bogie.

Each study is a function of :mod:`bogie.studies` at the level's settings (a :class:`Step`, see
:mod:`bogie.reproduce.steps`), run in its own folder under ``steps/`` of the output; the report
names the equivalent ``bogie`` command of every figure, so each one can be rerun alone. A finished
step leaves ``done.json`` (its command and time) and is skipped when the run is repeated; an
interrupted step resumes from its sweep stores or optimiser checkpoint. The headline
numbers (:mod:`bogie.reproduce.numbers`) set each number the paper states against ours, with the
difference and, where they differ, the reason; ``summary.json`` holds them with the steps, and
``report.html`` (:mod:`bogie.reproduce.report`) shows them with every figure, in one file.

Settings levels: the paper's (the default: its grids, NSGA-II with population 500 for 1000
generations, 21 delays, 30 root-locus speeds, ...), ``quick`` (coarser grids and budgets, for a
first look in minutes) and ``smoke`` (the smallest grids that give every number: a check of the
pipeline); every step says what its settings change. Any parameter file reruns everything for
another bogie.
"""

from __future__ import annotations

import dataclasses
import json
import time
from pathlib import Path
from typing import Any, Callable, Sequence

from bogie._internal.atomic import own_folder, write_atomically
from bogie._internal.jsonio import dumps
from bogie._internal.lock import folder_lock
from bogie.linear.parameters import BogieParameters
from bogie.reproduce.steps import LEVELS, PARAMETERS_FILE, Step, steps
from bogie.reproduce.summary import HeadlineRow, Reproduction, StepRecord
from bogie.studies.settings import ProgressFactory, check_level
from bogie.sweep import SweepInterrupted

SETTINGS_FILE = "reproduce.json"
#: The layout of the studies' result files; a step finished under another is run again (3: the
#: delay studies record the least zeta_max and the paper's gains beside the Eq. 13 designs; 4: the
#: nonlinear runs record the actuators' forces and strokes, and the parameters have the actuator limits;
#: 5: Fig. 7's rows are continued downwards, and the delayed designs' roots start from a smaller CTA).
RESULTS_VERSION = 5


def _claim_folder(out: Path, level: str, params: BogieParameters) -> None:
    """The output folder belongs to one level and one bogie: a rerun with others would mix them."""
    wanted = {"level": level, "parameters": params.to_dict()}
    path = out / SETTINGS_FILE
    if path.exists():
        try:
            found = json.loads(path.read_text(encoding="utf-8"))
        except ValueError as error:
            raise ValueError(f"{path} cannot be read ({error}); delete the folder, or give another --out") from None
        what, differences = _differences(found if isinstance(found, dict) else {}, wanted)
        if differences:
            raise ValueError(f"output folder {out} holds a reproduction with other {what}: "
                             f"{'; '.join(differences)} (the folder's vs this run's); give another --out, "
                             "or delete the folder")
    else:
        write_atomically(path, dumps(wanted))
    write_atomically(out / PARAMETERS_FILE, params.to_toml())


def _differences(found: dict[str, Any], wanted: dict[str, Any]) -> tuple[str, list[str]]:
    """What differs between the settings of a folder and those of this run: ``"settings"`` or
    ``"parameters"``, and one phrase per difference."""
    if found.get("level") != wanted["level"]:
        return "settings", [f"level {found.get('level')} vs {wanted['level']}"]
    theirs = found.get("parameters") if isinstance(found.get("parameters"), dict) else {}
    # A parameter added since the folder was made has its default there (the bogie it ran).
    theirs = {**BogieParameters().to_dict(), **theirs} if theirs else theirs
    ours = wanted["parameters"]
    return "parameters", [f"{name} {_shown(theirs.get(name))} vs {_shown(ours.get(name))}"
                          for name in sorted(set(theirs) | set(ours)) if theirs.get(name) != ours.get(name)]


def _shown(value: Any) -> str:
    """A parameter value in a message: numbers short (1.2e+04), a missing one as such."""
    if value is None:
        return "(none)"
    return f"{value:g}" if isinstance(value, float) else str(value)


def _finished(step: Step, folder: Path) -> dict[str, Any] | None:
    """The ``done.json`` of a step that finished with its current command and result files of
    this version, else ``None``."""
    try:
        finished = json.loads((folder / "done.json").read_text(encoding="utf-8"))
    except (OSError, ValueError):  # none, or unreadable: the step is run (again)
        return None
    if not isinstance(finished, dict) or finished.get("results_version") != RESULTS_VERSION:
        return None
    return finished if finished.get("command") == step.shown() else None


def _set_aside_older_stores(folder: Path) -> None:
    """A step finished under an older results version: its sweep stores (of another layout, which
    the sweep would refuse) are renamed ``*.v<version>.jsonl``, kept but no longer resumed."""
    try:
        version = json.loads((folder / "done.json").read_text(encoding="utf-8")).get("results_version")
    except (OSError, ValueError, AttributeError):
        return
    if version == RESULTS_VERSION:
        return
    for store in folder.glob("*_store.jsonl"):
        store.replace(store.with_name(f"{store.stem}.v{version}.jsonl"))


def _record(step: Step, seconds: float, error: str | None = None) -> StepRecord:
    """A step's record: its command, what its settings change, its figures and time."""
    return StepRecord(step.name, step.title, step.shown(), step.differs, step.figures, seconds, error=error)


def _with_numbers(record: StepRecord, step: Step, folder: Path, every: Sequence[Step] = ()) -> StepRecord:
    """``record`` with the headline numbers of the step's result (or the error of reading it); a
    step whose rows also read other steps' (:data:`bogie.reproduce.numbers.NEEDS`) gets those of
    ``every`` that finished."""
    from bogie.reproduce.numbers import NEEDS, headline_numbers

    try:
        others = {other.name: _finished_result(other, folder.parent / other.name) for other in every
                  if other.name in NEEDS.get(step.name, ())}
        return dataclasses.replace(record, numbers=tuple(headline_numbers(step.name, step.load(folder), others)))
    except (OSError, ValueError, KeyError, IndexError) as error:  # an output missing or malformed
        return dataclasses.replace(record, error=f"reading the results: {type(error).__name__}: {error}")


def _finished_result(step: Step, folder: Path):
    """The result of a step that finished in ``folder``, else None."""
    return step.load(folder) if folder.is_dir() and _finished(step, folder) is not None else None


def _step_folder(out: Path, step: Step, create: bool = True) -> Path:
    """A step's folder, ``steps/NAME``; ``ValueError`` if it or ``steps/`` is a symbolic link."""
    return own_folder(own_folder(out / "steps", create) / step.name, create)


#: Runs a step's study: (step, parameters, the step's folder) -> anything (the result is read from the folder).
Runner = Callable[[Step, BogieParameters, Path], Any]


def run_step(step: Step, out: Path, params: BogieParameters, runner: Runner, every: Sequence[Step] = ()
             ) -> StepRecord:
    """Run one step unless it is done; returns its record (command, seconds, numbers or error).

    ``done.json`` records that the study finished (and its time); the numbers are computed from
    the step's result files each time, so a better reader serves runs made before it. A study
    that fails (on its input, its files, or a bug) gives a record with the error, and the step is
    run again next time; an interruption (Ctrl-C, :class:`bogie.sweep.SweepInterrupted`) propagates.
    ``every``: the level's steps, whose finished results the rows of some steps also read."""
    folder = _step_folder(out, step)
    finished = _finished(step, folder)
    if finished is not None:
        return _with_numbers(_record(step, finished["seconds"]), step, folder, every)
    _set_aside_older_stores(folder)
    start = time.perf_counter()
    try:
        runner(step, params, folder)
    except SweepInterrupted:  # saved what it had: the rerun resumes
        raise
    except Exception as error:  # noqa: BLE001 - one failed study must not cost the others; a rerun retries it
        where = "" if isinstance(error, (ValueError, OSError)) else " (a bug in bogie: please report it)"
        return _record(step, time.perf_counter() - start, f"{type(error).__name__}: {error}{where}")
    seconds = time.perf_counter() - start
    write_atomically(folder / "done.json", dumps({"command": step.shown(), "seconds": seconds,
                                                  "results_version": RESULTS_VERSION}))
    return _with_numbers(_record(step, seconds), step, folder, every)


def reproduce(
    out: str | Path = "bogie-reproduce",
    params: BogieParameters | None = None,
    level: str = "paper",
    only: Sequence[str] | None = None,
    progress: Callable[[str], None] | None = None,
    bars: ProgressFactory | None = None,
    runner: Runner | None = None,
    fitted: Sequence[str] | None = None,
) -> Reproduction:
    """Every study of the paper at one settings level, the headline numbers and the HTML report.

    Finished steps are not run again; an interrupted run resumes when called again.

    Parameters
    ----------
    out : str or Path
        The output folder: ``steps/<name>/`` per study, ``summary.json``, ``report.html``; it belongs
        to one level and one bogie (a call with others is refused).
    params : BogieParameters, optional
        The bogie (default: the built-in one).
    level : {"paper", "quick", "smoke"}
        The studies' settings presets (:data:`LEVELS`).
    only : sequence of str, optional
        Run only these steps; the summary and the report still cover every finished step.
    progress : callable, optional
        Receives a line per step.
    bars : ProgressFactory, optional
        Makes the progress callbacks of the studies' sweeps.
    runner : callable, optional
        ``runner(step, params, folder)`` runs a step's study (default: :meth:`Step.run`; tests give
        their own).
    fitted : sequence of str, optional
        For a calibrated bogie: the keys of the headline rows its calibration fitted
        (:func:`bogie.calibration.shipped.fitted_targets`); each row is then marked ``fitted`` or
        ``predicted``.

    Returns
    -------
    Reproduction
        What ``summary.json`` holds: the level, the parameters, each step's record (command,
        seconds, figures, numbers or error) and every headline row.

    Raises
    ------
    ValueError
        An unknown step or level, a folder of another level or bogie, a folder (``out``, ``steps/``,
        a step's) that is a symbolic link.
    bogie._internal.lock.FolderInUseError
        Another run holds the folder.
    bogie.sweep.SweepInterrupted
        Interrupted; what was computed is saved and the same call resumes.
    """
    params = params if params is not None else BogieParameters()
    out = Path(out)
    every = steps(check_level(level))
    names = [s.name for s in every]
    if only:
        unknown = sorted(set(only) - set(names))
        if unknown:
            raise ValueError(f"unknown steps {unknown}; steps: {', '.join(names)}")
    chosen = [s for s in every if not only or s.name in only]
    with folder_lock(own_folder(out), "bogie reproduce"):  # after the checks: a refused call leaves no folder
        _claim_folder(out, level, params)
        run = runner or (lambda step, p, folder: step.run(p, folder, progress=bars))
        return _run_steps(out, level, params, every, chosen, progress or (lambda line: None), run,
                          None if fitted is None else tuple(fitted))


def _marked(record: StepRecord, fitted: tuple[str, ...] | None) -> StepRecord:
    """The step's rows marked fitted or predicted, for a calibrated bogie."""
    if fitted is None:
        return record
    rows = tuple(dataclasses.replace(row, basis="fitted" if row.key in fitted else "predicted") for row in record.numbers)
    return dataclasses.replace(record, numbers=rows)


def _run_steps(out: Path, level: str, params: BogieParameters, every: Sequence[Step], chosen: Sequence[Step],
               say: Callable[[str], None], runner: Runner, fitted: tuple[str, ...] | None = None) -> Reproduction:
    """Run the ``chosen`` steps; write the summary and the report of every finished step."""
    from bogie.reproduce.numbers import NEEDS
    from bogie.reproduce.report import write_report

    records = {}
    for i, step in enumerate(chosen, 1):
        say(f"[{i}/{len(chosen)}] {step.title}\n    {step.shown()}")
        records[step.name] = run_step(step, out, params, runner, every)
        if records[step.name].failed:
            say(f"    failed: {records[step.name].error}")
    for step in every:
        folder = _step_folder(out, step, create=False)
        if step.name in records:  # run now: a step whose rows read others' is read again, after all of them ran
            if step.name in NEEDS and not records[step.name].failed:
                records[step.name] = _with_numbers(dataclasses.replace(records[step.name], numbers=()), step, folder,
                                                   every)
            continue
        finished = _finished(step, folder)  # not run now, finished before
        if finished is not None:
            records[step.name] = _with_numbers(_record(step, finished["seconds"]), step, folder, every)
    ordered = tuple(_marked(records[s.name], fitted) for s in every if s.name in records)
    summary = Reproduction(level, params.to_dict(), ordered, tuple(row for r in ordered for row in r.numbers),
                           sum(r.seconds for r in ordered), fitted)
    summary.save(out)
    write_report(summary, out)
    return summary

__all__ = ["HeadlineRow", "LEVELS", "PARAMETERS_FILE", "RESULTS_VERSION", "Reproduction", "SETTINGS_FILE", "Runner", "Step",
           "StepRecord", "reproduce", "run_step", "steps"]
