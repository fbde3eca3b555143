"""The nonlinear bogie (paper section 6): saturated creep forces, contact geometry, flange contact.

The suspension, oscillators and control are those of the linear model; the wheel-rail forces are
computed per wheel from the creepages (linear Kalker coefficients, then the Shen-Hedrick-Elkins
saturation with the normal load ``axle_load / 2`` and ``friction_coefficient``), the rolling-radius
difference comes from a conicity polynomial or a table (:class:`ContactGeometry`), and the flange
is a dead-band spring. The control ``u(t) = -K_c z(t - tau)`` reads a buffer of past forces. The
fixed-step RK4 integration runs in C++ with the GIL released; :func:`simulate_many` spreads many
runs over all cores. See ``docs/nonlinear.md``.
"""

from __future__ import annotations

import dataclasses
import io
import math
from pathlib import Path
from typing import Literal, Sequence

import numpy as np

from bogie import _core
from bogie._internal.atomic import write_atomically
from bogie._internal.result import Result, new_axes, read_json
from bogie.linear.batch import is_empty_batch
from bogie._internal.inputs import (MAX_SPEED_KMH, MIN_SPEED_KMH, SPEED_RANGE_TEXT, check_speed_kmh, integer,
                           threads as thread_count)
from bogie._internal.units import kmh_to_ms
from bogie.linear.model import Configuration, core_configuration, gains_array, state_names
from bogie.linear.parameters import BogieParameters

Status = Literal["completed", "diverged", "flange_exceeded"]


@dataclasses.dataclass(frozen=True)
class ContactGeometry:
    """The half rolling-radius difference ``rho(y) = (r_left - r_right) / 2`` of a wheelset [m].

    Build it with :meth:`polynomial` (equivalent conicity ``lambda(y) = c0 + c1 y + c2 y^2 + ...``,
    ``rho = lambda(y) y``) or :meth:`table` (rolling-radius difference against lateral
    displacement, interpolated by a not-a-knot cubic spline). Without one, a simulation uses the
    parameters' ``equivalent_conicity + conicity_quadratic y^2``. Picklable (for the sweep engine).
    """

    conicity_coefficients: tuple[float, ...] = ()
    y_m: tuple[float, ...] = ()
    radius_difference_m: tuple[float, ...] = ()

    @classmethod
    def polynomial(cls, conicity_coefficients: Sequence[float]) -> "ContactGeometry":
        """``lambda(y) = sum_k c_k y^k`` (y in m; c_k in 1/m^k)."""
        geometry = cls(conicity_coefficients=tuple(float(c) for c in conicity_coefficients))
        geometry.core()  # validates
        return geometry

    @classmethod
    def table(cls, y_m: Sequence[float], radius_difference_m: Sequence[float]) -> "ContactGeometry":
        """A table of ``r_left - r_right`` [m] at strictly increasing lateral displacements [m]."""
        geometry = cls(y_m=tuple(float(v) for v in y_m), radius_difference_m=tuple(float(v) for v in radius_difference_m))
        geometry.core()
        return geometry

    @classmethod
    def from_csv(cls, path: str | Path) -> "ContactGeometry":
        """A two-column CSV file (header allowed): y [m], rolling-radius difference [m]."""
        try:
            data = np.loadtxt(path, delimiter=",", ndmin=2, comments="#", skiprows=_header_rows(path))
        except ValueError as error:
            raise ValueError(f"contact geometry file {path}: {error}") from error
        if data.shape[1] != 2:
            raise ValueError(f"contact geometry file {path} must have 2 columns (y [m], dr [m]), got {data.shape[1]}")
        return cls.table(data[:, 0], data[:, 1])

    def core(self) -> "_core.nonlinear.ContactGeometry":
        """The C++ geometry (validated)."""
        if self.y_m:
            return _core.nonlinear.ContactGeometry.table(np.asarray(self.y_m), np.asarray(self.radius_difference_m))
        return _core.nonlinear.ContactGeometry.polynomial(list(self.conicity_coefficients))

    def half_radius_difference(self, y_m: float | np.ndarray) -> np.ndarray:
        """``rho(y)`` [m] at lateral displacements ``y_m`` [m]."""
        return np.asarray(self.core().half_radius_difference(np.asarray(y_m, dtype=float)))

    @property
    def conicity_at_centre(self) -> float:
        """The equivalent conicity of the linear model, ``d rho / dy`` at ``y = 0`` [-]."""
        return float(self.core().conicity_at_centre())


def _header_rows(path: str | Path) -> int:
    first = Path(path).read_text(encoding="utf-8").lstrip().split("\n", 1)[0]
    try:
        [float(v) for v in first.split(",")]
        return 0
    except ValueError:
        return 1


