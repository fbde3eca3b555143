"""The headline numbers of ``bogie reproduce``: what the paper states, against ours.

One function per step reads the result its study saved (loaded by the step) and returns rows. A row names the claim
and where the paper makes it, the paper's value (a number, or a statement with the test that
decides it), ours, the difference, whether they agree (within a tolerance written in the row),
and, where they differ, the reason. The reasons are the findings recorded in the method notes
(``docs/``), phrased for the default bogie; with another parameter file they say what to check.
"""

from __future__ import annotations

from typing import Any, Callable, Mapping, Sequence

import numpy as np

from bogie._internal.result import Result
from bogie.design.optimize import PAPER_ZETA_LIMIT
from bogie.reproduce.summary import HeadlineRow, Reading
from bogie.reproduce.verdicts import (BAND, DESIGN_NOISE, FIXED_NOISE, best_interval, by_construction,
                                      chosen_reading, interval_verdict, sign_verdict, spread_verdict)
from bogie.studies.gain_choices import CHOICES, DESIGNED, LABELS

#: Why a number may differ, by cause.
REPRESENTATIVE = ("the default bogie is representative: the paper's parameter table is incomplete "
                  "(docs/parameters.md)")
CONTACT = ("the paper's conicity polynomial and flange data (its reference [21]) are not available; the "
           "default contact is representative (docs/nonlinear.md)")
UNKNOWN_GAINS = "the paper does not give its gains for this oscillator; ours are the Eq. 13 design at 350 km/h"


def _row(key: str, where: str, claim: str, unit: str, ours: float | None, paper: float | None = None,
         tolerance: float | None = None, verdict: str | None = None, paper_text: str = "",
         reason: str = "", note: str = "", reading: str = "", interval: tuple[float, float] | None = None,
         alternatives: tuple[Reading, ...] = ()) -> HeadlineRow:
    """One headline row; the verdict is ``|ours - paper| <= tolerance`` unless given. ``reason``
    says why a row differs (kept only when it does); ``note`` what decided the verdict."""
    ours = None if ours is None or not np.isfinite(ours) else float(ours)
    difference = ours - paper if ours is not None and paper is not None else None
    if verdict is None:
        verdict = "agrees" if difference is not None and abs(difference) <= tolerance else "differs"
    return HeadlineRow(key, where, claim, unit, paper,
                       paper_text or (f"{paper:g}" + (f" {unit}" if unit != "-" else "") if paper is not None else ""),
                       ours, difference, tolerance, verdict, reason if verdict == "differs" else "", note, reading,
                       interval, alternatives)


def _read(key: str, where: str, claim: str, unit: str, readings: Sequence[Reading], chosen: int,
          paper_text: str, reason: str = "", paper: float | None = None,
          intervals: Sequence[tuple[float, float] | None] | None = None) -> HeadlineRow:
    """A row read several ways: the value and verdict of reading ``chosen``, every reading beside it."""
    used = readings[chosen]
    return _row(key, where, claim, unit, used.ours, paper, verdict=used.verdict, paper_text=paper_text,
                reason=reason, note=used.note, reading=used.name,
                interval=intervals[chosen] if intervals else None, alternatives=tuple(readings))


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


def _holds(statement: bool) -> str:
    """The verdict of a statement that is either true or false (no noise to weigh)."""
    return "agrees" if statement else "differs"


