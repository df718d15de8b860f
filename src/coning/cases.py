"""The resolved case: a profile resolved once into what the library computes from.

A ``Profile`` is what the user wrote (SI, validated); a ``Case`` is that profile resolved for a shot: the muzzle
state in the air at the firing point (``Muzzle``), the air at the firing point and at the zero, the
aerodynamic model at the muzzle (``aero.build``), the stability at the muzzle (``stability.analyse``) and the
point-mass shot (``trajectory.Shot``: the drag function, the wind, the Earth's rotation at the site, the zero
conditions, BC bands, the [truing] drag scale). ``resolve`` is the one place these are derived from a profile;
the library functions (``solution``, ``table``, ``truing``, ``montecarlo``, ...) take a case and read them
off it, so a command derives each of them once, however many results it builds on them.

The muzzle state and the shots are derived when the case is resolved; the aerodynamic model and the stability
when first asked for, and kept (a table without corrections never builds the aerodynamic model, which may be
missing: its error is raised where it is asked for, as before). A case is immutable: another profile (a
trial of a fit, a Monte Carlo draw, the level zeroing flight) is another case. (The parameter that carries one
is named ``resolved``: ``case`` is a soft keyword of Python's ``match``.)
"""

from __future__ import annotations

import functools
import math
from dataclasses import field, replace

from . import aero as _aero
from . import drag as _drag
from . import gravity as _gravity
from . import memo as _memo
from . import stability as _stab
from . import trajectory as _traj
from .atmosphere import density, speed_of_sound
from .errors import InputError
from .model import Profile
from .records import dataclass

COVERAGE_SLACK = 1e-6  # Mach: a table ending at the muzzle Mach to print precision covers it


@dataclass(frozen=True)
class Muzzle:
    velocity: float
    mach: float
    spin: float  # rev/s
    rho: float
    speed_of_sound: float
    temperature: float
    pressure: float


@dataclass(frozen=True)
class Case:
    """A profile resolved once (see the module's docstring). Build it with :func:`resolve`."""

    profile: Profile
    muzzle: Muzzle  # the muzzle state in the air at the firing point
    shot: _traj.Shot  # the point-mass shot: wind and zones, the Earth's rotation, the zero conditions
    calm: _traj.Shot  # the same shot calm and on a non-rotating Earth (the corrections are computed on it)
    _parts: dict = field(default_factory=dict, repr=False, compare=False)  # what has been derived so far

    def _part(self, key, derive):
        parts = self._parts
        try:
            return parts[key]
        except KeyError:
            value = parts[key] = derive()
            return value

    # --- the inputs, as given ---
    @property
    def bullet(self):
        return self.profile.bullet

    @property
    def rifle(self):
        return self.profile.rifle

    @property
    def air(self):
        """The air at the firing point."""
        return self.profile.air

    def calm_stepped(self, step: float) -> _traj.Shot:
        """The calm shot integrated with ``step`` (m) instead (a dense flight integrated again), one per case."""
        return self._part(("calm", step), lambda: replace(self.calm, step=step))

    @property
    def zero_air(self):
        """The air the rifle was zeroed in ([zero]), None when it is the firing point's."""
        z = self.profile.zero
        return z.air if z else None

    # --- what is derived when first asked for (it may be unavailable) ---
    @property
    def model(self) -> _aero.AeroModel:
        """The aerodynamic model at the muzzle state (``aero.build``); AeroInputError when the data are missing,
        InputError when a custom drag table does not reach the muzzle Mach."""
        return self._part("model", self._model)

    def _model(self) -> _aero.AeroModel:
        m = self.muzzle
        self.drag_coverage(m.mach, m.mach, "the muzzle")
        # Remembered by all its inputs (``memo``): the requests of a batch on one load (another wind, other
        # ranges) share one model, its coefficient lookups and its muzzle stability.
        return _memo.remember(
            "aero-model",
            self.model_key,
            lambda: _aero.build(
                self.profile.bullet,
                self.profile.rifle.twist,
                m.velocity,
                m.rho,
                m.temperature,
                m.pressure,
                m.speed_of_sound,
            ),
        )

    @property
    def model_key(self) -> str:
        """The inputs of the aerodynamic model (``aero.build``) as a memo key: the bullet, the twist, the muzzle."""
        return self._part("model-key", lambda: f"{self.profile.bullet!r} {self.profile.rifle.twist!r} {self.muzzle!r}")

    @property
    def miller_sg(self) -> float:
        """Miller's Sg at the muzzle: needs only weight, diameter, length, twist and the air."""
        m, b = self.muzzle, self.profile.bullet
        return _aero.miller_sg(
            b.mass, b.diameter, b.length, self.profile.rifle.twist, m.velocity, m.temperature, m.pressure
        )

    def stability(self, sg: float | None = None, coning_angle: float = math.radians(0.1)) -> _stab.Stability:
        """The stability at the muzzle (``stability.analyse``), Sg ``sg`` when it is given (measured)."""
        return self._part(("stability", sg, coning_angle), lambda: self._stability(sg, coning_angle))

    def _stability(self, sg: float | None, coning_angle: float) -> _stab.Stability:
        m = self.muzzle
        mdl = self.model  # first: its errors are the model's
        return _memo.remember(
            "muzzle-stability",
            f"{self.model_key} {sg!r} {coning_angle!r}",
            lambda: _stab.analyse(
                mdl,
                velocity=m.velocity,
                mach=m.mach,
                spin=m.spin,
                rho=m.rho,
                temperature=m.temperature,
                pressure=m.pressure,
                sg_override=sg,
                coning_angle=coning_angle,
            ),
        )

    def drag_coverage(self, low: float, high: float, what: str = "this shot") -> str | None:
        """Whether a custom drag table covers the Mach range ``low``..``high`` a result needs.

        Between its points the table is a broken line (docs/physics.md §2); beyond its ends nothing is known,
        so a flight outside it is an input error naming both ranges, unless the profile asks for the end
        values to be held (``[bullet.drag_table] extrapolate = "hold"``): then the returned note says so.
        A standard function (G1, G7, ...) is tabulated for Mach 0 to 5 and held at its ends beyond (issue 25):
        a flight outside that is no error, but the returned note says where the drag is held.
        None when the table or function covers the flight."""
        b = self.profile.bullet
        if b.drag_model != "CUSTOM" or b.drag_table is None:
            if b.drag_model not in _drag.STANDARD_MODELS:
                return None
            machs = _drag.standard_table(b.drag_model)[0]
            first, last = machs[0], machs[-1]
            if first - COVERAGE_SLACK <= low and high <= last + COVERAGE_SLACK:
                return None
            return (
                f"the {b.drag_model} drag function is tabulated for Mach {first:g} to {last:g}; {what} needs Mach "
                f"{low:.2f} to {high:.2f}: its end value is held beyond it, so the drag there is a guess"
            )
        first, last = b.drag_table[0][0], b.drag_table[0][-1]
        if first - COVERAGE_SLACK <= low and high <= last + COVERAGE_SLACK:
            return None
        covered, needed = f"Mach {first:g} to {last:g}", f"Mach {low:.2f} to {high:.2f}"
        if not b.drag_hold:
            raise InputError(
                f"bullet.drag_table covers {covered}, but {what} needs {needed}: extend the table, or "
                'set [bullet.drag_table] extrapolate = "hold" to hold its end values beyond it'
            )
        return (
            f"bullet.drag_table covers {covered}; {what} needs {needed}: its end values are held beyond it "
            '(extrapolate = "hold"), so the drag outside the table is a guess'
        )


