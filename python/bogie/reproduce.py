"""``bogie reproduce``: every study of the founding paper in one run, on one bogie.

Each study is a ``bogie`` command (a :class:`Step`) run in its own folder under ``steps/`` of the
output; the report names the command of every figure, so each one can be rerun alone. A finished
step leaves ``done.json`` (its command and time) and is skipped when the run is
repeated; an interrupted step resumes from its sweep stores or optimiser checkpoint. The headline
numbers (:mod:`bogie.reproduce_numbers`) set each number the paper states against ours, with the
difference and, where they differ, the reason; ``summary.json`` holds them with the steps, and
``report.html`` (:mod:`bogie.reproduce_report`) shows them with every figure, in one file.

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

from bogie._json import dumps
from bogie._atomic import own_folder, write_atomically
from bogie._lock import folder_lock
from bogie.parameters import BogieParameters
from bogie.sweep import SweepInterrupted

SETTINGS_FILE = "reproduce.json"
PARAMETERS_FILE = "parameters.toml"


@dataclasses.dataclass(frozen=True)
class Step:
    """One study: a ``bogie`` command, the figures it makes, and how it differs from the paper."""

    name: str
    title: str
    command: tuple[str, ...]        # the arguments after ``bogie``, without --params and the output
    figures: tuple[str, ...]        # PNG files the command writes into the step's folder
    differs: str = ""               # what these settings change against the paper's
    output: str = "--out"           # how the command takes its output: "--out" (a folder) or "--json"

    def arguments(self, folder: Path, parameters: Path) -> list[str]:
        where = [self.output, str(folder / "result.json")] if self.output == "--json" else ["--out", str(folder)]
        return [*self.command, "--params", str(parameters), *where]

    def shown(self) -> str:
        """The command as a user would type it in the output folder."""
        where = f"{self.output} steps/{self.name}" + ("/result.json" if self.output == "--json" else "")
        return " ".join(["bogie", *self.command, "--params", PARAMETERS_FILE, where])


#: The settings levels: the paper's, reduced for a first look, minimal for checking the pipeline.
LEVELS = ("paper", "quick", "smoke")


def steps(level: str = "paper") -> tuple[Step, ...]:
    """The studies of Figs. 2-11, in the paper's order, at a settings level (:data:`LEVELS`):
    ``paper``, ``quick`` (reduced grids and budgets, minutes) or ``smoke`` (the smallest grids
    that still give every headline number; what the tests run, numbers too coarse to judge)."""
    if level not in LEVELS:
        raise ValueError(f"level must be one of {', '.join(LEVELS)}, got {level!r}")
    reduced, smoke = level != "paper", level == "smoke"

    def pick(paper, quick, tiny=None):
        return (tiny if tiny is not None else quick) if smoke else quick if reduced else paper

    q = ["--quick"] if reduced else []
    delays = pick([], ["--delays-ms", "0", "5", "10", "15", "20", "30", "40", "60", "100"],
                  ["--delays-ms", "0", "15", "40"])
    nine_hz = ["--set", "oscillator_frequency=9", "--set", "oscillator_damping_ratio=0.9"]
    one_suspension = ["--frequencies-hz", "5"] if smoke else []
    return (
        Step("linear", "Linear critical speeds, modes at 350 km/h, root loci without delay (Fig. 9 a, b)",
             ("report",), ("root_loci.png", "zeta_max_vs_speed.png")),
        Step("fig2-fig4", "Figs. 2 and 4: minimum zeta_max over the oscillator's frequency, damping and mass",
             ("design-map", *q), ("fig2_design_map.png", "fig4_mass_effect.png"),
             pick("zeta_max minimised by differential evolution, not read off an NSGA-II front",
                  "6 x 6 map (paper 11 x 11), 3 masses for Fig. 4, smaller DE budget")),
        Step("fig3", "Fig. 3: Pareto fronts of zeta_max and effort at 350 km/h, 10 and 850 kg; the Eq. 13 gains",
             ("optimize", "--masses", "10", "850", *q), ("pareto_fronts.png",),
             pick("", "NSGA-II population 100 for 100 generations (paper 500 for 1000)")),
        Step("fig5", "Fig. 5: zeta_max against the delay, 10 and 850 kg (gains by Eq. 13 at each delay)",
             ("delay-study", "--figure", "5", *q, *delays), ("fig5.png",),
             pick("", "9 delays from 0 to 100 ms (paper 21)", "3 delays (paper 21)")),
        Step("fig6", "Fig. 6: zeta_max against the delay for several oscillator suspensions",
             ("delay-study", "--figure", "6", *q, *delays, *(["--speeds-kmh", "200"] + one_suspension if smoke else [])),
             ("fig6.png",), pick("", "9 delays, f_o 3, 5, 9 Hz at xi_o 0.5 (paper: 4 x 3 suspensions, 21 delays)",
                                 "200 km/h, 5 Hz / 0.5, 3 delays")),
        Step("fig7", "Fig. 7: zeta_max maps over f_o and xi_o at 0 and 15 ms, gains by Eq. 13 at every point",
             ("delay-study", "--figure", "7", *q,
              *(["--frequencies-hz", "2", "5", "8", "--damping-ratios", "0.5"] if smoke else [])), ("fig7.png",),
             pick("", "6 x 3 map (paper 20 x 20)", "f_o 2, 5, 8 Hz at xi_o 0.5")),
        *(Step(f"fig8-{short}", f"Fig. 8: robustness of 350 km/h designs against {label}",
               ("delay-study", "--figure", "8", "--vary", vary, *q, *one_suspension), (f"fig8_{vary}.png",),
               pick("", "f_o 3, 5, 9 Hz, every second value", "5 Hz only, every second value"))
          for short, vary, label in (("speed", "speed_kmh", "the speed"),
                                     ("conicity", "equivalent_conicity", "the equivalent conicity"),
                                     ("yaw-damping", "yaw_damping", "the yaw damping"))),
        Step("fig9-delay", "Fig. 9 c, d: root locus with 15 ms delay, the paper's gains (faulty bogie)",
             ("root-locus", "--fault", "--paper-gains", "--delay-ms", "15"), ("root_locus.png",)),
        Step("fig9-9hz", "Fig. 9 e, f: root locus with 15 ms delay, 9 Hz / 0.9 with its Eq. 13 gains",
             ("root-locus", "--fault", "--design-gains", *nine_hz, "--delay-ms", "15"), ("root_locus.png",),
             "gains by Eq. 13 at 350 km/h (the paper does not give them)"),
        Step("critical-15ms", "Linear critical speeds with 15 ms delay, the paper's gains",
             ("critical-speed", "--fault", "--paper-gains", "--delay-ms", "15"), (), output="--json"),
        Step("cta-accuracy", "The CTA's root error against Newton-refined roots, by number of nodes",
             ("delay-accuracy",), ("cta_accuracy.png",)),
        Step("fig10", "Fig. 10: nonlinear time histories at 350 km/h", ("simulate",), ("fig10.png",)),
        Step("fig11", "Fig. 11: bifurcation diagrams with the continued branches, nonlinear critical speeds",
             ("continuation", *q), ("continuation.png",),
             pick("the paper's speed grid and initial states are not stated: 31 speeds x 4 amplitudes x 15 s",
                  "brute force on 11 speeds x 3 amplitudes x 8 s (default 31 x 4 x 15 s)")),
        Step("fig11-offsets", "Fig. 11 by the paper's method: brute force from lateral offsets only",
             ("bifurcation", "--initial", "offset", *q), ("fig11.png",), pick("", "11 speeds x 3 offsets x 8 s")),
    )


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
    ours = wanted["parameters"]
    return "parameters", [f"{name} {_shown(theirs.get(name))} vs {_shown(ours.get(name))}"
                          for name in sorted(set(theirs) | set(ours)) if theirs.get(name) != ours.get(name)]


def _shown(value: Any) -> str:
    """A parameter value in a message: numbers short (1.2e+04), a missing one as such."""
    if value is None:
        return "(none)"
    return f"{value:g}" if isinstance(value, float) else str(value)


def _finished(step: Step, folder: Path) -> dict[str, Any] | None:
    """The ``done.json`` of a step that finished with its current command, else ``None``."""
    try:
        finished = json.loads((folder / "done.json").read_text(encoding="utf-8"))
    except (OSError, ValueError):  # none, or unreadable: the step is run (again)
        return None
    return finished if isinstance(finished, dict) and finished.get("command") == step.shown() else None


def _record(step: Step, seconds: float) -> dict[str, Any]:
    """A step's record: its command, what its settings change, its figures and time."""
    return {"name": step.name, "title": step.title, "command": step.shown(), "differs": step.differs,
            "figures": list(step.figures), "seconds": seconds}


