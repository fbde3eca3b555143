"""The linear commands of ``bogie``: ``params``, ``stability``, ``critical-speed``, ``root-locus``, ``report``."""

from __future__ import annotations

from pathlib import Path

from bogie.cli import options as shared
from bogie.linear.parameters import markdown_table
from bogie.nonlinear.cases import DESIGN_SPEED_KMH


def cmd_params(args) -> None:
    """`bogie params`: print the parameters with units and meanings, or write them to TOML."""
    if args.markdown:
        print(markdown_table())
        return
    params = shared.params(args)
    print(params.table())
    if args.write:
        args.write.parent.mkdir(parents=True, exist_ok=True)
        params.to_toml(args.write)
        print(f"wrote {args.write}")


def cmd_stability(args) -> None:
    """`bogie stability`: the modes, damping ratios and zeta_max at one speed."""
    from bogie.linear.stability import modal_analysis

    control = shared.control(args)
    result = modal_analysis(shared.params(args), args.speed_kmh, control.gains, control.configuration)
    print(f"speed {args.speed_kmh:g} km/h, {result.configuration}, gains {control.gains}")
    print(result.table())
    shared.write_json(args.json, result.to_dict())


def critical_speed_settings(args):
    """The settings of ``bogie critical-speed``'s options."""
    from bogie.studies.critical_speeds import CriticalSpeedSettings

    control = shared.control(args)
    return CriticalSpeedSettings(tuple(args.range_kmh), control if control.controlled else None, args.fault)


def cmd_critical_speed(args) -> None:
    """`bogie critical-speed`: linear critical speeds with and without the fault."""
    from bogie.studies.critical_speeds import critical_speeds

    result = critical_speeds(shared.params(args), critical_speed_settings(args))
    print(result.table())
    if args.json:
        shared.write_json_text(args.json, result.to_json())
    if args.csv:
        shared.write_csv(args.csv, [vars(row) for row in result.cases], ["yaw_damper", "case", "status",
                                                                         "critical_speed_kmh"])
        print(f"wrote {args.csv}")


def root_locus_settings(args):
    """The settings of ``bogie root-locus``'s options."""
    from bogie.studies.root_loci import RootLocusSettings

    if args.design_gains and shared.gains_of(args) is not None:
        raise ValueError("--design-gains chooses the gains: drop --gains/--paper-gains")
    control = shared.control(args) if not args.design_gains else None
    return RootLocusSettings(tuple(shared.speed_grid(args.speeds_kmh, "--speeds-kmh")),
                             control.gains if control else None, args.design_gains, args.delay_s or 0.0,
                             bool(control) and not control.oscillators, args.max_frequency_hz, args.zoom_frequency_hz)


def cmd_root_locus(args) -> None:
    """`bogie root-locus`: the root locus over speed (CSV, JSON, figure), with delay by the CTA."""
    from bogie.studies.root_loci import root_loci

    result = root_loci(shared.params(args), root_locus_settings(args), args.out)
    print(f"{'speed [km/h]':>12}{'hunting [Hz]':>14}{'damping ratio':>15}")
    for speed, frequency, ratio in zip(result.speeds_kmh, result.hunting_frequency_hz, result.hunting_damping_ratio):
        print(f"{speed:>12.1f}{frequency:>14.3f}{ratio:>15.4f}")
    print(f"wrote {args.out / 'root_locus.csv'}, root_locus.json and root_locus.png")


def report_settings(args):
    """The settings of ``bogie report`` (it has one preset)."""
    from bogie.studies.linear_report import LinearReportSettings

    return LinearReportSettings()


def cmd_report(args) -> None:
    """`bogie report`: the linear analyses of the bogie with figures and a summary."""
    from bogie.studies.linear_report import linear_report

    report = linear_report(shared.params(args), report_settings(args), args.out,
                           progress=lambda line: print(line, flush=True))
    print(report.table())
    print(f"wrote {args.out}/summary.json, summary.md, root_loci.png, zeta_max_vs_speed.png")


def add_parsers(sub) -> None:
    """The linear subcommands on the ``bogie`` parser."""
    p = sub.add_parser("params", help="show the parameters (name, value, unit, meaning); write a TOML file")
    shared.common(p)
    p.add_argument("--write", type=shared.output_file, help="write the parameters to this TOML file")
    p.add_argument("--markdown", action="store_true", help="print the documentation's table of every parameter")
    p.set_defaults(run=cmd_params)

    p = sub.add_parser("stability", help="modes, damping ratios and zeta_max at one speed")
    shared.common(p)
    shared.gains_options(p)
    p.add_argument("--speed-kmh", type=float, default=350.0, help="running speed [km/h] (default 350)")
    p.add_argument("--passive", action="store_true", help="the bogie without the oscillators")
    p.add_argument("--json", type=shared.output_file, help="write the modes to this JSON file")
    p.set_defaults(run=cmd_stability)

    p = sub.add_parser("critical-speed", help="linear critical speeds with and without the fault")
    shared.common(p)
    shared.gains_options(p)
    p.add_argument("--range-kmh", type=float, nargs=2, default=(20.0, 800.0), metavar=("LOW", "HIGH"),
                   help="speed range searched [km/h] (default 20 800)")
    p.add_argument("--delay-ms", dest="delay_s", type=shared.milliseconds, metavar="MS",
                   help="control delay [ms] for the controlled case (CTA, band-limited index)")
    p.add_argument("--json", type=shared.output_file, help="write the results to this JSON file")
    p.add_argument("--csv", type=shared.output_file, help="write the results to this CSV file")
    p.set_defaults(run=cmd_critical_speed, settings=critical_speed_settings)

    p = sub.add_parser("root-locus", help="root locus over speed: CSV data and a figure like the paper's Fig. 9")
    shared.common(p)
    shared.gains_options(p)
    p.add_argument("--speeds-kmh", type=float, nargs=3, default=(20.0, 600.0, 30), metavar=("LOW", "HIGH", "N"),
                   help="N speeds from LOW to HIGH [km/h] (default: the paper's 20 600 30)")
    p.add_argument("--design-gains", action="store_true",
                   help=f"gains by Eq. 13 at {DESIGN_SPEED_KMH:g} km/h without delay for the parameters' oscillator "
                        "(Fig. 9 e, f: --set oscillator_frequency=9 --set oscillator_damping_ratio=0.9)")
    p.add_argument("--passive", action="store_true", help="the bogie without the oscillators")
    p.add_argument("--delay-ms", dest="delay_s", type=shared.milliseconds, metavar="MS",
                   help="control delay [ms] (Fig. 9 c-f): roots of the CTA in the band")
    p.add_argument("--max-frequency-hz", type=float, default=40.0, help="frequency axis limit of the full view")
    p.add_argument("--zoom-frequency-hz", type=float, default=10.0, help="frequency limit of the enlarged view")
    p.add_argument("--out", type=shared.output_folder, default=Path("root-locus"), help="output folder")
    p.set_defaults(run=cmd_root_locus, settings=root_locus_settings)

    p = sub.add_parser("report", help="the linear analyses of the bogie, figures and summary")
    shared.common(p)
    p.add_argument("--out", type=shared.output_folder, default=Path("bogie-report"), help="output folder (default bogie-report)")
    p.set_defaults(run=cmd_report, settings=report_settings)