@dataclasses.dataclass(frozen=True)
class Disturbance:
    """``d(t)`` of Eq. 1, a lateral track displacement [m] acting through ``w = [k_py, 0, k_py, ...]``.

    ``impulse``: ``amplitude_m`` for ``start_s <= t < start_s + duration_s``; ``sine``:
    ``amplitude_m sin(2 pi frequency_hz (t - start_s))`` for ``duration_s``; ``sampled``:
    ``samples_m`` at ``start_s + k sample_interval_s``, linear in between, 0 outside.
    """

    kind: Literal["none", "impulse", "sine", "sampled"] = "none"
    amplitude_m: float = 0.0
    start_s: float = 0.0
    duration_s: float = math.inf
    frequency_hz: float = 0.0
    samples_m: tuple[float, ...] = ()
    sample_interval_s: float = 0.0

    @classmethod
    def impulse(cls, amplitude_m: float, duration_s: float, start_s: float = 0.0) -> "Disturbance":
        """A pulse of ``amplitude_m`` [m] for ``duration_s`` [s] from ``start_s``."""
        return cls("impulse", amplitude_m=amplitude_m, duration_s=duration_s, start_s=start_s)

    @classmethod
    def sine(cls, amplitude_m: float, frequency_hz: float, duration_s: float = math.inf,
             start_s: float = 0.0) -> "Disturbance":
        """``amplitude_m sin(2 pi frequency_hz (t - start_s))`` [m] for ``duration_s`` [s]."""
        return cls("sine", amplitude_m=amplitude_m, frequency_hz=frequency_hz, duration_s=duration_s, start_s=start_s)

    @classmethod
    def sampled(cls, samples_m: Sequence[float], sample_interval_s: float, start_s: float = 0.0) -> "Disturbance":
        """Samples [m] every ``sample_interval_s`` [s] from ``start_s``, linear in between."""
        return cls("sampled", samples_m=tuple(float(v) for v in samples_m), sample_interval_s=sample_interval_s,
                   start_s=start_s)

    def core(self) -> "_core.nonlinear.Disturbance":
        """The C++ disturbance, validated (``ValueError`` naming a field out of range)."""
        kinds = dict(_core.nonlinear.DisturbanceKind.__members__)  # none, impulse, sine, sampled
        if self.kind not in kinds:
            raise ValueError(f"disturbance kind must be one of {sorted(kinds)}, got {self.kind!r}")
        d = _core.nonlinear.Disturbance()
        d.kind = kinds[self.kind]
        d.amplitude, d.start, d.duration = self.amplitude_m, self.start_s, self.duration_s
        d.frequency, d.sample_interval = self.frequency_hz, self.sample_interval_s
        d.samples = np.asarray(self.samples_m, dtype=float)
        _core.nonlinear.validate(d)
        return d

    def value(self, t_s: float | np.ndarray) -> np.ndarray:
        """``d(t)`` [m]."""
        return np.asarray(self.core().value(np.asarray(t_s, dtype=float)))


@dataclasses.dataclass(frozen=True)
class SimulationSettings:
    """Integration settings (SI): RK4 step, duration, kept samples, ramp, stop criteria."""

    step_s: float = 5e-4
    duration_s: float = 10.0
    decimation: int = 10          # keep every n-th step; 0 keeps none (amplitudes only)
    speed_rate_kmh_per_s: float = 0.0  # the speed changes by this per second (ramp test: < 0)
    flange_margin_m: float = 0.01      # stop when |y_w| > flange_clearance + this
    divergence_limit: float = 10.0     # stop when any state leaves +-this (m, rad, m/s, rad/s)
    window_s: float = 2.0              # amplitude windows at the end of the run

    def core(self) -> "_core.nonlinear.SimulationOptions":
        """The C++ options (the speed rate in m/s^2), validated (``ValueError`` naming a setting)."""
        o = _core.nonlinear.SimulationOptions()
        o.step, o.duration, o.decimation = self.step_s, self.duration_s, integer(self.decimation, "decimation", 0)
        o.speed_rate = kmh_to_ms(self.speed_rate_kmh_per_s)
        o.flange_margin, o.divergence_limit, o.window = self.flange_margin_m, self.divergence_limit, self.window_s
        _core.nonlinear.validate(o)
        return o


