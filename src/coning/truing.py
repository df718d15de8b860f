"""Truing: the muzzle velocity and drag that make ``coning table`` reproduce what the shooter saw.

Every prediction here is a come-up (or a velocity) of :func:`coning.table.build`, the function behind
``coning table``, for the profile with a candidate truing applied exactly as a trued profile applies it
(``model.Truing``: the trued muzzle velocity replaces the rifle's, the drag scale multiplies CD inside the
solver, ``trajectory.Shot.drag_scale``), so a trued profile's table reproduces its observations.

- ``true_mv``: one come-up (or a chronograph reading at a distance) -> the muzzle velocity, a 1-D root
  (the come-up falls monotonically as the muzzle velocity rises).
- ``true_drag``: come-ups below Mach 1.2 -> a drag scale by Mach, piecewise linear, 1 at and above
  Mach 1.2, one knot at the Mach of each observation, solved in descending Mach, each a 1-D root (the
  come-up rises monotonically with the drag). Beside it the Applied-Ballistics-style drop scale factor,
  observed / predicted drop (Litz, *Applied Ballistics for Long-Range Shooting*, 3rd ed., ch. 5 on
  truing).
- ``fit``: weighted least squares of the muzzle velocity and one global drag scale (equivalently the BC,
  BC_trued = BC / scale) from come-ups and chronograph readings, with Gaussian priors; Gauss-Newton with
  a Levenberg damping, the covariance the inverse of J^T J of the whitened residuals (the observations'
  standard deviations taken as known).

Pure library code: SI in, SI out; errors name quantities (the CLI adds flags). Writing the result into a
profile is :func:`write` (atomically, through :mod:`coning.files`).
"""

from __future__ import annotations

import datetime as _dt
import math
import re
from dataclasses import replace
from pathlib import Path

from scipy.optimize import brentq

from . import table as _table
from . import units as U
from .errors import InputError, RangeNotReached, SolverError
from .model import Observation, Profile, Truing
from .profile import BOUNDS, DRAG_SCALE_LIMITS
from .records import dataclass
from .trajectory import TRANSONIC_MACH

MV_BRACKET = (0.6, 1.5)  # the muzzle velocity is searched from 60 % to 150 % of the profile's
SCALE_BRACKET = (0.5, 2.0)  # and a drag scale from half to twice the drag model's
MV_TOLERANCE = 1e-4  # m/s
MV_WARNING = 0.1  # a trued muzzle velocity this far (relative) from the profile's is probably a mistaken input
SCALE_TOLERANCE = 1e-7
KNOT_MACH_TOLERANCE = 1e-5
MIN_KNOT_SPACING = 0.01  # Mach: two observations closer than this are one knot
RELATIVE_STEP = 1e-3  # of the parameter, for the fit's central differences (far above the zero's 1e-9 rad noise)


class OutOfReach(SolverError):
    """An observation no muzzle velocity (or drag scale) in the search bracket reproduces.

    ``low``/``high``: the come-ups (rad) the bracket's ends give, for a hint about units."""

    def __init__(self, message: str, low: float | None = None, high: float | None = None, observation=None):
        super().__init__(message)
        self.low, self.high, self.observation = low, high, observation


@dataclass(frozen=True)
class Settings:
    """The table's correction options the predictions use (those of ``coning table``)."""

    jump: bool = True
    jump_method: str | None = None  # None: the profile's [corrections], else the table's default
    sg: float | None = None
    system: U.System | None = None  # the user's units, for messages only (SI without)

    def velocity(self, v: float) -> str:
        if self.system is None:
            return f"{v:.1f} m/s"
        return f"{self.system('velocity', v):.1f} {self.system.unit('velocity')}"

    def range(self, x: float) -> str:
        if self.system is None:
            return f"{x:.1f} m"
        return f"{self.system('range', x):.0f} {self.system.unit('range')}"


@dataclass(frozen=True)
class ComeUp:
    range: float  # m
    value: float  # rad to dial, relative to the zero, positive up
    sigma: float | None = None  # rad
    given: str = ""  # as written, e.g. "120 clicks"
    label: str = ""  # the range as written, e.g. "1000yd"


@dataclass(frozen=True)
class Chrono:
    range: float  # m from the muzzle
    velocity: float  # m/s
    sigma: float | None = None  # m/s
    given: str = ""
    label: str = ""


# --- predictions --------------------------------------------------------------------------------


def base(profile: Profile) -> Profile:
    """The profile without its truing of the muzzle velocity and drag (its sight scale kept)."""
    t = profile.truing
    if t is None:
        return profile
    rifle = profile.rifle
    if t.muzzle_velocity is not None and t.profile_muzzle_velocity is not None:
        rifle = replace(rifle, muzzle_velocity=t.profile_muzzle_velocity)
    kept = Truing(sight_scale=t.sight_scale) if t.sight_scale != 1.0 else None
    return replace(profile, rifle=rifle, truing=kept)


def trued(
    profile: Profile,
    muzzle_velocity: float | None = None,
    drag_scale: tuple[tuple[float, float], ...] | None = None,
    **fields,
) -> Profile:
    """``profile`` with a truing applied as ``profile.load`` applies a [truing] section: the muzzle velocity
    (default: the profile's current one) and the drag scale (default: the current one) replaced."""
    t = profile.truing or Truing(profile_muzzle_velocity=profile.rifle.muzzle_velocity)
    if t.profile_muzzle_velocity is None:
        t = replace(t, profile_muzzle_velocity=profile.rifle.muzzle_velocity)
    mv = profile.rifle.muzzle_velocity if muzzle_velocity is None else muzzle_velocity
    knots = t.drag_scale if drag_scale is None else tuple(drag_scale)
    t = replace(t, muzzle_velocity=mv, drag_scale=knots, **fields)
    return replace(profile, rifle=replace(profile.rifle, muzzle_velocity=mv), truing=t)


