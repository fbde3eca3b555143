"""The ``bogie`` command line."""

from __future__ import annotations

import argparse
import functools
import re
import sys
import traceback
import warnings
from pathlib import Path
from typing import Sequence

import numpy as np

from bogie._atomic import save_figure, write_atomically
from bogie._json import dumps
from bogie import cli_options as shared
from bogie.model import PAPER_GAINS
from bogie.nonlinear_cases import DESIGN_SPEED_KMH
from bogie.parameters import markdown_table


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
    from bogie.stability import modal_analysis

    gains = shared.gains(args)
    result = modal_analysis(shared.params(args), args.speed_kmh, gains, shared.configuration(args, gains))
    print(f"speed {args.speed_kmh:g} km/h, {result.configuration}, gains {gains}")
    print(result.table())
    shared.write_json(args.json, result.to_dict())


def cmd_critical_speed(args) -> None:
    """`bogie critical-speed`: linear critical speeds with and without the fault."""
    from bogie.stability import critical_speed

    base = shared.params(args)
    gains = shared.gains(args)
    rows = []
    configurations = [("passive bogie (no oscillators)", "passive", None),
                      ("oscillators, no control", "with_oscillators", None)]
    delay_s = args.delay_ms / 1000.0 if args.delay_ms is not None else None
    if delay_s is not None and gains is None:
        raise ValueError("--delay-ms acts in the feedback: give --gains or --paper-gains")
    if gains is not None:
        label = f"controlled, gains {list(gains)}" + (f", delay {args.delay_ms:g} ms" if delay_s is not None else "")
        configurations.append((label, "with_oscillators", gains))
    states = [True] if args.fault else [False, True]
    for fault in states:
        for label, configuration, k in configurations:
            result = critical_speed(base.with_yaw_damper_fault(fault), k, configuration, tuple(args.range_kmh),
                                    delay_s=delay_s if k is not None else None)
            rows.append({"yaw_damper": "fault" if fault else "design", "case": label,
                         "status": result.status, "critical_speed_kmh": result.speed_kmh, "text": str(result)})
    width = max(len(r["case"]) for r in rows)
    print(f"{'yaw damper':<12}{'case':<{width + 2}}linear critical speed")
    for r in rows:
        print(f"{r['yaw_damper']:<12}{r['case']:<{width + 2}}{r['text']}")
    shared.write_json(args.json, rows)
    if args.csv:
        shared.write_csv(args.csv, rows, ["yaw_damper", "case", "status", "critical_speed_kmh"])
        print(f"wrote {args.csv}")