@dataclasses.dataclass(frozen=True)
class Simulation(Result):
    """One run: kept samples of every state (SI) and how it ended (``simulation.json`` holds the
    run without its samples, ``simulation.csv`` the samples, ``simulation.png`` y_w1 against time)."""

    FILE = "simulation.json"
    FIGURE = "simulation.png"

    speed_kmh: float
    delay_s: float
    gains: tuple[float, ...] | None
    status: Status
    end_time_s: float
    times_s: np.ndarray
    states: np.ndarray            # rows: samples; columns: state_names
    final_state: np.ndarray
    amplitude_m: float            # max |y_w1| over the last window
    previous_amplitude_m: float   # max |y_w1| over the window before it
    state_names: tuple[str, ...]
    speed_rate_kmh_per_s: float = 0.0
    final_history: np.ndarray | None = None  # u [N] at history_nodes before end_time_s (given an initial history)
    limit: "LimitCrossing | None" = None     # what stopped a run that did not complete
    forces_n: np.ndarray | None = None       # rows: samples; the actuators' delivered forces u_1, u_2 [N]
    peak_force_n: float = 0.0                # largest |u_i| at the run's steps [N]
    peak_stroke_m: float = 0.0               # largest |z_i|, oscillator relative to its mount, at the steps [m]
    window_peak_force_n: float = 0.0         # largest |u_i| at the steps of the last window [N]
    window_peak_stroke_m: float = 0.0        # largest |z_i| at the steps of the last window [m]

    @property
    def completed(self) -> bool:
        """True when the run reached its duration (no divergence, no flange limit)."""
        return self.status == "completed"

    def describe_end(self) -> str:
        """One line on how the run ended: its duration, or the time and the state that crossed a limit."""
        if self.limit is None:
            return f"completed {self.end_time_s:g} s"
        return f"{self.status} at t = {self.end_time_s:.4g} s: {self.limit}"

    def state(self, name: str) -> np.ndarray:
        """The kept samples of one state, by name (``"y_w1"``, ``"dy_f/dt"``, ...)."""
        try:
            return self.states[:, self.state_names.index(name)]
        except ValueError:
            raise ValueError(f"unknown state {name!r}; states: {', '.join(self.state_names)}") from None

    @property
    def speeds_kmh(self) -> np.ndarray:
        """The speed at each kept sample [km/h] (constant unless a ramp)."""
        return self.speed_kmh + self.speed_rate_kmh_per_s * self.times_s

    def save_csv(self, path: str | Path) -> None:
        """Time [s], every state (SI) and the actuators' forces ``u_1, u_2`` [N] when recorded, with
        a header naming them."""
        columns, names = [self.times_s, self.states], ["t_s", *self.state_names]
        if self.forces_n is not None:
            columns.append(self.forces_n)
            names.extend(FORCE_COLUMNS)
        text = io.StringIO()
        np.savetxt(text, np.column_stack(columns), delimiter=",", header=",".join(names), comments="")
        write_atomically(path, text.getvalue())

    @staticmethod
    def read_csv(path: str | Path) -> tuple[np.ndarray, np.ndarray, tuple[str, ...], np.ndarray | None]:
        """The times [s], the states (rows: samples), the state names and the actuators' forces [N]
        (None in a file without them) of :meth:`save_csv`'s file."""
        names = tuple(Path(path).read_text(encoding="utf-8").split("\n", 1)[0].split(",")[1:])
        data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2).reshape(-1, len(names) + 1)
        if names[-len(FORCE_COLUMNS):] != FORCE_COLUMNS:
            return data[:, 0], data[:, 1:], names, None
        count = len(names) - len(FORCE_COLUMNS)
        return data[:, 0], data[:, 1:count + 1], names[:count], data[:, count + 1:]

    def to_dict(self) -> dict:
        """Every field but the samples (they are in the CSV file), JSON-ready."""
        data = super().to_dict()
        del data["times_s"], data["states"], data["forces_n"]
        return data

    @classmethod
    def from_dict(cls, data: dict, times_s: np.ndarray | None = None, states: np.ndarray | None = None,
                  forces_n: np.ndarray | None = None) -> "Simulation":
        """The run of :meth:`to_dict`, with the samples given (none by default)."""
        count = len(data["state_names"])
        samples = {"times_s": np.zeros(0) if times_s is None else times_s,
                   "states": np.zeros((0, count)) if states is None else states, "forces_n": forces_n}
        return super().from_dict({**data, **samples})

    def write_files(self, folder: Path) -> None:
        """``simulation.csv``: the samples."""
        self.save_csv(folder / "simulation.csv")

    @classmethod
    def load(cls, folder: str | Path, name: str | None = None) -> "Simulation":
        """The run saved in ``folder``, its samples read back from its CSV file."""
        folder = Path(folder)
        times, states, _, forces = cls.read_csv(folder / "simulation.csv")
        return cls.from_dict(read_json(folder / (name or cls.FILE), cls), times, states, forces)

    def plot(self, ax=None):
        """y_w1 [mm] against time [s]; returns the figure."""
        figure, axes = new_axes(ax, size=(7, 3))
        axes[0, 0].plot(self.times_s, self.state("y_w1") * 1e3, lw=0.8)
        axes[0, 0].set_xlabel("time [s]")
        axes[0, 0].set_ylabel("y_w1 [mm]")
        axes[0, 0].set_title(f"{self.speed_kmh:g} km/h: {self.describe_end()}", fontsize=9)
        figure.tight_layout()
        return figure

    def rows(self) -> list[tuple[str, str]]:
        rows = [("speed", f"{self.speed_kmh:g} km/h"), ("end", self.describe_end()),
                ("amplitude", f"{self.amplitude_m * 1e3:.3f} mm (window before: {self.previous_amplitude_m * 1e3:.3f} mm)")]
        if self.gains is not None:
            rows.append(("actuators", describe_actuators(self.peak_force_n, self.peak_stroke_m, self.window_peak_force_n,
                                                         self.window_peak_stroke_m)))
        return rows + [("samples", f"{len(self.times_s)} of {len(self.state_names)} states")]


#: The CSV columns of the actuators' forces [N], after the states.
FORCE_COLUMNS = ("u_1", "u_2")


def describe_actuators(peak_force_n: float, peak_stroke_m: float, window_force_n: float | None = None,
                       window_stroke_m: float | None = None) -> str:
    """One line on the largest actuator force [N] and oscillator stroke [m] of a run (and of its
    last window, when given)."""
    text = f"peak force {peak_force_n / 1e3:.3f} kN, peak stroke {peak_stroke_m * 1e3:.3f} mm"
    if window_force_n is not None:
        text += f" (last window: {window_force_n / 1e3:.3f} kN, {window_stroke_m * 1e3:.3f} mm)"
    return text


