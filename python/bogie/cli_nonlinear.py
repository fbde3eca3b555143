"""The nonlinear commands of ``bogie``: ``simulate`` (Fig. 10), ``bifurcation`` (Fig. 11), ``ramp-test``."""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from bogie import cli_options as shared
from bogie._atomic import save_figure, write_atomically
from bogie._json import dumps
from bogie.nonlinear import ContactGeometry, Disturbance, SimulationSettings
from bogie.nonlinear_cases import NonlinearCase, figure_10_cases, figure_11_cases, select_cases, with_gains


def _integration_options(parser: argparse.ArgumentParser, duration_s: float) -> None:
    group = parser.add_argument_group("integration")
    group.add_argument("--step-ms", type=float, default=0.5, help="RK4 step [ms] (default 0.5)")
    group.add_argument("--duration-s", type=float, default=duration_s, help=f"run length [s] (default {duration_s:g})")
    _geometry_option(group)


def _geometry_option(parser) -> None:
    parser.add_argument("--geometry", type=Path,
                        help="CSV of y [m], rolling-radius difference r_left - r_right [m] (default: the conicity "
                             "polynomial of the parameters)")


def _geometry(args) -> ContactGeometry | None:
    return ContactGeometry.from_csv(args.geometry) if args.geometry else None


def _custom_case(args) -> NonlinearCase | None:
    """A case from --gains/--paper-gains/--passive and --delay-ms, when any is given."""
    gains = shared.gains(args)
    if gains is None and not args.passive:
        return None
    params = shared.params(args)
    oscillator = None if gains is None else (params.oscillator_frequency, params.oscillator_damping_ratio)
    return NonlinearCase("custom", "(custom) " + ("passive" if gains is None else f"gains {gains}"),
                         params.yaw_damper_fault, oscillator, (args.delay_ms or 0.0) / 1000.0, gains)


def cmd_simulate(args) -> None:
    """`bogie simulate`: the nonlinear time histories of Fig. 10 (CSV per case, figure, summary)."""
    import matplotlib

    matplotlib.use("Agg")
    from bogie.time_histories import time_histories

    base = shared.params(args)
    custom = _custom_case(args)
    cases = [custom] if custom else select_cases(figure_10_cases(), args.cases)
    cases = with_gains(cases, base)
    settings = SimulationSettings(step_s=args.step_ms / 1000.0, duration_s=args.duration_s, decimation=4,
                                  window_s=min(1.0, args.duration_s / 2))
    disturbance = (Disturbance.impulse(args.impulse_mm / 1000.0, args.impulse_ms / 1000.0, args.impulse_at_s)
                   if args.impulse_mm else None)
    result = time_histories(cases, base, args.speed_kmh, args.initial_mm / 1000.0, settings, disturbance,
                            _geometry(args))
    result.save(args.out)
    save_figure(result.plot(), args.out / "fig10.png", dpi=110)
    for row in result.summary():
        if row["limit"] is not None:  # stopped at a limit: no amplitude or growth to report
            print(f"{row['case']:<16} {row['end']}")
            continue
        rate = row["growth_rate_per_s"]
        growth = "died out" if rate is None else f"{rate:+8.3f} 1/s"
        print(f"{row['case']:<16} {row['status']:<16} final amplitude {row['final_amplitude_m'] * 1e3:8.3f} mm, "
              f"envelope growth {growth}")
    print(f"wrote {args.out}/fig10.(png|json) and one CSV per case")


def _figure_11(args, names):
    """The parameters and the Fig. 11 cases named (all when none), with their gains."""
    base = shared.params(args)
    return base, with_gains(select_cases(figure_11_cases(args.harder_hz), names), base)


