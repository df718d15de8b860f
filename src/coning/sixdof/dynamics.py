"""The 6-DoF equations of motion (MEB ch. 9, vector form; see the package docstring) and the RK4 flight."""

from __future__ import annotations

import math
from collections import namedtuple
from typing import Callable

import numpy as np

from ..errors import InputError, SimulationError
from ..records import dataclass

Vec = tuple[float, float, float]

DEFAULT_SAMPLE = 2e-4  # s: the paper's 0.2 ms data interval
STEP_PHASE = 0.1  # rad of the fastest mode per RK4 step: phase error ~1e-7 per step
MAX_ALPHA = math.radians(20.0)  # beyond this a linear aerodynamic model means nothing: stop
MAX_TIME = 4.0  # s of flight: a limit on run time (about 3 s of computing per simulated second)
MIN_SPEED = 30.48  # m/s: the point-mass solver's floor (100 ft/s)


# --- inputs ----------------------------------------------------------------------------------


@dataclass(frozen=True)
class Body:
    mass: float  # kg
    diameter: float  # m
    ix: float  # kg m^2, axial
    iy: float  # kg m^2, transverse about the CG

    @property
    def area(self) -> float:
        from ..drag import reference_area

        return reference_area(self.diameter)


# The eight linear coefficients the equations of motion use, all floats (0 when not given).
Aero = namedtuple("Aero", "cd0 cd_alpha2 cl_alpha cm_alpha cmq_cmad clp cmpa cnpa")

VACUUM = Aero(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)


# The coefficients of ``Aero`` after CD0 (the point mass's drag) that a measured table may hold, in its order.
MEASURED_6DOF = ("cd_alpha2", "cl_alpha", "cm_alpha", "cmq_cmad", "clp", "cmpa")

POINT_MASS_DRAG = "the point-mass drag (the profile's drag model and BC, or its custom table)"


def aero_from_model(model) -> tuple[Callable[[float], Aero], dict[str, str]]:
    """``mach -> Aero`` from the one aerodynamic model (``aero.AeroModel.at``); a coefficient the model
    cannot supply (CDα², CMq+CMα̇, CMpα) is taken as 0. Returns the function and, per coefficient,
    what was used (the model's source, or "not given: taken as 0").

    The zero-yaw drag is the point mass's (``aero.drag_cd0``), not a measured CD0 column: the 6-DoF, the
    point mass and the modified point mass fly one drag, so what separates them is the angular motion alone.
    (The paper's bullet has McCoy's measured CD0, up to 6 % from its G7 BC; the coning-theory formulas use it.)"""
    from ..aero import damping_estimate, drag_cd0_line, measured_columns

    bullet = model.bullet
    values = model.values()
    cd0_of = drag_cd0_line(bullet)
    make = tuple.__new__  # an Aero made as namedtuple's own __new__ makes it, without its call (once a stage)
    has_cnpa = measured_columns(model, ("cnpa",)) is not None
    measured = (
        measured_columns(model, (*MEASURED_6DOF, *(("cnpa",) if has_cnpa else ())))
        if damping_estimate(bullet) is None
        else None
    )
    if measured is not None:  # every coefficient a measured column (the paper's bullet): one search a stage

        def at_measured(mach: float) -> Aero:
            v = measured(mach)
            return make(Aero, (cd0_of(mach), v[0], v[1], v[2], v[3], v[4], v[5], v[6] if has_cnpa else 0.0))

        return at_measured, _aero_notes(model)

    def at(mach: float) -> Aero:
        c = values(mach)
        return make(
            Aero,
            (
                cd0_of(mach),
                c.cd_alpha2 or 0.0,
                c.cl_alpha,
                c.cm_alpha,
                c.cmq_cmad or 0.0,
                c.clp or 0.0,
                c.cmpa or 0.0,
                c.cnpa,
            ),
        )

    return at, _aero_notes(model)


def _aero_notes(model) -> dict[str, str]:
    c = model.at(model.muzzle_mach)
    notes = {}
    for key in Aero._fields:
        src = c.sources.get(key, "")
        if getattr(c, key) is None:
            src = f"{src}; taken as 0 in the simulation" if src else "not given: taken as 0"
        notes[key] = src
    notes["cd0"] = POINT_MASS_DRAG
    return notes