@dataclasses.dataclass(frozen=True)
class LimitCrossing:
    """The state that crossed a stop limit, its value at the end of the run and the limit (SI)."""

    state: str
    value: float
    limit: float

    def __str__(self) -> str:
        return f"{self.state} = {self.value:.4g} beyond the limit {self.limit:.4g}"

    def to_dict(self) -> dict:
        """A JSON-ready form (a non-finite value as its text: JSON has no NaN)."""
        text = lambda x: x if math.isfinite(x) else str(x)  # noqa: E731
        return {"state": self.state, "value": text(self.value), "limit": text(self.limit)}

    @classmethod
    def from_dict(cls, data: dict) -> "LimitCrossing":
        """The crossing of :meth:`to_dict` (a non-finite value from its text)."""
        return cls(data["state"], float(data["value"]), float(data["limit"]))


def _limit_crossing(status: str, final_state: np.ndarray, names: Sequence[str], params: BogieParameters,
                    settings: SimulationSettings) -> LimitCrossing | None:
    """Which state stopped a run (the C++ core ends on the first step that crosses a limit)."""
    if status == "completed":
        return None
    if status == "flange_exceeded":
        wheelset = 0 if abs(final_state[0]) >= abs(final_state[2]) else 2
        return LimitCrossing(names[wheelset], float(final_state[wheelset]),
                             params.flange_clearance + settings.flange_margin_m)
    magnitude = np.where(np.isfinite(final_state), np.abs(final_state), np.inf)
    worst = int(np.argmax(magnitude))
    return LimitCrossing(names[worst], float(final_state[worst]), settings.divergence_limit)


#: The most memory the kept samples of one :func:`simulate_many` call may take [bytes].
MAX_KEPT_BYTES = 4 * 2**30
#: |R(h lambda)| of classical RK4, R(z) = 1 + z + z^2/2 + z^3/6 + z^4/24: a step is stable for a
#: decaying mode when |R| <= 1 (on the real axis up to h |lambda| = 2.785, on the imaginary 2.828).
_RK4_COEFFICIENTS = np.array([1 / 24, 1 / 6, 1 / 2, 1.0, 1.0])


def _rk4_unstable(step_s: float, eigenvalues: np.ndarray) -> bool:
    decaying = eigenvalues[eigenvalues.real < 0]
    return bool(np.any(np.abs(np.polyval(_RK4_COEFFICIENTS, step_s * decaying)) > 1.0 + 1e-12))


#: The linear spectra check_step has computed, by (bogie, speed [km/h], gains, configuration): a
#: continuation integrates the same cases hundreds of times (its Jacobians), and recomputing them
#: cost 13 % of a hunting branch. Emptied when it reaches SPECTRA_KEPT entries.
_SPECTRA: dict[tuple, np.ndarray] = {}
SPECTRA_KEPT = 4096


def _linear_spectra(keys: list[tuple], configuration: Configuration) -> np.ndarray:
    """The linear model's eigenvalues [rad/s] of every (bogie, speed [km/h], gains or None) key,
    concatenated: those not kept yet in one batch call (a few cases: no thread start-up)."""
    from bogie.linear.stability import eigenvalues

    missing = list(dict.fromkeys(key for key in keys if (*key, configuration) not in _SPECTRA))
    if missing:
        if len(_SPECTRA) + len(missing) > SPECTRA_KEPT:  # emptied: this call's kept keys are computed again
            _SPECTRA.clear()
            missing = list(dict.fromkeys(keys))
        gains = [g for _, _, g in missing]
        values = eigenvalues([p for p, _, _ in missing], np.array([v for _, v, _ in missing]),
                             None if gains[0] is None else np.array(gains), configuration, threads=1)
        for key, row in zip(missing, np.asarray(values).reshape(len(missing), -1)):
            _SPECTRA[(*key, configuration)] = row
    return np.concatenate([_SPECTRA[(*key, configuration)] for key in keys])


