"""Batch point-mass solver: many shots at once over numpy arrays (docs/physics.md §2).

The physics is the single-shot solver's: ``trajectory.make_rates`` (the equations of
motion, ``dv/dt = -(rho S CD(M)/2m)|u|u + g`` with the ICAO lapse) and
``trajectory.rk4_step`` (x-stepped RK4), called here with numpy arrays of shot
parameters and states instead of floats. Only the drag function differs in form
(``drag_function``): the same piecewise-linear curve as ``drag.interpolator``, held
constant beyond its ends, evaluated over arrays.

Every shot may differ in muzzle velocity, form factor (BC), bore elevation, wind speed
and direction, and atmosphere; mass, calibre, sight height, zero range, drag table,
look angle and step come from one base ``trajectory.Shot``. Rows are taken on the
same step grid as ``trajectory.solve`` (``trajectory.step_grid``), so each shot's result
equals the single-shot solver's to rounding.

A shot that cannot be zeroed or slows below ``min_velocity`` is not an error here (one
bad shot must not lose a million good ones): its elevation is NaN and its rows are
flagged in ``reached``; the caller decides what to report.

The base shot's shooting conditions apply to every shot as in ``trajectory.solve``: the Earth's rotation
(3-D through ``trajectory.shot_rates``, or the closed form of ``trajectory.coriolis_closed_form``), wind
zones (whose speeds and directions may differ per shot), BC bands and the drag scale, the zero offset. In
zero conditions (``base.zero_air``/``zero_velocity``) every shot is zeroed in that one air and, if given,
at that one muzzle velocity: the rifle was zeroed once.
"""

from __future__ import annotations

import math
from typing import Sequence

import numpy as np

from . import drag as _drag
from . import trajectory as _traj
from .atmosphere import Air, density, speed_of_sound
from .constants import LAPSE
from .records import dataclass


@dataclass(frozen=True)
class Shots:
    """A batch of shots: ``base`` for what all share, per-shot values as arrays (or one float
    when every shot has the same value, which saves array work in the inner loop)."""

    base: _traj.Shot
    size: int
    muzzle_velocity: np.ndarray | float
    form_factor: np.ndarray | float
    wind_speed: np.ndarray | float
    wind_from: np.ndarray | float
    rho: np.ndarray | float  # air density at the firing point, kg/m^3
    speed_of_sound: np.ndarray | float  # m/s
    temperature: np.ndarray | float  # K
    # (from range m, speed, from rad, vertical m/s) of each wind zone; speeds and directions per shot
    wind_zones: tuple = ()

    def take(self, index) -> Shots:
        """The shots selected by a boolean mask or index array."""
        sel = np.arange(self.size)[index]

        def pick(v):
            return v[sel] if isinstance(v, np.ndarray) else v

        zones = tuple(
            (start, pick(speed), pick(wfrom), pick(vertical)) for start, speed, wfrom, vertical in self.wind_zones
        )
        return Shots(self.base, int(sel.size), *(pick(getattr(self, f)) for f in _PER_SHOT), wind_zones=zones)


_PER_SHOT = ("muzzle_velocity", "form_factor", "wind_speed", "wind_from", "rho", "speed_of_sound", "temperature")


def _compact(values, n: int, name: str) -> np.ndarray | float:
    """A float when every shot shares the value, else a float64 array of length n."""
    a = np.asarray(values, dtype=float)
    if a.ndim == 0:
        return float(a)
    a = np.ravel(a)
    if a.size != n:
        raise ValueError(f"{name}: expected {n} values (one per shot), got {a.size}")
    if a.size and np.all(a == a[0]):
        return float(a[0])
    return a


def _size(n: int | None, values) -> int:
    sizes = {np.shape(v)[0] for v in values if v is not None and np.ndim(v) > 0}
    if n is not None:
        sizes.add(n)
    if len(sizes) > 1:
        raise ValueError(f"per-shot arrays disagree in length: {sorted(sizes)}")
    return sizes.pop() if sizes else 1


