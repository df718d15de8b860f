"""Range tables: point-mass rows plus the coning-theory corrections, all SI.

The point-mass solution gives drop and wind drift. Added on top, each switchable:
- the crosswind aerodynamic jump (``solution.jump``), an angle applied from the ~10 yd
  establishment distance on, to drop; McCoy's Eq 12.98 by default (the 6-DoF's value, docs/corrections.md);
- spin drift (``solution.drift``), to windage; by default the ScF of paper Eq 47 fitted to the modified point
  mass.

The zero puts the point of impact on the point of aim at the zero range in both axes, in calm air: the sight
of a rifle zeroed there has taken out the spin drift at the zero, so the table's spin drift is referenced to
it, ``SD(x) - SD(x0) x/x0`` with ``SD(x0)`` flown level and calm as the zeroing was (``coning drift`` reports
drift from the bore line, as the paper and PRODAS do).
- cant (``trajectory.cant_offset``), to both, for the elevation each row dials.
The Earth's rotation, wind zones and zero conditions are inside the point-mass solution itself.
"""

from __future__ import annotations

import math
from dataclasses import field, replace

from . import drift as _drift
from . import jump as _jump
from . import memo as _memo
from . import solution as _sol
from . import trajectory as _traj
from .cases import Case, resolve, takes_case
from .errors import AeroInputError, InputError, SolverError
from .model import DEFAULT_JUMP_METHOD, Profile  # noqa: F401 (re-exported)
from .notes import Note, note
from .records import dataclass

DEFAULT_DRIFT_METHOD = "scf"  # paper Eq 47 ...
DEFAULT_SCF = "mpm"  # ... with the ScF fitted to the modified point mass (MEB ch. 9)


@dataclass(frozen=True)
class TableRow:
    range: float
    time: float
    drop: float  # below the LOS, corrections included
    windage: float  # right of the LOS, corrections included
    elevation: float  # rad to dial, positive = up ([truing] sight_scale applied)
    windage_dial: float  # rad to dial, positive = right
    velocity: float
    mach: float
    energy: float
    drop_bore: float
    jump: float  # the part of -drop due to the jump (positive = up)
    spin_drift: float  # the part of windage due to spin drift (positive = right)
    wind_drift: float  # point-mass windage (the Earth's rotation included)
    coriolis_vertical: float = 0.0  # the part of -drop due to the Earth's rotation (up +)
    coriolis_horizontal: float = 0.0  # the part of windage due to it (right +)
    cant: float = 0.0  # the part of windage due to cant (right +)
    cant_vertical: float = 0.0  # the part of -drop due to cant (up +, never positive)
    # On a sloped LOS (issue 25): ``elevation`` is solved (``solved_hold``); the rules beside it, for comparison.
    elevation_rifleman: float | None = None  # rad: the level hold at the horizontal distance R cos θ
    elevation_cosine: float | None = None  # rad: the level hold at R, times cos θ


@dataclass(frozen=True)
class Correction:
    name: str
    applied: bool
    method: str | None
    detail: str
    at_last_range: float = 0.0  # m, signed
    angle: float | None = None  # rad, for the jump


@dataclass(frozen=True)
class RangeTable:
    profile: Profile
    elevation: float  # bore above LOS for the zero
    rows: tuple[TableRow, ...]
    events: tuple[_traj.Row, ...]
    jump: Correction
    spin_drift: Correction
    sg: float | None = None
    notes: tuple[str | Note, ...] = field(default=())  # Notes; a custom drag table's end is still a sentence
    sources: dict[str, str] = field(default_factory=dict)
    # (slant range, hold by the rifleman's rule, the table's solved point-mass hold, hold by the cosine rule),
    # rad, at the last row of a sloped LOS
    rifleman_rule: tuple[float, float, float, float] | None = None
    # Dynamic stability along the calm flight at each row (solution.dynamic_along), when linear theory has
    # the coefficients it needs (CMq+CMα̇ and CMpα); () otherwise.
    dynamic: tuple = ()
    # What the estimate of an estimated bullet puts on Sg, spin drift and jump (estimation.uncertainty), or
    # None when nothing the corrections use is estimated (docs/estimation.md).
    estimate_uncertainty: dict | None = None
    resolved: Case | None = field(default=None, repr=False, compare=False)  # the case the table is of