def check_step(params: Sequence[BogieParameters], speeds_kmh: np.ndarray, gain_rows: np.ndarray,
               settings: SimulationSettings, configuration: Configuration = "with_oscillators") -> None:
    """``ValueError`` before any run when the RK4 step is too large for the model's fastest mode.

    The inputs broadcast as in :func:`simulate_many`. The estimate is the linear model's spectrum
    (creep forces unsaturated, their stiffest) at each run's first and last speed, with the control
    undelayed, plus the flange spring as an undamped oscillator of the wheelset and the end stop's
    of an oscillator that has one: saturation only softens the contact, so a refused step would make
    decaying motion grow. The message gives the
    largest stable step.

    Parameters
    ----------
    params : sequence of BogieParameters
        The bogie of each run (one, or one per run).
    speeds_kmh : ndarray
        The runs' start speeds [km/h], 1-D (one, or one per run).
    gain_rows : ndarray
        Gains ``(n, 4)``: k1, k3 [N/m] on the relative displacement, k2, k4 [N s/m] on the absolute
        velocity; ``(0, 4)``: no feedback.
    settings : SimulationSettings
        The step [s], and the duration [s] and speed rate [km/h per s] that give the last speed.
    configuration : {"with_oscillators", "passive"}
        ``"with_oscillators"`` (default): the two oscillators attached; ``"passive"``: the bogie of 6
        DOF without them, which takes no gains. The rule of :mod:`bogie.linear.control`.

    Returns
    -------
    None
        When the step is stable for every run.

    Raises
    ------
    ValueError
        ``settings.step_s`` too large (the message gives the largest stable step [s]); and the checks
        of :func:`bogie.linear.stability.eigenvalues` on the inputs.

    Examples
    --------
    >>> import numpy as np
    >>> from bogie import BogieParameters
    >>> check_step([BogieParameters()], np.array([350.0]), np.zeros((0, 4)), SimulationSettings(step_s=0.05))
    Traceback (most recent call last):
    ...
    ValueError: step_s = 0.05 s is too large for this model: ... the largest stable step is 0.0083 s ...
    """
    n = max(len(params), speeds_kmh.size, gain_rows.shape[0], 1)
    index = np.arange(n)
    pick = lambda count: index if count > 1 else np.zeros(n, dtype=int)  # noqa: E731 - broadcasting
    p_index, s_index, g_index = pick(len(params)), pick(speeds_kmh.size), pick(gain_rows.shape[0])
    rows = sorted({(p, s, g) for p, s, g in zip(p_index, s_index, g_index)})
    ramp = settings.speed_rate_kmh_per_s * settings.duration_s
    # The cases once each, the runs' bogies told apart by identity first: hashing a BogieParameters
    # costs more than the check itself, and a batch's runs often share one.
    cases = {}
    for p, s, g in rows:
        gains = tuple(float(k) for k in gain_rows[g]) if gain_rows.shape[0] else None
        for speed in (float(speeds_kmh[s]), float(speeds_kmh[s]) + ramp):
            cases.setdefault((id(params[p]), speed, gains), (params[p], speed, gains))
    spectrum = _linear_spectra(list(cases.values()), configuration)
    springs = [1j * math.sqrt((p.primary_lateral_stiffness + p.flange_stiffness) / p.wheelset_mass) for p in params]
    if configuration == "with_oscillators":  # an end stop stiffens the oscillator beyond its stroke
        springs += [1j * math.sqrt((p.oscillator_stiffness + p.end_stop_stiffness) / p.oscillator_mass)
                    for p in params if math.isfinite(p.oscillator_stroke)]
    spectrum = np.concatenate([spectrum, np.array(springs) - 1e-12])
    if not _rk4_unstable(settings.step_s, spectrum):
        return
    low, high = 0.0, settings.step_s
    for _ in range(60):  # the largest stable step, by bisection
        middle = 0.5 * (low + high)
        low, high = (low, middle) if _rk4_unstable(middle, spectrum) else (middle, high)
    fastest = float(np.max(np.abs(spectrum)))
    raise ValueError(f"step_s = {settings.step_s:g} s is too large for this model: its fastest mode (|lambda| = "
                     f"{fastest:.4g} 1/s, linear model with the flange spring and end stops) makes RK4 grow motion "
                     "that decays; "
                     f"the largest stable step is {low:.3g} s (a quarter of it for accuracy)")


def _check_ramp(speed_kmh: float, settings: SimulationSettings) -> None:
    """``ValueError`` when a ramp leaves the model's speed range before the run ends."""
    final = speed_kmh + settings.speed_rate_kmh_per_s * settings.duration_s
    if not MIN_SPEED_KMH <= final <= MAX_SPEED_KMH:
        raise ValueError(f"speed_rate_kmh_per_s = {settings.speed_rate_kmh_per_s:g} km/h per s brings the speed from "
                         f"{speed_kmh:g} to {final:g} km/h by the end of the run: it must stay in {SPEED_RANGE_TEXT}")


def check_memory(runs: int, state_count: int, settings: SimulationSettings) -> None:
    """``ValueError`` naming the size when the kept samples of ``runs`` runs exceed ``MAX_KEPT_BYTES``.

    Parameters
    ----------
    runs : int
        The number of runs of one call.
    state_count : int
        States per run (16, or 12 for the passive bogie).
    settings : SimulationSettings
        The step [s], duration [s] and decimation that give the kept samples (none with decimation 0).

    Returns
    -------
    None
        When the samples fit in ``MAX_KEPT_BYTES`` (4 GiB).

    Raises
    ------
    ValueError
        The samples would exceed ``MAX_KEPT_BYTES``; the message gives their size [GiB].

    Examples
    --------
    >>> check_memory(100, 16, SimulationSettings())
    >>> check_memory(100000, 16, SimulationSettings(duration_s=100.0))
    Traceback (most recent call last):
    ...
    ValueError: the kept samples of 100000 run(s) would take 283.2 GiB (limit 4 GiB): ...
    """
    if settings.decimation == 0:
        return
    samples = int(round(settings.duration_s / settings.step_s)) // settings.decimation + 2
    needed = runs * samples * (state_count + 1 + len(FORCE_COLUMNS)) * 8  # time, states, forces
    if needed > MAX_KEPT_BYTES:
        raise ValueError(f"the kept samples of {runs} run(s) would take {needed / 2**30:.1f} GiB (limit "
                         f"{MAX_KEPT_BYTES / 2**30:.0f} GiB): {samples} samples of {state_count} states each; raise "
                         f"decimation (now {settings.decimation}) or step_s, or shorten duration_s")