def predict(profile: Profile, ranges, settings: Settings = Settings()) -> _table.RangeTable:
    """The range table at ``ranges`` as ``coning table`` computes it, for the elevations.

    Spin drift moves windage only and the crosswind jump is zero without wind, so they are left out
    where they cannot change an elevation (the elevations are the full table's, bit for bit)."""
    jump = settings.jump and profile.wind.speed > 0
    return _table.build(profile, ranges, jump=jump, jump_method=settings.jump_method, spin_drift=False, sg=settings.sg)


def come_ups(profile: Profile, ranges, settings: Settings = Settings()) -> list[float]:
    return [r.elevation for r in predict(profile, ranges, settings).rows]


def _row(profile: Profile, range_: float, settings: Settings):
    return predict(profile, [range_], settings).rows[0]


def _range_error(exc: RangeNotReached, what: str, settings: Settings) -> OutOfReach:
    return OutOfReach(
        f"{what}: beyond the solver's reach: the bullet slows below the solver's minimum velocity "
        f"before {settings.range(exc.requested)} (at about {settings.range(exc.stopped_at)})"
    )


# --- checks ----------------------------------------------------------------------------------------


def check_come_ups(
    profile: Profile, obs: list[ComeUp], *, strict: bool, settings: Settings = Settings()
) -> list[ComeUp]:
    """Sorted by range; refused: ranges at or inside the zero, non-monotone come-ups.

    ``strict`` (drag truing): one come-up per range, each above the nearer one's. Otherwise (a fit of
    noisy data) a fall by more than twice the combined standard deviation is refused."""
    if not obs:
        raise InputError("no observations given")
    zero = profile.rifle.zero_range
    out = sorted(obs, key=lambda o: o.range)
    for o in out:
        if not o.range > zero * 1.0001:
            raise InputError(
                f"the observation {_at(o, settings)} is not beyond the zero range "
                f"({settings.range(zero)}): "
                "there the come-up hardly depends on the muzzle velocity or the drag"
            )
        if not math.isfinite(o.value):
            raise InputError(f"the come-up {_at(o, settings)} is not a number")
    for a, b in zip(out, out[1:]):
        same = b.range - a.range < 1e-6
        if strict and same:
            raise InputError(f"two observations {_at(a, settings)}: give one come-up per range")
        limit = 0.0 if strict else 2.0 * math.hypot(a.sigma or 0.0, b.sigma or 0.0)
        if not same and b.value <= a.value - limit:
            raise InputError(
                f"the come-ups are not monotone: {_given(b)} {_at(b, settings)} is below "
                f"{_given(a)} {_at(a, settings)} (a farther target needs more come-up; "
                "check the ranges and units)"
            )
    return out


def _given(o: ComeUp) -> str:
    return o.given or f"{o.value / U.MIL:.2f} mil"


def _angle_like(o: ComeUp, rad: float) -> str:
    """An angle in the unit of the observation's come-up (MOA if it was given in MOA, else mil)."""
    if o.given.lower().endswith("moa"):
        return f"{rad / U.MOA:.2f} MOA"
    return f"{rad / U.MIL:.2f} mil"


def _at(o, settings: Settings) -> str:
    return f"at {settings.range(o.range) if settings.system is not None or not o.label else o.label}"


# --- muzzle velocity -----------------------------------------------------------------------------


@dataclass(frozen=True)
class MVResult:
    start: float  # m/s, the muzzle velocity before (the profile's, trued if it was)
    profile_muzzle_velocity: float  # m/s, the file's rifle.muzzle_velocity
    muzzle_velocity: float  # m/s, trued
    observation: ComeUp | Chrono
    predicted_before: float  # rad (or m/s for a chronograph)
    predicted: float  # with the trued muzzle velocity
    residual: float  # predicted - observed
    mach: float  # at the observation, trued
    velocity: float  # m/s at the observation, trued
    warnings: tuple[str, ...]
    profile: Profile  # trued


def _mv_bracket(profile: Profile) -> tuple[float, float]:
    v0 = profile.rifle.muzzle_velocity
    lo_bound, hi_bound, _ = BOUNDS["rifle.muzzle_velocity"]
    return max(lo_bound, MV_BRACKET[0] * v0), min(hi_bound, MV_BRACKET[1] * v0)


def true_mv(profile: Profile, obs: ComeUp | Chrono, settings: Settings = Settings()) -> MVResult:
    """The muzzle velocity at which the table's come-up (or velocity at the chronograph) is the observed one.

    The profile's drag scale and sight scale are kept; the root is bracketed in ``MV_BRACKET`` of the
    current muzzle velocity and found by Brent's method to ``MV_TOLERANCE``."""
    start = profile.rifle.muzzle_velocity
    own = profile.truing.profile_muzzle_velocity if profile.truing is not None else start
    lo, hi = _mv_bracket(profile)
    if isinstance(obs, Chrono):
        if not 0 <= obs.range <= 100.0:
            raise InputError(f"a chronograph {_at(obs, settings)}: expected 0 to 100 m (330 ft) from the muzzle")

        def value(v: float) -> float:
            return _row(trued(profile, v), obs.range, settings).velocity

        target = obs.velocity
        lo = max(lo, target)  # the bullet only slows down
        what = "velocity"
    else:
        check_come_ups(profile, [obs], strict=True, settings=settings)

        def value(v: float) -> float:
            return _row(trued(profile, v), obs.range, settings).elevation

        target = obs.value
        what = "come-up"
    before = value(start) if _reaches(value, start) else math.nan

    def f(v: float) -> float:
        return value(v) - target

    f_lo, lo = _first_reaching(f, lo, hi, settings)
    f_hi = f(hi)
    if f_lo * f_hi > 0:
        need = "above" if (f_hi > 0) == (what == "come-up") else "below"
        edge = hi if need == "above" else lo
        if what == "come-up":
            raise OutOfReach(
                f"no muzzle velocity from {settings.velocity(lo)} to {settings.velocity(hi)} gives a "
                f"come-up of {_given(obs)} {_at(obs, settings)} (it would need one {need} "
                f"{settings.velocity(edge)}): check the come-up, its unit and the range",
                low=f_hi + target,
                high=f_lo + target,
                observation=obs,
            )
        raise OutOfReach(
            f"no muzzle velocity from {settings.velocity(lo)} to {settings.velocity(hi)} gives "
            f"{settings.velocity(target)} {_at(obs, settings)}: check the velocity, its unit and the "
            "distance"
        )
    v = brentq(f, lo, hi, xtol=MV_TOLERANCE)
    out = trued(profile, v)
    row = _row(out, obs.range, settings)
    predicted = row.velocity if what == "velocity" else row.elevation
    warnings = []
    if what == "come-up" and row.mach < TRANSONIC_MACH:
        warnings.append(
            f"the bullet is at Mach {row.mach:.2f} {_at(obs, settings)}, below Mach {TRANSONIC_MACH:g}: "
            "muzzle-velocity truing belongs to the supersonic part of the flight; below it, true "
            "the drag (coning true drag) from a supersonic MV"
        )
    if abs(v - start) > MV_WARNING * start:
        warnings.append(
            f"the trued muzzle velocity is {abs(v - start) / start:.0%} "
            f"{'above' if v > start else 'below'} {settings.velocity(start)}: more than a chronograph "
            "or lot change explains; check the range, the come-up and the zero"
        )
    return MVResult(
        start=start,
        profile_muzzle_velocity=own,
        muzzle_velocity=v,
        observation=obs,
        predicted_before=before,
        predicted=predicted,
        residual=predicted - target,
        mach=row.mach,
        velocity=row.velocity,
        warnings=tuple(warnings),
        profile=out,
    )


