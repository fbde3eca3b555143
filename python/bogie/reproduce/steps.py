"""The steps of ``bogie reproduce``: each study of the paper at a settings level, with the
equivalent ``bogie`` command that the report shows (the test suite checks that the command's
options give the same settings).

A step runs one study function of :mod:`bogie.studies` on the parameters of the reproduction
(with the yaw-damper fault where the paper's study has it, and the step's own parameter changes)
and writes its files into the step's folder.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any, Callable

from bogie._internal.result import Result
from bogie.delay.accuracy import CtaAccuracy
from bogie.linear.control import Control
from bogie.linear.model import PAPER_GAINS
from bogie.linear.parameters import BogieParameters
from bogie.studies import delay_figures as delay
from bogie.studies import nonlinear_figures as nonlinear
from bogie.studies.bifurcation_results import BifurcationStudy, ContinuationStudy
from bogie.studies.critical_speeds import CriticalSpeeds, CriticalSpeedSettings, critical_speeds
from bogie.studies.cta_accuracy import CtaAccuracySettings, cta_accuracy_study
from bogie.studies.design_maps import DesignMaps, DesignMapsSettings, design_maps
from bogie.studies.gain_choices import GainChoices, GainChoicesSettings, gain_choices
from bogie.studies.linear_report import LinearReport, LinearReportSettings, linear_report
from bogie.studies.pareto_fronts import ParetoFronts, ParetoFrontsSettings, pareto_fronts
from bogie.studies.root_loci import RootLocusSettings, RootLocusStudy, root_loci
from bogie.studies.delay_sweeps import DelayMap, DelayStudy, Robustness
from bogie.studies.settings import LEVELS, ProgressFactory, check_level
from bogie.studies.time_histories import TimeHistories

PARAMETERS_FILE = "parameters.toml"
#: The wider gain box of the least-zeta_max reading's check [N/m, N s/m]: the default's three times.
WIDE_BOX = 3e5
#: A study of a step: (parameters, settings, output folder, executor, progress) -> result.
Study = Callable[[BogieParameters, Any, Path, Any, "ProgressFactory | None"], Result]


def _plain(study) -> Study:
    """A study that takes neither executor nor progress."""
    return lambda params, settings, out, executor, progress: study(params, settings, out)


def _with_progress(study) -> Study:
    """A study that takes a progress factory but no executor."""
    return lambda params, settings, out, executor, progress: study(params, settings, out, progress=progress)


def _swept(study) -> Study:
    """A study on the sweep engine: executor and progress."""
    return lambda params, settings, out, executor, progress: study(params, settings, out, executor, progress)


@dataclasses.dataclass(frozen=True)
class Step:
    """One study at one settings level: what it runs, the command that runs it alone, its figures
    and how its settings differ from the paper's."""

    name: str
    title: str
    study: Study
    settings: Any  #: the study's settings object
    result: type  #: the result class (its ``load`` reads the step's folder)
    command: tuple[str, ...]  #: the arguments after ``bogie``, without --params and the output
    figures: tuple[str, ...]  #: PNG files the study writes into the step's folder
    differs: str = ""  #: what these settings change against the paper's
    fault: bool = False  #: the study runs on the faulty bogie (as the paper's design studies)
    changes: tuple[tuple[str, float], ...] = ()  #: parameters the step sets (``--set NAME=VALUE``)
    output: str = "--out"  #: how the command takes its output: "--out" (a folder) or "--json"
    result_file: str | None = None  #: the result's JSON file when its name depends on the data

    def parameters(self, params: BogieParameters) -> BogieParameters:
        """The step's parameters: the reproduction's, with its changes and fault state."""
        changed = params.replace(**dict(self.changes))
        return changed.with_yaw_damper_fault(True) if self.fault else changed

    def run(self, params: BogieParameters, folder: Path, executor=None, progress: ProgressFactory | None = None) -> Result:
        """Run the study into ``folder``; returns its result."""
        return self.study(self.parameters(params), self.settings, folder, executor, progress)

    def load(self, folder: Path) -> Result:
        """The result the study saved in ``folder``."""
        return self.result.load(folder, self.result_file)

    def shown(self) -> str:
        """The equivalent command as a user would type it in the output folder."""
        where = f"{self.output} steps/{self.name}" + ("/result.json" if self.output == "--json" else "")
        return " ".join(["bogie", *self.command, "--params", PARAMETERS_FILE, where])


def _ms(values_s) -> list[str]:
    """Delays [s] as the command's ``--delays-ms`` values."""
    return [f"{v * 1e3:g}" for v in values_s]