def cmd_root_locus(args) -> None:
    """`bogie root-locus`: the root locus over speed (CSV, JSON, figure), with delay by the CTA."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from bogie.stability import root_locus

    gains = shared.gains(args)
    if args.design_gains:
        from bogie.design import select_gains

        if gains is not None:
            raise ValueError("--design-gains chooses the gains: drop --gains/--paper-gains")
        gains = tuple(float(g) for g in select_gains(shared.params(args), DESIGN_SPEED_KMH)["gains"])
    label = f"{'fault' if args.fault else 'design'}, {'gains ' + str([round(g) for g in gains]) if gains else 'no control'}"
    speeds = shared.speed_grid(args.speeds_kmh, "--speeds-kmh")
    if args.delay_ms is not None:
        from bogie.delay import delayed_root_locus

        if gains is None:
            raise ValueError("--delay-ms acts in the feedback: give --gains or --paper-gains")
        locus = delayed_root_locus(shared.params(args), speeds, gains, args.delay_ms / 1000.0,
                                   label=f"{label}, delay {args.delay_ms:g} ms")
    else:
        locus = root_locus(shared.params(args), speeds, gains, shared.configuration(args, gains), label=label)
    args.out.mkdir(parents=True, exist_ok=True)
    locus.to_csv(args.out / "root_locus.csv")
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5))
    locus.plot(ax=axes[0], max_frequency_hz=args.max_frequency_hz)
    locus.plot(ax=axes[1], max_frequency_hz=args.zoom_frequency_hz, title="low-frequency modes")
    fig.tight_layout()
    save_figure(fig, args.out / "root_locus.png", dpi=120)
    h = locus.hunting
    summary = {"label": label, "gains": list(gains) if gains else None, "delay_ms": args.delay_ms,
               "speeds_kmh": locus.speeds_kmh.tolist(), "hunting_frequency_hz": (h.imag / (2 * np.pi)).tolist(),
               "hunting_damping_ratio": (h.real / np.abs(h)).tolist()}
    if args.delay_ms is not None:
        summary["zeta_max"] = locus.zeta_max.tolist()
    write_atomically(args.out / "root_locus.json", dumps(summary))
    print(f"{'speed [km/h]':>12}{'hunting [Hz]':>14}{'damping ratio':>15}")
    for speed, lam in zip(locus.speeds_kmh, h):
        print(f"{speed:>12.1f}{lam.imag / (2 * np.pi):>14.3f}{lam.real / abs(lam):>15.4f}")
    print(f"wrote {args.out / 'root_locus.csv'}, root_locus.json and root_locus.png")


def cmd_optimize(args) -> None:
    """`bogie optimize`: NSGA-II Pareto fronts (Fig. 3) and the Eq. 13 gains; resumable."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from bogie.optimize import optimize_gains

    population, generations = (100, 100) if args.quick else (args.population, args.generations)
    base = shared.params(args)
    masses = args.masses or [base.oscillator_mass]
    args.out.mkdir(parents=True, exist_ok=True)
    fig, axes = plt.subplots(1, len(masses), figsize=(6.5 * len(masses), 4.5), squeeze=False)
    for ax, mass in zip(axes[0], masses):
        tag = f"m{mass:g}kg"
        with shared.ProgressBar(f"NSGA-II, m_o = {mass:g} kg") as bar:
            front = optimize_gains(base.replace(oscillator_mass=mass), args.speed_kmh, tuple(args.bounds), population,
                                   generations, args.seed, progress=bar, checkpoint=args.out / f"checkpoint_{tag}.npz",
                                   driver=args.driver, delays_s=shared.delays_s(args))
        stem = front.save(args.out / f"pareto_front_{tag}")
        chosen = front.select(args.zeta_limit)
        front.plot(ax=ax, zeta_limit=args.zeta_limit)
        ax.set_title(f"Pareto front, {args.speed_kmh:g} km/h, m_o = {mass:g} kg")
        print(f"m_o = {mass:g} kg: {args.driver} NSGA-II, population {population}, {generations} generations, "
              f"seed {args.seed}: {len(front.zeta_max)} Pareto designs in {front.settings['seconds']:.1f} s")
        print(f"  minimum zeta_max on the front: {front.zeta_max.min():.4f}")
        print(f"  Eq. 13 design (zeta_set = {chosen.zeta_set:.4f}): gains k1..k4 = "
              + ", ".join(f"{g:.1f}" for g in chosen.gains) + f"; zeta_max {chosen.zeta_max:.4f}; effort {chosen.effort:.4g}")
        print(f"  wrote {stem}.npz, .csv, .json")
    fig.tight_layout()
    save_figure(fig, args.out / "pareto_fronts.png", dpi=120)
    print(f"wrote {args.out / 'pareto_fronts.png'}")