def _diagrams(args, cases, base, executor):
    """The brute-force diagrams of the bifurcation options (``--quick``, ``--speeds-kmh``, ...)."""
    from bogie.bifurcation import DEFAULT_AMPLITUDES_M, DEFAULT_SETTINGS, DEFAULT_SPEEDS_KMH, bifurcation_diagrams

    if args.speeds_kmh:
        speeds = shared.speed_grid(args.speeds_kmh, "--speeds-kmh")
    else:
        speeds = np.linspace(200.0, 700.0, 11) if args.quick else DEFAULT_SPEEDS_KMH
    amplitudes = (np.asarray(args.amplitudes_mm) / 1000.0 if args.amplitudes_mm
                  else (0.001, 0.006, 0.012) if args.quick else DEFAULT_AMPLITUDES_M)
    duration = args.duration_s or (8.0 if args.quick else DEFAULT_SETTINGS.duration_s)
    settings = SimulationSettings(step_s=args.step_ms / 1000.0, duration_s=duration, decimation=0,
                                  window_s=min(2.0, duration / 4))
    args.out.mkdir(parents=True, exist_ok=True)
    with shared.ProgressBar("bifurcation points") as bar:
        return bifurcation_diagrams(cases, args.out / "fig11_store.jsonl", base, speeds, amplitudes, settings,
                                    refine_tolerance_kmh=2.0 if args.quick else 1.0, geometry=_geometry(args),
                                    initial=args.initial, executor=executor, progress=bar)


def _table(rows, columns) -> None:
    """Print rows as a table; columns: (header, key, width), the first left-aligned."""
    def cell(value, width, first):
        text = "-" if value is None else f"{value:.2f}" if isinstance(value, float) else str(value)
        return f"{text:<{width}}" if first else f"{text:>{width}}"

    print("".join(cell(header, width, i == 0) for i, (header, _, width) in enumerate(columns)))
    for row in rows:
        print("".join(cell(row.get(key), width, i == 0) for i, (_, key, width) in enumerate(columns)))


