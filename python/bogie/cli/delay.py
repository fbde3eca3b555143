"""The delay commands of ``bogie``: ``delay-study`` (Figs. 5-8) and ``delay-accuracy`` (the CTA's error)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from bogie.cli import options as shared


def delay_study_settings(args):
    """The settings of ``bogie delay-study``'s options (their class tells the figure)."""
    from bogie.studies import delay_figures as figures

    level = shared.level(args)
    common = dict(delays_s=tuple(args.delays_s) if args.delays_s else None,
                  frequencies_hz=tuple(args.frequencies_hz) if args.frequencies_hz else None)
    if args.figure == "5" and args.frequencies_hz:
        raise ValueError("--frequencies-hz: Fig. 5 varies the mass at one suspension; use --set oscillator_frequency=F")
    if args.figure in ("5", "8") and args.damping_ratios:
        raise ValueError(f"--damping-ratios: Fig. {args.figure} has no damping-ratio axis; "
                         "use --set oscillator_damping_ratio=X")
    speeds = tuple(args.speeds_kmh) if args.speeds_kmh else None
    ratios = tuple(args.damping_ratios) if args.damping_ratios else None
    if args.bounds is not None and args.figure not in ("5", "6"):
        raise ValueError(f"--bounds: Fig. {args.figure} designs in the default box (Figs. 5 and 6 take it)")
    if args.masses is not None and args.figure != "5":
        raise ValueError(f"--masses: Fig. {args.figure} has no mass axis; use --set oscillator_mass=KG")
    box = tuple(args.bounds) if args.bounds is not None else None
    if args.figure == "5":
        return figures.MassDelaySettings.preset(level).replace(
            speeds_kmh=speeds, delays_s=common["delays_s"], gains=args.gains, method=args.method,
            masses_kg=tuple(args.masses) if args.masses else None, bounds=box)
    if args.figure == "6":
        return figures.SuspensionDelaySettings.preset(level).replace(
            speeds_kmh=speeds, damping_ratios=ratios, gains=args.gains, method=args.method, bounds=box, **common)
    if args.figure == "7":
        return figures.DelayMapSettings.preset(level).replace(
            speeds_kmh=speeds, damping_ratios=ratios, method=args.method, **common)
    return figures.RobustnessSettings.preset(level).replace(parameter=args.vary, method=args.method, **common)


def cmd_delay_study(args) -> None:
    """`bogie delay-study`: Figs. 5-8, zeta_max against delay, delay maps, robustness; resumable."""
    from bogie.studies import delay_figures as figures

    study = {"5": figures.mass_delay, "6": figures.suspension_delay, "7": figures.delay_map,
             "8": figures.robustness}[args.figure]
    settings = delay_study_settings(args)
    with shared.executor(args) as executor:
        result = study(shared.params(args), settings, args.out, executor, shared.ProgressBar)
    zeta = result.zeta_max
    print(f"Fig. {args.figure}: zeta_max from {np.nanmin(zeta):.4f} to {np.nanmax(zeta):.4f} over {zeta.size} points")
    print(f"wrote {args.out}/{Path(result.file_name()).stem}.(png|json)")


def delay_accuracy_settings(args):
    """The settings of ``bogie delay-accuracy``'s options (the paper's gains unless given)."""
    from bogie.linear.control import Control
    from bogie.linear.model import PAPER_GAINS
    from bogie.studies.cta_accuracy import CtaAccuracySettings

    return CtaAccuracySettings(args.speed_kmh, Control.feedback(shared.gains_of(args) or PAPER_GAINS, args.delay_s))


def cmd_delay_accuracy(args) -> None:
    """`bogie delay-accuracy`: the CTA's root error against Newton-refined roots."""
    from bogie.studies.cta_accuracy import cta_accuracy_study

    result = cta_accuracy_study(shared.params(args), delay_accuracy_settings(args), args.out)
    print(f"{'N':>4}" + "".join(f"{form + ' error':>16}" for form in result.errors))
    for i, n in enumerate(result.nodes):
        print(f"{n:>4}" + "".join(f"{result.errors[form][i]:>16.2e}" for form in result.errors))
    print(f"reference: {result.reference.size} Newton-refined roots, residuals <= {result.residuals.max():.1e}")
    print(f"wrote {args.out / 'cta_accuracy.csv'}, cta_accuracy.json and cta_accuracy.png")


def add_parsers(sub) -> None:
    """The delay subcommands on the ``bogie`` parser."""
    p = sub.add_parser("delay-study", help="Figs. 5-8: zeta_max against the control delay, delay maps, robustness; gains by Eq. 13")
    shared.common(p, fault_by_default=True)
    p.add_argument("--figure", choices=("5", "6", "7", "8"), default="5",
                   help="5: delays x masses; 6: delays x suspension; 7: f_o x xi_o maps at 0 and 15 ms; "
                        "8: robustness of a 350 km/h design (see --vary)")
    p.add_argument("--vary", choices=("speed_kmh", "equivalent_conicity", "yaw_damping"), default="speed_kmh",
                   help="Fig. 8: the parameter varied around the design")
    p.add_argument("--gains", choices=("per-delay", "undelayed"), default="per-delay",
                   help="Figs. 5, 6: Eq. 13 design for each delay (default) or once without delay")
    p.add_argument("--method", choices=("gradient", "de"), default="gradient",  # bogie.design.eq13.DESIGN_METHODS
                   help="how each Eq. 13 design is made: gradient (SQP on exact sensitivities, default) or de "
                        "(differential evolution, to check)")
    p.add_argument("--quick", action="store_true", help="11 delays, fewer oscillator settings")
    p.add_argument("--speeds-kmh", type=float, nargs="+", help="speeds [km/h] (default 200 350 500; not Fig. 8)")
    p.add_argument("--delays-ms", dest="delays_s", type=shared.milliseconds, nargs="+", metavar="MS",
                   help="delays [ms] (default 0 to 100 in steps of 5)")
    p.add_argument("--frequencies-hz", type=float, nargs="+", help="Figs. 6-8: oscillator frequencies f_o [Hz]")
    p.add_argument("--damping-ratios", type=float, nargs="+", help="Figs. 6, 7: oscillator damping ratios xi_o [-]")
    p.add_argument("--masses", type=float, nargs="+", metavar="KG", help="Fig. 5: oscillator masses [kg] "
                   "(default 10 100 300 850)")
    p.add_argument("--bounds", type=float, nargs=2, metavar=("LOW", "HIGH"),
                   help="Figs. 5, 6: the box of every gain [N/m, N s/m] (default -1e5 1e5)")
    shared.sweep_options(p, "delay-study")
    p.set_defaults(run=cmd_delay_study, settings=delay_study_settings)

    p = sub.add_parser("delay-accuracy", help="CTA root error against Newton-refined roots, by number of nodes")
    shared.common(p, fault_by_default=True)
    shared.gains_options(p)
    p.add_argument("--speed-kmh", type=float, default=350.0, help="speed [km/h] (default 350)")
    p.add_argument("--delay-ms", dest="delay_s", type=shared.milliseconds, default=0.015, metavar="MS",
                   help="delay [ms] (default 15)")
    p.add_argument("--out", type=shared.output_folder, default=Path("delay-accuracy"), help="output folder")
    p.set_defaults(run=cmd_delay_accuracy, settings=delay_accuracy_settings)
