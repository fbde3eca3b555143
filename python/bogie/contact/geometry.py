"""The rigid contact geometry of a wheelset on a track, from wheel and rail profiles.

Track frame: ``Y`` lateral, positive to the left; ``Z`` upward. The left rail (``+Y``) is tilted
toward the track centre by the inclination (``tan`` of the cant: 1/40, 1/20, 0) and placed so its
top is at ``Z = 0`` and its gauge point (the gauge face, :data:`GAUGE_POINT_DEPTH_M` below the
top) at ``Y = gauge / 2``; the right rail is its mirror image. The wheels' flange backs are
``flange_back_spacing / 2`` either side of the wheelset's centre, and a wheel point ``s`` of
radius increase ``F(s)`` lies ``r0 + F(s) - F(taping line)`` below the axle.

For each lateral displacement ``y`` of the wheelset (to the left; no yaw), its height ``z`` and roll
``phi`` (left side up) are those at which each wheel touches its rail and neither enters it: per
side the gap ``g(s) = h(s) - f(u(s))`` between the wheel point ``s`` and the rail below it, in the
rail's frame, has its least value 0. The least gap of each side is found on a 0.2 mm grid over the
wheel, refined by Newton's method on ``g'(s) = 0`` (so the contact point is where wheel and rail
share a tangent, to rounding), and the two conditions are solved for ``(z, phi)`` by Newton's
method, whose Jacobian is exact by the envelope theorem (``dg_min / dz = dg / dz`` at the
minimising ``s``). A final grid search at the solution makes sure no other part of the wheel
enters the rail (else the search restarts there): the contact point found is the global one.

A **jump** of the contact point (two-point contact) is where, between neighbouring displacements,
the contact point moves to a part of the wheel separated from the old one by a gap of more than
:data:`JUMP_GAP_M`. **Flange contact** begins where the contact angle first exceeds
:data:`FLANGE_CONTACT_ANGLE_RAD`.
"""

from __future__ import annotations

import dataclasses
import functools
import math

import numpy as np
from scipy.optimize import brentq

from bogie._internal.units import metres_and_mm
from bogie.contact.profiles import Profile

#: Depth of the gauge point below the rail top [m] (EN 13848-1: 14 mm).
GAUGE_POINT_DEPTH_M = 0.014
#: Spacing of the wheel points of the global search [m].
SEARCH_GRID_M = 2e-4
#: A gap this large [m] between the old and the new contact point means they lie on separate parts
#: of the wheel: the contact jumped (two-point contact in between). Rigid contact: an elastic
#: contact under load bridges gaps of tens of micrometres, so small jumps are worth knowing of.
JUMP_GAP_M = 1e-6
#: The contact angle [rad] beyond which the contact is on the flange (45 degrees).
FLANGE_CONTACT_ANGLE_RAD = math.pi / 4
#: Convergence of the contact conditions [m].
TOLERANCE_M = 1e-13
#: A wheel point this far inside the rail [m] at a found pose means the contact is elsewhere (far
#: above the rail's linear interpolation error in the global search, 1e-9 m).
ENTRY_M = 1e-8

_LIMITS = {"inclination": (0.0, 0.1), "gauge_m": (0.9, 1.8), "flange_back_spacing_m": (0.8, 1.75),
           "rolling_radius_m": (0.1, 1.0)}


