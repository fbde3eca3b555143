"""The controlled and passive cases of the paper's nonlinear study (Figs. 10 and 11).

Every case runs at the faulty state unless its name says ``nofault``. Gains: the paper's published
gains (1858 N/m, 40,630 N s/m) for 5 Hz / 0.5; for the harder oscillators, whose gains the paper does
not give, the Eq. 13 design at 350 km/h without delay (:func:`bogie.design.select_gains`). The
delayed cases use the same gains as the undelayed ones: the delay is a flaw of the implementation,
not a design condition (as in the paper's Figs. 9-11).
"""

from __future__ import annotations

import dataclasses
from typing import Sequence

from bogie.linear.control import Control
from bogie.linear.model import PAPER_GAINS, Configuration
from bogie.linear.parameters import BogieParameters

#: The paper's nonlinear critical speeds [km/h] (section 6, Fig. 11), by case family.
PAPER_NONLINEAR_CRITICAL_KMH = {
    "passive-nofault": 420.0,
    "passive-fault": 310.0,
    "5hz-0ms": 400.0,
    "5hz-15ms": 360.0,
    "harder-0ms": 663.0,
    "harder-15ms": 450.0,
}
DESIGN_SPEED_KMH = 350.0


@dataclasses.dataclass(frozen=True)
class NonlinearCase:
    """One condition: the bogie (fault state, oscillator or none), the feedback gains and delay.

    A case without an oscillator is the passive bogie; a case with one is controlled, and gets its
    gains from :func:`with_gains` (its :attr:`control` needs them)."""

    name: str
    title: str
    fault: bool
    oscillator: tuple[float, float] | None  # (f_o [Hz], xi_o [-]); None: no oscillators, no control
    delay_s: float = 0.0
    gains: tuple[float, float, float, float] | None = None

    @property
    def control(self) -> Control:
        """What acts on the bogie: :meth:`Control.passive` without an oscillator, else the feedback
        with the case's gains and delay (``ValueError`` for a case without its gains yet)."""
        if self.oscillator is None:
            return Control.passive()
        require_gains([self])
        return Control.feedback(self.gains, self.delay_s)

    @property
    def configuration(self) -> Configuration:
        """The model of :attr:`control`: ``"passive"`` or ``"with_oscillators"``."""
        return self.control.configuration

    def params(self, base: BogieParameters) -> BogieParameters:
        """The case's parameters: ``base`` with its fault state and oscillator suspension."""
        params = base.with_yaw_damper_fault(self.fault)
        if self.oscillator is not None:
            params = params.replace(oscillator_frequency=self.oscillator[0], oscillator_damping_ratio=self.oscillator[1])
        return params

    def linear_critical_speed(self, base: BogieParameters, speed_range_kmh: tuple[float, float] = (20.0, 1000.0)):
        """The case's linear critical speed (:class:`bogie.linear.stability.CriticalSpeed`; by the CTA
        with its delay)."""
        from bogie.linear.stability import critical_speed

        control = self.control
        return critical_speed(self.params(base), control.gains, control.configuration, speed_range_kmh=speed_range_kmh,
                              delay_s=control.delay_s or None)

    @property
    def paper_nonlinear_critical_kmh(self) -> float | None:
        """The paper's nonlinear critical speed for this case's family, if it reports one [km/h]
        (its controlled cases are of the faulty bogie)."""
        milliseconds = round(self.delay_s * 1e3)
        if self.oscillator is None:
            family = self.name
        elif not self.fault:
            family = ""
        elif self.oscillator == (5.0, 0.5):
            family = f"5hz-{milliseconds}ms"
        elif self.oscillator[1] == 0.5 and self.oscillator[0] > 5.0:
            family = f"harder-{milliseconds}ms"
        else:
            family = ""
        return PAPER_NONLINEAR_CRITICAL_KMH.get(family)


def _controlled(frequency_hz: float, damping_ratio: float, delay_s: float, title: str) -> NonlinearCase:
    name = f"{frequency_hz:g}hz-{damping_ratio:g}-{round(delay_s * 1e3)}ms"
    return NonlinearCase(name, title, True, (float(frequency_hz), float(damping_ratio)), float(delay_s))


def figure_10_cases() -> list[NonlinearCase]:
    """Fig. 10 at 350 km/h: (a) passive without and with fault; (b) 5 Hz / 0.5 at 0 and 15 ms; (c) 9 Hz / 0.9 at 15 ms.

    Returns
    -------
    list of NonlinearCase
        The five cases; the controlled ones have no gains yet (see :func:`with_gains`).

    Examples
    --------
    >>> [case.name for case in figure_10_cases()]
    ['passive-nofault', 'passive-fault', '5hz-0.5-0ms', '5hz-0.5-15ms', '9hz-0.9-15ms']
    """
    return [
        NonlinearCase("passive-nofault", "(a) uncontrolled, without fault", False, None),
        NonlinearCase("passive-fault", "(a) uncontrolled, with fault", True, None),
        _controlled(5.0, 0.5, 0.0, "(b) 5 Hz / 0.5, 0 ms"),
        _controlled(5.0, 0.5, 0.015, "(b) 5 Hz / 0.5, 15 ms"),
        _controlled(9.0, 0.9, 0.015, "(c) 9 Hz / 0.9, 15 ms"),
    ]