def steps(level: str = "paper") -> tuple[Step, ...]:
    """The studies of Figs. 2-11, in the paper's order, at a settings level (:data:`LEVELS`):
    ``paper``, ``quick`` (reduced grids and budgets, minutes) or ``smoke`` (the smallest grids
    that still give every headline number; what the tests run, numbers too coarse to judge)."""
    reduced, smoke = check_level(level) != "paper", level == "smoke"

    def pick(paper, quick, tiny=None):
        return (tiny if tiny is not None else quick) if smoke else quick if reduced else paper

    q = ["--quick"] if reduced else []
    preset = "quick" if reduced else "paper"  # the studies' smoke presets are their quick ones
    delays_s = pick(None, (0.0, 0.005, 0.010, 0.015, 0.020, 0.030, 0.040, 0.060, 0.100), (0.0, 0.015, 0.040))
    delays = ["--delays-ms", *_ms(delays_s)] if delays_s else []
    nine_hz = (("oscillator_frequency", 9.0), ("oscillator_damping_ratio", 0.9))
    fifteen_ms = Control.feedback(PAPER_GAINS, 0.015)
    fig5 = delay.MassDelaySettings.preset(preset).replace(delays_s=delays_s)
    fig6 = delay.SuspensionDelaySettings.preset(preset).replace(delays_s=delays_s)
    fig7 = delay.DelayMapSettings.preset(preset)
    if smoke:
        fig6 = fig6.replace(speeds_kmh=(200.0,), frequencies_hz=(5.0,))
        fig7 = fig7.replace(frequencies_hz=(2.0, 5.0, 8.0), damping_ratios=(0.5,))
    one_suspension = ["--frequencies-hz", "5"] if smoke else []
    gain_choice_settings = GainChoicesSettings.preset(preset)
    gain_choice_options = ["--nonlinear-delays-ms", "15", "--nonlinear-choices", "symmetric"] if smoke else []
    if smoke:
        gain_choice_settings = gain_choice_settings.replace(nonlinear_delays_s=(0.015,), nonlinear_choices=("symmetric",))
    return (
        Step("linear", "Linear critical speeds, modes at 350 km/h, root loci without delay (Fig. 9 a, b)",
             _plain(linear_report), LinearReportSettings(), LinearReport, ("report",),
             ("root_loci.png", "zeta_max_vs_speed.png")),
        Step("fig2-fig4", "Figs. 2 and 4: minimum zeta_max over the oscillator's frequency, damping and mass",
             _swept(design_maps), DesignMapsSettings.preset(preset), DesignMaps, ("design-map", *q),
             ("fig2_design_map.png", "fig4_mass_effect.png"),
             pick("zeta_max minimised by differential evolution, not read off an NSGA-II front",
                  "6 x 6 map (paper 11 x 11), 3 masses for Fig. 4, smaller DE budget"), fault=True),
        Step("fig3", "Fig. 3: Pareto fronts of zeta_max and effort at 350 km/h, 10 and 850 kg; the Eq. 13 gains",
             _with_progress(pareto_fronts), ParetoFrontsSettings.preset(preset).replace(masses_kg=(10.0, 850.0)),
             ParetoFronts, ("optimize", "--masses", "10", "850", *q), ("pareto_fronts.png",),
             pick("", "NSGA-II population 100 for 100 generations (paper 500 for 1000)"), fault=True),
        Step("fig5", "Fig. 5: zeta_max against the delay, 10 and 850 kg (gains by Eq. 13 at each delay)",
             _swept(delay.mass_delay), fig5, DelayStudy, ("delay-study", "--figure", "5", *q, *delays),
             ("fig5.png",), pick("", "9 delays from 0 to 100 ms (paper 21)", "3 delays (paper 21)"), fault=True,
             result_file="fig5.json"),
        Step("fig5-wide-box", "Figs. 5 and 6 in a wider gain box: the least zeta_max at each delay with every gain "
             f"within +-{WIDE_BOX:g}", _swept(delay.mass_delay), fig5.replace(masses_kg=(10.0, 850.0),
                                                                           bounds=(-WIDE_BOX, WIDE_BOX)),
             DelayStudy, ("delay-study", "--figure", "5", *q, *delays, "--masses", "10", "850", "--bounds",
                          f"{-WIDE_BOX:g}", f"{WIDE_BOX:g}"), ("fig5.png",),
             pick("10 and 850 kg, gains within +-3e5 (the paper gives no box)", "10 and 850 kg, gains within +-3e5, "
                  "9 delays", "10 and 850 kg, gains within +-3e5, 3 delays"), fault=True, result_file="fig5.json"),
        Step("fig6", "Fig. 6: zeta_max against the delay for several oscillator suspensions",
             _swept(delay.suspension_delay), fig6, DelayStudy,
             ("delay-study", "--figure", "6", *q, *delays, *(["--speeds-kmh", "200"] + one_suspension if smoke else [])),
             ("fig6.png",), pick("", "9 delays, f_o 3, 5, 9 Hz at xi_o 0.5 (paper: 4 x 3 suspensions, 21 delays)",
                                 "200 km/h, 5 Hz / 0.5, 3 delays"), fault=True, result_file="fig6.json"),
        Step("fig7", "Fig. 7: zeta_max maps over f_o and xi_o at 0 and 15 ms, gains by Eq. 13 at every point",
             _swept(delay.delay_map), fig7, DelayMap,
             ("delay-study", "--figure", "7", *q,
              *(["--frequencies-hz", "2", "5", "8", "--damping-ratios", "0.5"] if smoke else [])), ("fig7.png",),
             pick("", "6 x 3 map (paper 20 x 20)", "f_o 2, 5, 8 Hz at xi_o 0.5"), fault=True),
        *(Step(f"fig8-{short}", f"Fig. 8: robustness of 350 km/h designs against {label}", _swept(delay.robustness),
               delay.RobustnessSettings.preset(preset).replace(
                   parameter=vary, frequencies_hz=(5.0,) if smoke else None),
               Robustness, ("delay-study", "--figure", "8", "--vary", vary, *q, *one_suspension),
               (f"fig8_{vary}.png",), pick("", "f_o 3, 5, 9 Hz, every second value", "5 Hz only, every second value"),
               fault=True, result_file=f"fig8_{vary}.json")
          for short, vary, label in (("speed", "speed_kmh", "the speed"),
                                     ("conicity", "equivalent_conicity", "the equivalent conicity"),
                                     ("yaw-damping", "yaw_damping", "the yaw damping"))),
        Step("fig9-delay", "Fig. 9 c, d: root locus with 15 ms delay, the paper's gains (faulty bogie)",
             _plain(root_loci), RootLocusSettings(gains=PAPER_GAINS, delay_s=0.015), RootLocusStudy,
             ("root-locus", "--fault", "--paper-gains", "--delay-ms", "15"), ("root_locus.png",), fault=True),
        Step("fig9-9hz", "Fig. 9 e, f: root locus with 15 ms delay, 9 Hz / 0.9 with its Eq. 13 gains",
             _plain(root_loci), RootLocusSettings(design_gains=True, delay_s=0.015), RootLocusStudy,
             ("root-locus", "--fault", "--design-gains", "--set", "oscillator_frequency=9", "--set",
              "oscillator_damping_ratio=0.9", "--delay-ms", "15"), ("root_locus.png",),
             "gains by Eq. 13 at 350 km/h (the paper does not give them)", fault=True, changes=nine_hz),
        Step("critical-15ms", "Linear critical speeds with 15 ms delay, the paper's gains",
             _plain(critical_speeds), CriticalSpeedSettings(control=fifteen_ms, fault_only=True), CriticalSpeeds,
             ("critical-speed", "--fault", "--paper-gains", "--delay-ms", "15"), (), fault=True, output="--json"),
        Step("gain-choices", "Which gains: the paper's gain-dependent numbers under each choice of gains (Fig. 9 d-f, "
             "Fig. 10 c, Fig. 11 e-f, section 4.1)", _swept(gain_choices), gain_choice_settings, GainChoices,
             ("gain-choices", *q, *gain_choice_options), ("gain_choices.png",),
             pick("the paper gives gains for 5 Hz / 0.5 only; ours are designed at 350 km/h",
                  "Fig. 11 e-f at 9 Hz only", "Fig. 11 e-f at 9 Hz / 15 ms, the symmetric design only"), fault=True),
        Step("cta-accuracy", "The CTA's root error against Newton-refined roots, by number of nodes",
             _plain(cta_accuracy_study), CtaAccuracySettings(), CtaAccuracy, ("delay-accuracy",),
             ("cta_accuracy.png",), fault=True),
        Step("fig10", "Fig. 10: nonlinear time histories at 350 km/h", _plain(nonlinear.fig10_time_histories),
             nonlinear.TimeHistorySettings(), TimeHistories, ("simulate",), ("fig10.png",)),
        Step("fig11", "Fig. 11: bifurcation diagrams with the continued branches, nonlinear critical speeds",
             _swept(nonlinear.fig11_continuation), nonlinear.ContinuationSettings.preset(preset),
             ContinuationStudy, ("continuation", *q), ("continuation.png",),
             pick("the paper's speed grid and initial states are not stated: 31 speeds x 4 amplitudes x 15 s",
                  "brute force on 11 speeds x 3 amplitudes x 8 s (default 31 x 4 x 15 s)")),
        Step("fig11-offsets", "Fig. 11 by the paper's method: brute force from lateral offsets only",
             _swept(nonlinear.fig11_bifurcation), nonlinear.BifurcationSettings.preset(preset).replace(initial="offset"),
             BifurcationStudy, ("bifurcation", "--initial", "offset", *q), ("fig11.png",),
             pick("", "11 speeds x 3 offsets x 8 s")),
    )


__all__ = ["LEVELS", "PARAMETERS_FILE", "Step", "steps"]
