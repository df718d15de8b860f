"""Point-mass (3-DoF) trajectory: equations of motion, zeroing, rows at exact ranges.

docs/physics.md §2: ``dv/dt = -(rho S CD(M) / 2m) |u| u + g`` with ``u = v - w`` the
air-relative velocity and ``M = |u|/a``.

Frame: x along the line of sight (LOS), y perpendicular to it and up, z to the
right; the muzzle is at (0, -sight height, 0). The independent variable is x, not
time, so every requested range is a step end and rows are exact, not
interpolated or rounded to a step. Density and speed of sound follow the ICAO
lapse rate with height above the firing point.

The same ``rates``/``rk4_step`` pair serves the single-shot solver here and the
batch solver (``batch.py``), whose shot parameters are numpy arrays: only plain
arithmetic, powers and the injected ``sqrt``/``cos``/``sin`` are used, so floats and
arrays both go through.

Shooting conditions (issue 13), each free when absent: the Earth's rotation (``latitude`` and
``azimuth``: the Coriolis and Eötvös accelerations integrated with the trajectory; ``latitude`` alone:
the closed form of the horizontal term), wind zones along the range, zero conditions (the bore angle
solved in the air, muzzle velocity and look angle of the zeroing, with a zero offset), BCs by velocity
band and a drag scale by Mach (both multiplying CD inside the equations of motion).
"""

from __future__ import annotations

import math
from dataclasses import field, replace
from functools import cache
from operator import attrgetter
from typing import NamedTuple

from . import drag as _drag
from .atmosphere import Air, density, speed_of_sound
from .constants import DENSITY_EXPONENT, EARTH_ROTATION, G0, LAPSE, SUBSONIC_MACH, TRANSONIC_MACH
from .errors import RangeNotReached, TrajectoryError  # noqa: F401 (re-exported)
from .records import dataclass

G = G0  # m/s^2
DEFAULT_STEP = 45.72  # m (50 yd): RK4 error at 1000 yd under 0.01 in in drop and windage, 0.2 ft/s
MAX_RANGE = 10000.0  # m: beyond the reach of any small arm; also bounds the step grid


@dataclass(frozen=True)
class Shot:
    """Everything the point-mass solver needs, SI units, angles in radians."""

    muzzle_velocity: float
    mass: float
    diameter: float
    drag_mach: tuple[float, ...]
    drag_cd: tuple[float, ...]
    form_factor: float  # multiplies drag_cd; 1 for a custom CD table
    sight_height: float
    zero_range: float
    air: Air
    wind_speed: float = 0.0
    wind_from: float = 0.0  # clockwise from a head wind: pi/2 = from the right
    look_angle: float = 0.0  # LOS above horizontal
    min_velocity: float = 30.48  # 100 ft/s
    step: float = DEFAULT_STEP
    # --- shooting conditions (issue 13); the defaults are the plain point mass ---
    latitude: float | None = None  # rad, north positive
    azimuth: float | None = None  # rad, true bearing of fire, clockwise from north
    # Wind zones: (from range m, speed m/s, from rad, vertical m/s up) in increasing range; the plain
    # wind (wind_speed, wind_from) blows before the first.
    wind_zones: tuple[tuple[float, float, float, float], ...] = ()
    # Zero conditions: None = the current ones. The zero look angle is level unless given.
    zero_air: Air | None = None
    zero_velocity: float | None = None
    zero_look_angle: float = 0.0
    zero_offset_up: float = 0.0  # m: point of impact above the aim at the zero range
    zero_offset_right: float = 0.0  # m: and right of it
    # BC bands: (velocity m/s, multiplier of form_factor) in increasing velocity, each applying above
    # its velocity; the lowest applies below it too. () = one BC.
    bc_bands: tuple[tuple[float, float], ...] = ()
    # Drag scale: (Mach, factor) knots multiplying CD, piecewise linear, constant beyond the ends.
    drag_scale: tuple[tuple[float, float], ...] = ()
    # Gravity (m/s^2): standard unless the site's latitude gives WGS-84 normal gravity (gravity.py, issue 25).
    gravity: float = G0

    @property
    def area(self) -> float:
        return _drag.reference_area(self.diameter)

    @property
    def rotating_earth(self) -> str | None:
        """ "3d" (latitude and azimuth), "closed-form" (latitude alone) or None."""
        if self.latitude is None:
            return None
        return "closed-form" if self.azimuth is None else "3d"

    def wind_vector(self) -> tuple[float, float]:
        """(along-range, right) components of the air's velocity over the ground."""
        return wind_components(self.wind_speed, self.wind_from)


def wind_components(speed, wind_from, cos=math.cos, sin=math.sin):
    """(along-range, right) components of a wind blowing *from* ``wind_from`` (clockwise from a head
    wind: pi/2 = from the right). ``cos``/``sin`` may be numpy's, for arrays of shots."""
    return -speed * cos(wind_from), -speed * sin(wind_from)


class Row(NamedTuple):
    """One point of the trajectory, SI. ``drop`` is below the LOS, ``windage`` right of it.

    A named tuple, not a dataclass: the solver makes one per row and a frozen dataclass costs
    several times as much to build."""

    range: float
    time: float
    drop: float
    windage: float
    velocity: float
    mach: float
    energy: float
    drop_bore: float  # below the projected bore axis (spin drift scales with this)
    kind: str = "range"  # "range", or the event name: "transonic", "subsonic", "zero"
    coriolis_vertical: float = 0.0  # the part of -drop due to the Earth's rotation (up +), included in drop
    coriolis_horizontal: float = 0.0  # the part of windage due to it (right +), included in windage


@dataclass(frozen=True)
class Trajectory:
    elevation: float  # bore above the LOS, rad
    rows: tuple[Row, ...]
    events: tuple[Row, ...]  # exact crossings, kept apart from the sampled rows
    dense: tuple[Row, ...] = field(default=(), repr=False)  # every step, when asked for
    bore_windage: float = 0.0  # bore right of the LOS, rad (a zero offset to the right)

    def event(self, kind: str) -> Row | None:
        return next((e for e in self.events if e.kind == kind), None)


def earth_rotation(latitude: float, azimuth: float, look_angle: float = 0.0) -> tuple[float, float, float]:
    """The Earth's rotation vector in the LOS frame (x along the LOS, y up from it, z right), rad/s.

    In east-north-up axes Ω = Ω(0, cos λ, sin λ) (Ω = ``constants.EARTH_ROTATION``, λ the latitude);
    the LOS points at true bearing ``azimuth`` (clockwise from north), ``look_angle`` above the
    horizontal. Forward f = (sin A, cos A, 0), right (cos A, -sin A, 0), up (0, 0, 1); x = f cos θ + up sin θ,
    y = -f sin θ + up cos θ, z = right, so Ω·x = Ω(cos θ cos A cos λ + sin θ sin λ),
    Ω·y = Ω(cos θ sin λ - sin θ cos A cos λ), Ω·z = -Ω sin A cos λ.
    """
    sl, cl = math.sin(latitude), math.cos(latitude)
    sa, ca = math.sin(azimuth), math.cos(azimuth)
    st, ct = math.sin(look_angle), math.cos(look_angle)
    w = EARTH_ROTATION
    return w * (ct * ca * cl + st * sl), w * (ct * sl - st * ca * cl), -w * sa * cl