def initial_state(configuration: str, wheelset_lateral_m: float = 0.0, **values: float) -> np.ndarray:
    """A state vector at rest with the front wheelset displaced by ``wheelset_lateral_m`` [m].

    Other states by name (``initial_state("passive", 0.004, y_f=0.001)``).

    Parameters
    ----------
    configuration : {"with_oscillators", "passive"}
        The model: 16 states with the oscillators, 12 without.
    wheelset_lateral_m : float
        ``y_w1``, the front wheelset's lateral displacement [m].
    **values : float
        Other states by name (see :func:`state_names`), in SI units (m, rad, m/s, rad/s).

    Returns
    -------
    ndarray
        The state ``x = [y; dy/dt]``, ``(16,)`` or ``(12,)``.

    Raises
    ------
    ValueError
        An unknown configuration or state name.

    Examples
    --------
    >>> initial_state("passive", 0.004, y_f=0.001).tolist()
    [0.004, 0.0, 0.0, 0.0, 0.001, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
    """
    names = state_names(configuration)
    x = np.zeros(len(names))
    x[0] = wheelset_lateral_m
    for name, value in values.items():
        if name not in names:
            raise ValueError(f"unknown state {name!r}; states: {', '.join(names)}")
        x[names.index(name)] = value
    return x


def simulate_many(
    params: BogieParameters | Sequence[BogieParameters],
    speeds_kmh: float | Sequence[float],
    initial_states: np.ndarray,
    gains: Sequence[float] | np.ndarray | None = None,
    delays_s: float | Sequence[float] = 0.0,
    geometry: ContactGeometry | None = None,
    disturbance: Disturbance | None = None,
    settings: SimulationSettings | None = None,
    threads: int = 0,
    initial_histories: np.ndarray | None = None,
    configuration: Configuration = "with_oscillators",
) -> list[Simulation]:
    """Many runs in one C++ call over all cores (GIL released).

    ``params``, ``speeds_kmh``, ``gains`` (``(4,)`` or ``(n, 4)``; ``None``: no feedback),
    ``delays_s`` and ``initial_states`` (``(n_states,)`` or ``(n, n_states)``) broadcast against
    each other; ``configuration`` says whether the oscillators are attached (``"passive"``: the
    bogie without them, which takes no gains; see :mod:`bogie.linear.control`). The delayed control's
    history before ``t = 0`` is the force of the initial state, or ``initial_histories``: the actuator
    forces ``u1, u2`` [N] at :func:`history_nodes` (``(nodes, 2)`` or ``(n, nodes, 2)``); each run then
    returns its ``final_history`` at the same nodes. Bad input raises ``ValueError`` naming it.

    Parameters
    ----------
    params : BogieParameters or sequence of BogieParameters
        The bogie, or one per run.
    speeds_kmh : float or sequence of float
        Start speeds [km/h], one or one per run; in [1, 1500] km/h, also at the end of a ramp.
    initial_states : ndarray
        Initial states ``x = [y; dy/dt]`` (SI, see :func:`state_names`), one or one row per run.
    gains : sequence of 4 float or ndarray, optional
        ``[k1, k2, k3, k4]``: k1, k3 [N/m] on the relative displacement, k2, k4 [N s/m] on the
        absolute velocity; ``(n, 4)`` for one row per run. ``None`` (default): no feedback, the same
        loop as zero gains.
    delays_s : float or sequence of float
        The feedback's delay [s], one or one per run; >= 0, and a delay needs gains.
    geometry : ContactGeometry, optional
        The contact geometry (default: the parameters' conicity polynomial).
    disturbance : Disturbance, optional
        The track's lateral displacement ``d(t)`` [m] (default: none).
    settings : SimulationSettings, optional
        Step [s], duration [s], decimation, speed ramp [km/h per s], stop limits, windows [s].
    threads : int
        Threads of the C++ batch; 0 (default): all cores.
    initial_histories : ndarray, optional
        The actuator forces ``u1, u2`` [N] before ``t = 0`` at :func:`history_nodes` (delayed runs).
    configuration : {"with_oscillators", "passive"}
        ``"with_oscillators"`` (default): the two oscillators attached; ``"passive"``: the bogie of 6
        DOF without them, which takes no gains. The rule of :mod:`bogie.linear.control`.

    Returns
    -------
    list of Simulation
        One run per case (empty when a batch input is empty): kept samples [SI], status, end time
        [s], the amplitudes max ``|y_w1|`` [m] of the last two windows.

    Raises
    ------
    ValueError
        ``params`` that are not ``BogieParameters``; a speed, or a ramp's end speed, outside
        [1, 1500] km/h; bad gains; a negative or non-finite delay, or a delay without gains; initial
        states of the wrong size or not finite; batch sizes that do not broadcast; histories of the
        wrong shape, or without a delay; a setting, geometry or disturbance out of its range; an RK4
        step too large (:func:`check_step`); kept samples above 4 GiB (:func:`check_memory`); an
        unknown configuration or gains with ``"passive"``; ``threads`` outside [0, 4096].

    Examples
    --------
    >>> from bogie import PAPER_GAINS, BogieParameters
    >>> runs = simulate_many(BogieParameters(), [300.0, 400.0], initial_state("with_oscillators", 0.003),
    ...                      PAPER_GAINS, [0.0, 0.015], settings=SimulationSettings(duration_s=1.0))
    >>> [(run.speed_kmh, run.delay_s, run.describe_end()) for run in runs]
    [(300.0, 0.0, 'completed 1 s'), (400.0, 0.015, 'completed 1 s')]
    """
    param_list = [params] if isinstance(params, BogieParameters) else list(params)
    speeds = np.atleast_1d(np.asarray(speeds_kmh, dtype=float))
    gain_rows = gains_array(gains)
    delays = np.atleast_1d(np.asarray(delays_s, dtype=float))
    states = np.atleast_2d(np.asarray(initial_states, dtype=float))
    settings = settings or SimulationSettings()
    histories = np.zeros((0, 4))
    if initial_histories is not None:
        histories = np.asarray(initial_histories, dtype=float)
        if histories.ndim not in (2, 3) or histories.shape[-1] != 2:
            raise ValueError(f"initial_histories must have shape (nodes, 2) or (n, nodes, 2), got {histories.shape}")
        histories = histories.reshape(-1 if histories.ndim == 3 else 1, 2 * histories.shape[-2])
    settings.core()  # validates the settings before the checks below use them
    if is_empty_batch(param_list, speeds, gains, delays) or states.shape[0] == 0:
        return []
    for speed in speeds:
        _check_ramp(check_speed_kmh(speed), settings)
    check_step(param_list, speeds, gain_rows, settings, configuration)
    check_memory(max(len(param_list), speeds.size, gain_rows.shape[0], delays.size, states.shape[0]),
                 len(state_names(configuration)), settings)
    raw = _core.nonlinear.simulate_batch(
        [p._core for p in param_list], kmh_to_ms(speeds), gain_rows, core_configuration(configuration),
        delays, states, geometry.core() if geometry is not None else None,
        (disturbance or Disturbance()).core(), settings.core(), thread_count(threads), histories)
    names = state_names(configuration)
    out = []
    for i, r in enumerate(raw):
        pick = lambda a: a[0] if len(a) == 1 else a[i]  # noqa: E731 - broadcasting
        # The result's arrays are read-only views into the C++ result: copied, a Simulation owns
        # writeable arrays as it always has.
        final_state, status = np.array(r.final_state), r.status.name
        out.append(Simulation(
            speed_kmh=float(pick(speeds)), delay_s=float(pick(delays)),
            gains=None if gain_rows.shape[0] == 0 else tuple(float(g) for g in pick(gain_rows)),
            status=status, end_time_s=float(r.end_time), times_s=np.array(r.times),
            states=np.array(r.states), final_state=final_state,
            amplitude_m=float(r.amplitude), previous_amplitude_m=float(r.previous_amplitude),
            state_names=names, speed_rate_kmh_per_s=settings.speed_rate_kmh_per_s,
            final_history=np.array(r.final_history) if initial_histories is not None else None,
            limit=_limit_crossing(status, final_state, names, pick(param_list), settings),
            forces_n=np.array(r.forces), peak_force_n=float(r.peak_force), peak_stroke_m=float(r.peak_stroke),
            window_peak_force_n=float(r.window_peak_force), window_peak_stroke_m=float(r.window_peak_stroke)))
    return out


