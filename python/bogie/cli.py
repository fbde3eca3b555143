"""The ``bogie`` command line."""

from __future__ import annotations

import argparse
import csv
import json
import sys
from pathlib import Path
from typing import Sequence

import numpy as np

from bogie.model import PAPER_GAINS
from bogie.parameters import BogieParameters, markdown_table


def _parse_assignment(text: str) -> tuple[str, object]:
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


def _common(parser: argparse.ArgumentParser) -> None:
    group = parser.add_argument_group("bogie parameters")
    group.add_argument("--params", type=Path, help="TOML parameter file (names not given keep the defaults)")
    group.add_argument("--set", dest="overrides", action="append", default=[], type=_parse_assignment,
                       metavar="NAME=VALUE", help="override one parameter (SI units); repeatable")
    group.add_argument("--fault", action="store_true", help="the paper's yaw-damper fault (c_sx at 1/4)")


def _gains_options(parser: argparse.ArgumentParser) -> None:
    group = parser.add_mutually_exclusive_group()
    group.add_argument("--gains", type=float, nargs=4, metavar=("K1", "K2", "K3", "K4"),
                       help="feedback gains: k1, k3 on the relative displacement [N/m], k2, k4 on the velocity [N s/m]")
    group.add_argument("--paper-gains", action="store_true", help=f"the paper's gains {PAPER_GAINS}")


def _params(args) -> BogieParameters:
    params = BogieParameters.from_toml(args.params) if args.params else BogieParameters()
    params = params.replace(**dict(args.overrides))
    return params.with_yaw_damper_fault(True) if args.fault else params


def _gains(args):
    if getattr(args, "paper_gains", False):
        return PAPER_GAINS
    return tuple(args.gains) if getattr(args, "gains", None) else None


def _configuration(args, gains) -> str:
    if getattr(args, "passive", False):
        if gains is not None:
            raise ValueError("--passive has no oscillators to feed back: drop --gains/--paper-gains")
        return "passive"
    return "with_oscillators"


def _write_json(path: Path | None, data) -> None:
    if path is not None:
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(json.dumps(data, indent=2), encoding="utf-8")
        print(f"wrote {path}")


def cmd_params(args) -> None:
    if args.markdown:
        print(markdown_table())
        return
    params = _params(args)
    print(params.table())
    if args.write:
        params.to_toml(args.write)
        print(f"wrote {args.write}")


def cmd_stability(args) -> None:
    from bogie.stability import modal_analysis

    gains = _gains(args)
    result = modal_analysis(_params(args), args.speed_kmh, gains, _configuration(args, gains))
    print(f"speed {args.speed_kmh:g} km/h, {result.configuration}, gains {gains}")
    print(result.table())
    _write_json(args.json, result.to_dict())


def cmd_critical_speed(args) -> None:
    from bogie.stability import critical_speed

    base = _params(args)
    gains = _gains(args)
    rows = []
    configurations = [("passive bogie (no oscillators)", "passive", None),
                      ("oscillators, no control", "with_oscillators", None)]
    if gains is not None:
        configurations.append((f"controlled, gains {list(gains)}", "with_oscillators", gains))
    states = [True] if args.fault else [False, True]
    for fault in states:
        for label, configuration, k in configurations:
            result = critical_speed(base.with_yaw_damper_fault(fault), k, configuration, tuple(args.range_kmh))
            rows.append({"yaw_damper": "fault" if fault else "design", "case": label,
                         "status": result.status, "critical_speed_kmh": result.speed_kmh, "text": str(result)})
    width = max(len(r["case"]) for r in rows)
    print(f"{'yaw damper':<12}{'case':<{width + 2}}linear critical speed")
    for r in rows:
        print(f"{r['yaw_damper']:<12}{r['case']:<{width + 2}}{r['text']}")
    _write_json(args.json, rows)
    if args.csv:
        with open(args.csv, "w", newline="", encoding="utf-8") as handle:
            writer = csv.DictWriter(handle, fieldnames=["yaw_damper", "case", "status", "critical_speed_kmh"],
                                    extrasaction="ignore")
            writer.writeheader()
            writer.writerows(rows)
        print(f"wrote {args.csv}")