def make_rates(k_drag, cd, v_wind, gx, gy, sin_look, cos_look, rho0, a0, t0, sqrt=math.sqrt, omega=None):
    """Right-hand side of the equations of motion with x as the independent variable.

    ``k_drag = S i / (2 m)``; ``cd(M)`` the (standard or custom) drag function; the
    returned function maps (x, y, vx, vy, vz) to the x-derivatives of (t, y, z, vx, vy, vz).
    ``sqrt`` is numpy's for arrays of shots.

    ``omega``: the Earth's rotation in the LOS frame (``earth_rotation``), adding the Coriolis
    acceleration -2 Ω × v of the rotating frame (Goldstein, *Classical Mechanics*, 3rd ed. §4.10; its
    vertical part for eastward or westward fire is the Eötvös effect). v is the velocity over the
    ground, the state's own. None leaves the plain equations, at no cost.
    """
    wx, wy, wz = v_wind
    lapse_t = LAPSE / t0
    k_rho = k_drag * rho0
    # The written-out table lookups take the cell with floor, not int (``drag.interpolator``'s cd): the same cell
    # once clamped (they differ only below 0, where both clamp to 0), and a plain function's call is cheaper.
    floor = math.floor

    if omega is None:

        def rates(x, y, vx, vy, vz):
            ux = vx - wx
            uy = vy - wy
            uz = vz - wz
            u = sqrt(ux * ux + uy * uy + uz * uz)
            ratio = 1.0 - lapse_t * (x * sin_look + y * cos_look)
            k = k_rho * ratio**DENSITY_EXPONENT * cd(u / (a0 * sqrt(ratio))) * u
            inv = 1.0 / vx
            return (inv, vy * inv, vz * inv, (gx - k * ux) * inv, (gy - k * uy) * inv, -k * uz * inv)

        def rk4(x, s, h):
            """``rk4_step(rates, x, s, h)`` with the four ``rates`` and the drag table's lookup (``cd``, an
            even-grid ``drag.interpolator``) written out: the same arithmetic in the same order (so the same
            numbers to the last bit), without the calls and their tuples."""
            t, y, z, vx, vy, vz = s
            h2 = 0.5 * h
            # stage a at (x, s)
            ux = vx - wx
            uy = vy - wy
            uz = vz - wz
            u = sqrt(ux * ux + uy * uy + uz * uz)
            ratio = 1.0 - lapse_t * (x * sin_look + y * cos_look)
            m = u / (a0 * sqrt(ratio))
            j = floor(m * inv_q + shift)
            if j < 0:
                j = 0
            elif j > top:
                j = top
            k = k_rho * ratio**DENSITY_EXPONENT * (intercept[j] + slope[j] * m) * u
            a0_ = 1.0 / vx
            a1, a2, a3, a4, a5 = vy * a0_, vz * a0_, (gx - k * ux) * a0_, (gy - k * uy) * a0_, -k * uz * a0_
            # stage b at the midpoint along a
            xm = x + h2
            by, bvx, bvy, bvz = y + h2 * a1, vx + h2 * a3, vy + h2 * a4, vz + h2 * a5
            ux = bvx - wx
            uy = bvy - wy
            uz = bvz - wz
            u = sqrt(ux * ux + uy * uy + uz * uz)
            ratio = 1.0 - lapse_t * (xm * sin_look + by * cos_look)
            m = u / (a0 * sqrt(ratio))
            j = floor(m * inv_q + shift)
            if j < 0:
                j = 0
            elif j > top:
                j = top
            k = k_rho * ratio**DENSITY_EXPONENT * (intercept[j] + slope[j] * m) * u
            b0 = 1.0 / bvx
            b1, b2, b3, b4, b5 = bvy * b0, bvz * b0, (gx - k * ux) * b0, (gy - k * uy) * b0, -k * uz * b0
            # stage c at the midpoint along b
            cy, cvx, cvy, cvz = y + h2 * b1, vx + h2 * b3, vy + h2 * b4, vz + h2 * b5
            ux = cvx - wx
            uy = cvy - wy
            uz = cvz - wz
            u = sqrt(ux * ux + uy * uy + uz * uz)
            ratio = 1.0 - lapse_t * (xm * sin_look + cy * cos_look)
            m = u / (a0 * sqrt(ratio))
            j = floor(m * inv_q + shift)
            if j < 0:
                j = 0
            elif j > top:
                j = top
            k = k_rho * ratio**DENSITY_EXPONENT * (intercept[j] + slope[j] * m) * u
            c0 = 1.0 / cvx
            c1, c2, c3, c4, c5 = cvy * c0, cvz * c0, (gx - k * ux) * c0, (gy - k * uy) * c0, -k * uz * c0
            # stage d at the end along c
            dy, dvx, dvy, dvz = y + h * c1, vx + h * c3, vy + h * c4, vz + h * c5
            ux = dvx - wx
            uy = dvy - wy
            uz = dvz - wz
            u = sqrt(ux * ux + uy * uy + uz * uz)
            ratio = 1.0 - lapse_t * ((x + h) * sin_look + dy * cos_look)
            m = u / (a0 * sqrt(ratio))
            j = floor(m * inv_q + shift)
            if j < 0:
                j = 0
            elif j > top:
                j = top
            k = k_rho * ratio**DENSITY_EXPONENT * (intercept[j] + slope[j] * m) * u
            d0 = 1.0 / dvx
            h6 = h / 6.0
            return (
                t + h6 * (a0_ + 2.0 * (b0 + c0) + d0),
                y + h6 * (a1 + 2.0 * (b1 + c1) + dvy * d0),
                z + h6 * (a2 + 2.0 * (b2 + c2) + dvz * d0),
                vx + h6 * (a3 + 2.0 * (b3 + c3) + (gx - k * ux) * d0),
                vy + h6 * (a4 + 2.0 * (b4 + c4) + (gy - k * uy) * d0),
                vz + h6 * (a5 + 2.0 * (b5 + c5) + -k * uz * d0),
            )

        def rates_tabled(x, y, vx, vy, vz):
            """``rates`` with the drag table's lookup (``cd``, an even-grid ``drag.interpolator``) written out:
            the same arithmetic in the same order, so the same numbers to the last bit."""
            ux = vx - wx
            uy = vy - wy
            uz = vz - wz
            u = sqrt(ux * ux + uy * uy + uz * uz)
            ratio = 1.0 - lapse_t * (x * sin_look + y * cos_look)
            m = u / (a0 * sqrt(ratio))
            j = floor(m * inv_q + shift)
            if j < 0:
                j = 0
            elif j > top:
                j = top
            k = k_rho * ratio**DENSITY_EXPONENT * (intercept[j] + slope[j] * m) * u
            inv = 1.0 / vx
            return (inv, vy * inv, vz * inv, (gx - k * ux) * inv, (gy - k * uy) * inv, -k * uz * inv)

        def rates_level(x, y, vx, vy, vz):
            """``rates_tabled`` on a level sight line with no vertical wind (``level`` below): the terms that are
            exactly 0 or 1 there left out, so the same numbers to the last bit."""
            ux = vx - wx
            uz = vz - wz
            u = sqrt(ux * ux + vy * vy + uz * uz)
            ratio = 1.0 - lapse_t * y
            m = u / (a0 * sqrt(ratio))
            j = floor(m * inv_q + shift)
            if j < 0:
                j = 0
            elif j > top:
                j = top
            k = k_rho * ratio**DENSITY_EXPONENT * (intercept[j] + slope[j] * m) * u
            inv = 1.0 / vx
            nk = -k
            return (inv, vy * inv, vz * inv, nk * ux * inv, (gy - k * vy) * inv, nk * uz * inv)

        def rk4_level(x, s, h):
            """``rk4`` on a level sight line with no vertical wind (``level`` below), as ``rates_level`` is
            ``rates_tabled``: the same numbers to the last bit, some ten fewer operations a stage."""
            t, y, z, vx, vy, vz = s
            h2 = 0.5 * h
            # stage a at (x, s)
            ux = vx - wx
            uz = vz - wz
            u = sqrt(ux * ux + vy * vy + uz * uz)
            ratio = 1.0 - lapse_t * y
            m = u / (a0 * sqrt(ratio))
            j = floor(m * inv_q + shift)
            if j < 0:
                j = 0
            elif j > top:
                j = top
            k = k_rho * ratio**DENSITY_EXPONENT * (intercept[j] + slope[j] * m) * u
            a0_ = 1.0 / vx
            nk = -k
            a1, a2, a3, a4, a5 = vy * a0_, vz * a0_, nk * ux * a0_, (gy - k * vy) * a0_, nk * uz * a0_
            # stage b at the midpoint along a
            by, bvx, bvy, bvz = y + h2 * a1, vx + h2 * a3, vy + h2 * a4, vz + h2 * a5
            ux = bvx - wx
            uz = bvz - wz
            u = sqrt(ux * ux + bvy * bvy + uz * uz)
            ratio = 1.0 - lapse_t * by
            m = u / (a0 * sqrt(ratio))
            j = floor(m * inv_q + shift)
            if j < 0:
                j = 0
            elif j > top:
                j = top
            k = k_rho * ratio**DENSITY_EXPONENT * (intercept[j] + slope[j] * m) * u
            b0 = 1.0 / bvx
            nk = -k
            b1, b2, b3, b4, b5 = bvy * b0, bvz * b0, nk * ux * b0, (gy - k * bvy) * b0, nk * uz * b0
            # stage c at the midpoint along b
            cy, cvx, cvy, cvz = y + h2 * b1, vx + h2 * b3, vy + h2 * b4, vz + h2 * b5
            ux = cvx - wx
            uz = cvz - wz
            u = sqrt(ux * ux + cvy * cvy + uz * uz)
            ratio = 1.0 - lapse_t * cy
            m = u / (a0 * sqrt(ratio))
            j = floor(m * inv_q + shift)
            if j < 0:
                j = 0
            elif j > top:
                j = top
            k = k_rho * ratio**DENSITY_EXPONENT * (intercept[j] + slope[j] * m) * u
            c0 = 1.0 / cvx
            nk = -k
            c1, c2, c3, c4, c5 = cvy * c0, cvz * c0, nk * ux * c0, (gy - k * cvy) * c0, nk * uz * c0
            # stage d at the end along c
            dy, dvx, dvy, dvz = y + h * c1, vx + h * c3, vy + h * c4, vz + h * c5
            ux = dvx - wx
            uz = dvz - wz
            u = sqrt(ux * ux + dvy * dvy + uz * uz)
            ratio = 1.0 - lapse_t * dy
            m = u / (a0 * sqrt(ratio))
            j = floor(m * inv_q + shift)
            if j < 0:
                j = 0
            elif j > top:
                j = top
            k = k_rho * ratio**DENSITY_EXPONENT * (intercept[j] + slope[j] * m) * u
            d0 = 1.0 / dvx
            nk = -k
            h6 = h / 6.0
            return (
                t + h6 * (a0_ + 2.0 * (b0 + c0) + d0),
                y + h6 * (a1 + 2.0 * (b1 + c1) + dvy * d0),
                z + h6 * (a2 + 2.0 * (b2 + c2) + dvz * d0),
                vx + h6 * (a3 + 2.0 * (b3 + c3) + nk * ux * d0),
                vy + h6 * (a4 + 2.0 * (b4 + c4) + (gy - k * dvy) * d0),
                vz + h6 * (a5 + 2.0 * (b5 + c5) + nk * uz * d0),
            )

        uniform = getattr(cd, "uniform", None)
        if uniform is None:  # a BC band, a drag scale, an uneven table: the generic rates and step
            return rates
        inv_q, shift, intercept, slope, top = uniform
        # Level (look angle 0, no vertical wind): x sin + y cos is y, the wind's vertical part and gravity's
        # along the sight line are signed zeros, so uy = vy and gx - k ux = -k ux, exactly (a zero's sign
        # cannot reach a result: every such term is added to a non-zero one or squared).
        scalar = type(wy) is float and type(gx) is float and type(gy) is float  # not a batch's arrays
        level = scalar and sin_look == 0.0 and cos_look == 1.0 and wy == 0.0 and gx == 0.0 and gy != 0.0
        fused, step = (rates_level, rk4_level) if level else (rates_tabled, rk4)
        fused.rk4 = step
        fused.generic = rates  # the same equations through ``cd`` (tests/test_fast_paths.py)
        return fused

    ox, oy, oz = (2.0 * o for o in omega)

    def rates_rotating(x, y, vx, vy, vz):
        ux = vx - wx
        uy = vy - wy
        uz = vz - wz
        u = sqrt(ux * ux + uy * uy + uz * uz)
        ratio = 1.0 - lapse_t * (x * sin_look + y * cos_look)
        k = k_rho * ratio**DENSITY_EXPONENT * cd(u / (a0 * sqrt(ratio))) * u
        inv = 1.0 / vx
        return (
            inv,
            vy * inv,
            vz * inv,
            (gx - k * ux - (oy * vz - oz * vy)) * inv,
            (gy - k * uy - (oz * vx - ox * vz)) * inv,
            (-k * uz - (ox * vy - oy * vx)) * inv,
        )

    return rates_rotating