def _design_maps(maps) -> list[HeadlineRow]:
    fig2, fig4 = maps.design_map, maps.mass_effect
    frequencies, ratios = fig2.frequencies_hz, fig2.damping_ratios
    zeta = fig2.zeta_max[int(np.argmin(fig2.masses_kg))]  # (frequencies, ratios)
    i, j = np.unravel_index(np.argmin(zeta), zeta.shape)
    near = zeta <= zeta.min() + BAND
    if np.ptp(zeta) < DESIGN_NOISE or near.all():
        corner, note = "not testable", f"every point of the map is within {BAND:g} of the best"
    else:
        corner = _holds(bool(near[-1, -1]))
        note = (f"the corner {frequencies[-1]:g} Hz / {ratios[-1]:g} is "
                f"{zeta[-1, -1] - zeta.min():.3g} above the best (within {BAND:g} counts as the best)")
    masses, mass_zeta = fig4.masses_kg, fig4.zeta_max[..., 0]
    five = int(np.argmin(np.abs(fig4.frequencies_hz - 5.0)))
    gain = float(mass_zeta[np.argmax(masses), five] - mass_zeta[np.argmin(masses), five])
    mass_verdict, mass_note = sign_verdict(gain, "< 0", DESIGN_NOISE)
    return [
        _row("fig2-best-suspension", "Fig. 2, section 3.2", "the larger f_o and xi_o, the more stable "
             f"({masses.min():g} kg): f_o of the least zeta_max (at xi_o = {ratios[j]:g})", "Hz", frequencies[i],
             paper_text=f"the largest of the map, {frequencies[-1]:g} Hz / {ratios[-1]:g}", verdict=corner,
             note=note, reason="the optimum lies inside the map on this bogie"),
        _row("fig4-mass", "Fig. 4, section 3.2", f"a larger oscillator mass improves stability: zeta_max at "
             f"{masses.max():g} kg minus at {masses.min():g} kg (5 Hz / 0.5)", "-", gain, paper_text="< 0",
             verdict=mass_verdict, note=mass_note, reason=REPRESENTATIVE),
    ]


def _fronts(fronts) -> list[HeadlineRow]:
    rows = []
    for mass, paper, tolerance in ((10, -0.16, 0.02), (850, -0.21, 0.02)):
        zeta = fronts.front(mass).zeta_max
        rows.append(_row(f"front-min-{mass}kg", "Fig. 3, section 3.2", f"least zeta_max on the Pareto front, "
                         f"{mass} kg", "-", zeta.min(), paper, tolerance,
                         reason=REPRESENTATIVE + "; the heavier oscillator helps more on it"))
    return rows


#: The readings of Figs. 5-7, in the order :func:`chosen_reading` prefers among equals: the paper's
#: words first (gains by Eq. 13 at each delay), then the uncapped end of its Pareto front, then its
#: one reported pair of gains held fixed.
EQ13_READING = "Eq. 13 gains per delay (zeta_set -0.15)"
LEAST_READING = "least zeta_max per delay (gain box +-1e5)"
PAPER_GAINS_READING = "the paper's gains held fixed"
READING_RULE = ("Where the paper leaves open which gains a figure uses, each row is read three ways: the Eq. 13 "
                "design at every delay (capped at zeta_set = -0.15), the least zeta_max reachable at every "
                "delay (uncapped, gains within +-1e5), and the paper's gains (1858 N/m, 40,630 N s/m) held "
                "fixed. The verdicts of a figure use one reading for all its rows: the one under which the "
                "most of them can be tested, the first in that order among equals; the rule never looks at "
                "whether a row agrees.")


def _delay_readings(study) -> list[tuple[str, np.ndarray, float, bool, np.ndarray | None]]:
    """(name, zeta_max of the grid's shape + delays, its noise, capped at zeta_set, the gains of an
    uncapped least zeta_max or None) per reading."""
    first = EQ13_READING if study.gains == "per-delay" else "Eq. 13 gains without delay, held fixed"
    return [(first, study.zeta_max, DESIGN_NOISE, study.gains == "per-delay", None),
            (LEAST_READING, study.zeta_least, DESIGN_NOISE, False, study.gains_least),
            (PAPER_GAINS_READING, study.zeta_paper_gains, FIXED_NOISE, False, None)]


def _wide_reading(study) -> tuple[str, np.ndarray, float, bool, np.ndarray]:
    """The least zeta_max of a study made in a wider box: a check of the box, not a reading to choose."""
    return (f"least zeta_max per delay (gain box +-{study.bounds[1]:.3g})", study.zeta_least, DESIGN_NOISE, False,
            study.gains_least)