def cmd_design_map(args) -> None:
    """`bogie design-map`: the oscillator design maps of Figs. 2 and 4; resumable."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from bogie import design

    if args.quick:
        frequencies, ratios = np.linspace(0, 10, 6), np.linspace(0, 1, 6)
        masses_fig4, budget = (10.0, 200.0, 850.0), {"population": 40, "generations": 150}
    else:
        frequencies, ratios = design.PAPER_FREQUENCIES_HZ, design.PAPER_DAMPING_RATIOS
        masses_fig4, budget = design.MASS_EFFECT_MASSES_KG, {"population": 60, "generations": 300}
    args.out.mkdir(parents=True, exist_ok=True)
    with shared.executor(args) as executor:
        options = dict(params=shared.params(args), speed_kmh=args.speed_kmh, method=args.method, executor=executor, **budget)
        with shared.ProgressBar("Fig. 2 points") as bar:
            fig2 = design.design_map(args.out / "fig2_store.jsonl", masses_kg=tuple(args.masses),
                                     frequencies_hz=frequencies, damping_ratios=ratios, progress=bar, **options)
        with shared.ProgressBar("Fig. 4 points") as bar:
            fig4 = design.mass_effect(args.out / "fig4_store.jsonl", masses_kg=masses_fig4, progress=bar, **options)
    fig2.save(args.out / "fig2_design_map.json")
    fig4.save(args.out / "fig4_mass_effect.json")
    axes = fig2.plot()
    axes[0].figure.tight_layout()
    save_figure(axes[0].figure, args.out / "fig2_design_map.png", dpi=120)
    plt.close(axes[0].figure)
    ax = fig4.plot()
    ax.figure.tight_layout()
    save_figure(ax.figure, args.out / "fig4_mass_effect.png", dpi=120)
    for mass, zeta in zip(fig2.masses_kg, fig2.zeta_max):
        i, j = np.unravel_index(np.argmin(zeta), zeta.shape)
        print(f"m_o = {mass:g} kg: minimum zeta_max {zeta.min():.4f} at f_o = {fig2.frequencies_hz[i]:g} Hz, "
              f"xi_o = {fig2.damping_ratios[j]:g}")
    print(f"method: {args.method}; wrote {args.out}/fig2_design_map.(png|json), fig4_mass_effect.(png|json)")


def cmd_delay_study(args) -> None:
    """`bogie delay-study`: Figs. 5-8, zeta_max against delay, delay maps, robustness; resumable."""
    import matplotlib

    matplotlib.use("Agg")

    from bogie import delay_study as studies

    options: dict = {}
    if args.speeds_kmh:
        options["speeds_kmh"] = tuple(args.speeds_kmh)
    if args.delays_ms:
        options["delays_s"] = tuple(np.asarray(args.delays_ms) / 1000.0)
    if args.figure in ("5", "6"):
        if args.quick:
            options.setdefault("delays_s", tuple(np.linspace(0.0, 0.1, 11)))
            options.update({"masses_kg": (10.0, 850.0)} if args.figure == "5"
                           else {"frequencies_hz": (3.0, 5.0, 9.0), "damping_ratios": (0.5,)})
        run = functools.partial(studies.delay_study, figure=args.figure, gains=args.gains)
    elif args.figure == "7":
        if args.quick:
            options.update(frequencies_hz=np.linspace(1.0, 10.0, 6), damping_ratios=(0.2, 0.5, 0.8))
        run = studies.delay_map
    else:
        options.pop("speeds_kmh", None)
        if args.quick:
            options["frequencies_hz"] = (3.0, 5.0, 9.0)
            options["values"] = studies.ROBUSTNESS_PARAMETERS[args.vary][::2]
        run = functools.partial(studies.robustness, parameter=args.vary)
    if args.frequencies_hz:
        if args.figure == "5":
            raise ValueError("--frequencies-hz: Fig. 5 varies the mass at one suspension; use --set oscillator_frequency=F")
        options["frequencies_hz"] = tuple(args.frequencies_hz)
    if args.damping_ratios:
        if args.figure in ("5", "8"):
            raise ValueError(f"--damping-ratios: Fig. {args.figure} has no damping-ratio axis; "
                             "use --set oscillator_damping_ratio=X")
        options["damping_ratios"] = tuple(args.damping_ratios)
    tag = f"fig{args.figure}" + (f"_{args.vary}" if args.figure == "8" else "")
    args.out.mkdir(parents=True, exist_ok=True)
    with shared.executor(args) as executor:
        with shared.ProgressBar(f"Fig. {args.figure} rows") as bar:
            study = run(args.out / f"{tag}_store.jsonl", params=shared.params(args), executor=executor, progress=bar,
                        **options)
    study.save(args.out / f"{tag}.json")
    save_figure(study.plot(), args.out / f"{tag}.png", dpi=110)
    zeta = study.zeta_max
    print(f"Fig. {args.figure}: zeta_max from {np.nanmin(zeta):.4f} to {np.nanmax(zeta):.4f} over {zeta.size} points")
    print(f"wrote {args.out}/{tag}.(png|json)")


def cmd_delay_accuracy(args) -> None:
    """`bogie delay-accuracy`: the CTA's root error against Newton-refined roots."""
    import matplotlib

    matplotlib.use("Agg")

    from bogie.delay import cta_accuracy

    result = cta_accuracy(shared.params(args), args.speed_kmh, shared.gains(args) or PAPER_GAINS, args.delay_ms / 1000.0)
    args.out.mkdir(parents=True, exist_ok=True)
    result.to_csv(args.out / "cta_accuracy.csv")
    ax = result.plot()
    ax.figure.tight_layout()
    save_figure(ax.figure, args.out / "cta_accuracy.png", dpi=120)
    print(f"{'N':>4}" + "".join(f"{form + ' error':>16}" for form in result.errors))
    for i, n in enumerate(result.nodes):
        print(f"{n:>4}" + "".join(f"{result.errors[form][i]:>16.2e}" for form in result.errors))
    print(f"reference: {result.reference.size} Newton-refined roots, residuals <= {result.residuals.max():.1e}")
    print(f"wrote {args.out / 'cta_accuracy.csv'} and {args.out / 'cta_accuracy.png'}")


