"""What the ``bogie`` commands share: parameter and gain options, unit-converting speed grids,
output paths and atomic JSON/CSV writing, the progress bar and the sweep executor.

The command modules (:mod:`bogie.cli`, :mod:`bogie.cli_nonlinear`) import this one, not each other.
"""

from __future__ import annotations

import argparse
import csv
import io
from pathlib import Path
from typing import Sequence

import numpy as np

from bogie._atomic import write_atomically
from bogie._json import dumps
from bogie.model import PAPER_GAINS
from bogie.parameters import BogieParameters


def parse_assignment(text: str) -> tuple[str, object]:
    """``--set NAME=VALUE`` as (name, float), or (name, bool) for ``yaw_damper_fault``."""
    name, sep, value = text.partition("=")
    if not sep:
        raise argparse.ArgumentTypeError(f"--set takes NAME=VALUE, got {text!r}")
    name = name.strip()
    if name == "yaw_damper_fault":
        if value.strip().lower() not in ("true", "false"):
            raise argparse.ArgumentTypeError("yaw_damper_fault takes true or false")
        return name, value.strip().lower() == "true"
    try:
        return name, float(value)
    except ValueError:
        raise argparse.ArgumentTypeError(f"--set {name}: {value!r} is not a number") from None


def common(parser: argparse.ArgumentParser, fault_by_default: bool = False, fault_option: bool = True) -> None:
    """The options every command takes: ``--params``, ``--set`` and the fault switch."""
    group = parser.add_argument_group("bogie parameters")
    group.add_argument("--params", type=Path, help="TOML parameter file (names not given keep the defaults)")
    group.add_argument("--set", dest="overrides", action="append", default=[], type=parse_assignment,
                       metavar="NAME=VALUE", help="override one parameter (SI units); repeatable")
    if not fault_option:  # the command sets the fault per study, as the paper does
        parser.set_defaults(fault=False)
    elif fault_by_default:  # the paper's design studies run at the faulty state
        group.add_argument("--no-fault", dest="fault", action="store_false",
                           help="design yaw damping instead of the paper's faulty state (the default here)")
        parser.set_defaults(fault=True)
    else:
        group.add_argument("--fault", action="store_true", help="the paper's yaw-damper fault (c_sx at 1/4)")


def gains_options(parser: argparse.ArgumentParser) -> None:
    """``--gains K1 K2 K3 K4`` or ``--paper-gains``."""
    group = parser.add_mutually_exclusive_group()
    group.add_argument("--gains", type=float, nargs=4, metavar=("K1", "K2", "K3", "K4"),
                       help="feedback gains: k1, k3 on the relative displacement [N/m], k2, k4 on the velocity [N s/m]")
    group.add_argument("--paper-gains", action="store_true", help=f"the paper's gains {PAPER_GAINS}")


def params(args) -> BogieParameters:
    """The parameters of ``--params``, ``--set`` and the fault switch."""
    params = BogieParameters.from_toml(args.params) if args.params else BogieParameters()
    params = params.replace(**dict(args.overrides))
    return params.with_yaw_damper_fault(True) if args.fault else params


def gains(args):
    """The gains of ``--gains``/``--paper-gains`` as a tuple, or None."""
    if getattr(args, "paper_gains", False):
        return PAPER_GAINS
    return tuple(args.gains) if getattr(args, "gains", None) else None


def sweep_options(parser: argparse.ArgumentParser, default_out: str) -> None:
    """The options of every command that runs on the sweep engine."""
    parser.add_argument("--dask", metavar="ADDRESS", help="run on the Dask scheduler at ADDRESS (bogie[dask])")
    parser.add_argument("--out", type=output_folder, default=Path(default_out),
                        help="output folder; its stores make an interrupted run resume")


def delays_s(args):
    """``--delay-ms`` values in seconds, or None."""
    delays = getattr(args, "delay_ms", None)
    return [d / 1000.0 for d in delays] if delays else None


def configuration(args, gains) -> str:
    """``passive`` with ``--passive`` (refused with gains), else ``with_oscillators``."""
    if getattr(args, "passive", False):
        if gains is not None:
            raise ValueError("--passive has no oscillators to feed back: drop --gains/--paper-gains")
        return "passive"
    return "with_oscillators"


def speed_grid(triple: Sequence[float], option: str) -> np.ndarray:
    """``LOW HIGH N`` of a speed-grid option as N speeds [km/h]; ``ValueError`` naming a bad one."""
    from bogie._inputs import check_speed_kmh, integer

    low, high = check_speed_kmh(triple[0], f"{option} LOW"), check_speed_kmh(triple[1], f"{option} HIGH")
    return np.linspace(low, high, integer(triple[2], f"{option} N", 2, 100000))


def write_json(path: Path | None, data) -> None:
    """``data`` as JSON at ``path`` (its folder made; written atomically; never NaN), if given."""
    if path is not None:
        text = dumps(data, indent=2)  # refused before any folder is made
        path.parent.mkdir(parents=True, exist_ok=True)
        write_atomically(path, text)
        print(f"wrote {path}")


def write_csv(path: Path, rows: Sequence[dict], fieldnames: Sequence[str]) -> None:
    """Rows as CSV at ``path`` (its folder made; written atomically)."""
    text = io.StringIO()
    writer = csv.DictWriter(text, fieldnames=list(fieldnames), extrasaction="ignore", lineterminator="\n")
    writer.writeheader()
    writer.writerows(rows)
    path.parent.mkdir(parents=True, exist_ok=True)
    write_atomically(path, text.getvalue())


def output_folder(text: str) -> Path:
    """An ``--out`` folder: a path that is a folder or does not exist yet."""
    path = Path(text)
    try:
        if path.exists() and not path.is_dir():
            raise argparse.ArgumentTypeError(f"{text} exists and is not a folder")
    except OSError as error:  # a name too long, a parent that cannot be searched
        raise argparse.ArgumentTypeError(f"{text}: {error.strerror}") from None
    return path


def output_file(text: str) -> Path:
    """A ``--json``/``--csv``/``--write`` file: not a folder (its missing folders are made)."""
    path = Path(text)
    try:
        if path.is_dir():
            raise argparse.ArgumentTypeError(f"{text} is a folder, not a file")
    except OSError as error:
        raise argparse.ArgumentTypeError(f"{text}: {error.strerror}") from None
    return path


class ProgressBar:
    """A tqdm bar fed by (done, total) or (generation, generations, best) callbacks."""

    def __init__(self, description: str) -> None:
        self.description, self.bar = description, None

    def __call__(self, done: int, total: int, best: float | None = None) -> None:
        from tqdm import tqdm

        if self.bar is None:
            self.bar = tqdm(total=total, initial=done, desc=self.description, unit="step", dynamic_ncols=True)
        self.bar.update(done - self.bar.n)
        if best is not None:
            self.bar.set_postfix(zeta_max=f"{best:.4f}")

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()

    def __enter__(self) -> "ProgressBar":
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def executor(args):
    """The sweep executor of ``--dask ADDRESS``, or a null context (local processes)."""
    import contextlib

    from bogie.sweep import dask_executor

    return dask_executor(args.dask) if args.dask else contextlib.nullcontext(None)