def _air_arrays(air, n: int):
    """(density, speed of sound, temperature) of one ``Air`` or one per shot."""
    if isinstance(air, Air):
        return density(air), speed_of_sound(air), air.temperature
    airs = list(air)
    if len(airs) != n:
        raise ValueError(f"air: expected {n} atmospheres (one per shot), got {len(airs)}")
    cache: dict[Air, tuple[float, float, float]] = {}
    for a in airs:  # atmospheres repeat in sweeps: compute each distinct one once
        if a not in cache:
            cache[a] = (density(a), speed_of_sound(a), a.temperature)
    cols = np.array([cache[a] for a in airs], dtype=float).reshape(n, 3)
    return tuple(_compact(cols[:, k], n, "air") for k in range(3))


def shots(
    base: _traj.Shot,
    n: int | None = None,
    *,
    muzzle_velocity=None,
    form_factor=None,
    wind_speed=None,
    wind_from=None,
    air: Air | Sequence[Air] | None = None,
    zone_speed_change=None,
    zone_direction_change=None,
) -> Shots:
    """Build a batch from ``base`` with per-shot overrides (scalars broadcast; SI units).

    ``n`` is needed only when no override is an array. ``zone_speed_change``/``zone_direction_change``
    (m/s, rad) are added to the wind zones of ``base``: one value per shot, shape (shots,), to every zone
    (a wind read wrong is read wrong along the whole range), or one per shot and zone, shape (shots, zones)
    with the columns in the order of ``base.wind_zones`` (each zone read with its own error).
    """
    per_shot = (muzzle_velocity, form_factor, wind_speed, wind_from, zone_speed_change, zone_direction_change)
    size = _size(n, per_shot + ((np.empty(len(air)) if air is not None and not isinstance(air, Air) else None),))

    def value(v, default, name):
        if v is None:
            return float(default)
        return float(v) if np.ndim(v) == 0 else _compact(v, size, name)

    count = len(base.wind_zones)
    dv = _per_zone(zone_speed_change, size, count, "zone_speed_change")
    dd = _per_zone(zone_direction_change, size, count, "zone_direction_change")
    zones = tuple(
        (float(start), speed + dv[k], wfrom + dd[k], float(vertical))
        for k, (start, speed, wfrom, vertical) in enumerate(base.wind_zones)
    )
    rho, a0, t0 = _air_arrays(base.air if air is None else air, size)
    return Shots(
        base=base,
        size=size,
        muzzle_velocity=value(muzzle_velocity, base.muzzle_velocity, "muzzle_velocity"),
        form_factor=value(form_factor, base.form_factor, "form_factor"),
        wind_speed=value(wind_speed, base.wind_speed, "wind_speed"),
        wind_from=value(wind_from, base.wind_from, "wind_from"),
        rho=rho,
        speed_of_sound=a0,
        temperature=t0,
        wind_zones=zones,
    )


def _per_zone(change, size: int, count: int, name: str) -> list:
    """The change of each of ``count`` zones: a float or a per-shot array (``_compact``) per zone."""
    if change is None:
        return [0.0] * count
    if np.ndim(change) == 2:
        a = np.asarray(change, dtype=float)
        if a.shape != (size, count):
            raise ValueError(f"{name}: expected shape ({size}, {count}) (shots, zones), got {a.shape}")
        return [_compact(a[:, k], size, name) for k in range(count)]
    one = float(change) if np.ndim(change) == 0 else _compact(change, size, name)
    return [one] * count