def _reaches(value, v: float) -> bool:
    try:
        value(v)
        return True
    except RangeNotReached:
        return False


def _first_reaching(f, lo: float, hi: float, settings: Settings) -> tuple[float, float]:
    """(f(lo'), lo') with lo' the lowest muzzle velocity in [lo, hi] whose bullet reaches the range."""
    try:
        return f(lo), lo
    except RangeNotReached as exc:
        try:
            f(hi)
        except RangeNotReached:
            raise _range_error(exc, "the observation", settings) from None
        a, b = lo, hi  # bisect for the lowest velocity that still reaches it
        for _ in range(40):
            m = 0.5 * (a + b)
            try:
                f(m)
                b = m
            except RangeNotReached:
                a = m
        return f(b), b


# --- drag scale by Mach ---------------------------------------------------------------------------


@dataclass(frozen=True)
class DragPoint:
    observation: ComeUp
    mach: float  # at the observation, trued (the knot's Mach)
    factor: float  # the knot's drag scale
    predicted_before: float  # rad, the profile's (drag scale 1 below Mach 1.2)
    predicted: float  # rad, trued
    residual: float  # rad, predicted - observed
    dsf: float  # observed / predicted drop, before truing (Applied Ballistics' drop scale factor)
    per_mil: float  # change of the factor per mil of come-up (earlier knots fixed): how well it is determined


@dataclass(frozen=True)
class DragResult:
    knots: tuple[tuple[float, float], ...]  # (Mach, factor), increasing Mach, (1.2, 1) the last
    points: tuple[DragPoint, ...]  # in increasing range
    muzzle_velocity: float
    profile: Profile  # trued


def true_drag(profile: Profile, observations: list[ComeUp], settings: Settings = Settings()) -> DragResult:
    """The drag scale by Mach that reproduces each subsonic/transonic come-up, solved knot by knot.

    Fixed at 1 at and above Mach 1.2; knot k sits at the Mach the bullet has at observation k with the
    trued drag (found by iterating the knot's position with its factor), its factor the 1-D root of the
    come-up there; the scale is linear between knots and constant below the last. The profile's muzzle
    velocity (trued if it was) is kept; its previous drag scale is replaced."""
    obs = check_come_ups(profile, observations, strict=True, settings=settings)
    start = trued(profile, drag_scale=())
    knots: list[tuple[float, float]] = [(TRANSONIC_MACH, 1.0)]
    points = []
    before = predict(start, [o.range for o in obs], settings).rows
    for o, b in zip(obs, before):
        current = tuple(sorted(knots))
        try:
            row = _row(trued(profile, drag_scale=current), o.range, settings)
        except RangeNotReached as exc:
            raise _range_error(exc, "the observation", settings) from None
        if row.mach >= TRANSONIC_MACH:
            raise InputError(
                f"the observation {_at(o, settings)} is at Mach {row.mach:.2f}, above Mach "
                f"{TRANSONIC_MACH:g}: the drag scale is fixed at 1 there; true the muzzle velocity "
                "with it instead (coning true mv)"
            )
        mach = row.mach
        factor = knots[-1][1]
        for _ in range(20):
            if knots[-1][0] - mach < MIN_KNOT_SPACING:
                raise InputError(
                    f"the observation {_at(o, settings)} is at Mach {mach:.3f}, within "
                    f"{MIN_KNOT_SPACING:g} of the knot at Mach {knots[-1][0]:.3f}: keep one of the two"
                )
            factor = _solve_factor(profile, current, mach, o, settings)
            with_knot = tuple(sorted(knots + [(mach, factor)]))
            new_mach = _row(trued(profile, drag_scale=with_knot), o.range, settings).mach
            if abs(new_mach - mach) < KNOT_MACH_TOLERANCE:
                break
            mach = new_mach
        factor = _solve_factor(profile, current, mach, o, settings)
        slope = _factor_slope(profile, current, mach, factor, o, settings)
        knots.append((mach, factor))
        row = _row(trued(profile, drag_scale=tuple(sorted(knots))), o.range, settings)
        dsf = math.tan(o.value) / math.tan(b.elevation) if b.elevation > 0 else math.nan
        points.append(
            DragPoint(
                observation=o,
                mach=mach,
                factor=factor,
                predicted_before=b.elevation,
                predicted=row.elevation,
                residual=row.elevation - o.value,
                dsf=dsf,
                per_mil=U.MIL / slope if slope > 0 else math.inf,
            )
        )
    final = tuple(sorted(knots))
    return DragResult(
        knots=final,
        points=tuple(points),
        muzzle_velocity=profile.rifle.muzzle_velocity,
        profile=trued(profile, drag_scale=final),
    )