def dial_angles(range_: float, drop: float, windage: float) -> tuple[float, float]:
    """(elevation up, windage right) to dial so the bullet lands on the aim point."""
    if range_ <= 0:
        return 0.0, 0.0
    return math.atan2(drop, range_), -math.atan2(windage, range_)


def sight_scale(profile: Profile) -> float:
    """[truing] sight_scale: the scope's actual movement per unit dialed (1 = true to its marks)."""
    return profile.truing.sight_scale if profile.truing is not None else 1.0


@dataclass(frozen=True)
class Corrections:
    """What a range table adds to the point-mass solution, as functions of the crosswind and the range.

    One object decides which method applies (or why none does), so the table, the cards and the Monte
    Carlo never disagree. Without aerodynamic data both corrections fall back to Litz's rules, which
    need only Miller's Sg.
    """

    resolved: Case
    jump: bool
    jump_method: str
    spin_drift: bool
    drift_method: str
    stability: object | None  # stability.Stability at the muzzle, when the aerodynamics are known
    litz_sg: float | None  # the fallback's Sg, when they are not
    reason: str  # why the aerodynamics are unavailable ("" when they are)
    notes: tuple[Note, ...]  # corrections.* (output/notes.py writes them)
    scf: str | float = "mpm"  # the ScF source of the scf method (solution.drift)

    @property
    def profile(self) -> Profile:
        return self.resolved.profile

    @property
    def sg(self) -> float | None:
        return self.stability.sg if self.stability is not None else self.litz_sg

    def jump_angle(self, wind_speed: float, wind_from: float) -> tuple[float | None, str, str | None]:
        """(vertical jump angle or None, detail, method used) for a wind at the muzzle."""
        if not self.jump:
            return None, "switched off", None
        crosswind = _jump.crosswind_component(wind_speed, wind_from)
        if self.litz_sg is not None:
            angle = _jump.litz_jump(
                crosswind, self.litz_sg, self.profile.bullet.length_cal, self.profile.rifle.twist_sign
            )
            return angle, f"Litz's rule (the aerodynamic data for the {self.jump_method} method are missing)", "litz"
        if self.stability is None:
            return None, self.reason, self.jump_method
        jr = _sol.jump(self.resolved, wind_speed, wind_from, stab=self.stability)
        angle = jr.angle(self.jump_method)
        if math.isnan(angle):
            return None, jr.firing_point_note, self.jump_method
        return angle, _sol.JUMP_DETAILS[self.jump_method], self.jump_method

    def drift_at(self, ranges, elevation: float) -> tuple[dict[float, float] | None, str, str | None]:
        """(spin drift by range or None, detail, method used), right positive, referenced to the zero: the
        drift at the zero range, flown level and calm as the zeroing was, is taken out along the sight line
        (``SD(x) - SD(x0) x/x0``)."""
        if not self.spin_drift:
            return None, "switched off", None
        stops = sorted({float(r) for r in ranges})
        x0 = self.profile.rifle.zero_range
        zeroed = "; referenced to the zero"
        if self.litz_sg is not None:
            sign = self.profile.rifle.twist_sign
            traj = _traj.solve(self.resolved.calm, stops, elevation, events=False)
            flat = resolve(replace(self.profile, table=replace(self.profile.table, look_angle=0.0)))
            t0 = _traj.solve(flat.calm, [x0], elevation, events=False).rows[-1].time
            sd0 = sign * _drift.litz_drift(self.litz_sg, t0)
            values = {r.range: sign * _drift.litz_drift(self.litz_sg, r.time) - sd0 * r.range / x0 for r in traj.rows}
            return (
                values,
                (
                    f"Litz 1.25 (Sg + 1.2) TOF^1.83 (the aerodynamic data for the {self.drift_method} "
                    f"method are missing){zeroed}"
                ),
                "litz",
            )
        if self.stability is None:
            return None, self.reason, self.drift_method
        method = self.drift_method  # canonical: ``corrections`` named it
        dr = _sol.drift(
            self.resolved,
            stops,
            stab=self.stability,
            elevation=elevation,
            scf=self.scf,
            zero_reference=True,
            methods=(method,),
        )
        values = {row.range: dr.value(row, method) for row in dr.rows}
        sd0 = dr.value(dr.zero, method)
        if sd0 is None or any(v is None for v in values.values()):
            why = dr.scf_detail if method == "scf" else dr.coning_note if method == "paper" else ""
            return None, why, method
        values = {x: v - sd0 * x / x0 for x, v in values.items()}
        detail = {
            "scf": f"ScF {dr.scf:.5f} ({dr.scf_detail}) x drop from the bore axis" if dr.scf is not None else "",
            "mpm": "modified point mass (MEB ch. 9)",
            "paper": "the paper's Eqs 66-69 as written (about 3.7x the 6-DoF; docs/corrections.md)",
            "litz": "Litz 1.25 (Sg + 1.2) TOF^1.83",
        }
        return values, detail[method] + zeroed, method