def _on_bound(gains: np.ndarray | None, bound: float, delays_s: np.ndarray) -> str:
    """Where an uncapped design sits on its box (``gains``: delays x 4): the reading depends on the box."""
    if gains is None:
        return ""
    on = np.max(np.abs(gains), axis=-1) >= bound * (1 - 1e-6)
    if not on.any():
        return ""
    if on.all():
        return f"; a gain on the +-{bound:.3g} bound at every delay"
    where = ", ".join(f"{tau * 1e3:g}" for tau in delays_s[on])
    return f"; a gain on the +-{bound:.3g} bound at {on.sum()} of {on.size} delays ({where} ms)"


def _nearest(values, target: float) -> int:
    return int(np.argmin(np.abs(np.asarray(values, float) - target)))


def _fig5_readings(study, name: str, zeta: np.ndarray, noise: float, capped: bool, gains) -> list[Reading]:
    """The three Fig. 5 rows under one reading."""
    speeds, masses, delays = np.asarray(study.axes["speed_kmh"]), np.asarray(study.axes["oscillator_mass"]), study.delays_s
    small, large = _nearest(masses, masses.min()), _nearest(masses, masses.max())
    fast, mid = _nearest(speeds, 500), _nearest(speeds, 350)
    early = delays < 0.020 - 1e-12  # "below 20 ms"
    bound = study.bounds[1]
    better = float(np.mean(zeta[fast, large] - zeta[fast, small]))
    spread, verdict, note = spread_verdict(zeta[mid, small][early], 0.01)
    if capped and np.all(study.zeta_least[mid, small][early] <= PAPER_ZETA_LIMIT + DESIGN_NOISE):
        verdict, note = by_construction("the Eq. 13 design meets zeta_set = -0.15 at every delay below 20 ms, "
                                        "where the least zeta_max is below it")
    later = float(np.mean(zeta[fast, small][~early]) - np.mean(zeta[fast, small][early]))
    at = (lambda i, j: _on_bound(gains[i, j], bound, delays)) if gains is not None else (lambda i, j: "")
    first, third = sign_verdict(better, "< 0", noise), sign_verdict(later, "> 0", noise)
    return [Reading(name, better, first[0], first[1] + at(fast, small)),
            Reading(name, spread, verdict, note + (at(mid, small) if not capped else "")),
            Reading(name, later, third[0], third[1] + at(fast, small))]


def _fig5(study, wide=None) -> list[HeadlineRow]:
    delays, masses = study.delays_s, np.asarray(study.axes["oscillator_mass"])
    early = delays < 0.020 - 1e-12
    readings = [_fig5_readings(study, *reading) for reading in _delay_readings(study)]
    k = chosen_reading(list(zip(*readings)))
    if wide is not None:
        readings.append(_fig5_readings(wide, *_wide_reading(wide)))
    rows = list(zip(*readings))  # rows[r][k]: row r under reading k
    return [
        _read("fig5-mass-500", "Fig. 5, section 4.1", f"at 500 km/h a large mass is much better: mean zeta_max "
              f"difference {masses.max():g} kg minus {masses.min():g} kg over 0-100 ms", "-", rows[0], k, "< 0",
              REPRESENTATIVE),
        _read("fig5-350-flat", "section 4.1", f"delays below 20 ms have basically no effect at 350 km/h: spread "
              f"of zeta_max over 0-{delays[early].max() * 1e3:g} ms ({masses.min():g} kg)", "-", rows[1], k,
              "< 0.01", REPRESENTATIVE),
        _read("fig5-long-delays-500", "section 5", f"delays above 20 ms reduce hunting stability at high speed: "
              f"mean zeta_max from 20 ms minus below 20 ms (500 km/h, {masses.min():g} kg)", "-", rows[2], k, "> 0",
              REPRESENTATIVE),
    ]