def stepper(rates):
    """``(x, s, h) -> rk4_step(rates, x, s, h)``: the fused step ``make_rates`` attaches to the plain
    equations (``rates.rk4``), else the generic one."""
    fused = getattr(rates, "rk4", None)
    if fused is not None:
        return fused
    return lambda x, s, h: rk4_step(rates, x, s, h)


def rk4_step(rates, x, s, h):
    """One classical Runge-Kutta step of size h in x; s = (t, y, z, vx, vy, vz)."""
    t, y, z, vx, vy, vz = s
    h2 = 0.5 * h
    a0, a1, a2, a3, a4, a5 = rates(x, y, vx, vy, vz)
    b0, b1, b2, b3, b4, b5 = rates(x + h2, y + h2 * a1, vx + h2 * a3, vy + h2 * a4, vz + h2 * a5)
    c0, c1, c2, c3, c4, c5 = rates(x + h2, y + h2 * b1, vx + h2 * b3, vy + h2 * b4, vz + h2 * b5)
    d0, d1, d2, d3, d4, d5 = rates(x + h, y + h * c1, vx + h * c3, vy + h * c4, vz + h * c5)
    h6 = h / 6.0
    return (
        t + h6 * (a0 + 2.0 * (b0 + c0) + d0),
        y + h6 * (a1 + 2.0 * (b1 + c1) + d1),
        z + h6 * (a2 + 2.0 * (b2 + c2) + d2),
        vx + h6 * (a3 + 2.0 * (b3 + c3) + d3),
        vy + h6 * (a4 + 2.0 * (b4 + c4) + d4),
        vz + h6 * (a5 + 2.0 * (b5 + c5) + d5),
    )


def shot_rates(
    area,
    mass,
    form_factor,
    cd,
    wind_speed,
    wind_from,
    look,
    rho0,
    a0,
    t0,
    *,
    wind: bool = True,
    cos=math.cos,
    sin=math.sin,
    sqrt=math.sqrt,
    wind_vertical=0.0,
    omega=None,
    gravity=G0,
):
    """``make_rates`` for a shot: drag constant ``k = S i/(2m)``, the wind (horizontal, plus an upward
    ``wind_vertical``) turned into the (possibly inclined) LOS frame, gravity's components in it, and the
    Earth's rotation ``omega`` in the LOS frame or None; ``gravity`` the local g (m/s^2). Shot values may be numpy arrays (pass numpy's
    ``cos``/``sin``); ``look`` is one angle for all."""
    sin_l, cos_l = math.sin(look), math.cos(look)
    wx, wz = wind_components(wind_speed, wind_from, cos, sin) if wind else (0.0, 0.0)
    wv = wind_vertical if wind else 0.0
    if isinstance(wv, (int, float)) and wv == 0.0:
        v_wind = (wx * cos_l, -wx * sin_l, wz)
    else:
        v_wind = (wx * cos_l + wv * sin_l, -wx * sin_l + wv * cos_l, wz)
    k_drag = area * form_factor / (2.0 * mass)
    return make_rates(
        k_drag, cd, v_wind, -gravity * sin_l, -gravity * cos_l, sin_l, cos_l, rho0, a0, t0, sqrt, omega
    ), v_wind


def wind_segments(shot: Shot) -> tuple[tuple[float, float, float, float], ...]:
    """(from range, speed, from, vertical) of each wind along the range, the first from 0: the plain wind,
    then the zones (a zone from 0 replaces the plain wind; of two zones from one range the last counts)."""
    out = [(0.0, shot.wind_speed, shot.wind_from, 0.0)]
    for start, speed, wind_from, vertical in sorted(shot.wind_zones, key=lambda zone: zone[0]):
        start = max(0.0, float(start))
        if start <= out[-1][0]:
            out[-1] = (out[-1][0], speed, wind_from, vertical)
        else:
            out.append((start, speed, wind_from, vertical))
    return tuple(out)