def drag_function(machs, cds):
    """``cd(M)`` over arrays: the broken line of ``drag.interpolator``, held constant beyond the ends.

    On the even grid of ``drag.uniform_segments`` the lookup is arithmetic, ~6x faster than
    ``np.interp`` (which was 70 % of the batch time); uneven custom tables use ``np.interp``.
    """
    u = _drag.uniform_segments(machs, cds)
    if u is None:
        m = np.asarray(machs, dtype=float)
        c = np.asarray(cds, dtype=float)

        def cd_search(mach):
            return np.interp(mach, m, c)

        return cd_search
    inv_q, shift, intercept, slope = u
    intercept, slope = np.asarray(intercept), np.asarray(slope)
    top = len(intercept) - 1

    def cd(mach):
        k = (mach * inv_q + shift).astype(np.intp)  # truncation = floor here: the sum is >= 0 in range
        np.clip(k, 0, top, out=k)
        return intercept[k] + slope[k] * mach

    return cd


def modulated(cd, a0, bands=(), knots=(), frozen=None):
    """``drag.modulated`` over arrays: the BC-band factor (Sierra's rule, each band above its velocity, the
    velocity M a0 with a0 each shot's firing-point speed of sound; ``frozen.factor`` instead while it is
    set, ``_FrozenBand``) and the drag scale (piecewise linear in Mach, constant beyond the ends)
    multiplying ``cd``; ``cd`` itself when both are empty."""
    if not bands and not knots:
        return cd
    thresholds = np.array([v for v, _ in bands], dtype=float)
    factors = np.array([f for _, f in bands], dtype=float)
    km = np.array([m for m, _ in knots], dtype=float)
    kf = np.array([f for _, f in knots], dtype=float)

    def cd_modulated(mach):
        c = cd(mach)
        if frozen is not None and frozen.factor is not None:
            c = c * frozen.factor
        elif factors.size:
            k = np.searchsorted(thresholds, mach * a0, side="left") - 1
            c = c * factors[np.clip(k, 0, None)]
        if kf.size:
            c = c * np.interp(mach, km, kf)
        return c

    return cd_modulated


def _segments(sh: Shots, *, wind: bool = True, zero: bool = False) -> list[tuple[float, object]]:
    """(from range, rates) of each wind along the range, the first from 0: ``trajectory.make_rates`` for the
    batch, through ``trajectory.shot_rates`` like the single-shot solver. ``zero``: in the zero conditions
    (no wind, no Earth rotation, the zero's air and look angle)."""
    b = sh.base
    if zero and b.zero_air is not None:
        rho, a0, t0 = density(b.zero_air), speed_of_sound(b.zero_air), b.zero_air.temperature
    else:
        rho, a0, t0 = sh.rho, sh.speed_of_sound, sh.temperature
    look = b.zero_look_angle if zero else b.look_angle
    edges, factors = _traj.band_factors(b.bc_bands)
    frozen = _FrozenBand() if edges else None
    cd = modulated(drag_function(b.drag_mach, b.drag_cd), a0, b.bc_bands, b.drag_scale, frozen)
    omega = _traj.earth_rotation(b.latitude, b.azimuth, look) if b.rotating_earth == "3d" and not zero else None
    winds = [(0.0, sh.wind_speed, sh.wind_from, 0.0)]
    if wind and not zero:
        for start, speed, wfrom, vertical in sorted(sh.wind_zones, key=lambda zone: zone[0]):
            if start <= winds[-1][0]:
                winds[-1] = (winds[-1][0], speed, wfrom, vertical)
            else:
                winds.append((start, speed, wfrom, vertical))
    out = []
    sin_l, cos_l = math.sin(look), math.cos(look)
    lapse_t = LAPSE / t0
    for start, speed, wfrom, vertical in winds:
        rates, v_wind = _traj.shot_rates(
            b.area,
            b.mass,
            sh.form_factor,
            cd,
            speed,
            wfrom,
            look,
            rho,
            a0,
            t0,
            wind=wind and not zero,
            cos=np.cos,
            sin=np.sin,
            sqrt=np.sqrt,
            wind_vertical=vertical,
            omega=omega,
            gravity=b.gravity,
        )
        rates.band_speed = _band_speed(v_wind, lapse_t, sin_l, cos_l)
        rates.band = (frozen, np.array(factors))
        out.append((start, rates))
    return out


