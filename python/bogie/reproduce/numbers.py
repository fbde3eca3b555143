"""The headline numbers of ``bogie reproduce``: what the paper states, against ours.

One function per step reads the result its study saved (loaded by the step) and returns rows. A row names the claim
and where the paper makes it, the paper's value (a number, or a statement with the test that
decides it), ours, the difference, whether they agree (within a tolerance written in the row),
and, where they differ, the reason. The reasons are the findings recorded in the method notes
(``docs/``), phrased for the default bogie; with another parameter file they say what to check.
"""

from __future__ import annotations

from typing import Any, Callable

import numpy as np

from bogie._internal.result import Result
from bogie.reproduce.summary import HeadlineRow

#: Why a number may differ, by cause.
REPRESENTATIVE = ("the default bogie is representative: the paper's parameter table is incomplete "
                  "(docs/parameters.md)")
CONTACT = ("the paper's conicity polynomial and flange data (its reference [21]) are not available; the "
           "default contact is representative (docs/nonlinear.md)")
UNKNOWN_GAINS = "the paper does not give its gains for this oscillator; ours are the Eq. 13 design at 350 km/h"


def _row(key: str, where: str, claim: str, unit: str, ours: float | None, paper: float | None = None,
         tolerance: float | None = None, agrees: bool | None = None, paper_text: str = "",
         reason: str = "") -> HeadlineRow:
    """One headline row; ``agrees`` is decided by ``|ours - paper| <= tolerance`` unless given."""
    ours = None if ours is None or not np.isfinite(ours) else float(ours)
    difference = ours - paper if ours is not None and paper is not None else None
    if agrees is None:
        agrees = difference is not None and abs(difference) <= tolerance
    return HeadlineRow(key, where, claim, unit, paper,
                       paper_text or (f"{paper:g}" + (f" {unit}" if unit != "-" else "") if paper is not None else ""),
                       ours, difference, tolerance, bool(agrees), "" if agrees else reason)


def _linear(report) -> list[HeadlineRow]:
    cases = {c.case: c for c in report.cases}
    controlled, passive = cases["fault, paper gains"], cases["fault, passive"]
    return [
        _row("critical-5hz-0ms", "Fig. 9 b", "linear critical speed, 5 Hz / 0.5, the paper's gains, no delay",
             "km/h", controlled.critical_speed_kmh, 520.0, 0.05 * 520.0, reason=REPRESENTATIVE),
        _row("zeta-paper-gains", "section 4.1", "zeta_max at 350 km/h with the gains 1858 N/m, 40,630 N s/m",
             "-", controlled.zeta_max_350, -0.15, 0.01, reason=REPRESENTATIVE),
        _row("zeta-passive-fault", "section 3.2", "the faulty bogie without control at 350 km/h: critically stable",
             "-", passive.zeta_max_350, 0.0, 0.03, paper_text="about 0 (critically stable)",
             reason=REPRESENTATIVE),
    ]


def _design_maps(maps) -> list[HeadlineRow]:
    fig2, fig4 = maps.design_map, maps.mass_effect
    frequencies, ratios = fig2.frequencies_hz, fig2.damping_ratios
    zeta = fig2.zeta_max[int(np.argmin(fig2.masses_kg))]
    i, j = np.unravel_index(np.argmin(zeta), zeta.shape)
    corner = (i == len(frequencies) - 1) and (j == len(ratios) - 1)
    masses, mass_zeta = fig4.masses_kg, fig4.zeta_max[..., 0]
    five = int(np.argmin(np.abs(fig4.frequencies_hz - 5.0)))
    gain = mass_zeta[np.argmax(masses), five] - mass_zeta[np.argmin(masses), five]
    return [
        _row("fig2-best-suspension", "Fig. 2, section 3.2", "the larger f_o and xi_o, the more stable "
             f"({masses.min():g} kg): f_o of the least zeta_max (at xi_o = {ratios[j]:g})", "Hz", frequencies[i],
             paper_text=f"the largest of the map, {frequencies[-1]:g} Hz / {ratios[-1]:g}", agrees=corner,
             reason="the optimum lies inside the map on this bogie"),
        _row("fig4-mass", "Fig. 4, section 3.2", f"a larger oscillator mass improves stability: zeta_max at "
             f"{masses.max():g} kg minus at {masses.min():g} kg (5 Hz / 0.5)", "-", gain, paper_text="< 0",
             agrees=gain < 0, reason=REPRESENTATIVE),
    ]


