"""The design commands of ``bogie``: ``optimize`` (Fig. 3, Eq. 13), ``design-map`` (Figs. 2 and 4) and
``gain-choices`` (the paper's numbers under each choice of gains)."""

from __future__ import annotations

from pathlib import Path

from bogie.cli import options as shared

#: bogie.studies.gain_choices.CHOICES (the parser is built without importing the studies)
CHOICE_KEYS = ("paper", "least-effort", "least-zeta", "symmetric", "symmetric-least-zeta")


def optimize_settings(args):
    """The settings of ``bogie optimize``'s options: the preset's (``--quick`` or the paper's),
    with the population and generations given."""
    from bogie.studies.pareto_fronts import ParetoFrontsSettings

    return ParetoFrontsSettings.preset(shared.level(args)).replace(
        speed_kmh=args.speed_kmh, masses_kg=tuple(args.masses) if args.masses else None, seed=args.seed,
        bounds=tuple(args.bounds), zeta_limit=args.zeta_limit, driver=args.driver,
        delays_s=tuple(args.delays_s) if args.delays_s else None, population=args.population,
        generations=args.generations, method=args.method, symmetric=args.symmetric)


def cmd_optimize(args) -> None:
    """`bogie optimize`: Pareto fronts (Fig. 3) by NSGA-II (resumable) or the epsilon-constraint method, and the
    Eq. 13 gains."""
    from bogie.studies.pareto_fronts import pareto_fronts

    settings = optimize_settings(args)
    result = pareto_fronts(shared.params(args), settings, args.out, progress=shared.ProgressBar)
    for mass, front, chosen in zip(result.masses_kg, result.fronts, result.designs()):
        how = (f"{settings.driver} NSGA-II, population {settings.population}, {settings.generations} generations, "
               f"seed {settings.seed}" if front.settings.get("method") != "epsilon"
               else f"epsilon-constraint, {front.settings['levels']} levels")
        print(f"m_o = {mass:g} kg: {how}: {len(front.zeta_max)} Pareto designs in {front.settings['seconds']:.1f} s"
              f" (hypervolume {front.hypervolume():.6f})")
        print(f"  minimum zeta_max on the front: {front.zeta_max.min():.4f}")
        print(f"  Eq. 13 design (zeta_set = {chosen.zeta_set:.4f}): gains k1..k4 = "
              + ", ".join(f"{g:.1f}" for g in chosen.gains) + f"; zeta_max {chosen.zeta_max:.4f}; effort {chosen.effort:.4g}")
        print(f"  wrote {args.out / f'pareto_front_m{mass:g}kg'}.npz, .csv, .json")
    for mass, other in zip(result.masses_kg, result.others):
        print(f"m_o = {mass:g} kg: epsilon-constraint front, {len(other.zeta_max)} designs in "
              f"{other.settings['seconds']:.1f} s (hypervolume {other.hypervolume():.6f}), in {args.out / 'epsilon'}")
    print(f"wrote {args.out / 'pareto_fronts.png'}")


def design_map_settings(args):
    """The settings of ``bogie design-map``'s options."""
    from bogie.studies.design_maps import DesignMapsSettings

    return DesignMapsSettings.preset(shared.level(args)).replace(speed_kmh=args.speed_kmh,
                                                                 masses_kg=tuple(args.masses), method=args.method,
                                                                 symmetric=args.symmetric)


def cmd_design_map(args) -> None:
    """`bogie design-map`: the oscillator design maps of Figs. 2 and 4; resumable."""
    from bogie.studies.design_maps import design_maps

    with shared.executor(args) as executor:
        result = design_maps(shared.params(args), design_map_settings(args), args.out, executor, shared.ProgressBar)
    for mass, zeta, frequency, ratio in result.best():
        print(f"m_o = {mass:g} kg: minimum zeta_max {zeta:.4f} at f_o = {frequency:g} Hz, xi_o = {ratio:g}")
    print(f"method: {args.method}{' (k1 = k3, k2 = k4)' if args.symmetric else ''}; wrote "
          f"{args.out}/fig2_design_map.(png|json), fig4_mass_effect.(png|json)")


def gain_choices_settings(args):
    """The settings of ``bogie gain-choices``'s options: the preset's, with the cases given."""
    from bogie.studies.gain_choices import GainChoicesSettings

    settings = GainChoicesSettings.preset(shared.level(args)).replace(speed_kmh=args.speed_kmh, delay_s=args.delay_s)
    chosen = {"nonlinear_hz": args.nonlinear_hz, "nonlinear_delays_s": args.nonlinear_delays_s,
              "nonlinear_choices": args.nonlinear_choices}
    return settings.replace(**{name: tuple(value) for name, value in chosen.items() if value is not None})


def cmd_gain_choices(args) -> None:
    """`bogie gain-choices`: the paper's gain-dependent numbers under each choice of gains."""
    from bogie.studies.gain_choices import gain_choices

    with shared.executor(args) as executor:
        result = gain_choices(shared.params(args), gain_choices_settings(args), args.out, executor,
                              progress=shared.ProgressBar)
    for label, text in result.rows():
        print(f"{label:<36} {text}")
    for run in result.histories:
        print(f"{run.case:<36} {run.end}" + ("" if run.growth_rate_per_s is None else f", growth {run.growth_rate_per_s:.3g} 1/s"))
    print(f"k1's influence at 5 Hz / 0.5: zeta_max of the paper's pair minus with k1 = k3 = 0: {result.k1_influence:.2g}")
    print(f"wrote {args.out / result.FILE} and {result.FIGURE}")