def cmd_root_locus(args) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from bogie.stability import root_locus

    gains = _gains(args)
    lo, hi, n = args.speeds_kmh
    label = f"{'fault' if args.fault else 'design'}, {'gains ' + str(list(gains)) if gains else 'no control'}"
    locus = root_locus(_params(args), np.linspace(lo, hi, int(n)), gains, _configuration(args, gains), label=label)
    args.out.mkdir(parents=True, exist_ok=True)
    locus.to_csv(args.out / "root_locus.csv")
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5))
    locus.plot(ax=axes[0], max_frequency_hz=args.max_frequency_hz)
    locus.plot(ax=axes[1], max_frequency_hz=args.zoom_frequency_hz, title="low-frequency modes")
    fig.tight_layout()
    fig.savefig(args.out / "root_locus.png", dpi=120)
    h = locus.hunting
    print(f"{'speed [km/h]':>12}{'hunting [Hz]':>14}{'damping ratio':>15}")
    for speed, lam in zip(locus.speeds_kmh, h):
        print(f"{speed:>12.1f}{lam.imag / (2 * np.pi):>14.3f}{lam.real / abs(lam):>15.4f}")
    print(f"wrote {args.out / 'root_locus.csv'} and {args.out / 'root_locus.png'}")


def cmd_report(args) -> None:
    from bogie.report import linear_report, summary_table

    summary = linear_report(_params(args), args.out, progress=lambda line: print(line, flush=True))
    print(summary_table(summary))
    print(f"wrote {args.out}/summary.json, summary.md, root_loci.png, zeta_max_vs_speed.png")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="bogie", description=__doc__.strip() if __doc__ else None)
    sub = parser.add_subparsers(dest="command", required=True)

    p = sub.add_parser("params", help="show the parameters (name, value, unit, meaning); write a TOML file")
    _common(p)
    p.add_argument("--write", type=Path, help="write the parameters to this TOML file")
    p.add_argument("--markdown", action="store_true", help="print the documentation's table of every parameter")
    p.set_defaults(run=cmd_params)

    p = sub.add_parser("stability", help="modes, damping ratios and zeta_max at one speed")
    _common(p)
    _gains_options(p)
    p.add_argument("--speed-kmh", type=float, default=350.0, help="running speed [km/h] (default 350)")
    p.add_argument("--passive", action="store_true", help="the bogie without the oscillators")
    p.add_argument("--json", type=Path, help="write the modes to this JSON file")
    p.set_defaults(run=cmd_stability)

    p = sub.add_parser("critical-speed", help="linear critical speeds with and without the fault")
    _common(p)
    _gains_options(p)
    p.add_argument("--range-kmh", type=float, nargs=2, default=(20.0, 800.0), metavar=("LOW", "HIGH"),
                   help="speed range searched [km/h] (default 20 800)")
    p.add_argument("--json", type=Path, help="write the results to this JSON file")
    p.add_argument("--csv", type=Path, help="write the results to this CSV file")
    p.set_defaults(run=cmd_critical_speed)

    p = sub.add_parser("root-locus", help="root locus over speed: CSV data and a figure like the paper's Fig. 9")
    _common(p)
    _gains_options(p)
    p.add_argument("--speeds-kmh", type=float, nargs=3, default=(20.0, 600.0, 30), metavar=("LOW", "HIGH", "N"),
                   help="N speeds from LOW to HIGH [km/h] (default: the paper's 20 600 30)")
    p.add_argument("--passive", action="store_true", help="the bogie without the oscillators")
    p.add_argument("--max-frequency-hz", type=float, default=40.0, help="frequency axis limit of the full view")
    p.add_argument("--zoom-frequency-hz", type=float, default=10.0, help="frequency limit of the enlarged view")
    p.add_argument("--out", type=Path, default=Path("root-locus"), help="output folder")
    p.set_defaults(run=cmd_root_locus)

    p = sub.add_parser("report", help="the main job: linear analyses of the bogie, figures and summary")
    _common(p)
    p.add_argument("--out", type=Path, default=Path("bogie-report"), help="output folder (default bogie-report)")
    p.set_defaults(run=cmd_report)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        args.run(args)
    except ValueError as error:
        print(f"bogie {args.command}: error: {error}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