def _band_speed(v_wind, lapse_t, sin_l, cos_l):
    """The speed the BC bands are read at, M a0 = |u|/sqrt(T/T0) (``modulated``), as a function of (x, state)."""
    wx, wy, wz = v_wind

    def speed(x, s):
        ux, uy, uz = s[3] - wx, s[4] - wy, s[5] - wz
        ratio = 1.0 - lapse_t * (x * sin_l + s[1] * cos_l)
        return np.sqrt((ux * ux + uy * uy + uz * uz) / ratio)

    return speed


def band_edges(bands) -> tuple[float, ...]:
    """The velocities (m/s, decreasing) where a BC band's factor changes (``trajectory.band_factors``)."""
    return _traj.band_factors(bands)[0]


class _FrozenBand:
    """The BC-band factor per shot that ``modulated`` applies while ``_advance`` flies a sub-step inside one
    band (None: read the band at every evaluation). Local to one batch's rates, set and cleared by
    ``_advance`` alone."""

    __slots__ = ("factor",)

    def __init__(self):
        self.factor = None


def _advance(rates, x, s, x_next, edges):
    """``trajectory._advance`` for a batch: one RK4 step, ended and restarted exactly at a BC-band edge
    for every shot that crosses one inside it (each shot its own crossing, found by Illinois' regula falsi
    on RK4 sub-steps from ``x``), each sub-step flown with its band's factor fixed (``_FrozenBand``); a step
    no shot crosses an edge in costs two speed evaluations."""
    if not edges:
        return _traj.rk4_step(rates, x, s, x_next - x)
    frozen, factors = rates.band
    speed = rates.band_speed
    k = (np.asarray(speed(x, s))[..., None] <= np.asarray(edges)).sum(axis=-1)  # edges crossed: the band
    try:
        frozen.factor = factors[k]
        h = x_next - x
        s1 = _traj.rk4_step(rates, x, s, h)
        for j, vt in enumerate(edges):
            f1 = speed(x_next, s1) - vt
            crossed = (k == j) & (f1 <= 0)
            if not crossed.any():
                continue
            f0 = speed(x, s) - vt
            lo, hi = np.zeros_like(f0), np.ones_like(f0)
            f_lo, f_hi = np.where(crossed, np.maximum(f0, 0.0), 1.0), np.where(crossed, f1, -1.0)
            side = np.zeros(f0.shape, dtype=np.int8)
            theta = lo + (hi - lo) * f_lo / (f_lo - f_hi)
            for _ in range(40):
                st = _traj.rk4_step(rates, x, s, theta * h)
                f = np.where(crossed, speed(x + theta * h, st) - vt, 0.0)
                if np.all(np.abs(f) < 1e-6):  # m/s: ~1e-6 m along the range
                    break
                above = f > 0
                lo, f_lo = np.where(above, theta, lo), np.where(above, f, f_lo)
                hi, f_hi = np.where(above, hi, theta), np.where(above, f_hi, f)
                # Illinois: an end kept twice running has its value halved, so the bracket closes from both sides
                f_hi = np.where(above & (side == 1), 0.5 * f_hi, f_hi)
                f_lo = np.where(~above & (side == -1), 0.5 * f_lo, f_lo)
                side = np.where(above, 1, -1).astype(np.int8)
                theta = lo + (hi - lo) * f_lo / (f_lo - f_hi)
            xe = x + theta * h
            se = _traj.rk4_step(rates, x, s, theta * h)
            k = np.where(crossed, k + 1, k)
            frozen.factor = factors[k]
            rest = _traj.rk4_step(rates, xe, se, x_next - xe)
            s1 = tuple(np.where(crossed, a, b) for a, b in zip(rest, s1))
            x = np.where(crossed, xe, x)
            s = tuple(np.where(crossed, a, b) for a, b in zip(se, s))
            h = x_next - x
    finally:
        frozen.factor = None
    return s1