def history_nodes(delay_s: float, count: int) -> np.ndarray:
    """The times [s] of a control history, from 0 down to ``-delay_s`` (Chebyshev points).

    ``theta_j = -tau (1 - cos(j pi / (count - 1))) / 2``; the values between are their interpolant.

    Parameters
    ----------
    delay_s : float
        The delay tau [s], > 0.
    count : int
        The number of nodes, >= 2.

    Returns
    -------
    ndarray
        The ``count`` times [s], from 0 to ``-delay_s``.

    Raises
    ------
    ValueError
        A delay not > 0, or fewer than 2 nodes.

    Examples
    --------
    >>> history_nodes(0.015, 3).round(6).tolist()
    [-0.0, -0.0075, -0.015]
    """
    return np.asarray(_core.nonlinear.history_nodes(float(delay_s), int(count)))


def simulate(
    params: BogieParameters,
    speed_kmh: float,
    initial: np.ndarray | float = 0.005,
    gains: Sequence[float] | None = None,
    delay_s: float = 0.0,
    geometry: ContactGeometry | None = None,
    disturbance: Disturbance | None = None,
    settings: SimulationSettings | None = None,
    configuration: Configuration = "with_oscillators",
) -> Simulation:
    """One run of the nonlinear bogie at ``speed_kmh`` [km/h].

    ``initial``: a full state vector, or a front-wheelset lateral displacement [m] (the rest at
    rest). ``gains=None`` is no feedback; with gains the control acts with delay ``delay_s`` [s]
    (the history before t = 0 is the initial state). ``configuration="passive"`` is the bogie
    without the oscillators (see :mod:`bogie.linear.control`).

    Parameters
    ----------
    params : BogieParameters
        The bogie.
    speed_kmh : float
        Vehicle speed [km/h] (at the start of a ramp), in [1, 1500] km/h.
    initial : ndarray or float
        The initial state (SI, see :func:`state_names`), or ``y_w1`` [m].
    gains : sequence of 4 float, optional
        ``[k1, k2, k3, k4]``: k1, k3 [N/m] on the relative displacement, k2, k4 [N s/m] on the
        absolute velocity. ``None`` (default): no feedback, the same loop as zero gains.
    delay_s : float
        The feedback's delay [s], >= 0; a delay needs gains.
    geometry : ContactGeometry, optional
        The contact geometry (default: the parameters' conicity polynomial).
    disturbance : Disturbance, optional
        The track's lateral displacement ``d(t)`` [m] (default: none).
    settings : SimulationSettings, optional
        Step [s], duration [s], decimation, speed ramp [km/h per s], stop limits, windows [s].
    configuration : {"with_oscillators", "passive"}
        ``"with_oscillators"`` (default): the two oscillators attached; ``"passive"``: the bogie of 6
        DOF without them, which takes no gains. The rule of :mod:`bogie.linear.control`.

    Returns
    -------
    Simulation
        The kept samples [SI], how the run ended (status, end time [s], the state that crossed a
        limit) and the amplitudes max ``|y_w1|`` [m] of the last two windows.

    Raises
    ------
    ValueError
        As :func:`simulate_many`.

    Examples
    --------
    >>> from bogie import PAPER_GAINS, BogieParameters
    >>> run = simulate(BogieParameters().with_yaw_damper_fault(), 350.0, 0.003, PAPER_GAINS, 0.015,
    ...                settings=SimulationSettings(duration_s=1.0))
    >>> run.describe_end(), run.states.shape
    ('completed 1 s', (201, 16))
    """
    x0 = initial_state(configuration, float(initial)) if np.ndim(initial) == 0 else np.asarray(initial, dtype=float)
    return simulate_many(params, speed_kmh, x0, gains, delay_s, geometry, disturbance, settings,
                         configuration=configuration)[0]