@dataclass(frozen=True)
class Launch:
    """The state as the bullet leaves the muzzle blast. ``spin`` in rad/s, positive = right-hand (along
    the axis); ``axis_rate`` = dx/dt (perpendicular to ``axis``), zero for a perfect launch."""

    position: Vec
    velocity: Vec
    axis: Vec
    spin: float
    axis_rate: Vec = (0.0, 0.0, 0.0)


@dataclass(frozen=True)
class Environment:
    """Gravity and wind in the LOS frame (m/s², m/s) and ``air(x, y) -> (rho, speed of sound)``.
    ``zones``: ranged wind, ``(from x, wind)`` in increasing x; ``wind`` blows before the first."""

    gravity: Vec
    wind: Vec
    air: Callable[[float, float], tuple[float, float]]
    zones: tuple[tuple[float, Vec], ...] = ()

    def wind_at(self, x: float) -> Vec:
        w = self.wind
        for start, zone in self.zones:
            if x < start:
                break
            w = zone
        return w


def environment_of(shot, *, wind: bool = True, zones=()) -> Environment:
    """The point-mass shot's gravity, wind and air (``trajectory.Shot``), for the 6-DoF: the same
    frame, the same horizontal wind in the inclined LOS frame and the same ICAO lapse
    (``trajectory.air_function``). ``zones``: ``(from range m, speed, from-direction)`` of ranged wind."""
    from dataclasses import replace

    from .. import trajectory as _traj

    sin_l, cos_l = math.sin(shot.look_angle), math.cos(shot.look_angle)

    def los(s) -> Vec:
        wx, wz = s.wind_vector()
        return (wx * cos_l, -wx * sin_l, wz)

    air = _traj.air_function(shot)

    muzzle = los(shot) if wind else (0.0, 0.0, 0.0)
    ranged = tuple(
        (float(x), los(replace(shot, wind_speed=speed, wind_from=direction))) for x, speed, direction in sorted(zones)
    )
    g = shot.gravity  # the shot's g (by latitude when known, trajectory.Shot.gravity)
    return Environment(gravity=(-g * sin_l, -g * cos_l, 0.0), wind=muzzle, air=air, zones=ranged)


# --- equations of motion ---------------------------------------------------------------------


def make_rates(body: Body, env: Environment, aero: Callable[[float], Aero]):
    """Right-hand side of the equations of motion in the module docstring (MEB ch. 9).

    The returned function maps the 12-tuple state (r, v, x, H) to its time derivative.
    """
    m, d, ix, iy = body.mass, body.diameter, body.ix, body.iy
    half_area = 0.5 * body.area
    gx, gy, gz = env.gravity
    wx, wy, wz = env.wind
    zoned = env.wind_at if env.zones else None
    air = env.air
    inv_m, inv_ix, inv_iy = 1.0 / m, 1.0 / ix, 1.0 / iy

    def rates(s):
        rx, ry, rz, vx, vy, vz, ax, ay, az, hx, hy, hz = s
        if zoned is None:
            ux, uy, uz = vx - wx, vy - wy, vz - wz
        else:
            w = zoned(rx)
            ux, uy, uz = vx - w[0], vy - w[1], vz - w[2]
        v2 = ux * ux + uy * uy + uz * uz
        v = v2**0.5
        rho, sound = air(rx, ry)
        cd0, cda2, cla, cma, cmq, clp, cmpa, cnpa = aero(v / sound)
        ua = ux * ax + uy * ay + uz * az  # u·x = V cos α
        sin2 = 1.0 - ua * ua / v2
        if sin2 < 0.0:
            sin2 = 0.0
        p = (hx * ax + hy * ay + hz * az) * inv_ix
        k = rho * half_area
        kd, kdd = k * d, k * d * d
        cx, cy, cz = uy * az - uz * ay, uz * ax - ux * az, ux * ay - uy * ax  # u × x
        drag = k * (cd0 + cda2 * sin2) * v
        lift = k * cla
        magnus_f = kd * cnpa * p
        fx = -drag * ux + lift * (v2 * ax - ua * ux) + magnus_f * cx
        fy = -drag * uy + lift * (v2 * ay - ua * uy) + magnus_f * cy
        fz = -drag * uz + lift * (v2 * az - ua * uz) + magnus_f * cz
        # transverse angular velocity ω⊥ = (H - Ix p x)/Iy
        axial = ix * p
        wpx, wpy, wpz = (hx - axial * ax) * inv_iy, (hy - axial * ay) * inv_iy, (hz - axial * az) * inv_iy
        over = kd * cma * v
        damp = kdd * cmq * v
        spin_damp = kdd * clp * v * p
        magnus_m = kdd * cmpa * p
        mx = over * cx + damp * wpx + spin_damp * ax + magnus_m * (ux - ua * ax)
        my = over * cy + damp * wpy + spin_damp * ay + magnus_m * (uy - ua * ay)
        mz = over * cz + damp * wpz + spin_damp * az + magnus_m * (uz - ua * az)
        return (
            vx,
            vy,
            vz,
            fx * inv_m + gx,
            fy * inv_m + gy,
            fz * inv_m + gz,
            (hy * az - hz * ay) * inv_iy,
            (hz * ax - hx * az) * inv_iy,
            (hx * ay - hy * ax) * inv_iy,
            mx,
            my,
            mz,
        )

    rates.rk4 = _fused_rk4(rates)
    return rates