def _rates(sh: Shots, *, wind: bool = True, level: bool = False):
    """The rates of the first wind segment (all of them without wind zones)."""
    return _segments(sh, wind=wind, zero=level)[0][1]


def _launch(sh: Shots, elevation, *, zero: bool = False):
    """State at the muzzle, (t, y, z, vx, vy, vz): bore ``elevation`` above the LOS and, except for the
    zero, ``trajectory.zero_windage`` right of it."""
    n = sh.size
    b = sh.base
    v0 = b.zero_velocity if zero and b.zero_velocity is not None else sh.muzzle_velocity
    windage = 0.0 if zero else _traj.zero_windage(b)
    zeros = np.zeros(n)
    horizontal = v0 * np.cos(elevation)
    if windage == 0.0:
        return (
            zeros,
            np.full(n, -b.sight_height),
            zeros,
            np.broadcast_to(horizontal, (n,)),
            np.broadcast_to(v0 * np.sin(elevation), (n,)),
            zeros,
        )
    return (
        zeros,
        np.full(n, -b.sight_height),
        zeros,
        np.broadcast_to(horizontal * math.cos(windage), (n,)),
        np.broadcast_to(v0 * np.sin(elevation), (n,)),
        np.broadcast_to(horizontal * math.sin(windage), (n,)),
    )


def _alive(s, vmin2: float, with_vz: bool = True):
    v2 = s[3] * s[3] + s[4] * s[4] + (s[5] * s[5] if with_vz else 0.0)
    return (s[3] > 0.0) & (v2 >= vmin2) & np.isfinite(v2)


def _heights_at_zero(rates, sh: Shots, elevation: np.ndarray):
    """y at the zero range for each shot (no wind, level), and whether each got there."""
    xz = sh.base.zero_range
    steps = max(1, math.ceil(xz / sh.base.step))
    h = xz / steps
    s, x = _launch(sh, elevation, zero=True), 0.0
    ok = np.ones(sh.size, dtype=bool)
    vmin2 = sh.base.min_velocity**2
    edges = band_edges(sh.base.bc_bands)
    for _ in range(steps):
        s = _advance(rates, x, s, x + h, edges)
        x += h
        ok &= _alive(s, vmin2, with_vz=False)
    return s[1] - sh.base.zero_offset_up, ok


def zero_elevation(sh: Shots) -> np.ndarray:
    """Bore elevation above the LOS that zeroes each shot at the base zero range (rad; NaN where
    the shot cannot be zeroed).

    The iteration of ``trajectory.zero_elevation`` run on every shot at once (a first step with
    slope dy/de ~ x, then secant), each shot frozen at its own convergence, so each result is the
    single-shot one.
    """
    xz = sh.base.zero_range
    if xz <= 0:
        raise _traj.TrajectoryError("zero range must be positive")
    n = sh.size
    rates = _rates(sh, wind=False, level=True)
    e0 = np.full(n, _traj.zero_first_guess(sh.base.sight_height, sh.base.zero_offset_up, xz))
    low, high = _traj.ZERO_BOUNDS
    with np.errstate(all="ignore"):
        y0, ok = _heights_at_zero(rates, sh, e0)
        e1 = e0 - y0 / xz
        result = np.full(n, np.nan)
        pending = ok.copy()
        for _ in range(_traj.ZERO_ITERATIONS):
            if not pending.any():
                break
            y1, reached = _heights_at_zero(rates, sh, e1)
            pending &= reached
            done = pending & (np.abs(y1) < _traj.ZERO_TOLERANCE)
            result[done] = e1[done]
            pending &= ~done
            e_next = _traj.zero_secant_step(e0, y0, e1, y1, xz, where=np.where)
            e0 = np.where(pending, e1, e0)
            y0 = np.where(pending, y1, y0)
            e1 = np.where(pending, e_next, e1)
            pending &= (e1 > low) & (e1 < high)
    return result