def _fronts(fronts) -> list[HeadlineRow]:
    rows = []
    for mass, paper, tolerance in ((10, -0.16, 0.02), (850, -0.21, 0.02)):
        zeta = fronts.front(mass).zeta_max
        rows.append(_row(f"front-min-{mass}kg", "Fig. 3, section 3.2", f"least zeta_max on the Pareto front, "
                         f"{mass} kg", "-", zeta.min(), paper, tolerance,
                         reason=REPRESENTATIVE + "; the heavier oscillator helps more on it"))
    chosen = fronts.front(10).select()
    flat = ("the front is flat near zeta_max = -0.15: many gain vectors meet Eq. 13 with about the same effort, so "
            "the chosen one is not unique (docs/optimization.md); the paper's gains meet the limit here too")
    rows += [
        _row("eq13-zeta", "section 3.2, Eq. 13", "zeta_max of the Eq. 13 design (10 kg)", "-", chosen.zeta_max,
             -0.15, 0.005, reason=REPRESENTATIVE),
        _row("eq13-k1", "section 4.1", "Eq. 13 gain k1, relative displacement (10 kg)", "N/m", chosen.gains[0],
             1858.0, 0.1 * 1858.0, reason=flat),
        _row("eq13-k2", "section 4.1", "Eq. 13 gain k2, absolute velocity (10 kg)", "N s/m", chosen.gains[1],
             40630.0, 0.1 * 40630.0, reason=flat),
    ]
    return rows


def _fig5(study) -> list[HeadlineRow]:
    axes, delays, zeta = study.axes, study.delays_s, study.zeta_max
    speeds, masses = np.asarray(axes["speed_kmh"]), np.asarray(axes["oscillator_mass"])
    at = lambda speed, mass: zeta[int(np.argmin(np.abs(speeds - speed))), int(np.argmin(np.abs(masses - mass)))]  # noqa: E731
    better = float(np.mean(at(500, masses.max()) - at(500, masses.min())))
    early = delays <= 0.020 + 1e-12
    flat = float(np.max(np.abs(at(350, masses.min())[early] + 0.15)))
    fast = at(500, masses.min())
    later = float(np.mean(fast[~early]) - np.mean(fast[early]))
    return [
        _row("fig5-mass-500", "Fig. 5, section 4.1", f"at 500 km/h a large mass is much better: mean zeta_max "
             f"difference {masses.max():g} kg minus {masses.min():g} kg over 0-100 ms", "-", better,
             paper_text="< 0", agrees=better < 0, reason=REPRESENTATIVE),
        _row("fig5-350-flat", "section 4.1", "with Eq. 13 gains, delays below 20 ms have basically no effect at "
             "350 km/h: largest |zeta_max - zeta_set| (10 kg)", "-", flat, 0.0, 0.01, paper_text="about 0",
             reason="the Eq. 13 design cannot reach zeta_set = -0.15 at some delays on this bogie"),
        _row("fig5-long-delays-500", "section 5", f"delays above 20 ms reduce hunting stability at high speed: mean "
             f"zeta_max above 20 ms minus up to 20 ms (500 km/h, {masses.min():g} kg)", "-", later, paper_text="> 0",
             agrees=later > 0, reason=REPRESENTATIVE),
    ]


def _fig6(study) -> list[HeadlineRow]:
    axes, delays, zeta = study.axes, study.delays_s, study.zeta_max
    speeds, frequencies = np.asarray(axes["speed_kmh"]), np.asarray(axes["oscillator_frequency"])
    ratios = np.asarray(axes["oscillator_damping_ratio"])
    curve = zeta[int(np.argmin(np.abs(speeds - 200))), int(np.argmin(np.abs(frequencies - 5))),
                 int(np.argmin(np.abs(ratios - 0.5)))]
    window = (delays > 0) & (delays <= 0.040 + 1e-12)
    worst = float(delays[window][np.argmax(curve[window])] * 1e3)
    spread = float(np.ptp(curve[window]))
    per_delay = ("with gains designed at each delay zeta_max stays near zeta_set up to 40 ms; the statement holds "
                 "for the fixed paper gains (docs/delay.md)")
    longer = (delays > 0.020 + 1e-12) & window
    fifteen = curve[int(np.argmin(np.abs(delays - 0.015)))]
    gain = float(np.min(curve[longer]) - fifteen) if longer.any() else float("nan")
    # A worst delay needs zeta_max to vary: by less than 0.005 it is the optimiser's noise.
    return [_row("worst-delay", "Fig. 7, section 4.2", "the most unfavourable delay (200 km/h, 5 Hz / 0.5, Eq. 13 "
                 f"gains per delay; zeta_max varies by {spread:.3g} over 0-40 ms)", "ms", worst, 15.0, 5.0,
                 agrees=abs(worst - 15.0) <= 5.0 and spread >= 0.005, reason=per_delay),
            _row("fig6-20-40ms", "Fig. 6, section 4.1", "delays of 20-40 ms can improve stability below 350 km/h: the "
                 "least zeta_max over 20-40 ms minus at 15 ms (200 km/h, 5 Hz / 0.5)", "-", gain, paper_text="< 0",
                 agrees=gain < 0, reason=per_delay)]