def _panels(diagrams, branches=None):
    """One panel per case: the brute-force diagram, with the continued branch over it if given."""
    import matplotlib.pyplot as plt

    columns = min(2, len(diagrams))
    rows = -(-len(diagrams) // columns)
    fig, axes = plt.subplots(rows, columns, figsize=(6 * columns, 4 * rows), squeeze=False)
    for diagram, ax in zip(diagrams, axes.ravel()):
        diagram.plot(ax)
        branch = (branches or {}).get(diagram.case)
        if branch is not None and not isinstance(branch, str):
            branch.plot(ax)
            ax.legend(fontsize=6, loc="upper left")
    for ax in axes.ravel()[len(diagrams):]:
        ax.set_visible(False)
    fig.tight_layout()
    return fig


def cmd_bifurcation(args) -> None:
    """`bogie bifurcation`: the brute-force bifurcation diagrams of Fig. 11; resumable."""
    import matplotlib

    matplotlib.use("Agg")

    base, cases = _figure_11(args, args.cases)
    with shared.executor(args) as executor:
        diagrams = _diagrams(args, cases, base, executor)
    save_figure(_panels(diagrams), args.out / "fig11.png", dpi=100)
    for diagram in diagrams:
        diagram.save(args.out / f"fig11_{diagram.case}.json")
    summary = [d.summary() for d in diagrams]
    write_atomically(args.out / "fig11_summary.json", dumps(summary))
    shared.write_csv(args.out / "critical_speeds.csv", summary, list(summary[0]))
    print("critical speeds [km/h]: linear (eigen-analysis), nonlinear (fold of the followed branch, or the Hopf "
          "point), lowest grid speed where a brute-force run hunts, the paper's nonlinear")
    _table(summary, [("case", "case", 16), ("linear", "linear_critical_kmh", 10),
                     ("nonlinear", "nonlinear_critical_kmh", 11), ("kind", "nonlinear_critical_kind", 6),
                     ("brute", "lowest_hunting_grid_kmh", 8), ("paper", "paper_nonlinear_critical_kmh", 8)])
    print(f"wrote {args.out}/fig11.png, fig11_summary.json, critical_speeds.csv and one JSON per case")


def cmd_continuation(args) -> None:
    """`bogie continuation`: limit-cycle branches by shooting and continuation over the Fig. 11 diagrams."""
    import matplotlib

    matplotlib.use("Agg")
    from bogie.continuation_study import continuation_study

    base, cases = _figure_11(args, args.cases)
    with shared.executor(args) as executor:
        diagrams = _diagrams(args, cases, base, executor)
        with shared.ProgressBar("branches") as bar:
            branches = continuation_study(cases, args.out / "continuation_store.jsonl", base, executor=executor,
                                          progress=bar)
    save_figure(_panels(diagrams, branches), args.out / "continuation.png", dpi=100)
    rows = []
    for diagram in diagrams:
        branch = branches[diagram.case]
        row = {"case": diagram.case, "linear_critical_kmh": diagram.linear_critical_kmh,
               "brute_force_fold_kmh": diagram.nonlinear_critical_kmh if diagram.nonlinear_critical_kind == "fold"
               else None, "paper_nonlinear_critical_kmh": diagram.paper_nonlinear_critical_kmh}
        if isinstance(branch, str):
            row.update(note=branch, folds_kmh=[], hopf_kmh=None, nonlinear_critical_kmh=None)
        else:
            branch.save(args.out / f"branch_{diagram.case}.json")
            row.update(branch.summary())
        rows.append(row)
    write_atomically(args.out / "continuation_summary.json", dumps(rows))
    print("speeds [km/h]: linear critical (eigen-analysis), Hopf point and folds of the continued branch, "
          "the fold of the brute-force branch, the paper's nonlinear critical speed")
    for row in rows:
        row["folds"] = "  " + (", ".join(f"{f:.2f}" for f in row["folds_kmh"]) or row.get("note", row.get("status", "")))
    _table(rows, [("case", "case", 16), ("linear", "linear_critical_kmh", 9), ("Hopf", "hopf_kmh", 9),
                  ("nonlinear", "nonlinear_critical_kmh", 11), ("brute", "brute_force_fold_kmh", 9),
                  ("paper", "paper_nonlinear_critical_kmh", 7), ("  folds", "folds", 0)])
    print(f"wrote {args.out}/continuation.png, continuation_summary.json and one branch JSON per case")


def cmd_ramp_test(args) -> None:
    """`bogie ramp-test`: the speed falls slowly from a hunting state; where hunting stops."""
    import matplotlib

    matplotlib.use("Agg")
    from bogie.bifurcation import ramp_test

    base, (case,) = _figure_11(args, [args.case])
    result = ramp_test(case, base, args.from_kmh, args.to_kmh, -abs(args.rate_kmh_per_s), args.initial_mm / 1000.0,
                       threshold_m=args.threshold_mm / 1000.0, step_s=args.step_ms / 1000.0, geometry=_geometry(args))
    args.out.mkdir(parents=True, exist_ok=True)
    ax = result.plot()
    ax.figure.tight_layout()
    save_figure(ax.figure, args.out / f"ramp_{case.name}.png", dpi=110)
    start = result.start_speed_kmh
    data = {"case": case.name, "start_speed_kmh": start, "end_speed_kmh": args.to_kmh,
            "rate_kmh_per_s": result.rate_kmh_per_s, "threshold_m": result.threshold_m,
            "status": result.status, "stop_speed_kmh": result.stop_speed_kmh}
    write_atomically(args.out / f"ramp_{case.name}.json", dumps(data))
    if result.stop_speed_kmh is not None:
        print(f"{case.name}: hunting stops at {result.stop_speed_kmh:.1f} km/h "
              f"(from {start:.0f} km/h at {result.rate_kmh_per_s:g} km/h per s)")
    else:
        print(f"{case.name}: {result.status.replace('_', ' ')}")
    print(f"wrote {args.out}/ramp_{case.name}.(png|json)")


def _harder_option(parser) -> None:
    parser.add_argument("--harder-hz", type=float, nargs="+", default=[7.0, 9.0],
                        help="harder oscillator frequencies for Fig. 11 (e, f) (default 7 9: caption and text)")


def _diagram_options(parser, cases_help: str) -> None:
    """The options of the commands that draw the brute-force Fig. 11 diagrams."""
    shared.common(parser)
    parser.add_argument("--cases", nargs="+", metavar="NAME", help=cases_help)
    _harder_option(parser)
    parser.add_argument("--speeds-kmh", type=float, nargs=3, metavar=("LOW", "HIGH", "COUNT"),
                        help="brute-force speed grid [km/h] (default 150 750 31)")
    parser.add_argument("--amplitudes-mm", type=float, nargs="+",
                        help="brute-force initial y_w1 amplitudes [mm] (default 1 4 8 12)")
    parser.add_argument("--initial", choices=("mode", "offset"), default="mode",
                        help="brute-force initial states: along the hunting mode (default) or a front-wheelset offset")
    parser.add_argument("--quick", action="store_true", help="11 speeds, 3 amplitudes, 8 s runs")
    parser.add_argument("--step-ms", type=float, default=0.5, help="RK4 step [ms] (default 0.5)")
    parser.add_argument("--duration-s", type=float, help="run length [s] (default 15; quick 8)")
    _geometry_option(parser)


def add_parsers(sub) -> None:
    """The nonlinear subcommands on the ``bogie`` parser."""
    names10 = ", ".join(c.name for c in figure_10_cases())
    p = sub.add_parser("simulate", help="Fig. 10: time histories of the nonlinear bogie (or one custom case)")
    shared.common(p)
    shared.gains_options(p)
    p.add_argument("--passive", action="store_true", help="custom case: the bogie without oscillators")
    p.add_argument("--delay-ms", type=float, help="custom case: control delay [ms]")
    p.add_argument("--cases", nargs="+", metavar="NAME", help=f"Fig. 10 cases to run (default all: {names10})")
    p.add_argument("--speed-kmh", type=float, default=350.0, help="speed [km/h] (default 350)")
    p.add_argument("--initial-mm", type=float, default=3.0, help="initial y_w1 [mm] (default 3)")
    p.add_argument("--impulse-mm", type=float, help="track disturbance d(t): a pulse of this height [mm] ...")
    p.add_argument("--impulse-ms", type=float, default=20.0, help="... lasting this long [ms] (default 20) ...")
    p.add_argument("--impulse-at-s", type=float, default=0.0, help="... starting at this time [s] (default 0)")
    _integration_options(p, 10.0)
    p.add_argument("--out", type=shared.output_folder, default=Path("simulate"), help="output folder")
    p.set_defaults(run=cmd_simulate)

    p = sub.add_parser("bifurcation", help="Fig. 11: hunting bifurcation diagrams, linear and nonlinear critical speeds")
    _diagram_options(p, "Fig. 11 cases (default all)")
    shared.sweep_options(p, "bifurcation")
    p.set_defaults(run=cmd_bifurcation)

    p = sub.add_parser("continuation", help="hunting branches by shooting and continuation: folds, Hopf points, "
                                             "stability, over the brute-force diagrams")
    _diagram_options(p, "Fig. 11 cases (default all)")
    shared.sweep_options(p, "continuation")
    p.set_defaults(run=cmd_continuation)

    p = sub.add_parser("ramp-test", help="speed falls slowly from a hunting state: where does hunting stop?")
    shared.common(p)
    p.add_argument("--case", default="passive-fault", help="a Fig. 11 case (default passive-fault)")
    _harder_option(p)
    p.add_argument("--from-kmh", type=float, help="start speed [km/h] (default 1.1 x the linear critical speed)")
    p.add_argument("--to-kmh", type=float, default=150.0, help="end speed [km/h] (default 150)")
    p.add_argument("--rate-kmh-per-s", type=float, default=2.0, help="deceleration [km/h per s] (default 2)")
    p.add_argument("--initial-mm", type=float, default=12.0, help="initial y_w1 to start hunting [mm] (default 12)")
    p.add_argument("--threshold-mm", type=float, default=1.0, help="hunting has stopped below this |y_w1| [mm]")
    p.add_argument("--step-ms", type=float, default=0.5, help="RK4 step [ms] (default 0.5)")
    _geometry_option(p)
    p.add_argument("--out", type=shared.output_folder, default=Path("ramp-test"), help="output folder")
    p.set_defaults(run=cmd_ramp_test)