@dataclass(frozen=True)
class Rows:
    """Rows of a batch, SI, arrays of shape (shots, ranges); NaN where ``reached`` is False.

    ``drop`` is below the LOS, ``windage`` right of it, ``drop_bore`` below the projected bore axis.
    """

    range: np.ndarray  # (ranges,) or, for ``impact``, (shots, 1)
    elevation: np.ndarray  # (shots,)
    time: np.ndarray
    drop: np.ndarray
    windage: np.ndarray
    velocity: np.ndarray
    energy: np.ndarray
    drop_bore: np.ndarray
    reached: np.ndarray  # bool


def _elevations(sh: Shots, elevation) -> np.ndarray:
    if elevation is None:
        return zero_elevation(sh)
    return np.broadcast_to(np.asarray(elevation, dtype=float), (sh.size,)).astype(float)


def _rows(sh: Shots, elevation: np.ndarray, x, states: list, alive: np.ndarray) -> Rows:
    """Assemble rows from the recorded states (each a (t, y, z, vx, vy, vz) tuple of arrays)."""
    n, k = sh.size, len(states)
    cols = np.empty((6, n, k))
    for j, s in enumerate(states):
        for c in range(6):
            cols[c, :, j] = s[c]
    t, y, z, vx, vy, vz = cols
    v2 = vx * vx + vy * vy + vz * vz
    xs = np.asarray(x, dtype=float)
    y_bore = -sh.base.sight_height + (xs if xs.ndim == 2 else xs[None, :]) * np.tan(elevation)[:, None]
    out = dict(time=t, drop=-y, windage=z, velocity=np.sqrt(v2), energy=0.5 * sh.base.mass * v2, drop_bore=y_bore - y)
    for arr in out.values():
        arr[~alive] = np.nan
    return Rows(range=xs, elevation=elevation, reached=alive, **out)


def _closed_form(sh: Shots) -> float | None:
    """The latitude when the Earth's rotation is the closed form (``trajectory.coriolis_closed_form``)."""
    return sh.base.latitude if sh.base.rotating_earth == "closed-form" else None


def _with_coriolis(sh: Shots, states: list, t_dx: list) -> list:
    """States with the closed-form Coriolis deflection added to z."""
    lat, look = sh.base.latitude, sh.base.look_angle
    return [
        None if st is None else (st[0], st[1], st[2] + _traj.coriolis_closed_form(lat, look, 1.0) * q, *st[3:])
        for st, q in zip(states, t_dx)
    ]


def solve(sh: Shots, ranges, elevation=None) -> Rows:
    """Fly every shot and return rows at exactly the requested ranges (m along the LOS).

    ``elevation`` (rad, one for all or one per shot) defaults to each shot's own zero. The
    step grid is ``trajectory.solve``'s (wind-zone starts included), so every shot matches the
    single-shot solver.
    """
    stops = sorted({float(r) for r in np.ravel(np.asarray(ranges, dtype=float))})
    if not stops:
        raise _traj.TrajectoryError("no ranges requested")
    if stops[0] < 0:
        raise _traj.TrajectoryError("ranges must not be negative")
    elev = _elevations(sh, elevation)
    segments = _segments(sh)
    starts = [start for start, _ in segments[1:] if start < stops[-1]]
    rates = segments[0][1]
    closed = _closed_form(sh)
    vmin2 = sh.base.min_velocity**2
    with np.errstate(all="ignore"):
        s = _launch(sh, elev)
        alive = np.isfinite(elev)
        wanted = {r: j for j, r in enumerate(stops)}
        states: list = [None] * len(stops)
        t_dx: list = [0.0] * len(stops)
        q = 0.0
        reached = np.zeros((sh.size, len(stops)), dtype=bool)
        if 0.0 in wanted:
            states[0], reached[:, 0] = s, alive
        x = 0.0
        grid = _traj.step_grid(sorted(set(stops) | set(starts)) if starts else stops, sh.base.step)
        edges = band_edges(sh.base.bc_bands)
        for x_next in grid:
            if starts and x >= starts[0]:
                while starts and x >= starts[0]:
                    starts.pop(0)
                rates = next(r for start, r in reversed(segments) if x >= start)
            s_prev = s
            s = _advance(rates, x, s, x_next, edges)
            if closed is not None:
                q = q + _traj._t_dx_step(x_next - x, s_prev[0], s_prev[3], s[0], s[3])
            x = x_next
            alive = alive & _alive(s, vmin2)
            j = wanted.get(x)
            if j is not None:
                states[j], reached[:, j], t_dx[j] = s, alive, q
        if closed is not None:
            states = _with_coriolis(sh, states, t_dx)
        return _rows(sh, elev, stops, states, reached)