class _Segment(NamedTuple):
    start: float  # m along the LOS: these rates apply from here on
    rates: object
    mach: object
    # With BC-band edges: the rates of each band, fastest first, its factor fixed (``_advance`` flies each
    # sub-step between edges in one band, as a step that ends exactly at the edge must).
    bands: tuple = ()


class _Model:
    """The equations of motion of a shot: one ``_Segment`` per wind along the range, and ``launch``."""

    __slots__ = ("segments", "launch", "edges")

    def __init__(self, segments: tuple[_Segment, ...], launch, edges: tuple[float, ...] = ()):
        self.segments = segments
        self.launch = launch
        self.edges = edges  # Mach of each BC-band edge (a jump in CD), decreasing: exact step ends

    def edges_below(self, mach: float) -> list[float]:
        """The BC-band edges a bullet at ``mach`` will still cross, in the order it crosses them."""
        return [e for e in self.edges if e < mach]

    @property
    def rates(self):
        return self.segments[0].rates

    @property
    def mach(self):
        return self.segments[0].mach

    def at(self, x: float) -> _Segment:
        """The segment a step starting at ``x`` flies through."""
        seg = self.segments[0]
        for other in self.segments[1:]:
            if x < other.start:
                break
            seg = other
        return seg


_AIR_KEY = attrgetter("temperature", "pressure", "humidity", "altitude")  # all an Air has (test_fast_paths)
_EQUATIONS: dict = {}  # _model's memo of _equations (a pure function's results: no state that shows)
EQUATIONS_KEPT = 32


def _model(shot: Shot, *, wind: bool = True, level: bool = False, zero: bool = False) -> _Model:
    """The equations of motion of ``shot``; ``zero`` = in its zero conditions (no wind, no Earth rotation,
    the zero's air, muzzle velocity and look angle, level unless given).

    The equations (``_equations``: the rates, the Mach function and the BC-band edges of each wind) do not
    depend on the muzzle velocity or the sight height, only the launch does; they are remembered by
    everything else they are built from (the drag table by identity: the objects are kept with them, so the
    identity cannot be another table's), the last ``EQUATIONS_KEPT``, so the zero and the flight of every
    shot of a sweep over muzzle velocity, range or elevation build them once (a table given as a list, which
    may change, is not remembered). The same functions, so the same numbers to the bit."""
    air = (shot.zero_air or shot.air) if zero else shot.air
    look = shot.zero_look_angle if zero else 0.0 if level else shot.look_angle
    v0 = (shot.zero_velocity or shot.muzzle_velocity) if zero else shot.muzzle_velocity
    wind = wind and not zero
    rotating = shot.latitude is not None and shot.azimuth is not None and not zero
    machs, cds = shot.drag_mach, shot.drag_cd
    key = (
        id(machs),
        id(cds),
        *_AIR_KEY(air),
        look,
        math.copysign(1.0, look),  # -0.0 == 0.0, but its sine is -0.0
        shot.bc_bands,
        shot.drag_scale,
        shot.diameter,
        shot.mass,
        shot.form_factor,
        shot.gravity,
        (shot.wind_speed, shot.wind_from, shot.wind_zones) if wind else None,
        (shot.latitude, shot.azimuth) if rotating else None,
    )
    known = _EQUATIONS.get(key)
    if known is None or known[0] is not machs or known[1] is not cds:
        known = (machs, cds, _equations(shot, air, look, wind, rotating))
        if type(machs) is tuple and type(cds) is tuple:  # not a list that may change
            if len(_EQUATIONS) >= EQUATIONS_KEPT:
                _EQUATIONS.clear()
            _EQUATIONS[key] = known
    segments, edges = known[2]
    sight = shot.sight_height

    def launch(elevation, windage=0.0):
        if windage == 0.0:
            return (0.0, -sight, 0.0, v0 * math.cos(elevation), v0 * math.sin(elevation), 0.0)
        horizontal = v0 * math.cos(elevation)
        return (
            0.0,
            -sight,
            0.0,
            horizontal * math.cos(windage),
            v0 * math.sin(elevation),
            horizontal * math.sin(windage),
        )

    return _Model(segments, launch, edges)


def _equations(shot: Shot, air: Air, look: float, wind: bool, rotating: bool):
    """(segments, BC-band edges) of ``_model``: the rates and the Mach function of each wind along the range
    in ``air`` on a sight line ``look`` above the horizontal, with the wind or calm, with the Earth's rotation
    or without."""
    rho0, a0, t0 = density(air), speed_of_sound(air), air.temperature
    sin_l, cos_l = math.sin(look), math.cos(look)
    plain_cd = _drag.interpolator(shot.drag_mach, shot.drag_cd)
    cd = plain_cd
    if shot.bc_bands or shot.drag_scale:
        cd = _drag.modulated(plain_cd, a0, shot.bc_bands, shot.drag_scale)
    edge_speeds, factors = band_factors(shot.bc_bands)
    band_cds = (
        tuple(_drag.modulated(plain_cd, a0, ((0.0, f),), shot.drag_scale) for f in factors) if edge_speeds else ()
    )
    omega = earth_rotation(shot.latitude, shot.azimuth, look) if rotating else None
    lapse_t = LAPSE / t0

    def segment(start, speed, wind_from, vertical) -> _Segment:
        def rates_with(drag):
            return shot_rates(
                shot.area,
                shot.mass,
                shot.form_factor,
                drag,
                speed,
                wind_from,
                look,
                rho0,
                a0,
                t0,
                wind=wind,
                wind_vertical=vertical,
                omega=omega,
                gravity=shot.gravity,
            )

        rates, v_wind = rates_with(cd)
        bands = tuple(rates_with(c)[0] for c in band_cds)

        def mach(x, s):
            ux, uy, uz = s[3] - v_wind[0], s[4] - v_wind[1], s[5] - v_wind[2]
            ratio = 1.0 - lapse_t * (x * sin_l + s[1] * cos_l)
            return math.sqrt(ux * ux + uy * uy + uz * uz) / (a0 * math.sqrt(ratio))

        mach.terms = (*v_wind, lapse_t, sin_l, cos_l, a0)  # for _solve's test of a crossing without the roots
        return _Segment(start, rates, mach, bands)

    if not wind:
        winds = ((0.0, 0.0, 0.0, 0.0),)
    elif shot.wind_zones:
        winds = wind_segments(shot)
    else:
        winds = ((0.0, shot.wind_speed, shot.wind_from, 0.0),)
    return tuple([segment(*w) for w in winds]), tuple(v / a0 for v in edge_speeds)


def band_factors(bands) -> tuple[tuple[float, ...], tuple[float, ...]]:
    """(edges, factors) of BC bands (``Shot.bc_bands``, increasing velocity, each applying above its
    velocity, the lowest below it too; ``drag.band_index``): the velocities (m/s, decreasing) where the
    factor changes, and the factor above the first edge, then below each edge in turn (one more than
    the edges). No edges (one band, or all equal): ((), ())."""
    edges = sorted({v for (v, f), (_, f_below) in zip(bands[1:], bands) if f != f_below}, reverse=True)
    if not edges:
        return (), ()
    thresholds = [v for v, _ in bands]
    below = [bands[max(_drag.band_index(thresholds, v), 0)][1] for v in edges]  # at v itself: the band below
    return tuple(edges), (bands[-1][1], *below)


def band_edges(bands, a0: float) -> tuple[float, ...]:
    """The Mach numbers, decreasing, where a BC band's factor changes (``drag.modulated`` reads the band
    from M a0)."""
    return tuple(v / a0 for v in band_factors(bands)[0])


