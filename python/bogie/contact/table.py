"""The contact table of a wheelset on a track: for every lateral displacement, the contact points,
rolling radii and their difference, contact angles and roll; the jumps of the contact point and
where flange contact begins (:func:`contact_table`, a :class:`ContactTable`)."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path
from typing import Sequence

import numpy as np

from bogie._internal.result import Result, new_axes
from bogie._internal.units import metres_and_mm
from bogie.contact.conicity import (REFERENCE_AMPLITUDE_M, ConicityCurve, RollingRadiusDifference, conicity_curve,
                                    equivalent_conicity)
from bogie.contact.geometry import (FLANGE_CONTACT_ANGLE_RAD, WheelsetOnTrack, find_jumps, placed_curves,
                                    solve_contact)
from bogie.linear.parameters import BogieParameters
from bogie.nonlinear.simulation import ContactGeometry

#: The default table: +-10 mm in 0.01 mm steps [m]; the least half range, and the most rows.
HALF_RANGE_M, STEP_M = 0.010, 1e-5
MIN_HALF_RANGE_M, MAX_ROWS = 0.006, 60001
#: The half range of a table for the nonlinear model [m]: beyond where a run stops (the flange
#: clearance, at most 10 mm on real profiles, plus SimulationSettings.flange_margin_m, 10 mm), so
#: its spline is never extrapolated.
MODEL_HALF_RANGE_M = 0.020
#: Rows per block of the search (its global search holds rows x wheel points at once).
BLOCK_ROWS = 2001
#: Displacements whose contact points the figure marks [m].
MARKED_M = (0.0, 0.002, 0.004, 0.006, 0.008)
_COLUMNS = ("roll_rad", "axle_height_m", "wheel_left_m", "wheel_right_m", "rail_left_m", "rail_right_m",
            "lateral_left_m", "lateral_right_m", "height_left_m", "height_right_m", "radius_left_m",
            "radius_right_m", "angle_left_rad", "angle_right_rad")


@dataclasses.dataclass(frozen=True)
class ContactJump:
    """A jump of one side's contact point between two neighbouring displacements [m]: from where
    to where on the wheel and on the rail (each in its own lateral coordinate), and the largest gap
    between wheel and rail between the two points (what separates them) [m]."""

    side: str
    y_before_m: float
    y_after_m: float
    wheel_from_m: float
    wheel_to_m: float
    rail_from_m: float
    rail_to_m: float
    separation_m: float


@dataclasses.dataclass(frozen=True)
class ContactTable(Result):
    """The rigid contact of a wheelset on a track against its lateral displacement ``y_m`` [m]
    (positive to the left, no yaw). Per side (left, right): the contact point on the wheel
    (``wheel_*_m``, from its taping line, positive toward its field side) and on the rail
    (``rail_*_m``, in the rail profile's coordinate), in the track (``lateral_*_m``,
    ``height_*_m``), the rolling radius (``radius_*_m``), the contact angle (``angle_*_rad``, the
    tangent's rise toward the field side); the wheelset's roll (``roll_rad``, left side up) and axle
    height above the rail tops (``axle_height_m``). Files: ``contact.json``, ``contact.csv``,
    ``contact.png``."""

    FILE = "contact.json"
    FIGURE = "contact.png"

    description: str
    rolling_radius_m: float
    y_m: np.ndarray
    roll_rad: np.ndarray
    axle_height_m: np.ndarray
    wheel_left_m: np.ndarray
    wheel_right_m: np.ndarray
    rail_left_m: np.ndarray
    rail_right_m: np.ndarray
    lateral_left_m: np.ndarray
    lateral_right_m: np.ndarray
    height_left_m: np.ndarray
    height_right_m: np.ndarray
    radius_left_m: np.ndarray
    radius_right_m: np.ndarray
    angle_left_rad: np.ndarray
    angle_right_rad: np.ndarray
    jumps: tuple[ContactJump, ...]
    #: The left wheel and rail in the track frame at y = 0, for the figure [m].
    drawing: dict[str, np.ndarray]

    @property
    def delta_r_m(self) -> np.ndarray:
        """The rolling-radius difference ``r_left - r_right`` [m]."""
        return self.radius_left_m - self.radius_right_m

    @property
    def flange_contact_m(self) -> tuple[float | None, float | None]:
        """Where flange contact begins [m], on the left (the least ``y > 0`` at which the left
        contact angle exceeds 45 degrees) and on the right (the same toward ``y < 0``, as a positive
        distance); None where the table does not reach it."""
        def onset(angle: np.ndarray, beyond: np.ndarray) -> float | None:
            hits = np.flatnonzero(beyond & (angle > FLANGE_CONTACT_ANGLE_RAD))
            return None if hits.size == 0 else float(np.min(np.abs(self.y_m[hits])))
        return onset(self.angle_left_rad, self.y_m > 0), onset(self.angle_right_rad, self.y_m < 0)

    @property
    def flange_clearance_m(self) -> float | None:
        """The smaller of the two flange-contact onsets [m] (the nonlinear model's dead band)."""
        onsets = [v for v in self.flange_contact_m if v is not None]
        return min(onsets) if onsets else None

    @property
    def contact_semispacing_m(self) -> float:
        """Half the lateral distance between the contact points of the centred wheelset [m]."""
        k = int(np.argmin(np.abs(self.y_m)))
        return float(0.5 * (self.lateral_left_m[k] - self.lateral_right_m[k]))

    def rolling_radius_difference(self) -> RollingRadiusDifference:
        """``Delta r(y)`` as a table for :func:`bogie.contact.equivalent_conicity`."""
        return RollingRadiusDifference(self.y_m, self.delta_r_m)

    def conicity(self, amplitudes_m: Sequence[float] | None = None) -> ConicityCurve:
        """The equivalent conicity (EN 15302 and the alternatives) against the amplitude [m]."""
        return conicity_curve(self.rolling_radius_difference(), amplitudes_m, source=self.description)

    def linear_parameters(self, amplitude_m: float, axle_load_n: float) -> dict[str, float]:
        """What the linear model takes from the geometry, linearised over ``|y| <= amplitude_m``:

        - ``equivalent_conicity``: EN 15302's at the amplitude (integration method);
        - ``gravitational_lateral_stiffness`` [N/m]: ``(W / 2) d(tan d_L - tan d_R) / dy``, the
          lateral components of the normal loads ``W / 2`` on the contact angles ``d_L, d_R``
          (Wickens), the slope by least squares over the amplitude;
        - ``gravitational_yaw_stiffness`` [N m/rad]: ``-W e tan d_0`` (the yawed wheelset's normal
          loads turn it further: negative), ``e`` the contact semispacing, ``tan d_0`` the mean of
          ``(tan d_L + tan d_R) / 2`` over the amplitude.

        Parameters
        ----------
        amplitude_m : float
            Amplitude of the linearisation [m], in (0, the table's half range / 2].
        axle_load_n : float
            The wheelset's axle load ``W`` [N], > 0.
        """
        reach = 0.5 * min(-self.y_m[0], self.y_m[-1])
        if not (0 < amplitude_m <= reach):
            raise ValueError(f"amplitude_m = {metres_and_mm(amplitude_m)} is outside (0, {reach:g}] m "
                             f"(0 to {reach * 1e3:g} mm, half the table's range)")
        if not (axle_load_n > 0 and math.isfinite(axle_load_n)):
            raise ValueError(f"axle_load_n = {axle_load_n!r} must be positive")
        near = np.abs(self.y_m) <= amplitude_m
        y = self.y_m[near]
        difference = np.tan(self.angle_left_rad[near]) - np.tan(self.angle_right_rad[near])
        mean = 0.5 * (np.tan(self.angle_left_rad[near]) + np.tan(self.angle_right_rad[near]))
        slope = np.polyfit(y, difference, 1)[0]
        return {"equivalent_conicity": float(equivalent_conicity(self.rolling_radius_difference(), amplitude_m)[0]),
                "gravitational_lateral_stiffness": float(0.5 * axle_load_n * slope),
                "gravitational_yaw_stiffness": float(-axle_load_n * self.contact_semispacing_m * np.mean(mean))}

    def nonlinear_geometry(self) -> ContactGeometry:
        """``Delta r(y)`` for the nonlinear model (:class:`bogie.nonlinear.ContactGeometry`), the
        whole table; re-centred where ``Delta r = 0`` when the pair is not symmetric. Make the
        table with ``half_range_m=MODEL_HALF_RANGE_M`` so the model's runs stay inside it."""
        centre = self.rolling_radius_difference().centre_m()
        return ContactGeometry.table(self.y_m - centre, self.delta_r_m)

    def apply_to(self, params: BogieParameters, amplitude_m: float = REFERENCE_AMPLITUDE_M) -> BogieParameters:
        """``params`` with what the geometry gives: the linear model's equivalent conicity and
        gravitational stiffnesses at ``amplitude_m`` [m] (:meth:`linear_parameters`) and the
        nonlinear model's flange clearance (where the table reaches flange contact)."""
        changes = self.linear_parameters(amplitude_m, params.axle_load)
        if self.flange_clearance_m is not None:
            changes["flange_clearance"] = self.flange_clearance_m
        return params.replace(**changes)

    def write_files(self, folder: Path) -> None:
        """``contact.csv``: one row per displacement, lengths in mm."""
        from bogie._internal.atomic import write_atomically

        header = ["y_mm", "delta_r_mm"] + [c.replace("_m", "_mm") if c.endswith("_m") else c for c in _COLUMNS]
        scales = [1e3 if c.endswith("_m") else 1.0 for c in _COLUMNS]
        data = np.column_stack([self.y_m * 1e3, self.delta_r_m * 1e3]
                               + [getattr(self, c) * scale for c, scale in zip(_COLUMNS, scales)])
        rows = [",".join(header)] + [",".join(f"{v:.9g}" for v in row) for row in data]
        write_atomically(folder / "contact.csv", "\n".join(rows) + "\n")

    def plot(self, ax=None):
        """Three panels: the left wheel and rail with the contact points at a few displacements,
        ``Delta r(y)``, and the contact angles; returns the figure."""
        figure, axes = new_axes(ax, 1, 3, size=(5.0, 4.2))
        profiles, radii, angles = axes[0]
        d = self.drawing
        profiles.plot(d["rail_y_m"] * 1e3, d["rail_z_m"] * 1e3, color="0.3", lw=1.2, label="rail")
        profiles.plot(d["wheel_y_m"] * 1e3, d["wheel_z_m"] * 1e3, color="tab:blue", lw=1.2, label="wheel (y = 0)")
        for mark in MARKED_M:
            k = int(np.argmin(np.abs(self.y_m - mark)))
            profiles.plot(self.lateral_left_m[k] * 1e3, self.height_left_m[k] * 1e3, "o", ms=4,
                          label=f"contact at y = {self.y_m[k] * 1e3:.0f} mm")
        profiles.set_xlabel("track lateral Y [mm]")
        profiles.set_ylabel("height Z [mm]")
        profiles.set_title("left wheel on its rail", fontsize=9)
        profiles.set_aspect("equal", adjustable="datalim")
        profiles.legend(fontsize=7)
        radii.plot(self.y_m * 1e3, self.delta_r_m * 1e3, lw=1.2)
        for jump in self.jumps:
            radii.axvline(jump.y_after_m * 1e3 if jump.y_after_m > 0 else jump.y_before_m * 1e3, color="tab:red",
                          lw=0.6, ls=":")
        radii.set_xlabel("wheelset lateral displacement y [mm]")
        radii.set_ylabel("rolling-radius difference r_L - r_R [mm]")
        radii.set_title("Delta r (dotted: contact jumps)", fontsize=9)
        for name, values in (("left", self.angle_left_rad), ("right", self.angle_right_rad)):
            angles.plot(self.y_m * 1e3, np.degrees(values), lw=1.2, label=name)
        angles.axhline(np.degrees(FLANGE_CONTACT_ANGLE_RAD), color="grey", lw=0.6, ls="--")
        angles.set_xlabel("wheelset lateral displacement y [mm]")
        angles.set_ylabel("contact angle [deg]")
        angles.set_title("contact angles (dashed: flange contact)", fontsize=9)
        angles.legend(fontsize=8)
        figure.suptitle(self.description, fontsize=10)
        figure.tight_layout()
        return figure

    def rows(self) -> list[tuple[str, str]]:
        left, right = self.flange_contact_m
        rows = [("pair", self.description), ("equivalent conicity at 3 mm", f"{self.conicity().at_reference['integration']:.4f}"),
                ("flange contact from", f"{_mm(left)} (left), {_mm(right)} (right)"), ("contact jumps", str(len(self.jumps)))]
        return rows


def _mm(value: float | None) -> str:
    return "beyond the table" if value is None else f"{value * 1e3:.2f} mm"


def _check_tread_contact(pair: WheelsetOnTrack, solved: dict[str, np.ndarray], centre: int) -> None:
    """``ValueError`` unless the centred wheelset runs on its treads: a contact steeper than flange
    contact, or higher up the wheel than a third of its flange, means the wheels do not fit the track."""
    for name, side in zip(("left", "right"), pair.sides):
        s, angle = solved[f"wheel_{name}_m"][centre], solved[f"angle_{name}_rad"][centre]
        flange = float(np.max(side.wheel.height_m)) - side.taping_height
        rise = float(side.wheel.height(s)) - side.taping_height
        if angle > FLANGE_CONTACT_ANGLE_RAD or rise > flange / 3:
            raise ValueError(f"the wheels do not fit the track: centred, the {name} wheel touches its rail "
                             f"{rise * 1e3:.1f} mm up its {flange * 1e3:.1f} mm flange (contact angle "
                             f"{math.degrees(angle):.0f} deg); check the gauge ({pair.gauge_m * 1e3:g} mm) and the "
                             f"flange backs ({pair.flange_back_spacing_m * 1e3:g} mm apart)")


def contact_table(pair: WheelsetOnTrack, half_range_m: float = HALF_RANGE_M, step_m: float = STEP_M) -> ContactTable:
    """The contact table of ``pair`` over ``|y| <= half_range_m`` in steps of ``step_m``.

    Parameters
    ----------
    pair : WheelsetOnTrack
        The profiles and the track.
    half_range_m : float
        The table spans ``-half_range_m`` to ``+half_range_m`` [m]; in [0.006, 0.03] (twice the
        3 mm of the usual conicity at least).
    step_m : float
        The step between displacements [m]; in [1e-6, 1e-3], a whole number of them in the half
        range, at most 60001 rows.

    Returns
    -------
    ContactTable

    Raises
    ------
    ValueError
        A range or step out of bounds; a profile that ends where the contact would be, or wheels
        that miss their rails; wheels that do not fit the track (flange contact when centred).
    """
    if not (MIN_HALF_RANGE_M <= half_range_m <= 0.03):
        raise ValueError(f"half_range_m = {metres_and_mm(half_range_m)} is outside "
                         f"[{MIN_HALF_RANGE_M * 1e3:g}, 30] mm (the table must "
                         "reach twice the 3 mm of the usual conicity)")
    if not (1e-6 <= step_m <= 1e-3):
        raise ValueError(f"step_m = {metres_and_mm(step_m)} is outside [0.001, 1] mm")
    count = int(round(half_range_m / step_m))
    if abs(count * step_m - half_range_m) > 1e-9 * half_range_m:
        raise ValueError(f"half_range_m = {half_range_m!r} m is not a whole number of steps of {step_m!r} m")
    if 2 * count + 1 > MAX_ROWS:
        raise ValueError(f"{2 * count + 1} rows are too many (at most {MAX_ROWS}): a larger step_m")
    y = np.arange(-count, count + 1) * step_m
    # In blocks: the global search holds a block's rows times the wheel's grid points.
    parts = [solve_contact(pair, block) for block in np.array_split(y, -(-y.size // BLOCK_ROWS))]
    solved = {key: np.concatenate([part[key] for part in parts]) for key in parts[0]}
    centre = int(np.argmin(np.abs(y)))
    _check_tread_contact(pair, solved, centre)
    jumps = tuple(ContactJump(**jump) for jump in find_jumps(pair, solved))
    return ContactTable(pair.describe(), pair.rolling_radius_m, y, *(solved[c] for c in _COLUMNS), jumps,
                        placed_curves(pair, float(solved["axle_height_m"][centre])))