def _with_numbers(record: dict[str, Any], folder: Path) -> dict[str, Any]:
    """``record`` with the headline numbers read from the step's files (or the error of reading them)."""
    from bogie.reproduce_numbers import headline_numbers

    try:
        return {**record, "numbers": headline_numbers(record["name"], folder)}
    except (OSError, ValueError, KeyError, IndexError) as error:  # an output missing or malformed
        return {**record, "error": f"reading the results: {type(error).__name__}: {error}"}


def _step_folder(out: Path, step: Step, create: bool = True) -> Path:
    """A step's folder, ``steps/NAME``; ``ValueError`` if it or ``steps/`` is a symbolic link."""
    return own_folder(own_folder(out / "steps", create) / step.name, create)


def run_step(step: Step, out: Path, run_command: Callable[[Sequence[str]], int]) -> dict[str, Any]:
    """Run one step unless it is done; returns its record (command, seconds, numbers or error).

    ``done.json`` records that the command finished (and its time); the numbers are read from the
    step's files each time, so a better reader serves runs made before it."""
    folder = _step_folder(out, step)
    finished = _finished(step, folder)
    if finished is not None:
        return _with_numbers(_record(step, finished["seconds"]), folder)
    start = time.perf_counter()
    code = run_command(step.arguments(folder.resolve(), (out / PARAMETERS_FILE).resolve()))
    seconds = time.perf_counter() - start
    if code == 130:
        raise SweepInterrupted(f"interrupted in step {step.name}; rerun the same command to resume")
    if code != 0:  # not marked done: a rerun tries again
        return {**_record(step, seconds), "error": f"the command ended with status {code} (see its message above)"}
    write_atomically(folder / "done.json", dumps({"command": step.shown(), "seconds": seconds}))
    return _with_numbers(_record(step, seconds), folder)