def _advance(seg: _Segment, x: float, s, x_next: float, edges: list[float], m: float):
    """One RK4 step from ``x`` to ``x_next``, ended and restarted exactly at every BC-band edge it crosses
    (``edges``, decreasing Mach, popped as crossed), each sub-step flown in one band (``_Segment.bands``):
    CD jumps at an edge, and an RK4 step across a jump, or with a stage that reads the other band, is only
    first-order accurate (0.76 in at 1000 yd for 50 yd steps, issue 25). Returns (state at x_next, and the
    start, state and Mach of the last sub-step, and the segment with its band's rates, for the Mach
    events' refinement)."""
    band = seg._replace(rates=seg.bands[len(seg.bands) - 1 - len(edges)])
    s1 = rk4_step(band.rates, x, s, x_next - x)
    while edges:
        m1 = seg.mach(x_next, s1)
        if m1 > edges[0]:
            break
        x, s = _refine(band, x, s, m, x_next, s1, m1, edges[0])
        m = edges.pop(0)
        band = seg._replace(rates=seg.bands[len(seg.bands) - 1 - len(edges)])
        s1 = rk4_step(band.rates, x, s, x_next - x) if x_next > x else s
    return s1, x, s, m, band


def step_grid(stops, step: float) -> list[float]:
    """Step ends from 0 to the last stop: a uniform grid with every stop inserted exactly."""
    return list(_step_grid(tuple(stops), step))


@cache
def _step_grid(stops: tuple[float, ...], step: float) -> tuple[float, ...]:
    end = stops[-1]
    nodes = set(stops)
    n = int(end / step)
    nodes.update(k * step for k in range(1, n + 1))
    out = sorted(v for v in nodes if 0.0 < v <= end)
    # Merge nodes closer than a millimetre: they only cost a step.
    merged: list[float] = []
    for v in out:
        if merged and v - merged[-1] < 1e-3 and merged[-1] not in stops:
            merged[-1] = v
        else:
            merged.append(v)
    return tuple(merged)


def _height_at(model: _Model, shot: Shot, elevation: float, x_target: float) -> float:
    """y at range x_target (``model`` in the zero conditions: no wind), for zeroing."""
    step, s, x = stepper(model.rates), model.launch(elevation), 0.0
    n = max(1, math.ceil(x_target / shot.step))
    h = x_target / n
    vmin = shot.min_velocity
    seg = model.segments[0]
    m = seg.mach(x, s) if model.edges else 0.0
    edges = model.edges_below(m)
    for k in range(n):
        if model.edges:  # the edges still ahead of the speed now (a wind can take it back above one)
            edges = model.edges_below(m)
        if edges:
            x_next = x_target if k == n - 1 else x + h
            s, _, _, m, _ = _advance(seg, x, s, x_next, edges, m)
            m = seg.mach(x_next, s)
        else:
            s = step(x, s, h)
        x += h
        if not (s[3] > 0.0 and s[3] * s[3] + s[4] * s[4] >= vmin * vmin):
            raise TrajectoryError(
                f"the bullet falls below the minimum velocity before the zero range ({x:.1f} m of {x_target:.1f} m)"
            )
    return s[1]


ZERO_TOLERANCE = 1e-7  # m of height at the zero range
ZERO_ITERATIONS = 30
ZERO_BOUNDS = (-0.5, 0.7)  # rad: outside, the bullet cannot be zeroed there on a flat trajectory


def _pick(condition, a, b):
    return a if condition else b


def zero_first_guess(sight_height, offset_up, zero_range):
    """The bore angle of a straight line from the bore to the zero point: the zeroing iteration's start."""
    return math.atan2(sight_height + offset_up, zero_range)


def zero_secant_step(e0, y0, e1, y1, zero_range, where=_pick):
    """The next bore angle of the zeroing iteration, shared by :func:`zero_elevation` and
    ``batch.zero_elevation`` (which passes ``numpy.where`` to step every shot at once): the secant through
    the last two (angle, height) pairs, or the near-exact slope dy/d(elevation) ~ x when the secant is
    flat, backward or undefined."""
    moved = e1 != e0
    slope = where(moved, (y1 - y0) / where(moved, e1 - e0, 1.0), zero_range)
    slope = where(slope > 0, slope, zero_range)
    return e1 - y1 / slope


def zero_elevation(shot: Shot) -> float:
    """Bore elevation above the LOS that puts the bullet on the LOS at the zero range (or
    ``zero_offset_up`` above it: a rifle zeroed high).

    Solved with no wind and no Earth rotation, in the zero conditions (``zero_air``, ``zero_velocity``,
    ``zero_look_angle``: by default the current air and muzzle velocity on a level LOS: a rifle is
    zeroed on a flat range; the same bore-to-sight angle then serves any look angle). Newton steps
    with the near-exact slope dy/d(elevation) ~ x, then secant: converges in 2-4 solves.
    """
    xz = shot.zero_range
    if not 0 < xz <= MAX_RANGE:
        raise TrajectoryError(f"the zero range must be positive and within {MAX_RANGE / 1000:g} km")
    model = _model(shot, zero=True)
    rk4 = None if model.edges else getattr(model.segments[0].rates, "rk4", None)
    if rk4 is None:

        def height(elevation):
            return _height_at(model, shot, elevation, xz)

    else:  # ``_height_at`` written out for the plain equations: the same steps and test
        n = max(1, math.ceil(xz / shot.step))
        h = xz / n
        vmin = shot.min_velocity
        vmin2 = vmin * vmin
        launch = model.launch

        def height(elevation):
            s, x = launch(elevation), 0.0
            for _ in range(n):
                s = rk4(x, s, h)
                x += h
                if not (s[3] > 0.0 and s[3] * s[3] + s[4] * s[4] >= vmin2):
                    raise TrajectoryError(
                        f"the bullet falls below the minimum velocity before the zero range ({x:.1f} m of {xz:.1f} m)"
                    )
            return s[1]

    up = shot.zero_offset_up
    e0 = zero_first_guess(shot.sight_height, up, xz)
    y0 = height(e0) - up
    e1 = e0 - y0 / xz
    for _ in range(ZERO_ITERATIONS):
        y1 = height(e1) - up
        if abs(y1) < ZERO_TOLERANCE:
            return e1
        e0, y0, e1 = e1, y1, zero_secant_step(e0, y0, e1, y1, xz)
        if not ZERO_BOUNDS[0] < e1 < ZERO_BOUNDS[1]:
            break
    raise TrajectoryError(f"cannot zero at {xz:.1f} m: the bullet does not reach it on a flat trajectory")


def zero_windage(shot: Shot) -> float:
    """Bore direction right of the LOS (rad) that puts the point of impact ``zero_offset_right`` right of
    the aim at the zero range. Exact for a zero with no wind on a level LOS: drag then slows the cross
    velocity in step with the forward one, so the path is straight in plan, z = x tan(windage)."""
    if shot.zero_offset_right == 0.0:
        return 0.0
    return math.atan2(shot.zero_offset_right, shot.zero_range)


def coriolis_closed_form(latitude: float, look_angle: float, t_dx: float) -> float:
    """The horizontal deflection by the Earth's rotation from the latitude alone (m, right +).

    For a flat shot the cross acceleration 2 Ω sin λ v_x meets the same drag as the forward velocity, so
    v_z = 2 Ω sin λ t v_x exactly (differentiate: d(t v_x)/dt = v_x - k t v_x), and
    Z = 2 Ω sin λ ∫ t dx = 2 Ω sin λ (X T - ∫₀ᵀ x dt) (by parts). ``t_dx`` is ∫₀ˣ t dx along the flown
    path. The textbook Ω X T sin λ neglects the slowing and is some 18 % high at 1000 yd. On an inclined
    LOS only the part of Ω normal to the LOS plane that does not depend on the azimuth, cos θ sin λ, is
    kept; the vertical (Eötvös) term needs the azimuth. (Goldstein, *Classical Mechanics*, 3rd ed.
    §4.10, for -2 Ω × v; the closed form as derived here.)
    """
    return 2.0 * EARTH_ROTATION * math.sin(latitude) * math.cos(look_angle) * t_dx