@dataclasses.dataclass(frozen=True)
class WheelsetOnTrack:
    """A wheelset's profiles on a track.

    Parameters
    ----------
    wheel, rail : Profile
        The left wheel and rail (and the right ones, unless given).
    inclination : float
        Rail inclination, ``tan`` of the cant toward the track centre [-] (1/40, 1/20, 0); in [0, 0.1].
    gauge_m : float
        Track gauge between the gauge points [m] (1.435); in [0.9, 1.8].
    flange_back_spacing_m : float
        Distance between the wheels' flange backs (back-to-back) [m] (1.360); in [0.8, 1.75].
    rolling_radius_m : float
        Nominal rolling radius, at the taping line [m] (0.46); in [0.1, 1].
    wheel_right, rail_right : Profile, optional
        Different right-hand profiles (worn, measured); each in its own side's coordinates
        (lateral toward its field side).
    roll : bool
        The rigid wheelset rolls as its wheels ride up and down (True, the default), or each wheel
        is lowered onto its rail on its own and the roll neglected (False; Klingel's textbook
        geometry, in which conical wheels give ``Delta r = 2 gamma y`` exactly).
    """

    wheel: Profile
    rail: Profile
    inclination: float = 1 / 40
    gauge_m: float = 1.435
    flange_back_spacing_m: float = 1.360
    rolling_radius_m: float = 0.46
    wheel_right: Profile | None = None
    rail_right: Profile | None = None
    roll: bool = True

    def __post_init__(self) -> None:
        for name, (low, high) in _LIMITS.items():
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and low <= value <= high):
                length = name.endswith("_m") and isinstance(value, (int, float))
                bounds = f"[{low:g}, {high:g}]" + (f" m, [{low * 1e3:g}, {high * 1e3:g}] mm" if length else "")
                raise ValueError(f"{name} = {metres_and_mm(value) if length else repr(value)} is outside {bounds}")
        for name, kind in (("wheel", "wheel"), ("rail", "rail"), ("wheel_right", "wheel"), ("rail_right", "rail")):
            profile = getattr(self, name)
            if profile is not None and (not isinstance(profile, Profile) or profile.kind != kind):
                raise ValueError(f"{name} must be a {kind} Profile")

    @functools.cached_property
    def sides(self) -> tuple["_Side", "_Side"]:
        """The left and the right wheel-rail pair, placed (once per pair)."""
        return (_Side(+1, self.wheel, self.rail, self),
                _Side(-1, self.wheel_right or self.wheel, self.rail_right or self.rail, self))

    def describe(self) -> str:
        names = f"{self.wheel.name}/{self.rail.name}"
        if self.wheel_right or self.rail_right:
            names += f" (right {(self.wheel_right or self.wheel).name}/{(self.rail_right or self.rail).name})"
        cant = "0" if self.inclination == 0 else f"1:{1 / self.inclination:.4g}"
        return (f"{names}, inclination {cant}, gauge {self.gauge_m * 1e3:.5g} mm, flange backs "
                f"{self.flange_back_spacing_m * 1e3:.5g} mm" + ("" if self.roll else ", no roll"))