def _fig7(study) -> list[HeadlineRow]:
    speeds, delays = study.speeds_kmh, study.delays_s
    frequencies, zeta = study.frequencies_hz, study.zeta_max
    spacing = float(np.max(np.diff(frequencies)))
    delayed = int(np.argmin(np.abs(delays - 0.015)))
    rows = []
    for speed, paper in ((200.0, 3.0), (350.0, 5.0), (500.0, 7.0)):
        grid = zeta[int(np.argmin(np.abs(speeds - speed))), delayed]  # (damping ratios, frequencies)
        best = frequencies[np.unravel_index(np.nanargmin(grid), grid.shape)[1]]
        rows.append(_row(f"fig7-best-f-{speed:g}", "Fig. 7, section 4.2", f"the best f_o with 15 ms at {speed:g} km/h "
                         f"(grid spacing {spacing:.2g} Hz)", "Hz", best, paper, max(1.0, spacing),
                         reason="on this bogie the delayed optimum sits at lower f_o, near 2-4 Hz (docs/delay.md); "
                                + REPRESENTATIVE))
    return rows


def _robustness(study) -> tuple[np.ndarray, np.ndarray]:
    five = int(np.argmin(np.abs(study.frequencies_hz - 5.0)))
    return study.values, study.zeta_max[int(np.argmin(study.delays_s)), five]


def _fig8_speed(study) -> list[HeadlineRow]:
    values, zeta = _robustness(study)
    best = float(values[np.argmin(zeta)])
    return [_row("fig8-best-speed", "Fig. 8 a, b, section 4.3", "the most stable speed of the 5 Hz design (0 ms)",
                 "km/h", best, paper_text="200-350", agrees=200.0 <= best <= 350.0, reason=REPRESENTATIVE)]


def _fig8_conicity(study) -> list[HeadlineRow]:
    values, zeta = _robustness(study)
    best = float(values[np.argmin(zeta)])
    return [_row("fig8-best-conicity", "Fig. 8 c, d, section 4.3", "the most favourable conicity of the 5 Hz "
                 "design (0 ms)", "-", best, paper_text="0.1-0.2", agrees=0.1 - 1e-9 <= best <= 0.2 + 1e-9,
                 reason=REPRESENTATIVE)]


def _fig8_yaw(study) -> list[HeadlineRow]:
    values, zeta = _robustness(study)
    change = float(zeta[-1] - zeta[0])
    return [_row("fig8-yaw-damping", "Fig. 8 e, f, section 4.3", f"stability improves with the yaw damping: "
                 f"zeta_max at {values[-1]:.3g} minus at {values[0]:.3g} N s/m (5 Hz, 0 ms)", "-", change,
                 paper_text="< 0", agrees=change < 0, reason=REPRESENTATIVE)]


def _fig9_nine_hz(locus) -> list[HeadlineRow]:
    speeds, zeta = locus.speeds_kmh, locus.zeta_max
    worst = float(np.max(zeta[speeds <= 350.0]))
    return [_row("fig9-9hz-15ms", "Fig. 9 e, f, section 5", "9 Hz / 0.9 with 15 ms: largest zeta_max from 20 to "
                 "350 km/h (the control is unstable)", "-", worst, paper_text="> 0 (unstable)", agrees=worst > 0,
                 reason=UNKNOWN_GAINS + "; with them the delayed loop stays stable")]


def _critical_15ms(speeds) -> list[HeadlineRow]:
    row = speeds.controlled()
    return [_row("critical-5hz-15ms", "Fig. 9 d, section 5", "linear critical speed, 5 Hz / 0.5, the paper's "
                 "gains, 15 ms delay (CTA)", "km/h", row.critical_speed_kmh, 460.0, 0.05 * 460.0,
                 reason="the paper's gains were designed without delay; on this bogie 15 ms costs more speed "
                        "(the CTA is checked against Newton-refined roots, docs/delay.md); " + REPRESENTATIVE)]


