"""Range tables: point-mass rows plus the coning-theory corrections, all SI.

The point-mass solution gives drop and wind drift. Added on top, each switchable:
- the crosswind aerodynamic jump (``solution.jump``), an angle applied from the ~10 yd
  establishment distance on, to drop;
- spin drift (``solution.drift``), to windage.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from . import drift as _drift
from . import jump as _jump
from . import solution as _sol
from . import trajectory as _traj
from .aero import AeroInputError
from .profile import Profile


@dataclass(frozen=True)
class TableRow:
    range: float
    time: float
    drop: float  # below the LOS, corrections included
    windage: float  # right of the LOS, corrections included
    elevation: float  # rad to dial, positive = up
    windage_dial: float  # rad to dial, positive = right
    velocity: float
    mach: float
    energy: float
    drop_bore: float
    jump: float  # the part of -drop due to the jump (positive = up)
    spin_drift: float  # the part of windage due to spin drift (positive = right)
    wind_drift: float  # point-mass windage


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
    notes: tuple[str, ...] = field(default=())
    sources: dict[str, str] = field(default_factory=dict)


def dial_angles(range_: float, drop: float, windage: float) -> tuple[float, float]:
    """(elevation up, windage right) to dial so the bullet lands on the aim point."""
    if range_ <= 0:
        return 0.0, 0.0
    return math.atan2(drop, range_), -math.atan2(windage, range_)


def build(profile: Profile, ranges=None, *, jump: bool = True, jump_method: str = "coning",
          spin_drift: bool = True, drift_method: str = "scf", sg: float | None = None) -> RangeTable:
    ranges = tuple(profile.table.ranges if ranges is None else ranges)
    sh = _sol.shot(profile)
    elevation = _traj.zero_elevation(sh)
    traj = _traj.solve(sh, ranges, elevation)
    notes: list[str] = []
    stab = None
    litz_sg = None  # Litz's rules need only Sg: the fallback when the aerodynamics are unknown
    need_aero = (jump and profile.wind.speed > 0) or spin_drift
    if need_aero:
        try:
            stab = _sol.stability(profile, sg=sg)[0]
        except AeroInputError as exc:
            litz_sg = sg if sg is not None else _sol.miller_sg(profile)
            how = "given" if sg is not None else "by Miller's rule"
            notes.append(f"{exc}; meanwhile the corrections use Litz's rules with Sg {litz_sg:.3f} {how}")
        except ValueError as exc:
            notes.append(f"corrections not applied: {exc}")
    crosswind = _jump.crosswind_component(profile.wind.speed, profile.wind.direction)

    jump_angle = 0.0
    jc = Correction("crosswind jump", False, None, "off (--no-jump)")
    if jump:
        if profile.wind.speed == 0:
            jc = Correction("crosswind jump", False, jump_method, "no wind")
        elif stab is None and litz_sg is not None:
            jump_angle = _jump.litz_jump(crosswind, litz_sg, profile.bullet.length_cal, profile.rifle.twist_sign)
            jc = Correction("crosswind jump", True, "litz", "Litz's rule (the aerodynamic data for the "
                            f"{jump_method} method are missing)", angle=jump_angle)
        elif stab is None:
            jc = Correction("crosswind jump", False, jump_method, "aerodynamic data missing")
        else:
            jr = _sol.jump(profile, profile.wind.speed, profile.wind.direction, stab=stab)
            jump_angle = jr.angle(jump_method)
            if math.isnan(jump_angle):
                jc = Correction("crosswind jump", False, jump_method, jr.firing_point_note)
                jump_angle = 0.0
            else:
                jc = Correction("crosswind jump", True, jump_method, f"{jump_method} method", angle=jump_angle)
    drift_by_range: dict[float, float] = {}
    dc = Correction("spin drift", False, None, "off (--no-spin-drift)")
    if spin_drift:
        if stab is None and litz_sg is not None:
            drift_by_range = {r.range: profile.rifle.twist_sign * _drift.litz_drift(litz_sg, r.time)
                              for r in traj.rows}
            dc = Correction("spin drift", True, "litz", "Litz 1.25 (Sg + 1.2) TOF^1.83 (the aerodynamic data "
                            f"for the {drift_method} method are missing)")
        elif stab is None:
            dc = Correction("spin drift", False, drift_method, "aerodynamic data missing")
        else:
            dr = _sol.drift(profile, ranges, stab=stab, elevation=elevation)
            vals = {row.range: dr.value(row, drift_method) for row in dr.rows}
            if any(v is None for v in vals.values()):
                why = dr.firing_point_note if drift_method == "scf" else dr.coning_note
                dc = Correction("spin drift", False, drift_method, why)
            else:
                drift_by_range = vals
                detail = {"scf": f"ScF {dr.firing_point.scf:.5f} x drop from the bore axis" if dr.firing_point
                          else "", "coning": "coning integration (Eqs 66-69)",
                          "litz": "Litz 1.25 (Sg + 1.2) TOF^1.83"}[drift_method]
                dc = Correction("spin drift", True, drift_method, detail)

    rows = []
    for r in traj.rows:
        j = _jump.impact_offset(jump_angle, r.range)
        sd = drift_by_range.get(r.range, 0.0)
        drop = r.drop - j
        windage = r.windage + sd
        el, wd = dial_angles(r.range, drop, windage)
        rows.append(TableRow(range=r.range, time=r.time, drop=drop, windage=windage, elevation=el,
                             windage_dial=wd, velocity=r.velocity, mach=r.mach, energy=r.energy,
                             drop_bore=r.drop_bore, jump=j, spin_drift=sd, wind_drift=r.windage))
    if rows:
        jc = Correction(jc.name, jc.applied, jc.method, jc.detail, rows[-1].jump, jc.angle)
        dc = Correction(dc.name, dc.applied, dc.method, dc.detail, rows[-1].spin_drift, dc.angle)
    return RangeTable(profile=profile, elevation=elevation, rows=tuple(rows), events=traj.events, jump=jc,
                      spin_drift=dc, sg=stab.sg if stab else litz_sg, notes=tuple(notes),
                      sources=dict(stab.sources) if stab else {})