def _factor_slope(profile: Profile, knots, mach: float, factor: float, o: ComeUp, settings: Settings) -> float:
    """d(come-up)/d(factor) of the knot at ``mach``, the earlier knots fixed (central differences)."""
    h = 1e-3

    def value(f: float) -> float:
        return _row(trued(profile, drag_scale=tuple(sorted(knots + ((mach, f),)))), o.range, settings).elevation

    return (value(factor + h) - value(factor - h)) / (2 * h)


def _solve_factor(profile: Profile, knots, mach: float, o: ComeUp, settings: Settings) -> float:
    def f(factor: float) -> float:
        ks = tuple(sorted(knots + ((mach, factor),)))
        return _row(trued(profile, drag_scale=ks), o.range, settings).elevation - o.value

    lo, hi = SCALE_BRACKET
    try:
        f_lo, f_hi = f(lo), f(hi)
    except RangeNotReached as exc:
        raise _range_error(exc, f"the observation {_at(o, settings)}", settings) from None
    if f_lo * f_hi > 0:
        need = "below" if f_lo > 0 else "above"
        span = f"{_angle_like(o, f_lo + o.value)} to {_angle_like(o, f_hi + o.value)}"
        raise OutOfReach(
            f"no drag scale from {lo:g} to {hi:g} at Mach {mach:.3f} gives a come-up of "
            f"{_given(o)} {_at(o, settings)}: those scales give {span} there (it would need one "
            f"{need} {lo if need == 'below' else hi:g}); the drag below Mach {TRANSONIC_MACH:g} moves "
            "the come-up little this close to the transonic range: check the come-up and its unit, "
            "true the muzzle velocity first, or observe farther",
            low=f_lo + o.value,
            high=f_hi + o.value,
            observation=o,
        )
    return brentq(f, lo, hi, xtol=SCALE_TOLERANCE)


# --- least-squares fit ----------------------------------------------------------------------------


@dataclass(frozen=True)
class Residual:
    observation: ComeUp | Chrono
    predicted: float  # rad or m/s
    residual: float  # predicted - observed
    normalised: float  # residual / sigma


@dataclass(frozen=True)
class FitResult:
    muzzle_velocity: float
    scale: float  # global drag scale (CD x scale; BC / scale)
    mv_se: float
    scale_se: float | None  # None when the scale was not fitted
    correlation: float | None
    residuals: tuple[Residual, ...]
    chi2: float
    dof: int
    iterations: int
    fitted: tuple[str, ...]  # "muzzle_velocity", "drag_scale"
    notes: tuple[str, ...]
    prior_mv: float
    mv_sd: float | None
    scale_sd: float | None
    knot_mach: float  # the Mach the global scale's knot is written at (the farthest come-up's)
    profile: Profile  # trued

    @property
    def knots(self) -> tuple[tuple[float, float], ...]:
        return ((self.knot_mach, self.scale),) if "drag_scale" in self.fitted else ()


