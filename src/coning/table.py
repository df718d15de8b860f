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
from . import solution as _sol
from . import trajectory as _traj
from .errors import AeroInputError, InputError, SolverError
from .model import Profile
from .notes import Note, note
from .records import dataclass

DEFAULT_JUMP_METHOD = "mccoy"  # McCoy MEB Eq 12.98 with CLα: what the 6-DoF measures (docs/corrections.md)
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
    # (slant range, hold by the rifleman's rule, the table's hold), rad, at the last row of a sloped LOS
    rifleman_rule: tuple[float, float, float] | None = None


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

    profile: Profile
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
        jr = _sol.jump(self.profile, wind_speed, wind_from, stab=self.stability)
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
            traj = _traj.solve(_sol.shot(self.profile, wind=False), stops, elevation, events=False)
            flat = replace(self.profile, table=replace(self.profile.table, look_angle=0.0))
            t0 = _traj.solve(_sol.shot(flat, wind=False), [x0], elevation, events=False).rows[-1].time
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
        method = _sol.drift_method_name(self.drift_method)
        dr = _sol.drift(
            self.profile,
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


def corrections(
    profile: Profile,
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
    m = profile.methods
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
            stab = _sol.stability(profile, sg=sg)[0]
        except AeroInputError as exc:
            litz_sg = sg if sg is not None else _sol.miller_sg(profile)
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
        profile=profile,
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


def build(
    profile: Profile,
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
    transonic range); every table that is shown checks it (``solution.drag_coverage``)."""
    ranges = tuple(profile.table.ranges if ranges is None else ranges)
    if corr is None:
        corr = corrections(
            profile,
            jump=jump,
            jump_method=jump_method,
            spin_drift=spin_drift,
            drift_method=drift_method,
            sg=sg,
            scf=scf,
        )
    sh = _sol.shot(profile)
    elevation = _traj.zero_elevation(sh)
    traj = _traj.solve(sh, ranges, elevation)
    muzzle_mach = _sol.muzzle(profile).mach
    drag_note = (
        _sol.drag_coverage(
            profile, min((r.mach for r in traj.rows), default=muzzle_mach), muzzle_mach, "the flight to the last range"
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
    for r in traj.rows:
        j = _jump.impact_offset(jump_angle, r.range)
        sd = drift_by_range.get(r.range, 0.0)
        drop = r.drop - j
        windage = r.windage + sd
        el, wd = dial_angles(r.range, drop, windage)
        c_right = c_up = 0.0
        if cant and r.range > 0:
            bore = r.range * math.tan(elevation + el) - profile.rifle.sight_height
            c_right, c_up = _traj.cant_offset(bore, cant)
            drop, windage = drop - c_up, windage + c_right
            el, wd = dial_angles(r.range, drop, windage)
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
            )
        )
    if rows:
        jc = Correction(jc.name, jc.applied, jc.method, jc.detail, rows[-1].jump, jc.angle)
        dc = Correction(dc.name, dc.applied, dc.method, dc.detail, rows[-1].spin_drift, dc.angle)
    stab = corr.stability
    last = traj.rows[-1] if traj.rows else None
    rule = rifleman_rule(sh, elevation, last) if last and profile.table.look_angle and last.range > 0 else None
    return RangeTable(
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
    )


def rifleman_rule(sh: _traj.Shot, elevation: float, last: _traj.Row) -> tuple[float, float, float]:
    """(slant range, the rifleman's-rule hold, the point-mass hold) at a row of a sloped LOS, rad: the rule
    holds for the level distance R cos θ what the level trajectory needs there; the table's rows are at
    slant range R with gravity across the sloped LOS (the point mass of docs/physics.md §2)."""
    from dataclasses import replace

    level = replace(sh, look_angle=0.0, latitude=None, azimuth=None)
    horizontal = last.range * math.cos(sh.look_angle)
    row = _traj.solve(level, [horizontal], elevation, events=False).rows[0]
    return last.range, math.atan2(row.drop, horizontal), math.atan2(last.drop, last.range)


def condition_notes(profile: Profile, lowest_mach: float | None = None) -> tuple[Note, ...]:
    """What the table says about the shooting conditions it applied (no units: the views render those, the
    muzzle velocity's warnings, ``Note``s, included, and the rifleman's-rule comparison, ``RangeTable.rifleman_rule``)."""
    notes = []  # a custom drag table's ends: solution.drag_coverage, checked (and said) by build
    site = profile.site
    if site.latitude is not None and site.azimuth is None:
        notes.append(note("earth.no_azimuth", ("site.azimuth",)))
    elif site.azimuth is not None and site.latitude is None:
        notes.append(note("earth.no_latitude", ("site.latitude",)))
    for mv in (profile.conditions, profile.zero.muzzle_velocity if profile.zero else None):
        if mv is not None and mv.warning is not None:
            notes.append(mv.warning)
    return tuple(notes)