def _fig6_readings(delays: np.ndarray, name: str, curve: np.ndarray, noise: float, gains,
                   bound: float) -> tuple[list[Reading], tuple[float, float]]:
    """The two Fig. 6 rows under one reading (``curve``: zeta_max against ``delays`` at 200 km/h, 5 Hz / 0.5,
    10 kg), and the worst delay's interval."""
    window = (delays > 0) & (delays <= 0.040 + 1e-12)
    longer = (delays > 0.020 + 1e-12) & window
    bounded = _on_bound(gains, bound, delays) if gains is not None else ""
    worst, low, high, whole = best_interval(delays[window] * 1e3, curve[window], maximise=True)
    verdict, note = interval_verdict(low, high, whole, 15.0, spread=float(np.ptp(curve[window])), noise=noise)
    gain = float(np.min(curve[longer]) - curve[_nearest(delays, 0.015)]) if longer.any() else float("nan")
    second = sign_verdict(gain, "< 0", noise)
    return [Reading(name, worst, verdict, note + bounded), Reading(name, gain, second[0], second[1] + bounded)], (low, high)


def _fig6(study, wide=None) -> list[HeadlineRow]:
    axes, delays = study.axes, study.delays_s
    at = (_nearest(axes["speed_kmh"], 200), _nearest(axes["oscillator_frequency"], 5),
          _nearest(axes["oscillator_damping_ratio"], 0.5))
    found = [_fig6_readings(delays, name, zeta[at], noise, None if gains is None else gains[at], study.bounds[1])
             for name, zeta, noise, _, gains in _delay_readings(study)]
    k = chosen_reading(list(zip(*(readings for readings, _ in found))))
    if wide is not None:  # Fig. 5's 10 kg at 200 km/h is Fig. 6's condition
        name, zeta, noise, _, gains = _wide_reading(wide)
        ten = (_nearest(wide.axes["speed_kmh"], 200), _nearest(wide.axes["oscillator_mass"], 10.0))
        found.append(_fig6_readings(wide.delays_s, name, zeta[ten], noise, gains[ten], wide.bounds[1]))
    rows = list(zip(*(readings for readings, _ in found)))
    intervals = [interval for _, interval in found]
    return [_read("worst-delay", "Fig. 7, section 4.2", "the most unfavourable delay (200 km/h, 5 Hz / 0.5, "
                  "delays up to 40 ms)", "ms", rows[0], k, "15 ms", REPRESENTATIVE, paper=15.0, intervals=intervals),
            _read("fig6-20-40ms", "Fig. 6, section 4.1", "delays of 20-40 ms can improve stability below 350 km/h: "
                  "the least zeta_max over 20-40 ms minus at 15 ms (200 km/h, 5 Hz / 0.5)", "-", rows[1], k, "< 0",
                  REPRESENTATIVE)]


def _fig7(study) -> list[HeadlineRow]:
    speeds, delays, frequencies = study.speeds_kmh, study.delays_s, study.frequencies_hz
    spacing = float(np.max(np.diff(frequencies))) if len(frequencies) > 1 else 0.0
    delayed = _nearest(delays, 0.015)
    readings = [(EQ13_READING, study.zeta_max, DESIGN_NOISE), (LEAST_READING, study.zeta_least, DESIGN_NOISE),
                (PAPER_GAINS_READING, study.zeta_paper_gains, FIXED_NOISE)]
    targets = ((200.0, 3.0), (350.0, 5.0), (500.0, 7.0))
    rows: list[list[Reading]] = [[] for _ in targets]
    intervals: list[list[tuple[float, float]]] = [[] for _ in targets]
    for name, zeta, noise in readings:
        for r, (speed, paper) in enumerate(targets):
            curve = np.nanmin(zeta[_nearest(speeds, speed), delayed], axis=0)  # the best xi_o at each f_o
            best, low, high, whole = best_interval(frequencies, curve)
            # "about 3 Hz": the paper's value to its half unit
            rows[r].append(Reading(name, best, *interval_verdict(low, high, whole, paper - 0.5, paper + 0.5,
                                                                 spread=float(np.ptp(curve)), noise=noise)))
            intervals[r].append((low, high))
    k = chosen_reading(rows)
    return [_read(f"fig7-best-f-{speed:g}", "Fig. 7, section 4.2", f"the best f_o with 15 ms at {speed:g} km/h, "
                  f"the best xi_o at each (grid spacing {spacing:.2g} Hz)", "Hz", rows[r], k, f"about {paper:g} Hz",
                  REPRESENTATIVE, paper=paper, intervals=intervals[r])
            for r, (speed, paper) in enumerate(targets)]