def _t_dx_step(h: float, t0: float, vx0: float, t1: float, vx1: float) -> float:
    """∫ t dx over one step from the values and slopes dt/dx = 1/v_x at its ends (the corrected
    trapezoid, exact for cubics)."""
    return 0.5 * h * (t0 + t1) + h * h * (1.0 / vx0 - 1.0 / vx1) / 12.0


def _row(shot: Shot, mach, elevation: float, x: float, s, kind: str = "range", coriolis_horizontal: float = 0.0) -> Row:
    """A row from the state ``s`` at ``x``; ``mach`` the Mach function of the wind there."""
    t, y, z, vx, vy, vz = s
    v2 = vx * vx + vy * vy + vz * vz
    y_bore = -shot.sight_height + x * math.tan(elevation)
    if coriolis_horizontal:
        return Row(
            x,
            t,
            -y,
            z + coriolis_horizontal,
            math.sqrt(v2),
            mach(x, s),
            0.5 * shot.mass * v2,
            y_bore - y,
            kind,
            0.0,
            coriolis_horizontal,
        )
    # Row's own tuple, every field in order (a named tuple built from keywords costs twice as much, and its
    # ``__new__`` is one more call)
    return _new_row(Row, (x, t, -y, z, math.sqrt(v2), mach(x, s), 0.5 * shot.mass * v2, y_bore - y, kind, 0.0, 0.0))


_new_row = tuple.__new__


TAYLOR_REACH = 1e-2  # m: the longest first-order Taylor correction of a Mach event's state


def _refine(seg: _Segment, x0: float, s0, m0: float, x1: float, s1, m1: float, target: float, *, taylor: bool = False):
    """Exact crossing of Mach ``target`` inside one step.

    A first guess from the cubic Hermite interpolant of the state between the step ends (values and
    x-derivatives), then secant steps on the length of a real RK4 sub-step from ``x0``: the drag
    table's kinks (Mach 1.0 has one) make the interpolant alone a few decimetres off.

    ``taylor`` (the Mach events, not the BC-band edges, which stay exact RK4 step ends): Newton steps
    instead, each from a real RK4 sub-step from ``x0``, with dM/dx along the state's own rates; once the
    Newton correction is under ``TAYLOR_REACH`` the state there is the sub-step's plus the correction times
    its rates (first-order Taylor: off by about dx^2/2 times the second derivative, under 1e-8 m and
    1e-8 Mach), so one or two sub-steps find a crossing instead of three or four.

    The Mach of a state (``seg.mach``) is written out where it is taken, the same arithmetic in the same
    order (so the same numbers to the last bit), without the calls and the interpolant's tuples.
    """
    rates, mach = seg.rates, seg.mach
    wx, wy, wz, lapse_t, sin_l, cos_l, a0 = mach.terms
    sqrt = math.sqrt
    h = x1 - x0
    _, y0, _, vx0, vy0, vz0 = s0
    _, y1, _, vx1, vy1, vz1 = s1
    _, p1, _, p3, p4, p5 = rates(x0, y0, vx0, vy0, vz0)
    _, q1, _, q3, q4, q5 = rates(x1, y1, vx1, vy1, vz1)

    lo, m_lo, hi, m_hi = 0.0, m0, 1.0, m1
    theta = (m0 - target) / (m0 - m1)
    for _ in range(2):  # toward the root of the interpolant: cheap arithmetic
        # the cubic Hermite at x0 + theta h (y, vx, vy, vz: what Mach needs)
        t2, t3 = theta * theta, theta * theta * theta
        a, b = 2 * t3 - 3 * t2 + 1, (t3 - 2 * t2 + theta) * h
        c, d = -2 * t3 + 3 * t2, (t3 - t2) * h
        y = a * y0 + b * p1 + c * y1 + d * q1
        ux = a * vx0 + b * p3 + c * vx1 + d * q3 - wx
        uy = a * vy0 + b * p4 + c * vy1 + d * q4 - wy
        uz = a * vz0 + b * p5 + c * vz1 + d * q5 - wz
        ratio = 1.0 - lapse_t * ((x0 + theta * h) * sin_l + y * cos_l)
        m = sqrt(ux * ux + uy * uy + uz * uz) / (a0 * sqrt(ratio))
        if m > target:
            lo, m_lo = theta, m
        else:
            hi, m_hi = theta, m
        theta = lo + (hi - lo) * (m_lo - target) / (m_lo - m_hi)
    lo, m_lo, hi, m_hi = 0.0, m0, 1.0, m1
    step = stepper(rates)
    if taylor:
        for _ in range(30):
            x = x0 + theta * h
            s = step(x0, s0, theta * h)
            t_, y_, z_, vx_, vy_, vz_ = s
            ux, uy, uz = vx_ - wx, vy_ - wy, vz_ - wz
            u2 = ux * ux + uy * uy + uz * uz
            ratio = 1.0 - lapse_t * (x * sin_l + y_ * cos_l)
            m = sqrt(u2) / (a0 * sqrt(ratio))
            if abs(m - target) < 1e-8:
                return x, s
            if m > target:
                lo, m_lo = theta, m
            else:
                hi, m_hi = theta, m
            d0_, d1_, d2_, d3_, d4_, d5_ = rates(x, y_, vx_, vy_, vz_)
            # dM/dx of M = |u| / (a0 sqrt(1 - lapse_t (x sin + y cos))) along the rates
            slope = m * ((ux * d3_ + uy * d4_ + uz * d5_) / u2 + 0.5 * lapse_t * (sin_l + d1_ * cos_l) / ratio)
            dx = (target - m) / slope if slope < 0.0 else math.inf
            if abs(dx) <= TAYLOR_REACH:
                xe, ye = x + dx, y_ + dx * d1_
                vxe, vye, vze = vx_ + dx * d3_, vy_ + dx * d4_, vz_ + dx * d5_
                ux, uy, uz = vxe - wx, vye - wy, vze - wz
                ratio = 1.0 - lapse_t * (xe * sin_l + ye * cos_l)
                if abs(sqrt(ux * ux + uy * uy + uz * uz) / (a0 * sqrt(ratio)) - target) < 1e-8:
                    return xe, (t_ + dx * d0_, ye, z_ + dx * d2_, vxe, vye, vze)
            nxt = theta + dx / h
            if not lo < nxt < hi:
                nxt = lo + (hi - lo) * (m_lo - target) / (m_lo - m_hi)
            theta = nxt
        return x0 + theta * h, s
    prev = (theta + 1.0, m + (m1 - m0))  # the step's mean dM/dtheta seeds the secant
    s = s1
    for _ in range(30):
        s = step(x0, s0, theta * h)
        m = mach(x0 + theta * h, s)
        if abs(m - target) < 1e-8:  # ~1e-5 m along the range
            break
        if m > target:
            lo, m_lo = theta, m
        else:
            hi, m_hi = theta, m
        nxt = theta - (m - target) * (theta - prev[0]) / (m - prev[1]) if prev and m != prev[1] else None
        if nxt is None or not lo < nxt < hi:
            nxt = lo + (hi - lo) * (m_lo - target) / (m_lo - m_hi)
        prev = (theta, m)
        theta = nxt
    return x0 + theta * h, s


def _check_ranges(ranges) -> list[float]:
    stops = sorted(set(map(float, ranges)))
    if not stops:
        raise TrajectoryError("no ranges requested")
    if not stops[0] >= 0:
        raise TrajectoryError("ranges must not be negative")
    if not stops[-1] <= MAX_RANGE:
        raise TrajectoryError(f"ranges beyond {MAX_RANGE / 1000:g} km are out of reach of any small arm")
    return stops