def cmd_report(args) -> None:
    """`bogie report`: the linear analyses of the bogie with figures and a summary."""
    from bogie.report import linear_report, summary_table

    summary = linear_report(shared.params(args), args.out, progress=lambda line: print(line, flush=True))
    print(summary_table(summary))
    print(f"wrote {args.out}/summary.json, summary.md, root_loci.png, zeta_max_vs_speed.png")


def cmd_reproduce(args) -> None:
    """`bogie reproduce`: every study of the paper and the HTML report (see :mod:`bogie.reproduce`)."""
    from bogie.reproduce import reproduce

    level = "smoke" if args.smoke else "quick" if args.quick else "paper"
    summary = reproduce(args.out, shared.params(args), level=level, only=args.only,
                        progress=lambda line: print(line, flush=True), run_command=main)
    rows = summary["headline"]
    width = max((len(r["claim"]) for r in rows), default=10)
    print(f"\n{'claim':<{min(width, 90)}}  {'paper':>22}  {'ours':>12}  verdict")
    for r in rows:
        ours = "-" if r["ours"] is None else f"{r['ours']:.4g}"
        print(f"{r['claim'][:90]:<{min(width, 90)}}  {r['paper_text'][:22]:>22}  {ours:>12}  "
              f"{'agrees' if r['agrees'] else 'differs'}")
    failed = [s["name"] for s in summary["steps"] if "error" in s]
    print(f"{sum(r['agrees'] for r in rows)} of {len(rows)} agree; {summary['seconds'] / 60:.1f} min; "
          f"wrote {args.out}/report.html, summary.json and steps/")
    if failed:
        raise ValueError(f"steps failed: {', '.join(failed)}; rerun the same command to retry them")


# A negative number in any notation (-1, -.5, -1e4, -2.5E+05): a value, not an option. argparse's
# own pattern misses the exponent, so "--gains -1e4 1 1 1" failed with "expected 4 arguments".
_NEGATIVE_NUMBER = re.compile(r"^-(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$")


class _Parser(argparse.ArgumentParser):
    """argparse with one-line errors and negative numbers in scientific notation taken as values."""

    def __init__(self, *args, **kwargs) -> None:
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = _NEGATIVE_NUMBER

    def error(self, message: str):
        sys.stderr.write(f"{self.prog}: error: {message} (see {self.prog} --help)\n")
        sys.exit(2)