def wheel_rail_rhs(params: BogieParameters, speed_kmh: float, state: np.ndarray, gains: Sequence[float] | None = None,
                   geometry: ContactGeometry | None = None,
                   configuration: Configuration = "with_oscillators") -> np.ndarray:
    """``dx/dt`` of the (undelayed) nonlinear model at one state, from the C++ core (SI).

    Parameters
    ----------
    params : BogieParameters
        The bogie.
    speed_kmh : float
        Vehicle speed [km/h], in [1, 1500] km/h.
    state : ndarray
        The state ``x = [y; dy/dt]`` (SI, see :func:`state_names`): 16 entries, or 12 for ``"passive"``.
    gains : sequence of 4 float, optional
        ``[k1, k2, k3, k4]``: k1, k3 [N/m] on the relative displacement, k2, k4 [N s/m] on the
        absolute velocity, undelayed. ``None`` (default): no feedback, the same loop as zero gains.
    geometry : ContactGeometry, optional
        The contact geometry (default: the parameters' conicity polynomial).
    configuration : {"with_oscillators", "passive"}
        ``"with_oscillators"`` (default): the two oscillators attached; ``"passive"``: the bogie of 6
        DOF without them, which takes no gains. The rule of :mod:`bogie.linear.control`.

    Returns
    -------
    ndarray
        ``dx/dt`` (SI: m/s, rad/s, m/s^2, rad/s^2), the size of ``state``.

    Raises
    ------
    ValueError
        An unknown configuration or gains with ``"passive"``; a state of the wrong size; a speed
        outside [1, 1500] km/h; bad gains; an invalid geometry.

    Examples
    --------
    >>> from bogie import BogieParameters
    >>> state = initial_state("with_oscillators", 0.001)
    >>> rate = wheel_rail_rhs(BogieParameters().with_yaw_damper_fault(), 350.0, state)
    >>> rate.shape, round(float(rate[8]), 3)
    ((16,), -5.263)
    """
    configuration = core_configuration(configuration)
    core_geometry = (geometry.core() if geometry is not None
                     else _core.nonlinear.ContactGeometry.from_parameters(params._core))
    g = np.zeros(0) if gains is None else gains_array(gains)[0]
    return np.asarray(_core.nonlinear.nonlinear_derivative(params._core, configuration, core_geometry, g, 0.0,
                                                           np.asarray(state, dtype=float), kmh_to_ms(speed_kmh),
                                                           np.zeros(2), 0.0))


__all__ = ["FORCE_COLUMNS", "ContactGeometry", "Disturbance", "LimitCrossing", "Simulation", "SimulationSettings",
           "check_memory", "check_step", "describe_actuators", "history_nodes", "initial_state",
           "simulate", "simulate_many", "state_names", "wheel_rail_rhs"]