def resolve(profile: Profile | Case) -> Case:
    """The case of a profile: the one place its muzzle state and shots are derived (a case is returned as it
    is)."""
    if isinstance(profile, Case):
        return profile
    # Remembered by the profile (``memo``): the requests of a batch on one load share its case, and with it what
    # the case has derived (the model, the stability, its shots' memo keys).
    return _memo.remember(
        "case",
        repr(profile),
        lambda: Case(profile, _muzzle(profile), _shot(profile, wind=True), _shot(profile, wind=False)),
    )


def _muzzle(profile: Profile) -> Muzzle:
    air = profile.air
    rho, a = density(air), speed_of_sound(air)
    v = profile.rifle.muzzle_velocity
    return Muzzle(
        velocity=v,
        mach=v / a,
        spin=_stab.spin_rate(v, profile.rifle.twist),
        rho=rho,
        speed_of_sound=a,
        temperature=air.temperature,
        pressure=air.pressure,
    )


def _shot(profile: Profile, *, wind: bool) -> _traj.Shot:
    """The point-mass shot of a profile: its wind and zones, the Earth's rotation at its site, its zero
    conditions and BC bands. ``wind=False``: the calm shot on a non-rotating Earth the corrections (spin
    drift, stability along the path) are computed on. The [truing] drag scale applies to both (the trued
    muzzle velocity is already the profile's, see ``profile.parse_profile``)."""
    b, r, z = profile.bullet, profile.rifle, profile.zero
    if b.drag_model == "CUSTOM":
        machs, cds = b.drag_table
        form = 1.0
    else:
        machs, cds = _drag.standard_table(b.drag_model)
        form = _drag.form_factor(b.mass, b.diameter, b.bc)
    bands = tuple((v, b.bc / bc) for v, bc in b.bc_bands) if b.bc_bands and b.drag_model != "CUSTOM" else ()
    site = profile.site
    return _traj.Shot(
        muzzle_velocity=r.muzzle_velocity,
        mass=b.mass,
        diameter=b.diameter,
        drag_mach=machs,
        drag_cd=cds,
        form_factor=form,
        sight_height=r.sight_height,
        zero_range=r.zero_range,
        air=profile.air,
        wind_speed=profile.wind.speed if wind else 0.0,
        wind_from=profile.wind.direction if wind else 0.0,  # calm: every wind's calm shot is one (one memo key)
        look_angle=profile.table.look_angle,
        step=_traj.DEFAULT_STEP,
        latitude=site.latitude if wind else None,
        azimuth=site.azimuth if wind else None,
        wind_zones=tuple(profile.wind.zones) if wind else (),
        zero_air=z.air if z else None,
        zero_velocity=z.muzzle_velocity.velocity if z else None,
        zero_look_angle=z.look_angle if z else 0.0,
        zero_offset_up=z.offset_up if z else 0.0,
        zero_offset_right=z.offset_right if z else 0.0,
        bc_bands=bands,
        drag_scale=profile.truing.drag_scale if profile.truing is not None else (),
        gravity=_gravity.site_gravity(site.latitude, profile.air.altitude)[0],
    )


def inputs(resolved: Profile | Case) -> Profile:
    """The profile a case is resolved from (what truing and the Monte Carlo vary: each variation is a case)."""
    return resolved.profile if isinstance(resolved, Case) else resolved


def takes_case(fn):
    """An entry point of the library: it takes a case as its first argument; a profile given instead is resolved
    here, at the library's edge, once (a case passes through). The function's body sees a case only."""

    @functools.wraps(fn)
    def entry(resolved, *args, **kwargs):
        return fn(resolved if isinstance(resolved, Case) else resolve(resolved), *args, **kwargs)

    return entry