def figure_11_cases(harder_hz: Sequence[float] = (7.0, 9.0)) -> list[NonlinearCase]:
    """Fig. 11: (a, b) passive without and with fault; (c, d) 5 Hz / 0.5 at 0 and 15 ms; (e, f) a harder oscillator.

    The harder oscillator / 0.5 at 0 and 15 ms, for each frequency of ``harder_hz`` (the paper's
    caption says 7 Hz, its text 9 Hz).

    Parameters
    ----------
    harder_hz : sequence of float
        The harder oscillators' frequencies f_o [Hz].

    Returns
    -------
    list of NonlinearCase
        Four cases and two per harder frequency; the controlled ones have no gains yet (see
        :func:`with_gains`).

    Examples
    --------
    >>> [case.name for case in figure_11_cases(harder_hz=(9.0,))]
    ['passive-nofault', 'passive-fault', '5hz-0.5-0ms', '5hz-0.5-15ms', '9hz-0.5-0ms', '9hz-0.5-15ms']
    """
    cases = [
        NonlinearCase("passive-nofault", "(a) uncontrolled, without fault", False, None),
        NonlinearCase("passive-fault", "(b) uncontrolled, with fault", True, None),
        _controlled(5.0, 0.5, 0.0, "(c) 5 Hz / 0.5, 0 ms"),
        _controlled(5.0, 0.5, 0.015, "(d) 5 Hz / 0.5, 15 ms"),
    ]
    for f in harder_hz:
        cases.append(_controlled(f, 0.5, 0.0, f"(e) {f:g} Hz / 0.5, 0 ms"))
        cases.append(_controlled(f, 0.5, 0.015, f"(f) {f:g} Hz / 0.5, 15 ms"))
    return cases


def with_gains(cases: Sequence[NonlinearCase], base: BogieParameters, threads: int = 0) -> list[NonlinearCase]:
    """The cases with their gains: the paper's at 5 Hz / 0.5 (faulty bogie), else the Eq. 13 design.

    The design is :func:`bogie.design.select_gains` at 350 km/h without delay, one per fault state
    and oscillator, shared by its delayed case. Passive cases and cases with gains are kept as they
    are.

    Parameters
    ----------
    cases : sequence of NonlinearCase
        The cases.
    base : BogieParameters
        The bogie the cases change (fault state, oscillator suspension).
    threads : int
        Threads of the design's batch calls; 0 (default): all cores.

    Returns
    -------
    list of NonlinearCase
        The cases in their order, each controlled one with gains ``[k1, k2, k3, k4]`` (k1, k3 [N/m],
        k2, k4 [N s/m]).

    Raises
    ------
    ValueError
        An oscillator suspension out of its parameter range.

    Examples
    --------
    >>> from bogie import BogieParameters
    >>> cases = select_cases(figure_10_cases(), ["passive-fault", "5hz-0.5-15ms"])
    >>> [case.gains for case in with_gains(cases, BogieParameters())]
    [None, (1858.0, 40630.0, 1858.0, 40630.0)]
    """
    from bogie.design.eq13 import select_gains

    # By (fault, oscillator): the design depends on both; the paper's gains are for the faulty bogie.
    designs: dict[tuple[bool, tuple[float, float]], tuple[float, ...]] = {(True, (5.0, 0.5)): tuple(PAPER_GAINS)}
    out = []
    for case in cases:
        if case.oscillator is None or case.gains is not None:
            out.append(case)
            continue
        key = (case.fault, case.oscillator)
        if key not in designs:
            design = select_gains(case.params(base), DESIGN_SPEED_KMH, threads=threads, method="gradient")
            designs[key] = design.gains
        out.append(dataclasses.replace(case, gains=designs[key]))
    return out


def require_gains(cases: Sequence[NonlinearCase]) -> None:
    """``ValueError`` for a case with an oscillator but no gains (see :func:`with_gains`).

    Parameters
    ----------
    cases : sequence of NonlinearCase
        The cases to check.

    Returns
    -------
    None
        When every case with an oscillator has gains.

    Raises
    ------
    ValueError
        The first case with an oscillator but no gains.

    Examples
    --------
    >>> require_gains(figure_10_cases())
    Traceback (most recent call last):
    ...
    ValueError: case 5hz-0.5-0ms has an oscillator but no gains: use bogie.nonlinear.cases.with_gains
    """
    for case in cases:
        if case.oscillator is not None and case.gains is None:
            raise ValueError(f"case {case.name} has an oscillator but no gains: use bogie.nonlinear.cases.with_gains")


def select_cases(cases: Sequence[NonlinearCase], names: Sequence[str] | None) -> list[NonlinearCase]:
    """The cases named (all when ``names`` is empty); ``ValueError`` for an unknown name.

    Parameters
    ----------
    cases : sequence of NonlinearCase
        The cases to choose from.
    names : sequence of str or None
        The names wanted, in the order wanted; ``None`` or empty: every case.

    Returns
    -------
    list of NonlinearCase
        The cases named.

    Raises
    ------
    ValueError
        An unknown name (the message lists the known ones).

    Examples
    --------
    >>> [case.title for case in select_cases(figure_10_cases(), ["passive-fault"])]
    ['(a) uncontrolled, with fault']
    """
    if not names:
        return list(cases)
    known = {c.name: c for c in cases}
    unknown = [n for n in names if n not in known]
    if unknown:
        raise ValueError(f"unknown case(s) {unknown}; cases: {', '.join(known)}")
    return [known[n] for n in names]