def _robustness(study) -> tuple[np.ndarray, np.ndarray]:
    five = int(np.argmin(np.abs(study.frequencies_hz - 5.0)))
    return study.values, study.zeta_max[int(np.argmin(study.delays_s)), five]


def _best_of_fixed_design(key: str, where: str, claim: str, unit: str, study, paper: tuple[float, float]
                          ) -> HeadlineRow:
    """An argmin row over a fixed design's curve (Fig. 8): agrees when the paper's range meets ours."""
    values, zeta = _robustness(study)
    best, low, high, whole = best_interval(values, zeta)
    verdict, note = interval_verdict(low, high, whole, *paper, spread=float(np.ptp(zeta)), noise=FIXED_NOISE)
    return _row(key, where, claim, unit, best, paper_text=f"{paper[0]:g}-{paper[1]:g}", verdict=verdict, note=note,
                reason=REPRESENTATIVE, interval=(low, high))


def _fig8_speed(study) -> list[HeadlineRow]:
    return [_best_of_fixed_design("fig8-best-speed", "Fig. 8 a, b, section 4.3", "the most stable speed of the "
                                  "5 Hz design (0 ms)", "km/h", study, (200.0, 350.0))]


def _fig8_conicity(study) -> list[HeadlineRow]:
    return [_best_of_fixed_design("fig8-best-conicity", "Fig. 8 c, d, section 4.3", "the most favourable "
                                  "conicity of the 5 Hz design (0 ms)", "-", study, (0.1, 0.2))]


def _fig8_yaw(study) -> list[HeadlineRow]:
    values, zeta = _robustness(study)
    change = float(zeta[-1] - zeta[0])
    verdict, note = sign_verdict(change, "< 0", FIXED_NOISE)
    return [_row("fig8-yaw-damping", "Fig. 8 e, f, section 4.3", f"stability improves with the yaw damping: "
                 f"zeta_max at {values[-1]:.3g} minus at {values[0]:.3g} N s/m (5 Hz, 0 ms)", "-", change,
                 paper_text="< 0", verdict=verdict, note=note, reason=REPRESENTATIVE)]


def _reproduced_by(readings: Sequence[Reading]) -> str:
    """``"reproduced by: symmetric least zeta_max"`` (or by none), for a row's reason."""
    which = [r.name for r in readings if r.verdict == "agrees"]
    return "reproduced by: " + (", ".join(which) if which else "none of the gain choices")


def _choice_readings(result, oscillator: str, value, verdict) -> list[Reading]:
    """One reading per gain choice of ``oscillator``: ``value(choice)`` and ``verdict(value)``."""
    readings = []
    for name in CHOICES:
        ours = value(result.choice(oscillator, name))
        readings.append(Reading(LABELS[name], ours, *verdict(ours)))
    return readings


def _within(paper: float, tolerance: float, missing: tuple[str, str] = ("not testable", "not measured")):
    """The verdict of a value against ``paper`` to ``tolerance``; ``missing`` (verdict, note) for None."""
    def verdict(ours: float | None) -> tuple[str, str]:
        if ours is None:
            return missing
        return ("agrees" if abs(ours - paper) <= tolerance else "differs"), f"{ours:.5g}"
    return verdict