@takes_case
def corrections(
    resolved: Case | Profile,
    *,
    jump: bool = True,
    jump_method: str | None = None,
    spin_drift: bool = True,
    drift_method: str | None = None,
    sg: float | None = None,
    scf: str | float | None = None,
) -> Corrections:
    """The corrections of a table. A method not given here comes from the profile's ``[corrections]``, else
    coning's default: McCoy's jump, spin drift by the ScF fitted to the modified point mass."""
    m = resolved.profile.methods
    jump_method = jump_method or m.jump_method or DEFAULT_JUMP_METHOD
    drift_method = _sol.drift_method_name(drift_method or m.drift_method or DEFAULT_DRIFT_METHOD)
    if jump_method not in _sol.JUMP_METHODS:
        raise InputError(f"the jump method must be one of {', '.join(_sol.JUMP_METHODS)}, got {jump_method!r}")
    if drift_method not in _sol.DRIFT_METHODS:
        raise InputError(f"the spin-drift method must be one of {', '.join(_sol.DRIFT_METHODS)}, got {drift_method!r}")
    asked_scf = scf is not None
    scf = scf if scf is not None else m.scf if m.scf is not None else DEFAULT_SCF
    _sol.scf_source(scf)
    stab, litz_sg, reason, notes = None, None, "", []
    if asked_scf and spin_drift and drift_method != "scf":
        notes.append(note("corrections.scf_unused", ("corrections.scf",), scf=str(scf), method=drift_method))
    if jump or spin_drift:
        try:
            stab = resolved.stability(sg)
        except AeroInputError as exc:
            litz_sg = sg if sg is not None else resolved.miller_sg
            how = "given" if sg is not None else "by Miller's rule"
            reason = str(exc)
            if litz_sg > 1.0:
                notes.append(note("corrections.litz_fallback", why=str(exc), sg=litz_sg, given=sg is not None))
            else:
                notes.append(note("corrections.unstable", sg=litz_sg, given=sg is not None))
                reason, litz_sg = f"gyroscopically unstable (Sg {litz_sg:.3f} {how})", None
        except SolverError as exc:
            reason = str(exc)
            notes.append(note("corrections.not_applied", why=str(exc)))
    return Corrections(
        resolved=resolved,
        jump=jump,
        jump_method=jump_method,
        spin_drift=spin_drift,
        drift_method=drift_method,
        stability=stab,
        litz_sg=litz_sg,
        reason=reason,
        notes=tuple(notes),
        scf=scf,
    )


def _fly(sh: _traj.Shot, ranges) -> tuple[float, _traj.Trajectory]:
    """(the zero's bore elevation, the shot's point-mass flight to ``ranges`` from it)."""
    elevation = _traj.zero_elevation(sh)
    return elevation, _traj.solve(sh, ranges, elevation)