def solve(
    shot: Shot, ranges, elevation: float | None = None, *, dense: bool = False, events: bool = True
) -> Trajectory:
    """Fly the shot and return rows at exactly the requested ranges (m along the LOS).

    ``elevation`` (bore above LOS, rad) defaults to the zero of ``shot``; the bore's windage is
    ``zero_windage(shot)``. Mach 1.2 (transonic) and Mach 1.0 (subsonic) crossings are returned as exact
    event rows. Raises ``RangeNotReached`` if the bullet slows below ``shot.min_velocity`` first.

    With latitude and azimuth the Earth's rotation is integrated in 3-D (``make_rates``); its parts of
    drop and windage (``coriolis_vertical``/``coriolis_horizontal``) are the differences from the same
    shot on a non-rotating Earth, flown once more. With the latitude alone the horizontal part is
    ``coriolis_closed_form`` along the flown path.
    """
    stops = _check_ranges(ranges)
    if elevation is None:
        elevation = zero_elevation(shot)
    if shot.latitude is None or shot.azimuth is None:  # not shot.rotating_earth == "3d"
        return _solve(shot, stops, elevation, dense, events)
    still = _solve(replace(shot, latitude=None, azimuth=None), stops, elevation, False, False)
    traj = _solve(shot, stops, elevation, dense, events)
    rows = tuple(
        r._replace(coriolis_vertical=q.drop - r.drop, coriolis_horizontal=r.windage - q.windage)
        for r, q in zip(traj.rows, still.rows)
    )
    return replace(traj, rows=rows)


def shortened(longer: Trajectory, ranges, step: float) -> Trajectory | None:
    """What ``solve(shot, ranges, elevation, events=True)`` returns (not dense), taken from ``longer``, the
    same call's trajectory for more ranges of which ``ranges`` are all those up to the last of them; None when
    they are not.

    The steps end at ``_step_grid``'s nodes: every multiple of ``step`` and every range asked for, nodes
    closer than a millimetre merged into the range. Up to the last of ``ranges`` both calls have the same
    nodes (the same multiples, the same ranges; a multiple a rounding past ``int(end / step)`` is merged into
    the end either way), so the same steps from the same launch, the same rows and the same Mach events, to
    the last bit. An event is refined inside the step it was found in: one within a step of the last range
    (where the step it came from cannot be told by its range alone) returns None."""
    stops = sorted({float(r) for r in ranges})
    if not stops:
        return None
    end = stops[-1]
    rows = tuple(r for r in longer.rows if r.range <= end)
    if [r.range for r in rows] != stops or len(rows) == len(longer.rows):
        return None
    if any(abs(e.range - end) <= step for e in longer.events):
        return None
    events = tuple(e for e in longer.events if e.range < end)
    return Trajectory(longer.elevation, rows, events, (), longer.bore_windage)


def _pieces(model: _Model, grid: tuple[float, ...], starts: list[float]) -> list[tuple[_Segment, tuple[float, ...]]]:
    """The step ends of ``grid`` split by wind zone: a step belongs to the zone it starts in (every zone
    start is a step end, so no step straddles two winds)."""
    if not starts:
        return [(model.segments[0], grid)]
    bounds = [0.0, *starts, math.inf]
    out = []
    for lo, hi in zip(bounds, bounds[1:]):
        nodes = tuple(x for x in grid if lo < x <= hi)
        if nodes:
            out.append((model.at(lo), nodes))
    return out


def _solve(shot: Shot, stops: list[float], elevation: float, dense: bool, events: bool) -> Trajectory:
    model = _model(shot)
    windage = zero_windage(shot)
    segments = model.segments
    if (
        not dense
        and not model.edges
        and shot.latitude is None
        and getattr(segments[0].rates, "rk4", None) is not None
        and (len(segments) == 1 or all(sg.start >= stops[-1] for sg in segments[1:]))
    ):
        return _fly_plain(
            shot, segments[0], _step_grid(tuple(stops), shot.step), stops, elevation, windage, events, model
        )
    starts = [sg.start for sg in model.segments[1:] if sg.start < stops[-1]]
    grid = _step_grid(tuple(sorted(set(stops) | set(starts))) if starts else tuple(stops), shot.step)
    pieces = _pieces(model, grid, starts)
    closed_form = shot.rotating_earth == "closed-form"
    per_t_dx = coriolis_closed_form(shot.latitude, shot.look_angle, 1.0) if closed_form else 0.0  # linear in ∫t dx
    t_dx = t_dx_prev = 0.0
    s = model.launch(elevation, windage)
    x = 0.0
    mach = model.segments[0].mach
    m_prev = mach(x, s)
    wanted = set(stops)
    rows: list[Row] = []
    evs: list[Row] = []
    dense_rows: list[Row] = [_row(shot, mach, elevation, 0.0, s)] if dense else []
    if 0.0 in wanted:
        rows.append(_row(shot, mach, elevation, 0.0, s))
    thresholds = [(TRANSONIC_MACH, "transonic"), (SUBSONIC_MACH, "subsonic")] if events else []
    thresholds = [th for th in thresholds if m_prev > th[0]]
    vmin2 = shot.min_velocity**2
    edges = model.edges_below(m_prev)
    # The Mach events: at each step end the squared airspeed is held against the next threshold's (no square
    # roots); only a step that may cross it takes the Mach numbers at its ends, with the functions the steps
    # that ended there flew (``prev_mach``), as refining it needs.
    prev_mach, known = mach, True  # m_prev is the Mach at x when known
    for seg, nodes in pieces:
        step, mach = stepper(seg.rates), seg.mach
        wx, wy, wz, lapse_t, sin_l, cos_l, a0 = mach.terms
        for x_next in nodes:
            s_prev, x_prev = s, x
            band = seg
            if model.edges:  # the edges still ahead of the speed now: a wind zone can take it back above one
                m_start = mach(x, s)
                edges = model.edges_below(m_start)
            if edges:  # the Mach events below refine within the last sub-step, in its band
                s, x_sub, s_sub, m_sub, band = _advance(seg, x, s, x_next, edges, m_start)
            else:
                s, x_sub = step(x, s, x_next - x), x
            x = x_next
            v2 = s[3] * s[3] + s[4] * s[4] + s[5] * s[5]
            if not (s[3] > 0.0 and v2 >= vmin2 and math.isfinite(v2)):
                reached = [r.range for r in rows]
                missing = next(r for r in stops if r >= x_next)
                raise RangeNotReached(
                    missing,
                    reached[-1] if reached else None,
                    x_prev,
                    f"the bullet slows below {shot.min_velocity:.1f} m/s before {missing:.1f} m "
                    f"(it reaches {x_prev:.1f} m)",
                )
            if closed_form:
                t_dx_prev = t_dx
                t_dx += _t_dx_step(x - x_prev, s_prev[0], s_prev[3], s[0], s[3])
            if thresholds:
                ux, uy, uz = s[3] - wx, s[4] - wy, s[5] - wz
                limit = thresholds[0][0] * a0
                ratio = 1.0 - lapse_t * (x * sin_l + s[1] * cos_l)
                if ux * ux + uy * uy + uz * uz > limit * limit * ratio * (1.0 + 1e-9):  # clearly above it
                    known, prev_mach = False, mach
                else:
                    if not known:
                        m_prev = prev_mach(x_prev, s_prev)
                    m_now = mach(x, s)
                    while thresholds and m_now <= thresholds[0][0]:
                        target, name = thresholds.pop(0)
                        if x_sub != x_prev and m_sub > target:
                            xe, se = _refine(band, x_sub, s_sub, m_sub, x, s, m_now, target, taylor=True)
                        else:
                            xe, se = _refine(band, x_prev, s_prev, m_prev, x, s, m_now, target, taylor=True)
                        t_dx_e = (
                            t_dx_prev + _t_dx_step(xe - x_prev, s_prev[0], s_prev[3], se[0], se[3])
                            if closed_form
                            else 0.0
                        )
                        evs.append(_row(shot, mach, elevation, xe, se, name, per_t_dx * t_dx_e))
                    m_prev, known, prev_mach = m_now, True, mach
            if dense:
                dense_rows.append(_row(shot, mach, elevation, x, s, "range", per_t_dx * t_dx))
            if x in wanted:
                rows.append(_row(shot, mach, elevation, x, s, "range", per_t_dx * t_dx))
    return Trajectory(
        elevation=elevation, rows=tuple(rows), events=tuple(evs), dense=tuple(dense_rows), bore_windage=windage
    )