def add_parsers(sub) -> None:
    """The design subcommands on the ``bogie`` parser."""
    p = sub.add_parser("optimize", help="optimal gains by NSGA-II (Eq. 12), the Eq. 13 design, a Fig. 3 front")
    shared.common(p, fault_by_default=True)
    p.add_argument("--speed-kmh", type=float, default=350.0, help="design speed [km/h] (default 350)")
    p.add_argument("--masses", type=float, nargs="+", metavar="KG",
                   help="one front per oscillator mass [kg] (Fig. 3: --masses 10 850); default: the parameters' mass")
    p.add_argument("--population", type=int, help="NSGA-II population (default: the paper's 500; --quick 100)")
    p.add_argument("--generations", type=int, help="NSGA-II generations (default: the paper's 1000; --quick 100)")
    p.add_argument("--quick", action="store_true", help="population 100, 100 generations (unless given)")
    p.add_argument("--seed", type=int, default=1, help="random seed (reproducible runs)")
    p.add_argument("--bounds", type=float, nargs=2, default=(-1e5, 1e5), metavar=("LOW", "HIGH"),
                   help="search box of every gain (default -1e5 1e5)")
    p.add_argument("--zeta-limit", type=float, default=-0.15, help="the -0.15 of Eq. 13")
    p.add_argument("--delay-ms", dest="delays_s", type=shared.milliseconds, nargs="+", metavar="MS",
                   help="design for a control delay [ms]; several values: the worst case over them")
    p.add_argument("--method", choices=("nsga2", "epsilon", "both"), default="nsga2",  # pareto_fronts.METHODS
                   help="nsga2: the paper's NSGA-II (default); epsilon: the epsilon-constraint front on exact "
                        "sensitivities (the same files, seconds); both: NSGA-II's, the epsilon fronts overlaid")
    p.add_argument("--symmetric", action="store_true",
                   help="both actuators alike (k1 = k3, k2 = k4): two decision variables, as the paper's one pair")
    p.add_argument("--driver", choices=("pymoo", "pygmo"), default="pymoo",
                   help="NSGA-II implementation: pymoo (default) or pygmo (bogie[pygmo]; less overhead per generation)")
    p.add_argument("--out", type=shared.output_folder, default=Path("optimize"), help="output folder (a checkpoint lives there "
                   "while running: rerun the same command to resume)")
    p.set_defaults(run=cmd_optimize, settings=optimize_settings)

    p = sub.add_parser("design-map", help="Figs. 2 and 4: minimum zeta_max over oscillator frequency, damping, mass")
    shared.common(p, fault_by_default=True)
    p.add_argument("--speed-kmh", type=float, default=350.0, help="speed [km/h] (default 350)")
    p.add_argument("--masses", type=float, nargs="+", default=[10.0, 850.0], help="Fig. 2 masses [kg]")
    p.add_argument("--method", choices=("de", "nsga2", "gradient"), default="gradient",  # bogie.design.eq13.METHODS
                   help="gradient: the SQP on the exact sensitivities (default); de: differential evolution on "
                        "zeta_max; nsga2: the front's minimum")
    p.add_argument("--symmetric", action="store_true",
                   help="both actuators alike, k1 = k3 and k2 = k4 (the paper's single reported pair; gradient or de)")
    p.add_argument("--quick", action="store_true", help="6 x 6 grid and 3 masses for Fig. 4")
    shared.sweep_options(p, "design-map")
    p.set_defaults(run=cmd_design_map, settings=design_map_settings)

    p = sub.add_parser("gain-choices", help="the paper's gain-dependent numbers (critical speeds, Fig. 9 d-f, "
                                             "Fig. 10 c, Fig. 11 e-f) under each choice of gains; resumable")
    shared.common(p, fault_by_default=True)
    p.add_argument("--quick", action="store_true", help="Fig. 11 e-f at 9 Hz only")
    p.add_argument("--speed-kmh", type=float, default=350.0, help="design speed [km/h] (default 350)")
    p.add_argument("--delay-ms", dest="delay_s", type=shared.milliseconds, default=0.015, metavar="MS",
                   help="delay of the delayed numbers [ms] (default 15)")
    p.add_argument("--nonlinear-hz", type=float, nargs="+", metavar="HZ",
                   help="the harder oscillators of Fig. 11 e-f, at xi_o 0.5 (default 7 9)")
    p.add_argument("--nonlinear-delays-ms", dest="nonlinear_delays_s", type=shared.milliseconds, nargs="+",
                   metavar="MS", help="their delays [ms] (default 0 15)")
    p.add_argument("--nonlinear-choices", nargs="+", choices=CHOICE_KEYS, metavar="CHOICE",
                   help="the choices whose nonlinear numbers are computed (default every one but least-effort, "
                        "which bogie continuation and bogie simulate give); of: " + ", ".join(CHOICE_KEYS))
    shared.sweep_options(p, "gain-choices")
    p.set_defaults(run=cmd_gain_choices, settings=gain_choices_settings)