@takes_case
def build(
    resolved: Case | Profile,
    ranges=None,
    *,
    jump: bool = True,
    jump_method: str | None = None,
    spin_drift: bool = True,
    drift_method: str | None = None,
    sg: float | None = None,
    scf: str | float | None = None,
    corr: Corrections | None = None,
    drag_check: bool = True,
) -> RangeTable:
    """A range table of ``profile`` at ``ranges`` (default: the profile's), corrections included.

    ``drag_check`` False lets a probe fly past a custom drag table's ends (the card's search for the
    transonic range); every table that is shown checks it (``Case.drag_coverage``)."""
    profile = resolved.profile
    ranges = tuple(profile.table.ranges if ranges is None else ranges)
    if corr is None:
        corr = corrections(
            resolved,
            jump=jump,
            jump_method=jump_method,
            spin_drift=spin_drift,
            drift_method=drift_method,
            sg=sg,
            scf=scf,
        )
    sh = resolved.shot
    # Remembered by the shot and the ranges (``memo``): the same table asked again in a process is not flown again.
    elevation, traj = _memo.remember("table-flight", f"{sh!r} {ranges!r}", lambda: _fly(sh, ranges))
    muzzle_mach = resolved.muzzle.mach
    drag_note = (
        resolved.drag_coverage(
            min((r.mach for r in traj.rows), default=muzzle_mach), muzzle_mach, "the flight to the last range"
        )
        if drag_check
        else None
    )

    jump_angle, jc = 0.0, Correction("crosswind jump", False, None, "switched off")
    muzzle_wind = profile.wind.at_muzzle()  # the jump happens at the muzzle, in the wind there
    if corr.jump and muzzle_wind[0] == 0:
        jc = Correction("crosswind jump", False, corr.jump_method, "no wind")
    elif corr.jump:
        angle, detail, method = corr.jump_angle(*muzzle_wind)
        jc = Correction("crosswind jump", angle is not None, method, detail, angle=angle)
        jump_angle = angle or 0.0
    values, detail, method = corr.drift_at(ranges, elevation)
    dc = Correction("spin drift", values is not None, method, detail)
    drift_by_range = values or {}

    sight = sight_scale(profile)
    rows = []
    cant = profile.shot.cant
    sloped = profile.table.look_angle != 0.0
    holds = inclined_holds(sh, elevation, traj.rows) if sloped else {}
    for r in traj.rows:
        j = _jump.impact_offset(jump_angle, r.range)
        sd = drift_by_range.get(r.range, 0.0)
        drop = r.drop - j
        windage = r.windage + sd
        el, wd = dial_angles(r.range, drop, windage)
        solved, by_rule, by_cosine = holds.get(r.range, (None, None, None))
        # The point-mass part of the hold solved on the slant line; the corrections' angles on top of it.
        shift = solved - math.atan2(r.drop, r.range) if solved is not None else 0.0
        el += shift
        c_right = c_up = 0.0
        if cant and r.range > 0:
            bore = r.range * math.tan(elevation + el) - profile.rifle.sight_height
            c_right, c_up = _traj.cant_offset(bore, cant)
            drop, windage = drop - c_up, windage + c_right
            el, wd = dial_angles(r.range, drop, windage)
            el += shift
        el, wd = el / sight, wd / sight  # the scope moves sight_scale x what is dialed
        rows.append(
            TableRow(
                range=r.range,
                time=r.time,
                drop=drop,
                windage=windage,
                elevation=el,
                windage_dial=wd,
                velocity=r.velocity,
                mach=r.mach,
                energy=r.energy,
                drop_bore=r.drop_bore,
                jump=j,
                spin_drift=sd,
                wind_drift=r.windage,
                coriolis_vertical=r.coriolis_vertical,
                coriolis_horizontal=r.coriolis_horizontal,
                cant=c_right,
                cant_vertical=c_up,
                elevation_rifleman=None if by_rule is None else by_rule / sight,
                elevation_cosine=None if by_cosine is None else by_cosine / sight,
            )
        )
    if rows:
        jc = Correction(jc.name, jc.applied, jc.method, jc.detail, rows[-1].jump, jc.angle)
        dc = Correction(dc.name, dc.applied, dc.method, dc.detail, rows[-1].spin_drift, dc.angle)
    stab = corr.stability
    last = traj.rows[-1] if traj.rows else None
    rule = None
    if last is not None and sloped and last.range > 0:
        solved, by_rule, by_cosine = holds[last.range]
        rule = (last.range, by_rule, solved, by_cosine)
    dyn = ()
    if stab is not None and stab.dynamic is not None:
        try:
            dyn = _sol.dynamic_along(resolved, ranges) or ()
        except SolverError:
            dyn = ()
    from .estimation import uncertainty as estimate_uncertainty

    return RangeTable(
        dynamic=dyn,
        estimate_uncertainty=estimate_uncertainty(resolved),  # reads the case's bullet and Miller Sg
        profile=profile,
        elevation=elevation,
        rows=tuple(rows),
        events=traj.events,
        jump=jc,
        spin_drift=dc,
        sg=corr.sg,
        notes=corr.notes + ((drag_note,) if drag_note else ()) + condition_notes(profile),
        sources=dict(stab.sources) if stab else {},
        rifleman_rule=rule,
        resolved=resolved,
    )