def _gain_choices(result) -> list[HeadlineRow]:
    symmetric, free = result.choice("5hz-0.5", "symmetric"), result.choice("5hz-0.5", "least-effort")
    k2_verdict = _within(40630.0, 4063.0)
    k2 = [Reading("symmetric Eq. 13 (k1 = k3, k2 = k4)", symmetric.gains[1], *k2_verdict(symmetric.gains[1])),
          Reading("least effort, free gains: k2", free.gains[1], *k2_verdict(free.gains[1])),
          Reading("least effort, free gains: k4", free.gains[3], *k2_verdict(free.gains[3]))]
    if abs(result.k1_influence) < DESIGN_NOISE:
        k1_verdict, k1_note = "not testable", (f"k1 does not influence zeta_max on this bogie: the paper's pair and "
                                               f"(0, 40,630) give zeta_max within {abs(result.k1_influence):.1g}")
    else:
        k1_verdict, k1_note = _within(1858.0, 185.8)(symmetric.gains[0])
    delayed = f"{result.delay_s * 1e3:g} ms"
    nine = _choice_readings(result, "9hz-0.9", lambda c: c.worst_low_speed_delayed,
                            lambda v: sign_verdict(v, "> 0", FIXED_NOISE))
    # No critical speed is a definite answer here: stable up to the search's 800 km/h, not 460.
    critical = _choice_readings(result, "5hz-0.5", lambda c: c.critical_delayed_kmh,
                                _within(460.0, 23.0, ("differs", "stable up to 800 km/h")))
    flat = ("the front is flat near zeta_max = -0.15: many gain vectors meet Eq. 13 with about the same effort "
            "(docs/optimization.md); " + REPRESENTATIVE)
    return [
        _row("eq13-k1", "section 4.1", "Eq. 13 gain k1 on the relative displacement (symmetric design, 5 Hz / 0.5, "
             "10 kg, 350 km/h)", "N/m", symmetric.gains[0], 1858.0, 185.8, verdict=k1_verdict, note=k1_note,
             reason=flat, reading="symmetric Eq. 13 (k1 = k3, k2 = k4)"),
        _read("eq13-k2", "section 4.1", "Eq. 13 gain k2 on the absolute velocity (one pair for both actuators, as "
              "the paper reports it; 5 Hz / 0.5, 10 kg, 350 km/h)", "N s/m", k2, 0, "40630 N s/m", flat,
              paper=40630.0),
        _read("fig9-9hz-15ms", "Fig. 9 e, f, section 5", f"9 Hz / 0.9 with {delayed}: largest zeta_max from 20 to "
              "350 km/h (the control is unstable)", "-", nine, CHOICES.index(DESIGNED), "> 0 (unstable)",
              UNKNOWN_GAINS + "; " + _reproduced_by(nine)),
        _read("critical-5hz-15ms", "Fig. 9 d, section 5", f"linear critical speed, 5 Hz / 0.5, {delayed} delay (CTA)",
              "km/h", critical, CHOICES.index("paper"), "460 km/h",
              "the paper's gains were designed without delay; on this bogie 15 ms costs more speed (the CTA is "
              "checked against Newton-refined roots, docs/delay.md); " + REPRESENTATIVE + "; "
              + _reproduced_by(critical), paper=460.0),
    ]


def _growth(run) -> float | None:
    """A run's envelope growth rate [1/s]: None when it stopped at a limit, -inf when it died out."""
    if run.stopped:
        return None
    return -np.inf if run.growth_rate_per_s is None else run.growth_rate_per_s


def _grows(run) -> bool:
    return run.stopped or _growth(run) > 0


def _under_choices(designed: Reading, others: Sequence[tuple[str, Any]], read) -> list[Reading]:
    """The designed gains' reading first (the row's own step), then each other choice's ``read(value)``."""
    return [designed, *(Reading(LABELS[name], *read(value)) for name, value in others if value is not None)]