def initial_state(body: Body, launch: Launch) -> tuple[float, ...]:
    """(r, v, x, H) from a launch: ``H = Ix p x + Iy (x × dx/dt)``."""
    ax, ay, az = _unit(launch.axis)
    rx, ry, rz = launch.axis_rate
    # the axis rate must be perpendicular to the axis: drop any component along it
    along = rx * ax + ry * ay + rz * az
    rx, ry, rz = rx - along * ax, ry - along * ay, rz - along * az
    wx, wy, wz = ay * rz - az * ry, az * rx - ax * rz, ax * ry - ay * rx
    axial = body.ix * launch.spin
    return (
        *launch.position,
        *launch.velocity,
        ax,
        ay,
        az,
        axial * ax + body.iy * wx,
        axial * ay + body.iy * wy,
        axial * az + body.iy * wz,
    )


def _unit(v: Vec) -> Vec:
    n = math.sqrt(v[0] ** 2 + v[1] ** 2 + v[2] ** 2)
    return v[0] / n, v[1] / n, v[2] / n


def rk4_step(rates, s, h):
    """One classical Runge-Kutta step of size h in time, the spin axis renormalised after it."""
    fused = getattr(rates, "rk4", None)
    if fused is not None:
        return fused(s, h)
    return _rk4_step(rates, s, h)


def _fused_rk4(rates):
    """``_rk4_step(rates, s, h)`` with the twelve components written out: the same arithmetic in the same
    order (the same numbers to the last bit), without the generator expressions."""

    def rk4(s, h):
        s0, s1, s2, s3, s4, s5, s6, s7, s8, s9, s10, s11 = s
        h2 = 0.5 * h
        a0, a1, a2, a3, a4, a5, a6, a7, a8, a9, a10, a11 = rates(s)
        b0, b1, b2, b3, b4, b5, b6, b7, b8, b9, b10, b11 = rates(
            (
                s0 + h2 * a0, s1 + h2 * a1, s2 + h2 * a2, s3 + h2 * a3, s4 + h2 * a4, s5 + h2 * a5,
                s6 + h2 * a6, s7 + h2 * a7, s8 + h2 * a8, s9 + h2 * a9, s10 + h2 * a10, s11 + h2 * a11,
            )
        )  # fmt: skip
        c0, c1, c2, c3, c4, c5, c6, c7, c8, c9, c10, c11 = rates(
            (
                s0 + h2 * b0, s1 + h2 * b1, s2 + h2 * b2, s3 + h2 * b3, s4 + h2 * b4, s5 + h2 * b5,
                s6 + h2 * b6, s7 + h2 * b7, s8 + h2 * b8, s9 + h2 * b9, s10 + h2 * b10, s11 + h2 * b11,
            )
        )  # fmt: skip
        d0, d1, d2, d3, d4, d5, d6, d7, d8, d9, d10, d11 = rates(
            (
                s0 + h * c0, s1 + h * c1, s2 + h * c2, s3 + h * c3, s4 + h * c4, s5 + h * c5,
                s6 + h * c6, s7 + h * c7, s8 + h * c8, s9 + h * c9, s10 + h * c10, s11 + h * c11,
            )
        )  # fmt: skip
        h6 = h / 6.0
        x = s6 + h6 * (a6 + 2.0 * (b6 + c6) + d6)
        y = s7 + h6 * (a7 + 2.0 * (b7 + c7) + d7)
        z = s8 + h6 * (a8 + 2.0 * (b8 + c8) + d8)
        n = math.sqrt(x**2 + y**2 + z**2)
        return (
            s0 + h6 * (a0 + 2.0 * (b0 + c0) + d0),
            s1 + h6 * (a1 + 2.0 * (b1 + c1) + d1),
            s2 + h6 * (a2 + 2.0 * (b2 + c2) + d2),
            s3 + h6 * (a3 + 2.0 * (b3 + c3) + d3),
            s4 + h6 * (a4 + 2.0 * (b4 + c4) + d4),
            s5 + h6 * (a5 + 2.0 * (b5 + c5) + d5),
            x / n,
            y / n,
            z / n,
            s9 + h6 * (a9 + 2.0 * (b9 + c9) + d9),
            s10 + h6 * (a10 + 2.0 * (b10 + c10) + d10),
            s11 + h6 * (a11 + 2.0 * (b11 + c11) + d11),
        )

    return rk4