def _fig10(histories) -> list[HeadlineRow]:
    def stopped(name: str) -> bool:  # diverged or beyond the flange: it grew, with no amplitude or rate measured
        return histories.case(name).stopped

    def amplitude(name: str) -> float | None:
        return None if stopped(name) else histories.case(name).final_amplitude_m * 1e3

    def rate(name: str) -> float | None:  # None: stopped at a limit; -inf: died out
        row = histories.case(name)
        if stopped(name):
            return None
        return -np.inf if row.growth_rate_per_s is None else row.growth_rate_per_s

    def grows(name: str) -> bool:
        return stopped(name) or rate(name) > 0

    def slower(a: str, b: str) -> float | None:
        return None if stopped(a) or stopped(b) else rate(a) - rate(b)

    fault = amplitude("passive-fault")
    return [
        _row("fig10-fault-hunts", "Fig. 10 a, section 6", "350 km/h, no control, with fault: hunts (last 2 s "
             "amplitude; none when the run left the flange limit)", "mm", fault, paper_text="hunts",
             agrees=stopped("passive-fault") or fault > 1, reason=REPRESENTATIVE),
        _row("fig10-5hz-converges", "Fig. 10 b, section 6", "5 Hz / 0.5 without delay converges (envelope growth "
             "rate)", "1/s", rate("5hz-0.5-0ms"), paper_text="< 0", agrees=not grows("5hz-0.5-0ms"),
             reason=REPRESENTATIVE),
        _row("fig10-15ms-worse", "Fig. 10 b, section 6", "15 ms converges more slowly: growth rate at 15 ms minus "
             "at 0 ms", "1/s", slower("5hz-0.5-15ms", "5hz-0.5-0ms"), paper_text="> 0",
             agrees=(stopped("5hz-0.5-15ms") and not stopped("5hz-0.5-0ms"))
             or (not stopped("5hz-0.5-0ms") and rate("5hz-0.5-15ms") > rate("5hz-0.5-0ms")), reason=REPRESENTATIVE),
        _row("fig10-9hz-unstable", "Fig. 10 c, section 6", "9 Hz / 0.9 with 15 ms is unstable (envelope growth "
             "rate)", "1/s", rate("9hz-0.9-15ms"), paper_text="> 0", agrees=grows("9hz-0.9-15ms"),
             reason=UNKNOWN_GAINS + "; with them the loop is stable (Fig. 9 e, f row)"),
    ]


def _fig11(study) -> list[HeadlineRow]:
    reasons = {
        "passive-fault": "the paper's brute force from lateral offsets gives about 310 here too (next rows); the "
                         "cycle survives down to the fold found by continuation",
        "5hz-0.5-0ms": "the controlled bogie loses stability at its Hopf point, to small cycles; " + CONTACT,
        "7hz-0.5-0ms": UNKNOWN_GAINS, "9hz-0.5-0ms": UNKNOWN_GAINS,
        "7hz-0.5-15ms": UNKNOWN_GAINS, "9hz-0.5-15ms": UNKNOWN_GAINS,
    }
    rows = []
    for case in study.summary():
        paper = case.paper_nonlinear_critical_kmh
        if paper is None:
            continue
        rows.append(_row(f"fig11-{case.case}", f"Fig. 11 {case.title.split(')')[0]})",
                         f"nonlinear critical speed, {_subject(case.title)} (continuation: the lowest fold, "
                         "or the Hopf point)", "km/h", case.nonlinear_critical_kmh, paper, 0.05 * paper,
                         reason=reasons.get(case.case, CONTACT)))
    return rows


def _fig11_offsets(study) -> list[HeadlineRow]:
    rows = []
    for diagram, case in zip(study.diagrams, study.summary()):
        if case.case not in ("passive-nofault", "passive-fault"):
            continue
        paper = case.paper_nonlinear_critical_kmh
        spacing = float(np.max(np.diff(diagram.speeds_kmh)))
        rows.append(_row(f"fig11-offsets-{case.case}", "Fig. 11 a, b (the paper's method)",
                         f"{_subject(case.title)}: lowest speed at which a run from a lateral offset hunts "
                         f"(brute force, speed grid spacing {spacing:.3g} km/h)", "km/h",
                         case.lowest_hunting_grid_kmh, paper, max(0.05 * paper, spacing), reason=CONTACT))
    return rows


def _subject(title: str) -> str:
    """``"(b) uncontrolled, with fault"`` -> ``"uncontrolled, with fault"``."""
    return title.split(") ", 1)[-1]


#: Each step's reader of its headline numbers, from the step's result.
READERS: dict[str, Callable[[Any], list[HeadlineRow]]] = {
    "linear": _linear, "fig2-fig4": _design_maps, "fig3": _fronts, "fig5": _fig5, "fig6": _fig6, "fig7": _fig7,
    "fig8-speed": _fig8_speed, "fig8-conicity": _fig8_conicity, "fig8-yaw-damping": _fig8_yaw,
    "fig9-9hz": _fig9_nine_hz, "critical-15ms": _critical_15ms, "fig10": _fig10, "fig11": _fig11,
    "fig11-offsets": _fig11_offsets,
}


def headline_numbers(step: str, result: Result) -> list[HeadlineRow]:
    """The rows of step ``step`` from its ``result`` (no rows for a step without numbers)."""
    reader = READERS.get(step)
    return reader(result) if reader is not None else []