def fit(
    profile: Profile,
    come_up_obs: list[ComeUp],
    chrono_obs: list[Chrono] = (),
    *,
    mv_sd: float | None = None,
    scale_sd: float | None = None,
    settings: Settings = Settings(),
    max_iterations: int = 30,
) -> FitResult:
    """Weighted least squares of the muzzle velocity and a global drag scale.

    Minimises sum((observed - predicted)/sigma)^2 + ((v - v0)/mv_sd)^2 + ((s - 1)/scale_sd)^2 from the
    profile's own muzzle velocity v0 and drag (its [truing] is set aside: the fit replaces it). Each
    observation needs its sigma. With a single observation the problem is under-determined: only the
    muzzle velocity is fitted (unless a drag-scale prior is given)."""
    start = base(profile)
    ups = check_come_ups(start, list(come_up_obs), strict=False, settings=settings) if come_up_obs else []
    chronos = list(chrono_obs)
    for o in [*ups, *chronos]:
        if not (o.sigma is not None and o.sigma > 0 and math.isfinite(o.sigma)):
            raise InputError(f"the observation {_at(o, settings)} needs a positive standard deviation (sigma)")
    for c in chronos:
        if not 0 <= c.range <= 1000.0:
            raise InputError(f"a chronograph reading {_at(c, settings)}: expected 0 to 1000 m")
    n_data = len(ups) + len(chronos)
    if n_data == 0:
        raise InputError("no observations given")
    notes = []
    v0 = start.rifle.muzzle_velocity
    fit_scale = n_data >= 2 or scale_sd is not None
    if not fit_scale:
        notes.append(
            "one observation cannot determine both the muzzle velocity and the drag (under-determined): "
            "only the muzzle velocity is fitted, the drag kept"
        )
    if not ups and fit_scale and not _spread(chronos):
        fit_scale = False
        notes.append(
            "chronograph readings close to the muzzle do not determine the drag: only the muzzle velocity is fitted"
        )
    ranges = sorted({o.range for o in [*ups, *chronos]})
    knot_mach = 1.0

    def model(x) -> list[float]:
        v, s = x[0], (x[1] if fit_scale else 1.0)
        p = trued(start, v, ((1.0, s),) if fit_scale else ())
        try:
            rows = {r.range: r for r in predict(p, ranges, settings).rows}
        except RangeNotReached as exc:
            raise _range_error(exc, "the observation", settings) from None
        res = [(o.value - rows[o.range].elevation) / o.sigma for o in ups]
        res += [(o.velocity - rows[o.range].velocity) / o.sigma for o in chronos]
        if mv_sd:
            res.append((v - v0) / mv_sd)
        if fit_scale and scale_sd:
            res.append((s - 1.0) / scale_sd)
        return res

    x = [v0, 1.0] if fit_scale else [v0]
    lo_v, hi_v = _mv_bracket(start)
    bounds = [(lo_v, hi_v), DRAG_SCALE_LIMITS]
    steps = [RELATIVE_STEP * v0, RELATIVE_STEP]
    lam = 1e-3
    r = model(x)
    cost = sum(e * e for e in r)
    iterations = 0
    for _ in range(max_iterations):
        iterations += 1
        jac = _jacobian(model, x, steps, bounds)
        dx = _damped_step(jac, r, lam)
        if dx is None:
            raise SolverError("the fit is degenerate: the observations do not constrain the muzzle velocity")
        trial = [min(max(xi + di, b[0]), b[1]) for xi, di, b in zip(x, dx, bounds)]
        r_trial = model(trial)
        c_trial = sum(e * e for e in r_trial)
        if c_trial <= cost:
            moved = [abs(t - xi) for t, xi in zip(trial, x)]
            x, r, cost, lam = trial, r_trial, c_trial, max(lam / 10, 1e-9)
            if moved[0] < MV_TOLERANCE and (len(x) < 2 or moved[1] < SCALE_TOLERANCE * 10):
                break
        else:
            lam *= 10
            if lam > 1e8:
                break
    else:
        raise SolverError(f"the fit did not converge in {max_iterations} iterations")
    jac = _jacobian(model, x, steps, bounds)
    cov = _inverse(_normal(jac))
    if cov is None:
        raise SolverError(
            "the fit is degenerate: the observations cannot separate the muzzle velocity from the "
            "drag; add an observation at another range, a chronograph reading or --bc-sd"
        )
    mv_se = math.sqrt(cov[0][0])
    scale_se = math.sqrt(cov[1][1]) if fit_scale else None
    corr = cov[0][1] / (mv_se * scale_se) if fit_scale and mv_se > 0 and scale_se > 0 else None
    trued_profile = trued(start, x[0], ((knot_mach, x[1]),) if fit_scale else ())
    if ups and fit_scale:  # one knot is a constant scale: it is written at the Mach of the farthest come-up
        knot_mach = round(predict(trued_profile, [ups[-1].range], settings).rows[0].mach, 4)
        trued_profile = trued(start, x[0], ((knot_mach, x[1]),))
    rows = {row.range: row for row in predict(trued_profile, ranges, settings).rows}
    residuals = []
    for o in ups:
        pred = rows[o.range].elevation
        residuals.append(Residual(o, pred, pred - o.value, (pred - o.value) / o.sigma))
    for o in chronos:
        pred = rows[o.range].velocity
        residuals.append(Residual(o, pred, pred - o.velocity, (pred - o.velocity) / o.sigma))
    n_priors = (1 if mv_sd else 0) + (1 if fit_scale and scale_sd else 0)
    dof = n_data + n_priors - len(x)
    if fit_scale and corr is not None and abs(corr) > 0.95:
        notes.append(
            f"the muzzle velocity and the drag scale are strongly correlated ({corr:+.3f}): the data "
            "barely separate them (observations far into the flight, or a chronograph, help)"
        )
    if fit_scale and x[1] in DRAG_SCALE_LIMITS:
        notes.append(f"the drag scale stopped at the limit {x[1]:g}: the data do not look like this bullet")
    return FitResult(
        muzzle_velocity=x[0],
        scale=x[1] if fit_scale else 1.0,
        mv_se=mv_se,
        scale_se=scale_se,
        correlation=corr,
        residuals=tuple(residuals),
        chi2=sum(e.normalised**2 for e in residuals),
        dof=dof,
        iterations=iterations,
        fitted=("muzzle_velocity", "drag_scale") if fit_scale else ("muzzle_velocity",),
        notes=tuple(notes),
        prior_mv=v0,
        mv_sd=mv_sd,
        scale_sd=scale_sd if fit_scale else None,
        knot_mach=knot_mach,
        profile=trued_profile,
    )


def _spread(chronos: list[Chrono]) -> bool:
    """Chronograph readings far enough apart (100 m or more) to see the drag."""
    rs = [c.range for c in chronos]
    return len(rs) >= 2 and max(rs) - min(rs) >= 100.0


def _jacobian(model, x, steps, bounds):
    """Central differences (one-sided at a bound) of the whitened residuals."""
    cols = []
    for k in range(len(x)):
        h = steps[k]
        up, down = list(x), list(x)
        up[k] = min(x[k] + h, bounds[k][1])
        down[k] = max(x[k] - h, bounds[k][0])
        ru, rd = model(up), model(down)
        cols.append([(a - b) / (up[k] - down[k]) for a, b in zip(ru, rd)])
    return [list(row) for row in zip(*cols)]  # rows: residuals, columns: parameters


def _normal(jac):
    n = len(jac[0])
    return [[sum(row[i] * row[j] for row in jac) for j in range(n)] for i in range(n)]


def _inverse(a):
    if len(a) == 1:
        return [[1.0 / a[0][0]]] if a[0][0] > 0 else None
    det = a[0][0] * a[1][1] - a[0][1] * a[1][0]
    if not det > 1e-12 * max(a[0][0] * a[1][1], 1e-300):
        return None
    return [[a[1][1] / det, -a[0][1] / det], [-a[1][0] / det, a[0][0] / det]]


def _damped_step(jac, r, lam: float):
    """Levenberg step: (J^T J + lam diag(J^T J)) dx = -J^T r (r = observed - predicted is minus the model's
    residual sign convention here: the model returns (observed - predicted)/sigma, so J = -d pred/dx / sigma)."""
    a = _normal(jac)
    n = len(a)
    g = [sum(row[i] * e for row, e in zip(jac, r)) for i in range(n)]
    damped = [[a[i][j] + (lam * a[i][i] if i == j else 0.0) for j in range(n)] for i in range(n)]
    inv = _inverse(damped)
    if inv is None:
        return None
    return [-sum(inv[i][j] * g[j] for j in range(n)) for i in range(n)]


# --- the [truing] section --------------------------------------------------------------------------