def impact(sh: Shots, distance, elevation=None, *, steps: int | None = None) -> Rows:
    """Each shot flown to its own range ``distance`` (m, one per shot): one row each.

    Each shot takes the same number of equal steps (``steps``, by default enough that none is
    longer than the base step), so the step error is the single-shot solver's; used where the
    range itself is uncertain (Monte Carlo). With wind zones each shot's steps also end at every zone
    start short of its distance (zero-length steps pad the shots with fewer), and each step flies the
    wind of the zone it starts in.
    """
    d = np.broadcast_to(np.asarray(distance, dtype=float), (sh.size,))
    if not np.all(d > 0):
        raise _traj.TrajectoryError("impact distances must be positive")
    elev = _elevations(sh, elevation)
    segments = _segments(sh)
    vmin2 = sh.base.min_velocity**2
    if steps is None:
        steps = max(1, math.ceil(float(d.max()) / sh.base.step))
    closed = _closed_form(sh)
    fractions = np.arange(1, steps + 1) / steps
    nodes = d[:, None] * fractions[None, :]
    starts = np.array([start for start, _ in segments[1:]])
    if starts.size:
        nodes = np.sort(np.concatenate([nodes, np.minimum(starts[None, :], d[:, None])], axis=1), axis=1)
    with np.errstate(all="ignore"):
        s = _launch(sh, elev)
        alive = np.isfinite(elev)
        x = np.zeros(sh.size)
        q = 0.0
        edges = band_edges(sh.base.bc_bands)
        for k in range(nodes.shape[1]):
            x_next = nodes[:, k]
            rates = segments[0][1] if not starts.size else _zoned_rates(sh, segments, x)
            s_prev = s
            s = _advance(rates, x, s, x_next, edges)
            if closed is not None:
                h = x_next - x
                q = q + np.where(h > 0, _traj._t_dx_step(h, s_prev[0], s_prev[3], s[0], s[3]), 0.0)
            x = x_next
            alive = alive & _alive(s, vmin2)
        if closed is not None:
            s = _with_coriolis(sh, [s], [q])[0]
        return _rows(sh, elev, d[:, None], [s], alive[:, None])


def _zoned_rates(sh: Shots, segments, x: np.ndarray):
    """Rates for one step of shots at different ranges ``x``: each shot in the wind of its own zone."""
    zone = np.searchsorted(np.array([start for start, _ in segments]), x, side="right") - 1
    every = [rates for _, rates in segments]

    def rates(x_, y, vx, vy, vz):
        parts = [r(x_, y, vx, vy, vz) for r in every]
        return tuple(np.choose(zone, [np.broadcast_to(p[c], zone.shape) for p in parts]) for c in range(6))

    speeds = [r.band_speed for r in every]

    def band_speed(x_, s):
        parts = [f(x_, s) for f in speeds]
        return np.choose(zone, [np.broadcast_to(p, zone.shape) for p in parts])

    rates.band_speed = band_speed
    rates.band = every[0].band  # one frozen factor for all the zones' rates (``_segments``)
    return rates