def build_parser() -> argparse.ArgumentParser:
    """The ``bogie`` argument parser with every subcommand."""
    parser = _Parser(prog="bogie", description=__doc__.strip() if __doc__ else None)
    sub = parser.add_subparsers(dest="command", required=True)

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
    p.add_argument("--delay-ms", type=float, help="control delay [ms] for the controlled case (CTA, band-limited index)")
    p.add_argument("--json", type=shared.output_file, help="write the results to this JSON file")
    p.add_argument("--csv", type=shared.output_file, help="write the results to this CSV file")
    p.set_defaults(run=cmd_critical_speed)

    p = sub.add_parser("root-locus", help="root locus over speed: CSV data and a figure like the paper's Fig. 9")
    shared.common(p)
    shared.gains_options(p)
    p.add_argument("--speeds-kmh", type=float, nargs=3, default=(20.0, 600.0, 30), metavar=("LOW", "HIGH", "N"),
                   help="N speeds from LOW to HIGH [km/h] (default: the paper's 20 600 30)")
    p.add_argument("--design-gains", action="store_true",
                   help=f"gains by Eq. 13 at {DESIGN_SPEED_KMH:g} km/h without delay for the parameters' oscillator "
                        "(Fig. 9 e, f: --set oscillator_frequency=9 --set oscillator_damping_ratio=0.9)")
    p.add_argument("--passive", action="store_true", help="the bogie without the oscillators")
    p.add_argument("--delay-ms", type=float, help="control delay [ms] (Fig. 9 c-f): roots of the CTA in the band")
    p.add_argument("--max-frequency-hz", type=float, default=40.0, help="frequency axis limit of the full view")
    p.add_argument("--zoom-frequency-hz", type=float, default=10.0, help="frequency limit of the enlarged view")
    p.add_argument("--out", type=shared.output_folder, default=Path("root-locus"), help="output folder")
    p.set_defaults(run=cmd_root_locus)

    p = sub.add_parser("optimize", help="optimal gains by NSGA-II (Eq. 12), the Eq. 13 design, a Fig. 3 front")
    shared.common(p, fault_by_default=True)
    p.add_argument("--speed-kmh", type=float, default=350.0, help="design speed [km/h] (default 350)")
    p.add_argument("--masses", type=float, nargs="+", metavar="KG",
                   help="one front per oscillator mass [kg] (Fig. 3: --masses 10 850); default: the parameters' mass")
    p.add_argument("--population", type=int, default=500, help="NSGA-II population (paper: 500)")
    p.add_argument("--generations", type=int, default=1000, help="NSGA-II generations (paper: 1000)")
    p.add_argument("--quick", action="store_true", help="population 100, 100 generations")
    p.add_argument("--seed", type=int, default=1, help="random seed (reproducible runs)")
    p.add_argument("--bounds", type=float, nargs=2, default=(-1e5, 1e5), metavar=("LOW", "HIGH"),
                   help="search box of every gain (default -1e5 1e5)")
    p.add_argument("--zeta-limit", type=float, default=-0.15, help="the -0.15 of Eq. 13")
    p.add_argument("--delay-ms", type=float, nargs="+", metavar="MS",
                   help="design for a control delay [ms]; several values: the worst case over them")
    p.add_argument("--driver", choices=("pymoo", "pygmo"), default="pymoo",
                   help="NSGA-II implementation: pymoo (default) or pygmo (bogie[pygmo]; less overhead per generation)")
    p.add_argument("--out", type=shared.output_folder, default=Path("optimize"), help="output folder (a checkpoint lives there "
                   "while running: rerun the same command to resume)")
    p.set_defaults(run=cmd_optimize)

    p = sub.add_parser("design-map", help="Figs. 2 and 4: minimum zeta_max over oscillator frequency, damping, mass")
    shared.common(p, fault_by_default=True)
    p.add_argument("--speed-kmh", type=float, default=350.0, help="speed [km/h] (default 350)")
    p.add_argument("--masses", type=float, nargs="+", default=[10.0, 850.0], help="Fig. 2 masses [kg]")
    p.add_argument("--method", choices=("de", "nsga2"), default="de",
                   help="de: differential evolution on zeta_max (fast, validated); nsga2: the front's minimum")
    p.add_argument("--quick", action="store_true", help="6 x 6 grid and 3 masses for Fig. 4")
    shared.sweep_options(p, "design-map")
    p.set_defaults(run=cmd_design_map)

    p = sub.add_parser("delay-study", help="Figs. 5-8: zeta_max against the control delay, delay maps, robustness; gains by Eq. 13")
    shared.common(p, fault_by_default=True)
    p.add_argument("--figure", choices=("5", "6", "7", "8"), default="5",
                   help="5: delays x masses; 6: delays x suspension; 7: f_o x xi_o maps at 0 and 15 ms; "
                        "8: robustness of a 350 km/h design (see --vary)")
    p.add_argument("--vary", choices=("speed_kmh", "equivalent_conicity", "yaw_damping"), default="speed_kmh",
                   help="Fig. 8: the parameter varied around the design")
    p.add_argument("--gains", choices=("per-delay", "undelayed"), default="per-delay",
                   help="Figs. 5, 6: Eq. 13 design for each delay (default) or once without delay")
    p.add_argument("--quick", action="store_true", help="11 delays, fewer oscillator settings")
    p.add_argument("--speeds-kmh", type=float, nargs="+", help="speeds [km/h] (default 200 350 500)")
    p.add_argument("--delays-ms", type=float, nargs="+", help="delays [ms] (default 0 to 100 in steps of 5)")
    p.add_argument("--frequencies-hz", type=float, nargs="+", help="Figs. 6-8: oscillator frequencies f_o [Hz]")
    p.add_argument("--damping-ratios", type=float, nargs="+", help="Figs. 6, 7: oscillator damping ratios xi_o [-]")
    shared.sweep_options(p, "delay-study")
    p.set_defaults(run=cmd_delay_study)

    p = sub.add_parser("delay-accuracy", help="CTA root error against Newton-refined roots, by number of nodes")
    shared.common(p, fault_by_default=True)
    shared.gains_options(p)
    p.add_argument("--speed-kmh", type=float, default=350.0, help="speed [km/h] (default 350)")
    p.add_argument("--delay-ms", type=float, default=15.0, help="delay [ms] (default 15)")
    p.add_argument("--out", type=shared.output_folder, default=Path("delay-accuracy"), help="output folder")
    p.set_defaults(run=cmd_delay_accuracy)

    from bogie.cli_nonlinear import add_parsers as add_nonlinear_parsers

    add_nonlinear_parsers(sub)

    p = sub.add_parser("reproduce", help="every study of the paper (Figs. 2-11 and its numbers) and an HTML "
                                          "report of ours against the paper's; resumes after an interruption")
    shared.common(p, fault_option=False)
    level = p.add_mutually_exclusive_group()
    level.add_argument("--quick", action="store_true", help="reduced grids and budgets: 4 minutes instead of 30 on 2 cores")
    level.add_argument("--smoke", action="store_true",
                       help="the smallest grids that give every number: checks the pipeline (what CI runs)")
    p.add_argument("--only", nargs="+", metavar="STEP", help="run only these steps (names as in the report)")
    p.add_argument("--out", type=shared.output_folder, default=Path("bogie-reproduce"),
                   help="output folder (default bogie-reproduce); rerun the same command to resume")
    p.set_defaults(run=cmd_reproduce)

    p = sub.add_parser("report", help="the linear analyses of the bogie, figures and summary")
    shared.common(p)
    p.add_argument("--out", type=shared.output_folder, default=Path("bogie-report"), help="output folder (default bogie-report)")
    p.set_defaults(run=cmd_report)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``bogie`` with ``argv``; returns 0, 2 for bad input or a missing extra (one line on stderr),
    130 when interrupted, 1 for an internal error (a bug: its traceback, and a line saying so)."""
    parser = build_parser()
    args = parser.parse_args(argv)
    from bogie.sweep import SweepInterrupted

    prefix = f"bogie {args.command}"
    library_format, warnings.formatwarning = warnings.formatwarning, (
        lambda message, category, *_, **__: f"{prefix}: warning: {message}\n")
    try:
        args.run(args)
    except SweepInterrupted as error:  # says itself what was saved and how to resume
        print(f"{prefix}: {error}", file=sys.stderr)
        return 130
    except KeyboardInterrupt:
        print(f"{prefix}: interrupted; rerun the same command to resume", file=sys.stderr)
        return 130
    except ValueError as error:
        print(f"{prefix}: error: {error}", file=sys.stderr)
        return 2
    except OSError as error:  # a file or folder that cannot be read or written
        where = f": {error.filename}" if error.filename else ""
        print(f"{prefix}: error: {error.strerror or error}{where}", file=sys.stderr)
        return 2
    except ImportError as error:  # an optional extra that is not installed
        print(f"{prefix}: error: {error}", file=sys.stderr)
        return 2
    except MemoryError:
        print(f"{prefix}: error: not enough memory for this run; make it smaller (fewer cases, a coarser grid, "
              "a larger decimation)", file=sys.stderr)
        return 2
    except Exception:  # noqa: BLE001 - anything else is a bug: show where, and say so
        traceback.print_exc()
        print(f"{prefix}: internal error (a bug in bogie, not in your input): please report it with the "
              "command and the traceback above", file=sys.stderr)
        return 1
    finally:
        warnings.formatwarning = library_format
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