def _rk4_step(rates, s, h):
    h2 = 0.5 * h
    k1 = rates(s)
    k2 = rates(tuple(a + h2 * b for a, b in zip(s, k1)))
    k3 = rates(tuple(a + h2 * b for a, b in zip(s, k2)))
    k4 = rates(tuple(a + h * b for a, b in zip(s, k3)))
    h6 = h / 6.0
    out = [a + h6 * (b1 + 2.0 * (b2 + b3) + b4) for a, b1, b2, b3, b4 in zip(s, k1, k2, k3, k4)]
    n = math.sqrt(out[6] ** 2 + out[7] ** 2 + out[8] ** 2)
    out[6] /= n
    out[7] /= n
    out[8] /= n
    return tuple(out)


def default_step(body: Body, launch: Launch, sample: float) -> float:
    """An RK4 step that divides the output interval and turns the fastest mode by at most
    ``STEP_PHASE`` rad: f1 < f1 + f2 = (Ix/Iy) p (docs/physics.md §3)."""
    fastest = body.ix / body.iy * abs(launch.spin)
    n = max(1, math.ceil(sample * fastest / STEP_PHASE))
    return sample / n


# --- the flight ------------------------------------------------------------------------------


@dataclass(frozen=True)
class Flight:
    """Samples on a uniform time grid (SI; arrays of shape (n,) or (n, 3))."""

    time: np.ndarray
    position: np.ndarray
    velocity: np.ndarray
    axis: np.ndarray
    spin: np.ndarray  # rad/s, signed
    wind: np.ndarray  # the wind at each sample
    density: np.ndarray
    sound: np.ndarray
    step: float
    sample: float

    @property
    def air_velocity(self) -> np.ndarray:
        return self.velocity - self.wind

    @property
    def mach(self) -> np.ndarray:
        return np.linalg.norm(self.air_velocity, axis=1) / self.sound

    @property
    def alpha(self) -> np.ndarray:
        """Total angle of attack (rad): between the spin axis and the air-relative velocity."""
        u = self.air_velocity
        cos_a = np.einsum("ij,ij->i", u, self.axis) / np.linalg.norm(u, axis=1)
        return np.arccos(np.clip(cos_a, -1.0, 1.0))

    def attitude(self, reference: str = "air") -> np.ndarray:
        """Complex ``pitch + i yaw`` (rad) of the spin axis relative to the air-relative velocity
        (``"air"``: the angle of attack), the CG velocity over the ground (``"ground"``: the paper's
        wind-axes plot, origin +V) or the fixed line-of-sight axes (``"fixed"``)."""
        if reference == "fixed":
            ref = np.tile([1.0, 0.0, 0.0], (len(self.time), 1))
        else:
            ref = self.air_velocity if reference == "air" else self.velocity
        return relative_attitude(self.axis, ref)