def conditions_of(profile: Profile) -> dict:
    """The air and wind the profile's table is computed in (SI), stored beside each observation."""
    a, w = profile.air, profile.wind
    out = {
        "temperature": a.temperature,
        "pressure": a.pressure,
        "humidity": a.humidity,
        "altitude": a.altitude,
        "wind_speed": w.speed,
        "wind_from": w.direction,
        "look_angle": profile.table.look_angle,
    }
    if profile.conditions is not None:  # the powder temperature the muzzle velocity was flown at
        out["powder_temperature"] = profile.conditions.powder_temperature
    return out


def observation(profile: Profile, o: ComeUp | Chrono, used_for: str, date: str) -> Observation:
    kind, value = ("velocity", o.velocity) if isinstance(o, Chrono) else ("come_up", o.value)
    return Observation(
        range=o.range,
        kind=kind,
        value=value,
        sigma=o.sigma,
        given=o.given,
        conditions=conditions_of(profile),
        date=date,
        used_for=used_for,
    )


def today() -> str:
    return _dt.date.today().isoformat()


def section_text(t: Truing, system: U.System, *, tool: str) -> str:
    """The [truing] section as TOML, quantities with units of the profile's system, parseable by profile.py."""
    import tomli_w

    vel = system.unit("velocity")
    rng = system.unit("range")

    def q(value: float, unit: str, dimension: str, digits: int) -> str:
        return f"{U.to(value, unit, dimension):.{digits}f} {unit}"

    doc: dict = {}
    if t.method:
        doc["method"] = t.method
    if t.date:
        doc["date"] = t.date
    if t.muzzle_velocity is not None:
        doc["muzzle_velocity"] = q(t.muzzle_velocity, vel, "velocity", 3)
    if t.drag_scale:
        doc["drag_scale"] = [[round(m, 5), round(f, 6)] for m, f in t.drag_scale]
    if t.sight_scale != 1.0:
        doc["sight_scale"] = round(t.sight_scale, 6)
    se = t.standard_errors
    if se:
        out = {}
        if "muzzle_velocity" in se:
            out["muzzle_velocity"] = q(se["muzzle_velocity"], vel, "velocity", 3)
        for key in ("drag_scale", "correlation"):
            if key in se:
                out[key] = round(se[key], 6)
        doc["standard_errors"] = out
    obs = []
    for o in t.observations:
        item: dict = {"range": q(o.range, rng, "length", 3)}
        if o.kind == "come_up":
            item["come_up"] = f"{o.value / U.MIL:.5f} mil"
            if o.sigma is not None:
                item["sigma"] = f"{o.sigma / U.MIL:.5f} mil"
        else:
            item["velocity"] = q(o.value, vel, "velocity", 3)
            if o.sigma is not None:
                item["sigma"] = q(o.sigma, vel, "velocity", 3)
        if o.given:
            item["given"] = o.given
        c = o.conditions
        if c:
            item["temperature"] = q(c["temperature"], system.unit("temperature"), "temperature", 2)
            if c.get("powder_temperature") is not None:
                item["powder_temperature"] = q(c["powder_temperature"], system.unit("temperature"), "temperature", 2)
            item["pressure"] = q(c["pressure"], system.unit("pressure"), "pressure", 3)
            item["humidity"] = round(c["humidity"] * 100, 2)
            item["altitude"] = q(c["altitude"], system.unit("altitude"), "length", 1)
            item["wind_speed"] = q(c["wind_speed"], system.unit("wind"), "velocity", 3)
            item["wind_from"] = f"{math.degrees(c['wind_from']) % 360:.3f} deg"
            item["look_angle"] = f"{math.degrees(c['look_angle']):.3f} deg"
        if o.date:
            item["date"] = o.date
        if o.used_for:
            item["used_for"] = o.used_for
        obs.append(item)
    if obs:
        doc["observations"] = obs
    header = (
        f"\n# [truing] written by `{tool}` on {t.date or today()}: every command applies it "
        "(--no-truing ignores it; `coning true clear` removes it).\n"
    )
    return header + tomli_w.dumps({"truing": doc})


_HEADER = re.compile(r"^\s*\[\[?\s*([A-Za-z0-9_.\"' -]+?)\s*\]\]?\s*(#.*)?$")


def strip_section(text: str) -> str:
    """The profile text without its [truing] tables (and the comment line coning wrote above them)."""
    lines = text.splitlines(keepends=True)
    out: list[str] = []
    inside = False
    for line in lines:
        m = _HEADER.match(line)
        if m:
            name = m.group(1).strip().strip('"').strip("'")
            inside = name == "truing" or name.startswith("truing.")
            if inside:
                while out and (out[-1].startswith("# [truing] written by") or not out[-1].strip()):
                    out.pop()
                continue
        if not inside:
            out.append(line)
    result = "".join(out)
    return result if result.endswith("\n") or not result else result + "\n"


@dataclass(frozen=True)
class Destination:
    path: Path
    text: str  # the profile's current text
    copied_from: str | None  # the bundled profile copied to the user's directory, if any


def destination(ref: str | None) -> Destination:
    """Where ``--write`` stores a [truing]: the file itself, or the user's copy of a bundled profile."""
    from . import profile as P

    source, text = P.read_text(ref)
    if source.startswith("bundled:"):
        name = source.split(":", 1)[1]
        return Destination(P.user_dir() / f"{name}.toml", text, name)
    return Destination(Path(source), text, None)


def has_section(text: str) -> bool:
    import tomllib

    try:
        return "truing" in tomllib.loads(text)
    except tomllib.TOMLDecodeError:
        return False