def _fig10(histories, choices=None) -> list[HeadlineRow]:
    def stopped(name: str) -> bool:  # diverged or beyond the flange: it grew, with no amplitude or rate measured
        return histories.case(name).stopped

    def amplitude(name: str) -> float | None:
        return None if stopped(name) else histories.case(name).final_amplitude_m * 1e3

    def rate(name: str) -> float | None:  # None: stopped at a limit; -inf: died out
        return _growth(histories.case(name))

    def grows(name: str) -> bool:
        return _grows(histories.case(name))

    def slower(a: str, b: str) -> float | None:
        return None if stopped(a) or stopped(b) else rate(a) - rate(b)

    fault = amplitude("passive-fault")
    run = histories.case("9hz-0.9-15ms")
    others = [(name, choices.history("9hz-0.9-15ms", name)) for name in CHOICES if name != DESIGNED] if choices else []

    def read(run) -> tuple[float | None, str, str]:
        return _growth(run), _holds(_grows(run)), run.end
    nine = _under_choices(Reading(LABELS[DESIGNED], *read(run)), others, read)
    return [
        _row("fig10-fault-hunts", "Fig. 10 a, section 6", "350 km/h, no control, with fault: hunts (last 2 s "
             "amplitude; none when the run left the flange limit)", "mm", fault, paper_text="hunts",
             verdict=_holds(stopped("passive-fault") or fault > 1), reason=REPRESENTATIVE),
        _row("fig10-5hz-converges", "Fig. 10 b, section 6", "5 Hz / 0.5 without delay converges (envelope growth "
             "rate)", "1/s", rate("5hz-0.5-0ms"), paper_text="< 0", verdict=_holds(not grows("5hz-0.5-0ms")),
             reason=REPRESENTATIVE),
        _row("fig10-15ms-worse", "Fig. 10 b, section 6", "15 ms converges more slowly: growth rate at 15 ms minus "
             "at 0 ms", "1/s", slower("5hz-0.5-15ms", "5hz-0.5-0ms"), paper_text="> 0",
             verdict=_holds((stopped("5hz-0.5-15ms") and not stopped("5hz-0.5-0ms"))
                            or (not stopped("5hz-0.5-0ms") and rate("5hz-0.5-15ms") > rate("5hz-0.5-0ms"))),
             reason=REPRESENTATIVE),
        _read("fig10-9hz-unstable", "Fig. 10 c, section 6", "9 Hz / 0.9 with 15 ms is unstable (envelope growth "
              "rate; none when the run left the flange limit)", "1/s", nine, 0, "> 0",
              UNKNOWN_GAINS + "; " + _reproduced_by(nine)),
    ]


def _fig11(study, choices=None) -> list[HeadlineRow]:
    reasons = {
        "passive-fault": "continuation follows the cycle down to its fold, below the speeds at which a run from "
                         "a lateral offset hunts (the fig11-offsets rows)",
        "5hz-0.5-0ms": "the controlled bogie loses stability at its Hopf point, to small cycles; " + CONTACT,
        "7hz-0.5-0ms": UNKNOWN_GAINS, "9hz-0.5-0ms": UNKNOWN_GAINS,
        "7hz-0.5-15ms": UNKNOWN_GAINS, "9hz-0.5-15ms": UNKNOWN_GAINS,
    }
    rows = []
    for case in study.summary():
        paper = case.paper_nonlinear_critical_kmh
        if paper is None:
            continue
        key, where = f"fig11-{case.case}", f"Fig. 11 {case.title.split(')')[0]})"
        claim = (f"nonlinear critical speed, {_subject(case.title)} (continuation: the lowest fold, or the Hopf "
                 "point)")
        within = _within(paper, 0.05 * paper)
        others = [(name, choices.nonlinear(case.case, name)) for name in CHOICES if name != DESIGNED] if choices else []
        if not any(value is not None for _, value in others):  # the paper's gains, or no other choice computed
            rows.append(_row(key, where, claim, "km/h", case.nonlinear_critical_kmh, paper, 0.05 * paper,
                             reason=reasons.get(case.case, CONTACT)))
            continue
        def read(speed: float | None, why: str) -> tuple[float | None, str, str]:  # no branch: nothing to compare
            return (speed, *(within(speed) if speed is not None else ("not testable", f"no branch: {why}")))
        speeds = _under_choices(Reading(LABELS[DESIGNED], *read(case.nonlinear_critical_kmh, case.note or case.status)),
                                others, lambda row: read(row.nonlinear_critical_kmh, row.note))
        rows.append(_read(key, where, claim, "km/h", speeds, 0, f"{paper:g} km/h",
                          reasons.get(case.case, CONTACT) + "; " + _reproduced_by(speeds), paper=paper))
    for diagram in study.diagrams:  # the paper's brute force: runs from approximate periodic solutions
        found = diagram.summary()
        paper = found["paper_nonlinear_critical_kmh"]
        if diagram.case not in ("passive-nofault", "passive-fault") or paper is None:
            continue
        spacing = float(np.max(np.diff(diagram.speeds_kmh)))
        rows.append(_row(f"fig11-brute-{diagram.case}", f"Fig. 11 {diagram.title.split(')')[0]}), section 6",
                         f"{_subject(diagram.title)}: lowest speed at which a run hunts, started from approximate "
                         f"periodic solutions as the paper describes (along the hunting mode; speed grid spacing "
                         f"{spacing:.3g} km/h)", "km/h", found["lowest_hunting_grid_kmh"], paper,
                         max(0.05 * paper, spacing), reason=CONTACT))
    return rows