def reproduce(
    out: str | Path = "bogie-reproduce",
    params: BogieParameters | None = None,
    level: str = "paper",
    only: Sequence[str] | None = None,
    progress: Callable[[str], None] | None = None,
    *,
    run_command: Callable[[Sequence[str]], int],
) -> dict[str, Any]:
    """Run every step (or those named in ``only``) at settings ``level`` (:data:`LEVELS`) into
    ``out``, then write ``summary.json`` and ``report.html``, which cover every finished step of
    the folder (``only`` chooses what runs, not what is reported). Finished steps are not run
    again; an interrupted run raises :class:`bogie.sweep.SweepInterrupted` and resumes when called
    again. ``progress`` receives a line per step. ``run_command(argv)`` runs one step's ``bogie``
    command and returns its exit code (the command line passes its own ``main``; the library does
    not import the CLI). Returns the summary.

    The folder is locked while the run lasts (a second run on it raises
    :class:`bogie._lock.FolderInUseError`); ``ValueError`` if it, ``steps/`` or a step's folder is a
    symbolic link."""
    params = params if params is not None else BogieParameters()
    out = Path(out)
    every = steps(level)
    names = [s.name for s in every]
    if only:
        unknown = sorted(set(only) - set(names))
        if unknown:
            raise ValueError(f"unknown steps {unknown}; steps: {', '.join(names)}")
    chosen = [s for s in every if not only or s.name in only]
    with folder_lock(own_folder(out), "bogie reproduce"):  # after the checks: a refused call leaves no folder
        _claim_folder(out, level, params)
        return _run_steps(out, level, params, every, chosen, progress or (lambda line: None), run_command)


def _run_steps(out: Path, level: str, params: BogieParameters, every: Sequence[Step], chosen: Sequence[Step],
               say: Callable[[str], None], run_command: Callable[[Sequence[str]], int]) -> dict[str, Any]:
    """Run the ``chosen`` steps; write the summary and the report of every finished step."""
    from bogie.reproduce_report import write_report

    records = {}
    for i, step in enumerate(chosen, 1):
        say(f"[{i}/{len(chosen)}] {step.title}\n    {step.shown()}")
        records[step.name] = run_step(step, out, run_command)
        if "error" in records[step.name]:
            say(f"    failed: {records[step.name]['error']}")
    for step in every:  # the steps not run now that finished before
        folder = _step_folder(out, step, create=False)
        finished = _finished(step, folder) if step.name not in records else None
        if finished is not None:
            records[step.name] = _with_numbers(_record(step, finished["seconds"]), folder)
    ordered = [records[s.name] for s in every if s.name in records]
    summary = {"level": level, "parameters": params.to_dict(), "steps": ordered,
               "headline": [row for r in ordered for row in r.get("numbers", [])],
               "seconds": sum(r["seconds"] for r in ordered)}
    write_atomically(out / "summary.json", dumps(summary))
    write_report(summary, out)
    return summary