def write(ref: str | None, t: Truing, system: U.System, *, force: bool, tool: str) -> Destination:
    """Store ``t`` as the profile's [truing], atomically; an existing [truing] is replaced only with ``force``.

    The rest of the file is kept as written (comments included); the result must load back to the same
    profile apart from the truing, else nothing is written."""
    import tomllib

    from . import files
    from . import profile as P
    from .errors import OutputError

    dest = destination(ref)
    if has_section(dest.text) and not force:
        raise OutputError(f"{dest.path}: already has a [truing] section; add --force to replace it")
    if dest.copied_from is not None and dest.path.exists():
        raise OutputError(f"{dest.path}: exists (a user profile named {dest.copied_from!r}); add --force")
    kept = strip_section(dest.text)
    if has_section(kept):
        raise OutputError(
            f"{dest.path}: its [truing] is written in a form coning cannot replace (an inline "
            "table?); remove it by hand"
        )
    new_text = kept.rstrip("\n") + "\n" + section_text(t, system, tool=tool)
    source = str(dest.path)
    old = P.parse_profile(tomllib.loads(dest.text), source)
    new = P.parse_profile(tomllib.loads(new_text), source)
    from .profile_write import profile_values

    if profile_values(replace(base(new), truing=None)) != profile_values(replace(base(old), truing=None)):
        raise SolverError(f"{dest.path}: writing [truing] would change other values of the profile; nothing written")
    if dest.copied_from is not None:
        dest.path.parent.mkdir(parents=True, exist_ok=True)
        files.write_text(dest.path, new_text, force=False, flag="profile")
    else:
        if dest.path.read_text(encoding="utf-8") != dest.text:
            raise OutputError(f"{dest.path}: changed while coning was reading it; nothing written")
        files.write_text(dest.path, new_text, force=True, flag="profile")
    return Destination(dest.path, new_text, dest.copied_from)


def clear(ref: str | None) -> Path:
    """Remove the profile's [truing] section (atomically)."""
    from . import files
    from .errors import OutputError

    dest = destination(ref)
    if dest.copied_from is not None:
        raise InputError(f"{dest.copied_from}: a bundled profile has no [truing] to clear")
    if not has_section(dest.text):
        raise InputError(f"{dest.path}: has no [truing] section")
    new_text = strip_section(dest.text)
    if has_section(new_text):
        raise OutputError(
            f"{dest.path}: the [truing] section is written in a form coning cannot remove "
            "(an inline table?); remove it by hand"
        )
    files.write_text(dest.path, new_text, force=True, flag="profile")
    return dest.path


# --- reading observations ----------------------------------------------------------------------------