def _fig11_offsets(study, continuation=None) -> list[HeadlineRow]:
    """The brute force from lateral offsets only; where the continuation (``fig11`` step) found a
    stable cycle well below the speeds at which these runs hunt, the offsets cannot reach it."""
    folds = {row.case: row.nonlinear_critical_kmh for row in continuation.summary()} if continuation else {}
    rows = []
    for diagram, case in zip(study.diagrams, study.summary()):
        if case.case not in ("passive-nofault", "passive-fault"):
            continue
        paper = case.paper_nonlinear_critical_kmh
        spacing = float(np.max(np.diff(diagram.speeds_kmh)))
        lowest, fold = case.lowest_hunting_grid_kmh, folds.get(case.case)
        largest = float(np.max(diagram.initial_amplitudes_m)) * 1e3
        verdict, note = None, ""
        if fold is not None and (lowest is None or lowest > fold + spacing):
            verdict = "not testable"
            note = (f"runs from lateral offsets up to {largest:.3g} mm do not reach the stable cycle that continuation "
                    f"finds from {fold:.4g} km/h up: the speed is the start's, not the bogie's")
        elif continuation is None:
            note = "the continuation step has not run: whether the offsets reach the cycle is not known"
        rows.append(_row(f"fig11-offsets-{case.case}", "Fig. 11 a, b (lateral offsets only)",
                         f"{_subject(case.title)}: lowest speed at which a run from a lateral offset hunts "
                         f"(brute force, speed grid spacing {spacing:.3g} km/h)", "km/h", lowest, paper,
                         max(0.05 * paper, spacing), verdict=verdict, note=note, reason=CONTACT))
    return rows


def _subject(title: str) -> str:
    """``"(b) uncontrolled, with fault"`` -> ``"uncontrolled, with fault"``."""
    return title.split(") ", 1)[-1]


#: Each step's reader of its headline numbers, from the step's result.
READERS: dict[str, Callable[[Any], list[HeadlineRow]]] = {
    "linear": _linear, "fig2-fig4": _design_maps, "fig3": _fronts, "fig5": _fig5, "fig6": _fig6, "fig7": _fig7,
    "fig8-speed": _fig8_speed, "fig8-conicity": _fig8_conicity, "fig8-yaw-damping": _fig8_yaw,
    "gain-choices": _gain_choices, "fig10": _fig10, "fig11": _fig11,
    "fig11-offsets": _fig11_offsets,
}


#: Steps whose rows also read other steps' results, by name.
NEEDS: dict[str, tuple[str, ...]] = {"fig5": ("fig5-wide-box",), "fig6": ("fig5-wide-box",),
                                     "fig10": ("gain-choices",), "fig11": ("gain-choices",),
                                     "fig11-offsets": ("fig11",)}


def headline_numbers(step: str, result: Result, others: Mapping[str, Result | None] | None = None
                     ) -> list[HeadlineRow]:
    """The rows of step ``step`` from its ``result`` (no rows for a step without numbers) and, for
    the steps of :data:`NEEDS`, from ``others``: the results of the steps it names (None for one
    that has not finished)."""
    reader = READERS.get(step)
    if reader is None:
        return []
    return reader(result, *((others or {}).get(name) for name in NEEDS.get(step, ())))