def _fly_plain(
    shot: Shot, seg: _Segment, grid, stops: list[float], elevation: float, windage: float, events: bool, model: _Model
) -> Trajectory:
    """``_solve`` for the plain shot (one wind over the requested ranges, no BC-band edges, no Earth rotation,
    no dense rows, the fused step): the same steps, tests, events and rows, written out for that case only
    (each step's end state unpacked once, the Mach and the rows built inline, nothing tested per step that
    cannot happen), so every number is the same to the last bit (tests/test_fast_paths.py)."""
    rk4, mach = seg.rates.rk4, seg.mach
    wx, wy, wz, lapse_t, sin_l, cos_l, a0 = mach.terms
    sqrt, new_row, inf = math.sqrt, tuple.__new__, math.inf
    s = model.launch(elevation, windage)
    x = 0.0
    m_prev = mach(x, s)
    wanted = set(stops)
    rows: list[Row] = []
    evs: list[Row] = []
    if 0.0 in wanted:
        rows.append(_row(shot, mach, elevation, 0.0, s))
    thresholds = []
    if events and m_prev > TRANSONIC_MACH:
        thresholds.append((TRANSONIC_MACH, "transonic"))
    if events and m_prev > SUBSONIC_MACH:
        thresholds.append((SUBSONIC_MACH, "subsonic"))
    vmin2 = shot.min_velocity**2
    half_mass = 0.5 * shot.mass
    tan_e = math.tan(elevation)
    minus_sight = -shot.sight_height
    limit = thresholds[0][0] * a0 if thresholds else 0.0
    limit2 = limit * limit
    known = True  # m_prev is the Mach at x when known
    u2_prev = ratio_prev = 1.0  # the squared airspeed and the lapse ratio at the step's start, once not known
    for x_next in grid:
        s_prev, x_prev = s, x
        s = rk4(x, s, x_next - x)
        t, y, z, vx, vy, vz = s
        x = x_next
        v2 = vx * vx + vy * vy + vz * vz
        if not (vx > 0.0 and vmin2 <= v2 < inf):  # v2 >= vmin2 and math.isfinite(v2), without the call
            reached = [r.range for r in rows]
            missing = next(r for r in stops if r >= x_next)
            raise RangeNotReached(
                missing,
                reached[-1] if reached else None,
                x_prev,
                f"the bullet slows below {shot.min_velocity:.1f} m/s before {missing:.1f} m "
                f"(it reaches {x_prev:.1f} m)",
            )
        want = x in wanted
        if not (thresholds or want):
            continue
        # the airspeed and the air's lapse at x (``mach``'s terms), for the events' test and the row's Mach
        ux, uy, uz = vx - wx, vy - wy, vz - wz
        ratio = 1.0 - lapse_t * (x * sin_l + y * cos_l)
        u2 = ux * ux + uy * uy + uz * uz
        if thresholds:
            if u2 > limit2 * ratio * (1.0 + 1e-9):  # clearly above it
                known = False
            else:
                if not known:  # mach(x_prev, s_prev), from the terms the step before kept
                    m_prev = sqrt(u2_prev) / (a0 * sqrt(ratio_prev))
                m_now = sqrt(u2) / (a0 * sqrt(ratio))
                while thresholds and m_now <= thresholds[0][0]:
                    target, name = thresholds.pop(0)
                    xe, se = _refine(seg, x_prev, s_prev, m_prev, x, s, m_now, target, taylor=True)
                    # _row(shot, mach, elevation, xe, se, name) written out
                    te, ye, ze, vxe, vye, vze = se
                    ve2 = vxe * vxe + vye * vye + vze * vze
                    uxe, uye, uze = vxe - wx, vye - wy, vze - wz
                    ratio_e = 1.0 - lapse_t * (xe * sin_l + ye * cos_l)
                    m = sqrt(uxe * uxe + uye * uye + uze * uze) / (a0 * sqrt(ratio_e))
                    row = (
                        xe,
                        te,
                        -ye,
                        ze,
                        sqrt(ve2),
                        m,
                        half_mass * ve2,
                        (minus_sight + xe * tan_e) - ye,
                        name,
                        0.0,
                        0.0,
                    )
                    evs.append(new_row(Row, row))
                m_prev, known = m_now, True
                if thresholds:
                    limit = thresholds[0][0] * a0
                    limit2 = limit * limit
            u2_prev, ratio_prev = u2, ratio
        if want:
            # _row(shot, mach, elevation, x, s) written out: every field of Row, in its order
            m = sqrt(u2) / (a0 * sqrt(ratio))
            row = (x, t, -y, z, sqrt(v2), m, half_mass * v2, (minus_sight + x * tan_e) - y, "range", 0.0, 0.0)
            rows.append(new_row(Row, row))
    # positional (elevation, rows, events, dense, bore_windage): no keywords to match
    return Trajectory(elevation, tuple(rows), tuple(evs), (), windage)


def time_to_mach(shot: Shot, target: float, elevation: float | None = None, limit: float = 3000.0):
    """The exact row where the bullet slows to Mach ``target`` (for t_ss of docs/physics.md §5), or None."""
    if elevation is None:
        elevation = zero_elevation(shot)
    model = _model(shot)
    s, x = model.launch(elevation, zero_windage(shot)), 0.0
    m_prev = model.mach(x, s)
    if m_prev <= target:
        return _row(shot, model.mach, elevation, 0.0, s, kind=f"mach {target:g}")
    edges = model.edges_below(m_prev)
    while x < limit:
        seg = model.at(x)
        x_next = x + shot.step
        s_prev, x_prev = s, x
        band = seg
        if model.edges:  # the edges still ahead of the speed now (a wind zone can take it back above one)
            edges = model.edges_below(m_prev)
        if edges:
            s, x_prev, s_prev, m_prev, band = _advance(seg, x, s, x_next, edges, m_prev)
        else:
            s = rk4_step(seg.rates, x, s, shot.step)
        x = x_next
        if not (s[3] > 0.0 and math.isfinite(s[3])):
            return None
        m_now = seg.mach(x, s)
        if m_now <= target:
            xe, se = _refine(band, x_prev, s_prev, m_prev, x, s, m_now, target, taylor=True)
            return _row(shot, seg.mach, elevation, xe, se, kind=f"mach {target:g}")
        m_prev = m_now
    return None


def air_at(shot: Shot, x: float, y: float) -> tuple[float, float]:
    """(density, speed of sound) at (x, y) of the LOS frame: the ICAO lapse with height above the firing
    point (docs/physics.md §1), as in ``make_rates``."""
    return air_function(shot)(x, y)


def air_function(shot: Shot):
    """``(x, y) -> air_at(shot, x, y)``, the firing point's air found once (for integrators that ask at
    every stage: the modified point mass, the 6-DoF)."""
    sin_l, cos_l = math.sin(shot.look_angle), math.cos(shot.look_angle)
    lapse_t = LAPSE / shot.air.temperature
    rho0, a0 = density(shot.air), speed_of_sound(shot.air)

    def air(x: float, y: float) -> tuple[float, float]:
        ratio = 1.0 - lapse_t * (x * sin_l + y * cos_l)
        return rho0 * ratio**DENSITY_EXPONENT, a0 * math.sqrt(ratio)

    return air


def airs_along(shot: Shot, rows) -> list[tuple[float, float]]:
    """``air_at`` each point of a trajectory (rows: range along the LOS, drop below it), the firing point's
    air found once."""
    air = air_function(shot)
    return [air(row.range, -row.drop) for row in rows]


def cant_offset(bore_above_impact: float, cant: float) -> tuple[float, float]:
    """(right, up) shift of the impact when the rifle is canted by ``cant`` (rad, clockwise as the shooter
    sees it), m. ``bore_above_impact`` is the height of the bore line above the level point of impact at the
    target (range × tan(bore angle above the sight line, dial included) - sight height): the rifle turns
    about the sight line, so the bore line's point turns by the cant about the aim point while gravity still
    pulls the bullet straight down from it: right D sin c, up -D (1 - cos c) (Litz, *Applied Ballistics
    for Long-Range Shooting*, on cant error: the sideways miss is the drop from the bore times sin c)."""
    return bore_above_impact * math.sin(cant), -bore_above_impact * (1.0 - math.cos(cant))