_CLICKS = ("click", "clicks", "clk")
_DROP_UNITS = ("in", "inch", "inches", "ft", "cm", "mm")
_VALUE = re.compile(r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*(.*?)\s*$")
COME_UP_FORMS = "an angle such as 9.8mil or 33.5moa, clicks such as 120clicks, or a drop such as 401in"


@dataclass(frozen=True)
class Given:
    """A come-up as the shooter wrote it: the number and its unit ("mil", "moa", "clicks", "in", ...)."""

    number: float
    unit: str

    def text(self) -> str:
        return f"{self.number:g} {self.unit}"


def read_given(text: str) -> Given:
    m = _VALUE.match(str(text))
    if not m:
        raise InputError(f"expected {COME_UP_FORMS}, got {text!r}")
    number, unit = float(m.group(1)), m.group(2).strip().lower()
    if not math.isfinite(number):
        raise InputError(f"expected a finite number, got {text!r}")
    if not unit:
        raise InputError(f"missing unit in {text!r}: expected {COME_UP_FORMS}")
    return Given(number, unit)


def come_up_angle(given: Given, range_: float, click: float | None) -> float:
    """A come-up (or its standard deviation) in rad to dial: angles as they are, clicks times
    ``rifle.click``, a drop at the target as atan(drop / range) (``table.dial_angles``)."""
    unit = given.unit
    if unit in _CLICKS:
        if not click:
            raise InputError(
                f"{given.text()}: the profile has no rifle.click, so clicks mean nothing; give the "
                "come-up in mil or MOA, or set rifle.click"
            )
        return given.number * click
    if unit in _DROP_UNITS:
        drop = U.from_unit(given.number, unit, "length")
        return math.atan2(drop, range_)
    try:
        return U.parse(given.number, "angle", default_unit=unit)
    except U.UnitError:
        pass
    for dim in ("velocity", "length"):
        try:
            U.parse(f"1 {unit}", dim)
        except U.UnitError:
            continue
        raise InputError(f"{given.text()} is a {dim}, not a come-up: expected {COME_UP_FORMS}")
    raise InputError(f"unknown come-up unit {given.unit!r}: expected {COME_UP_FORMS}")


def unit_hint(given: Given, range_: float, click: float | None, low: float | None, high: float | None) -> str:
    """ " (did you mean 33.5moa?)" when the number in another angle unit is within reach, else ""."""
    if low is None or high is None:
        return ""
    lo, hi = min(low, high), max(low, high)
    for unit in ("mil", "moa", "clicks", "in"):
        if unit == given.unit or (unit == "clicks" and not click) or (given.unit in ("mrad", "mils") and unit == "mil"):
            continue
        try:
            angle = come_up_angle(Given(given.number, unit), range_, click)
        except InputError:
            continue
        if lo <= angle <= hi:
            return f" (read as {given.number:g}{unit} it would be within reach: is the unit right?)"
    return ""


def parse_observations(
    text: str, source: str, system: U.System, click: float | None
) -> tuple[list[ComeUp], list[Chrono]]:
    """An observations CSV: ``range,come_up,unit,sigma`` rows; chronograph rows have a velocity unit in the
    unit column, or follow a header ``range,velocity,unit,sigma``. A bare range is in the system's unit
    (yd or m), a bare sigma in the row's unit; ``#`` starts a comment."""
    import csv
    import io

    ups: list[ComeUp] = []
    chronos: list[Chrono] = []
    columns: list[str] | None = None
    for n, cells in enumerate(csv.reader(io.StringIO(text)), start=1):
        cells = [c.strip() for c in cells]
        if not any(cells) or cells[0].startswith("#"):
            continue
        where = f"{source}:{n}"
        if cells[0].lower() == "range":
            columns = [c.lower() for c in cells]
            if not ({"come_up", "velocity"} & set(columns)):
                raise InputError(f"{where}: the header needs a come_up or a velocity column (range,come_up,unit,sigma)")
            continue
        if columns is None:
            raise InputError(f"{where}: expected a header line first: range,come_up,unit,sigma")
        row = dict(zip(columns, cells))
        if len(cells) > len(columns):
            raise InputError(f"{where}: {len(cells)} values for {len(columns)} columns ({','.join(columns)})")
        try:
            rng = system.parse(row.get("range", ""), "range")
        except U.UnitError as exc:
            raise InputError(f"{where}: range: {exc}") from None
        if not rng > 0:
            raise InputError(f"{where}: range must be positive")
        value_key = "velocity" if "velocity" in row and row["velocity"] else "come_up"
        raw = row.get(value_key, "")
        unit = row.get("unit", "")
        text_value = f"{raw} {unit}".strip() if unit and _VALUE.match(raw) and not _VALUE.match(raw).group(2) else raw
        if not raw:
            raise InputError(f"{where}: missing {value_key}")
        if value_key == "velocity" and not _has_unit(text_value) and _VALUE.match(text_value):
            text_value = f"{text_value} {system.unit('velocity')}"  # as a bare --chrono is read
        given = read_given(text_value) if _has_unit(text_value) else None
        if given is None:
            raise InputError(
                f"{where}: {value_key} {raw!r} has no unit: give the unit column "
                f"({'ft/s or m/s' if value_key == 'velocity' else 'mil, moa, clicks or in'})"
            )
        velocity = value_key == "velocity" or _is_velocity(given.unit)
        sigma_text = row.get("sigma", "")
        sigma = _sigma_given(sigma_text, given.unit, where) if sigma_text else None
        if velocity:
            try:
                v = U.parse(given.text(), "velocity")
            except U.UnitError as exc:
                raise InputError(f"{where}: {value_key}: {exc}") from None
            try:
                sd = U.parse(sigma.text(), "velocity") if sigma is not None else None
            except U.UnitError as exc:
                raise InputError(f"{where}: sigma: {exc} (a chronograph row's sigma is a velocity)") from None
            if sd is not None and not sd > 0:
                raise InputError(f"{where}: sigma must be positive, got {sigma_text!r}")
            chronos.append(Chrono(rng, v, sd, given.text(), row.get("range", "")))
            continue
        try:
            angle = come_up_angle(given, rng, click)
        except InputError as exc:
            raise InputError(f"{where}: {value_key}: {exc}") from None
        sd = None
        if sigma is not None:
            try:
                sd = come_up_angle(sigma, rng, click)
            except InputError as exc:
                raise InputError(f"{where}: sigma: {exc}") from None
        if sd is not None and not sd > 0:
            raise InputError(f"{where}: sigma must be positive, got {sigma_text!r}")
        ups.append(ComeUp(rng, angle, sd, given.text(), row.get("range", "")))
    if not ups and not chronos:
        raise InputError(f"{source}: no observations (expected rows range,come_up,unit,sigma)")
    return ups, chronos


def _sigma_given(text: str, unit: str, where: str) -> Given:
    """A row's sigma: a finite number in the row's unit, or a value with its own unit (``0.1mil``)."""
    m = _VALUE.match(text)
    number = float(m.group(1)) if m else math.nan
    if not m or not math.isfinite(number):
        raise InputError(
            f"{where}: sigma: expected a positive finite number (in the row's unit, {unit}) or a value with its "
            f"unit such as 0.1mil, got {text!r}"
        )
    return Given(number, m.group(2).strip().lower() or unit)


def _has_unit(text: str) -> bool:
    m = _VALUE.match(text)
    return bool(m and m.group(2))


def _is_velocity(unit: str) -> bool:
    try:
        U.parse(f"1 {unit}", "velocity")
        return True
    except U.UnitError:
        return False


def mv_standard_error(result: MVResult, sigma: float, settings: Settings = Settings()) -> float:
    """The muzzle velocity's standard error for an observation of standard deviation ``sigma``: sigma over
    the slope of the come-up (or chronograph velocity) with the muzzle velocity, by central differences."""
    o, v = result.observation, result.muzzle_velocity
    h = 0.5  # m/s: the slope is linear over far more; the zero's noise (1e-9 rad) is far below
    if isinstance(o, Chrono):

        def value(x):
            return _row(trued(result.profile, x), o.range, settings).velocity
    else:

        def value(x):
            return _row(trued(result.profile, x), o.range, settings).elevation

    slope = (value(v + h) - value(v - h)) / (2 * h)
    if slope == 0:
        raise SolverError("the observation does not depend on the muzzle velocity")
    return abs(sigma / slope)


def record(
    profile: Profile,
    *,
    method: str,
    date: str,
    observations,
    muzzle_velocity: float | None = None,
    drag_scale=None,
    standard_errors: dict | None = None,
    keep: tuple[str, ...] = (),
    sight_scale: float | None = None,
) -> Truing:
    """The [truing] to write: this command's result, with what it kept of the profile's current truing
    (``keep``: "mv" and/or "drag", with the observations they came from; the sight scale always)."""
    old = profile.truing
    kept_obs = tuple(o for o in (old.observations if old else ()) if o.used_for in keep)
    mv = muzzle_velocity
    if mv is None and "mv" in keep and old is not None:
        mv = old.muzzle_velocity
    knots = tuple(drag_scale) if drag_scale is not None else (old.drag_scale if old and "drag" in keep else ())
    errors = dict(standard_errors or {})
    if not errors and old is not None and set(keep) >= {"mv", "drag"}:
        errors = dict(old.standard_errors)
    sight = sight_scale if sight_scale is not None else (old.sight_scale if old else 1.0)
    own = (
        old.profile_muzzle_velocity
        if old is not None and old.profile_muzzle_velocity
        else profile.rifle.muzzle_velocity
    )
    return Truing(
        muzzle_velocity=mv,
        drag_scale=knots,
        sight_scale=sight,
        method=method,
        date=date,
        observations=kept_obs + tuple(observations),
        profile_muzzle_velocity=own,
        standard_errors=errors,
    )