class _Side:
    """One wheel on its rail: the rail's frame in the track and the wheel's points in the
    wheelset's frame (``sign`` +1 left, -1 right)."""

    def __init__(self, sign: int, wheel: Profile, rail: Profile, pair: WheelsetOnTrack) -> None:
        self.sign, self.wheel, self.rail = sign, wheel, rail
        cos, sin = 1.0 / math.hypot(1.0, pair.inclination), pair.inclination / math.hypot(1.0, pair.inclination)
        self.outward = np.array([sign * cos, sin])   # the rail's lateral axis, toward its field side
        self.up = np.array([-sign * sin, cos])       # the rail's height axis, tilted toward the centre
        u = np.linspace(*rail.bounds_m, int(round((rail.bounds_m[1] - rail.bounds_m[0]) / 1e-5)) + 1)
        self.rail_u, self.rail_z = u, rail.height(u)
        z = u * sin + self.rail_z * cos              # track heights of the rail, origin aside
        top = int(np.argmax(z))
        level = z[top] - GAUGE_POINT_DEPTH_M
        if z[0] > level:
            raise ValueError(f"rail profile {rail.name}: its gauge face does not reach {GAUGE_POINT_DEPTH_M * 1e3:g} mm "
                             "below its top (the gauge point)")
        u_gauge = brentq(lambda v: v * sin + float(rail.height(v)) * cos - level, u[0], u[top], xtol=1e-14)
        gauge_y = u_gauge * cos - float(rail.height(u_gauge)) * sin
        # The rail's origin in the track: top at Z = 0, gauge point at |Y| = gauge / 2.
        self.origin = np.array([sign * (0.5 * pair.gauge_m - gauge_y), -z[top]])
        if not wheel.bounds_m[0] <= wheel.taping_line_m <= wheel.bounds_m[1]:
            raise ValueError(f"wheel profile {wheel.name}: it does not reach its taping line, 70 mm outward of the "
                             "flange back")
        self.inward_reach = 0.5 * pair.flange_back_spacing_m
        self.taping_height = float(wheel.height(wheel.taping_line_m))
        self.radius = pair.rolling_radius_m
        self.roll = pair.roll

    def wheel_points(self, s: np.ndarray, derivative: int = 0) -> tuple[np.ndarray, np.ndarray]:
        """The wheel points at ``s`` (or their derivatives in ``s``) in the wheelset's frame."""
        if derivative == 0:
            return (self.sign * (self.inward_reach + s - self.wheel.flange_back_m),
                    -(self.radius + self.wheel.height(s) - self.taping_height))
        lateral = self.sign * np.ones_like(s) if derivative == 1 else np.zeros_like(s)
        return lateral, -self.wheel.height(s, derivative)

    def gaps(self, s: np.ndarray, y, z, phi, derivatives: bool = False, linear: bool = False):
        """The gap [m] between the wheel point ``s`` and the rail (in the rail's frame) at the pose
        ``(y, z, phi)``; with ``derivatives``, also ``dg/ds``, ``d2g/ds2``, ``dg/dz``, ``dg/dphi``
        and the rail point ``u``; ``linear``: the rail interpolated linearly (fast, for searches)."""
        z, phi = self.effective(z, phi)
        cos, sin = np.cos(phi), np.sin(phi)
        wy, wz = self.wheel_points(s)
        py, pz = y + cos * wy - sin * wz - self.origin[0], z + sin * wy + cos * wz - self.origin[1]
        u = py * self.outward[0] + pz * self.outward[1]
        h = py * self.up[0] + pz * self.up[1]
        inside = (u >= self.rail.bounds_m[0]) & (u <= self.rail.bounds_m[1])
        u_safe = np.clip(u, *self.rail.bounds_m)
        rail = np.interp(u_safe, self.rail_u, self.rail_z) if linear else self.rail.height(u_safe)
        if not derivatives:  # a wheel point beyond the rail's ends touches nothing
            return np.where(inside, h - rail, np.inf)
        gap = h - rail  # Newton's iterates: the rail's end continued flat (the global check follows)
        slope, bend = self.rail.height(u_safe, 1), self.rail.height(u_safe, 2)

        def along(vy, vz):  # the rate of the gap along a track-frame motion (vy, vz) of the wheel point
            du = vy * self.outward[0] + vz * self.outward[1]
            return vy * self.up[0] + vz * self.up[1] - slope * du, du

        ty, tz = self.wheel_points(s, 1)
        cy, cz = self.wheel_points(s, 2)
        dg_ds, du_ds = along(cos * ty - sin * tz, sin * ty + cos * tz)
        d2, du2 = along(cos * cy - sin * cz, sin * cy + cos * cz)
        d2g_ds2 = d2 - bend * du_ds**2
        dg_dz, _ = along(0.0, 1.0)
        dg_dphi, _ = along(-sin * wy - cos * wz, cos * wy - sin * wz) if self.roll else (self.sign * dg_dz, None)
        return gap, dg_ds, d2g_ds2, dg_dz, dg_dphi, u

    def effective(self, z, phi):
        """The height and roll of this side's wheel for the unknowns ``(z, phi)``: the wheelset's
        own, or without roll, this wheel's height ``z +- phi`` (metres) and no roll."""
        return (z, phi) if self.roll else (z + self.sign * phi, 0.0 * phi)

    def search_grid(self) -> np.ndarray:
        low, high = self.wheel.bounds_m
        return np.arange(low, high, SEARCH_GRID_M)

    def contact_angles(self, s: np.ndarray, phi) -> np.ndarray:
        """The contact angle [rad]: the common tangent's rise toward this side's field side."""
        ty, tz = self.wheel_points(s, 1)
        phi = self.effective(0.0, phi)[1]
        cos, sin = np.cos(phi), np.sin(phi)
        return np.arctan2(sin * ty + cos * tz, self.sign * (cos * ty - sin * tz))