def relative_attitude(axis: np.ndarray, reference: np.ndarray) -> np.ndarray:
    """``pitch + i yaw`` of unit vectors ``axis`` in the frame of ``reference`` (rows): pitch is the
    component along "up" perpendicular to the reference (up = LOS y), yaw along "right" (ref × up)."""
    e1 = reference / np.linalg.norm(reference, axis=1)[:, None]
    up0 = np.array([0.0, 1.0, 0.0])
    right = np.cross(e1, up0)
    right /= np.linalg.norm(right, axis=1)[:, None]
    up = np.cross(right, e1)
    along = np.einsum("ij,ij->i", axis, e1)
    pitch = np.arctan2(np.einsum("ij,ij->i", axis, up), along)
    yaw = np.arctan2(np.einsum("ij,ij->i", axis, right), along)
    return pitch + 1j * yaw


def simulate(
    body: Body,
    launch: Launch,
    env: Environment,
    aero: Callable[[float], Aero],
    *,
    duration: float | None = None,
    to_range: float | None = None,
    sample: float = DEFAULT_SAMPLE,
    step: float | None = None,
    max_alpha: float = MAX_ALPHA,
    max_time: float = MAX_TIME,
) -> Flight:
    """Integrate the equations of motion (fixed-step RK4, ``step`` dividing ``sample``) and return the
    flight on a uniform grid of ``sample`` seconds, to ``duration`` s or until the CG passes
    ``to_range`` m along the line of sight (the last sample is the first beyond it)."""
    if (duration is None) == (to_range is None):
        raise InputError("give either a duration or a range")
    if not sample > 0:
        raise InputError("the sample interval must be positive")
    if duration is not None and not 0.0 < duration <= max_time:
        raise SimulationError(f"the duration must be above 0 and at most {max_time:g} s, got {duration:g} s")
    h = step if step is not None else default_step(body, launch, sample)
    n_sub = max(1, round(sample / h))
    h = sample / n_sub
    rates = make_rates(body, env, aero)
    s = initial_state(body, launch)
    limit = duration if duration is not None else math.inf
    states = [s]
    k = 0
    cos_max = math.cos(max_alpha)
    while True:
        if duration is not None and (k + 1) * sample > limit + 1e-12:
            break
        if to_range is not None and s[0] >= to_range:
            break
        for _ in range(n_sub):
            s = rk4_step(rates, s, h)
        k += 1
        t = k * sample
        if not all(math.isfinite(c) for c in s):
            raise SimulationError(f"the simulation diverged at t = {t:.4f} s")
        wx, wy, wz = env.wind_at(s[0])
        ux, uy, uz = s[3] - wx, s[4] - wy, s[5] - wz
        speed = math.sqrt(ux * ux + uy * uy + uz * uz)
        if s[3] <= 0.0 or speed < MIN_SPEED:
            raise SimulationError(f"the bullet stops flying downrange at t = {t:.4f} s")
        if (ux * s[6] + uy * s[7] + uz * s[8]) / speed < cos_max:
            raise SimulationError(
                f"the angle of attack exceeds {math.degrees(max_alpha):.0f}° at t = {t:.4f} s "
                f"({s[0]:.1f} m): the bullet is tumbling and linear aerodynamics no longer apply"
            )
        states.append(s)
        if t > max_time + 1e-12:
            raise SimulationError(
                f"the bullet does not reach {to_range:.1f} m within {max_time:g} s of flight (it is at {s[0]:.1f} m)"
            )
    arr = np.array(states)
    airs = np.array([env.air(st[0], st[1]) for st in states])
    return Flight(
        time=np.arange(len(states)) * sample,
        position=arr[:, 0:3],
        velocity=arr[:, 3:6],
        axis=arr[:, 6:9],
        spin=np.einsum("ij,ij->i", arr[:, 9:12], arr[:, 6:9]) / body.ix,
        wind=np.array([env.wind_at(st[0]) for st in states]),
        density=airs[:, 0],
        sound=airs[:, 1],
        step=h,
        sample=sample,
    )