HOLD_TOLERANCE = 1e-5  # m: the solved bullet passes within this of the target on the sight line
HOLD_ITERATIONS = 12


def solved_hold(sh: _traj.Shot, elevation: float, row: _traj.Row) -> float:
    """The dial (rad, up +) that puts the bullet on the sight line at ``row``'s slant range: the bore angle
    ``e`` for which the trajectory flown at the look angle, in the shot's wind and Earth rotation, crosses the
    LOS there (drop 0), less the zero's bore angle ``elevation``. Newton's first step with
    d(drop)/d(e) ~ -R, then secants, from the straight-line guess ``atan(drop/R)``. On a level LOS the two
    agree to second order; on a sloped one, dialing turns the trajectory against gravity's component along
    the LOS, and ``atan(drop/R)`` is off by ~0.2 MOA at 1000 yd and ±30° (issue 25)."""
    x = row.range
    e0, y0 = elevation, row.drop
    e1 = elevation + math.atan2(row.drop, x)
    for _ in range(HOLD_ITERATIONS):
        y1 = _traj.solve(sh, [x], e1, events=False).rows[0].drop
        if abs(y1) < HOLD_TOLERANCE:
            return e1 - elevation
        slope = (y1 - y0) / (e1 - e0) if e1 != e0 else -x
        if not slope < 0:
            slope = -x
        e0, y0, e1 = e1, y1, e1 - y1 / slope
    raise SolverError(f"cannot solve the hold at {x:.1f} m on the sloped sight line")


def inclined_holds(sh: _traj.Shot, elevation: float, rows) -> dict[float, tuple[float, float, float]]:
    """{slant range: (solved hold, rifleman's-rule hold, cosine-rule hold)}, rad, for the rows of a sloped
    LOS. Solved: ``solved_hold``. The rifleman's rule holds for slant range R what a level shot needs at the
    horizontal distance R cos θ; the "improved" cosine rule holds the level hold at R times cos θ (Litz,
    *Applied Ballistics for Long-Range Shooting*, on inclined fire). Both level holds are flown level, calm
    and on a non-rotating Earth from the same bore angle, and are shown only for comparison."""
    from dataclasses import replace

    look = sh.look_angle
    level = replace(sh, look_angle=0.0, latitude=None, azimuth=None, wind_speed=0.0, wind_zones=())
    wanted = [r for r in rows if r.range > 0]
    if not wanted:
        return {}
    stops = sorted({r.range for r in wanted} | {r.range * math.cos(look) for r in wanted})
    flat = {q.range: q for q in _traj.solve(level, stops, elevation, events=False).rows}
    out = {}
    for r in wanted:
        h = r.range * math.cos(look)
        q_h = flat[min(flat, key=lambda x: abs(x - h))]
        q_r = flat[min(flat, key=lambda x: abs(x - r.range))]
        out[r.range] = (
            solved_hold(sh, elevation, r),
            math.atan2(q_h.drop, q_h.range),
            math.atan2(q_r.drop, q_r.range) * math.cos(look),
        )
    return out


def condition_notes(profile: Profile, lowest_mach: float | None = None) -> tuple[Note, ...]:
    """What the table says about the shooting conditions it applied (no units: the views render those, the
    muzzle velocity's warnings, ``Note``s, included, and the rifleman's-rule comparison, ``RangeTable.rifleman_rule``)."""
    notes = []  # a custom drag table's ends: Case.drag_coverage, checked (and said) by build
    site = profile.site
    if site.latitude is not None and site.azimuth is None:
        notes.append(note("earth.no_azimuth", ("site.azimuth",)))
    elif site.azimuth is not None and site.latitude is None:
        notes.append(note("earth.no_latitude", ("site.latitude",)))
    for mv in (profile.conditions, profile.zero.muzzle_velocity if profile.zero else None):
        if mv is not None and mv.warning is not None:
            notes.append(mv.warning)
    return tuple(notes)