def _newton_step(side: _Side, s: np.ndarray, slope: np.ndarray, curvature: np.ndarray,
                 cap: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """A Newton step toward ``g'(s) = 0`` (capped at ``cap``, so it stays in its valley; downhill
    where the gap is not convex): the new ``s`` and the step."""
    convex = curvature > 0
    step = np.where(convex, -slope / np.where(convex, curvature, 1.0), -np.sign(slope) * cap)
    step = np.clip(step, -cap, cap)
    return np.clip(s + step, *side.wheel.bounds_m), step


def _newton(sides, y, z, phi, s, iterations: int = 200):
    """Newton's method on the contact points (``g' = 0``) and the contact conditions (``g = 0``
    on both sides) at once, each displacement until it has converged."""
    z, phi, s = z.copy(), phi.copy(), [si.copy() for si in s]
    caps = [np.full_like(y, SEARCH_GRID_M), np.full_like(y, SEARCH_GRID_M)]
    steps = [np.zeros_like(y), np.zeros_like(y)]
    active = np.arange(len(y))
    for _ in range(iterations):
        at = (y[active], z[active], phi[active])
        (gl, sl, cl, zl, pl, _), (gr, sr, cr, zr, pr, _) = (side.gaps(si[active], *at, True) for side, si in zip(sides, s))
        moved = np.zeros(len(active), dtype=bool)
        for k, (slope, curvature) in enumerate(((sl, cl), (sr, cr))):
            old = s[k][active]
            new, step = _newton_step(sides[k], old, slope, curvature, caps[k][active])
            # A point bouncing between two valleys (near a two-point contact): halve its cap.
            bounced = (step * steps[k][active] < 0) & (np.abs(step) >= caps[k][active])
            caps[k][active] = np.where(bounced, 0.5 * caps[k][active], caps[k][active])
            s[k][active], steps[k][active] = new, step
            moved |= np.abs(new - old) >= 1e-12  # the move made: a point held at the wheel's edge has stopped
        determinant = zl * pr - pl * zr
        z[active] -= (gl * pr - pl * gr) / determinant
        phi[active] -= (zl * gr - gl * zr) / determinant
        active = active[moved | (np.abs(gl) >= TOLERANCE_M) | (np.abs(gr) >= TOLERANCE_M)]
        if active.size == 0:
            return z, phi, s
    raise ValueError(f"the contact search did not converge at y = {y[active[0]] * 1e3:g} mm (in {iterations} Newton "
                     "steps): the profiles do not meet there as wheel on rail")


def _global_minimum(side: _Side, y, z, phi) -> tuple[np.ndarray, np.ndarray]:
    """The wheel point of least gap on the search grid, per pose, and that gap (the rail
    interpolated linearly between its 0.01 mm samples: within 1e-9 m)."""
    grid = side.search_grid()
    # Only wheel points that can lie over the rail at some pose of the batch (the roll moves them by
    # up to r0 |phi|, a few mm even in flange contact: 20 mm of margin).
    lateral = side.wheel_points(grid)[0] * side.sign
    reach = side.sign * (side.origin[0] + np.array(side.rail.bounds_m) * side.outward[0])  # the rail, outward
    shift = side.sign * y
    keep = (lateral >= reach.min() - shift.max() - 0.02) & (lateral <= reach.max() - shift.min() + 0.02)
    grid = grid[keep] if np.any(keep) else grid
    gaps = side.gaps(grid[None, :], y[:, None], z[:, None], phi[:, None], linear=True)
    best = np.argmin(gaps, axis=1)
    return grid[best], gaps[np.arange(len(y)), best]


def solve_contact(pair: WheelsetOnTrack, y_m: np.ndarray) -> dict[str, np.ndarray]:
    """The rigid contact at each lateral displacement ``y_m`` [m]: the pose and, per side, the
    wheel and rail points of contact (see the module)."""
    y = np.asarray(y_m, dtype=float)
    sides = pair.sides
    # The axle a rolling radius above the rail tops, then lowered until its lower wheel touches;
    # then Newton's method on the contact points (g' = 0) and the contact conditions (g = 0 on
    # both sides) at once.
    z, phi = np.full_like(y, pair.rolling_radius_m), np.zeros_like(y)
    found = [_global_minimum(side, y, z, phi) for side in sides]
    for name, (_, gap) in zip(("left", "right"), found):
        if not np.all(np.isfinite(gap)):
            raise ValueError(f"the {name} wheel does not stand on its rail at y = {y[np.argmax(~np.isfinite(gap))] * 1e3:g} "
                             "mm: no wheel point lies over the rail (is the gauge or the flange-back spacing right?)")
    s = [point for point, _ in found]
    z = z - np.minimum(*(gap for _, gap in found))
    checking = np.arange(y.size)  # the displacements whose contact the global search has not confirmed
    for _ in range(8):  # rounds of Newton + a global check; one or two unless the contact jumps
        z, phi, s = _newton(sides, y, z, phi, s)
        deeper_any = np.zeros(checking.size, dtype=bool)
        for k, side in enumerate(sides):
            grid_s, grid_gap = _global_minimum(side, y[checking], z[checking], phi[checking])
            deeper = grid_gap < -ENTRY_M
            s[k][checking[deeper]] = grid_s[deeper]
            deeper_any |= deeper
        checking = checking[deeper_any]
        if checking.size == 0:
            break
    else:
        raise ValueError("the contact search found no pose at which neither wheel enters its rail")
    # The unknowns themselves (pose_*) too: without roll, phi is the wheels' height difference.
    out = {"y_m": y, "axle_height_m": z, "roll_rad": phi if pair.roll else np.zeros_like(phi), "pose_phi": phi}
    for name, side, si in zip(("left", "right"), sides, s):
        _, _, _, _, _, u = side.gaps(si, y, z, phi, True)
        _check_on_profiles(name, side, y, si, u)
        out[f"wheel_{name}_m"], out[f"rail_{name}_m"] = si, u
        out[f"radius_{name}_m"] = side.radius + side.wheel.height(si) - side.taping_height
        out[f"angle_{name}_rad"] = side.contact_angles(si, phi)
        wy, wz = side.wheel_points(si)
        height, roll = side.effective(z, phi)
        out[f"lateral_{name}_m"] = y + np.cos(roll) * wy - np.sin(roll) * wz  # the contact point in the track
        out[f"height_{name}_m"] = height + np.sin(roll) * wy + np.cos(roll) * wz
    return out


def _check_on_profiles(name: str, side: _Side, y: np.ndarray, s: np.ndarray, u: np.ndarray) -> None:
    """``ValueError`` naming the displacement where a contact point is not inside both profiles (a
    contact at a profile's end is that profile ending, not a contact)."""
    edge = 1e-9
    for points, (low, high), what in ((s, side.wheel.bounds_m, "wheel"), (u, side.rail.bounds_m, "rail")):
        outside = (points <= low + edge) | (points >= high - edge)
        if np.any(outside):
            k = int(np.argmax(outside))
            raise ValueError(f"at y = {y[k] * 1e3:g} mm the {name} contact falls at the end of the {what} profile "
                             f"{getattr(side, what).name} ({points[k] * 1e3:.2f} mm): the profile must reach further "
                             "(or the wheels do not fit the track)")


def find_jumps(pair: WheelsetOnTrack, table: dict[str, np.ndarray]) -> list[dict]:
    """Where the contact point jumps between neighbouring displacements: per side, the
    displacements either side of the jump, the wheel and rail points it leaves and reaches, and the
    largest gap between them (at either pose) [m]."""
    jumps = []
    for name, side in zip(("left", "right"), pair.sides):
        s, u = table[f"wheel_{name}_m"], table[f"rail_{name}_m"]
        for k in np.flatnonzero(np.abs(np.diff(s)) > 2 * SEARCH_GRID_M):
            between = np.linspace(s[k], s[k + 1], 81)
            # At each pose, what the wheel between the two points rises above the higher of them:
            # a contact sliding over a convex rail leaves its old point above the new one, but with
            # nothing higher between (wheel points beyond the rail's end count as far apart).
            humps = []
            for j in (k, k + 1):
                gap = np.minimum(side.gaps(between, table["y_m"][j], table["axle_height_m"][j], table["pose_phi"][j]), 1.0)
                humps.append(float(np.max(gap[1:-1]) - max(gap[0], gap[-1])))
            separation = max(humps)
            if separation > JUMP_GAP_M:
                jumps.append({"side": name, "y_before_m": float(table["y_m"][k]), "y_after_m": float(table["y_m"][k + 1]),
                              "wheel_from_m": float(s[k]), "wheel_to_m": float(s[k + 1]),
                              "rail_from_m": float(u[k]), "rail_to_m": float(u[k + 1]), "separation_m": separation})
    return jumps


def placed_curves(pair: WheelsetOnTrack, axle_height_m: float, spacing_m: float = 2e-4) -> dict[str, np.ndarray]:
    """The left rail and the left wheel of the centred wheelset in the track frame [m] (for
    figures): the rail as placed, the wheel with its axle at ``axle_height_m`` (the centred
    contact's)."""
    left = pair.sides[0]
    u = np.arange(*left.rail.bounds_m, spacing_m)
    rail = left.origin[:, None] + np.outer(left.outward, u) + np.outer(left.up, left.rail.height(u))
    s = np.arange(*left.wheel.bounds_m, spacing_m)
    wy, wz = left.wheel_points(s)
    return {"rail_y_m": rail[0], "rail_z_m": rail[1], "wheel_y_m": wy, "wheel_z_m": wz + axle_height_m}
