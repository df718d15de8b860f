"""The library API: a resolved case in (``cases.Case``; a validated profile is resolved at the entry), physics
results (SI) out.

Composes the pure physics modules; the CLI, tables, cards and plots all call these
functions, so each result has exactly one way of being computed. The muzzle state, the shots and the
aerodynamic model are the case's (``cases.resolve`` derives them, once): nothing here derives them again.
"""

from __future__ import annotations

import math
from dataclasses import replace

from . import aero as _aero
from . import drag as _drag
from . import drift as _drift
from . import jump as _jump
from . import memo as _memo
from . import stability as _stab
from . import trajectory as _traj
from .cases import COVERAGE_SLACK, Case, Muzzle, resolve, takes_case  # noqa: F401 (re-exported)
from .constants import YARD
from .errors import AeroInputError, InputError, RangeNotReached, UnstableError
from .model import DRIFT_METHOD_ALIASES, DRIFT_METHODS, JUMP_METHODS, SCF_SOURCES, Profile  # noqa: F401 (re-exported)
from .notes import JUMP_DETAILS  # noqa: F401 (re-exported)
from .records import dataclass

SPIN_DRIFT_METHODS = DRIFT_METHODS  # every spin-drift method; DRIFT_METHOD_ALIASES maps old names
DENSE_STEP = 4.572  # m (5 yd): the step for trajectories that are integrated again (spin drift, spin decay)


@takes_case
def shot(resolved: Case | Profile, *, wind: bool = True, step: float | None = None) -> _traj.Shot:
    """The point-mass shot of a case (``Case.shot``)."""
    sh = resolved.shot if wind else resolved.calm
    return replace(sh, step=step) if step else sh


@takes_case
def drag_coverage(resolved: Case | Profile, low: float, high: float, what: str = "this shot") -> str | None:
    """Whether the drag function covers the Mach range ``low``..``high`` a result needs (``Case.drag_coverage``)."""
    return resolved.drag_coverage(low, high, what)


@takes_case
def muzzle(resolved: Case | Profile) -> Muzzle:
    """The muzzle state of a case (``Case.muzzle``)."""
    return resolved.muzzle


@takes_case
def miller_sg(resolved: Case | Profile) -> float:
    """Miller's Sg at the muzzle: needs only weight, diameter, length, twist and the air (``Case.miller_sg``)."""
    return resolved.miller_sg


@takes_case
def drag_notes(resolved: Case | Profile, low: float | None = None) -> list[str]:
    """The held-drag note (:func:`drag_coverage`) of a result that needs the drag from the muzzle down to Mach
    ``low`` (default: at the muzzle only): ``coning stability``, ``twist`` and ``jump`` print it."""
    high = resolved.muzzle.mach
    note = resolved.drag_coverage(high if low is None else low, high, "the muzzle" if low is None else "the flight")
    return [note] if note else []


@takes_case
def model(resolved: Case | Profile) -> _aero.AeroModel:
    """The aerodynamic model at the muzzle (``Case.model``)."""
    return resolved.model


@takes_case
def stability(
    resolved: Case | Profile,
    *,
    sg: float | None = None,
    at_range: float | None = None,
    coning_angle: float = math.radians(0.1),
) -> tuple[_stab.Stability, _traj.Row | None]:
    """Stability at the muzzle, or at ``at_range`` along the no-wind trajectory (with spin decay)."""
    mdl = resolved.model
    if at_range is None or at_range == 0:
        return resolved.stability(sg, coning_angle), None
    (row, here), *_ = _conditions_along(resolved, [at_range], coning_angle)
    scale = None
    if sg is not None:
        scale = sg / resolved.stability().sg
    st = _stab.analyse(mdl, **here)
    if scale is not None:
        st = _stab.analyse(mdl, **here, sg_override=st.sg * scale)
    return st, row


def _conditions_along(resolved: Case, ranges, coning_angle: float = math.radians(0.1)) -> list:
    """[(row, the flight condition there as ``stability.analyse`` takes it)] at each of ``ranges`` along the
    calm trajectory, the spin decayed along it (``stability.spin_history``): one dense flight for all."""
    m, mdl = resolved.muzzle, resolved.model
    stops = sorted({float(r) for r in ranges})
    sh = resolved.calm_stepped(DENSE_STEP)
    traj = _traj.solve(sh, stops, dense=True, events=False)
    resolved.drag_coverage(min(r.mach for r in traj.rows), m.mach, "the flight to that range")
    samples = [r for r in traj.dense if r.range <= stops[-1] + 1e-9]
    airs = _traj.airs_along(sh, samples)
    speeds = [r.mach * a for r, (_, a) in zip(samples, airs)]
    spins = _stab.spin_history(
        [r.time for r in samples], speeds, [r.mach for r in samples], [rho for rho, _ in airs], mdl, m.spin
    )
    index = {r.range: k for k, r in enumerate(samples)}
    out = []
    for row in traj.rows:
        k = index.get(row.range)
        if k is None:  # a range the dense steps merged away: the nearest sample
            k = min(range(len(samples)), key=lambda j: abs(samples[j].range - row.range))
        rho, a = airs[k]
        temp = m.temperature * (a / m.speed_of_sound) ** 2
        here = dict(
            velocity=speeds[k],
            mach=row.mach,
            spin=spins[k],
            rho=rho,
            temperature=temp,
            pressure=m.pressure * (rho / m.rho) * (temp / m.temperature),
            coning_angle=coning_angle,
        )
        out.append((row, here))
    return out


@dataclass(frozen=True)
class DynamicRow:
    """Dynamic stability at one range (MEB ch. 10, ``stability.dynamic_stability``): Sd, the damping
    exponents of the fast and slow modes (1/s, positive = growing, negative = damped) and whether the flight is stable there
    (``1/Sg < Sd (2 - Sd)``, MEB ch. 10)."""

    range: float
    mach: float
    sg: float
    sd: float
    fast_rate: float  # 1/s
    slow_rate: float  # 1/s
    stable: bool
    growth: float  # exp(∫ λ_slow dt) from the muzzle: how much the slow mode's amplitude has grown
    sd_sd: float | None = None  # 1 SD of Sd when the damping moments are estimated (docs/estimation.md)
    marginal: bool = False  # Sd ± sd_sd straddles the stability limit


@takes_case
def dynamic_along(resolved: Case | Profile, ranges) -> tuple[DynamicRow, ...] | None:
    """Sd and the fast and slow modes' growth rates at the muzzle and each of ``ranges`` along the calm
    flight, the spin decayed, with the slow mode's growth factor from the muzzle, exp(∫ λ_slow dt) (the trapezoid over the
    rows and a 25 yd grid between them). None when the aerodynamics lack the pitch damping or the Magnus
    moment (CMq+CMα̇, CMpα) that linear theory needs, or the bullet is gyroscopically unstable somewhere."""
    wanted = {float(r) for r in ranges} | {0.0}  # the muzzle always: where an unstable flight starts
    # Remembered by its inputs (``memo``): the calm shot, the aerodynamic model's (the bullet, the twist, the
    # muzzle) and the ranges; a table run again on a load, in any wind, needs no dense flight.
    return _memo.remember(
        "dynamic",
        f"{resolved.calm!r} {resolved.model_key} {sorted(wanted)!r}",
        lambda: _dynamic_along(resolved, wanted),
    )


def _dynamic_along(resolved: Case, wanted: set) -> tuple[DynamicRow, ...] | None:
    last = max(wanted)
    grid = {k * GROWTH_STEP for k in range(int(last / GROWTH_STEP) + 1)}
    try:
        mdl = resolved.model
        at_muzzle = mdl.values()(resolved.muzzle.mach)
        if at_muzzle.cmq_cmad is None or at_muzzle.cmpa is None:  # known at every Mach or at none: no flight
            return None
        out, growth, prev = [], 0.0, None
        for row, here in _conditions_along(resolved, sorted(wanted | grid | {0.0})):
            st = _stab.analyse(mdl, **here)
            d = st.dynamic
            if d is None:
                return None
            if prev is not None:
                growth += 0.5 * (prev[1] + d.lambda_slow) * (row.time - prev[0])
            prev = (row.time, d.lambda_slow)
            if row.range in wanted:
                out.append(
                    DynamicRow(
                        row.range,
                        row.mach,
                        st.sg,
                        d.sd,
                        d.lambda_fast,
                        d.lambda_slow,
                        d.stable,
                        math.exp(growth),
                        d.sd_sd,
                        d.marginal,
                    )
                )
    except (UnstableError, AeroInputError, RangeNotReached):
        return None
    return tuple(out)


GROWTH_STEP = 25 * YARD  # m: the grid the slow mode's growth is integrated on between the rows


# --- crosswind jump -------------------------------------------------------------------------


@dataclass(frozen=True)
class JumpResult:
    wind_speed: float
    wind_from: float
    crosswind: float  # toward the right, m/s
    stability: _stab.Stability
    coning: _jump.ConingJump
    firing_point: _jump.FiringPointJump | None
    firing_point_note: str
    mccoy: float
    mccoy_adjusted: float
    litz: float
    twist_sign: int

    @property
    def coning_window_n(self) -> int:
        """Eq 33's N, the relative nutation cycles the coning jump averages over."""
        return self.coning.cycles

    @property
    def window_warning(self) -> str | None:
        """A warning when R is within 5 % of a step of Eq 33's N (R = 5, 9, ...): the coning jump changes by
        the factor N+1/N across it (doubles at R = 5)."""
        step = _jump.near_window_step(self.stability.ratio)
        if step is None:
            return None
        n_below, n_above = _jump.nutation_cycles(step - 1e-9), _jump.nutation_cycles(step + 1e-9)
        return (
            f"R = {self.stability.ratio:.3f} is within 5 % of {step:g}, where Eq 33's N steps from {n_below} "
            f"to {n_above}: the coning jump changes by x{n_above / n_below:g} there, McCoy's and the 6-DoF's do not"
        )

    def angle(self, method: str) -> float:
        """The vertical jump (rad) of ``method`` (NaN where it has no value); KeyError for another name."""
        if method == "mccoy":
            return self.mccoy
        if method == "coning":
            return self.coning.vertical
        if method == "firing-point":
            return self.firing_point.vertical if self.firing_point else math.nan
        if method == "mccoy-adjusted":
            return self.mccoy_adjusted
        if method == "litz":
            return self.litz
        raise KeyError(method)

    def offset(self, method: str, distance: float) -> float:
        """The vertical impact offset (m, up) at ``distance`` of ``method``'s jump, ``jump.impact_offset``
        (NaN where the method has no value)."""
        return _jump.impact_offset(self.angle(method), distance)


@takes_case
def jump(
    resolved: Case | Profile,
    wind_speed: float,
    wind_from: float,
    *,
    sg: float | None = None,
    stab: _stab.Stability | None = None,
) -> JumpResult:
    """Every crosswind-jump method of docs/physics.md §4 for one wind, at muzzle conditions."""
    st = stab or resolved.stability(sg)
    b, r = resolved.bullet, resolved.rifle
    m = resolved.muzzle
    c = st.coefficients
    cw = _jump.crosswind_component(wind_speed, wind_from)
    cj = _jump.coning_jump(cw, m.velocity, b.mass, st.ratio, st.tn, st.qs, c.cl_alpha, c.cd0, r.twist_sign)
    # A given (measured) Sg implies CMα: Sg ∝ 1/CMα at the muzzle state (linear theory, MEB ch. 10).
    cm_alpha = (
        c.cm_alpha * _aero.linear_sg(c.ix, c.iy, m.spin, m.rho, b.area, b.diameter, m.velocity, c.cm_alpha) / st.sg
    )
    mc, mca = _jump.mccoy_jumps(
        cw, m.velocity, c.ix, b.mass, b.diameter, c.cl_alpha, c.cd0, cm_alpha, r.twist / b.diameter, r.twist_sign
    )
    lz = _jump.litz_jump(cw, st.sg, b.length_cal, r.twist_sign)
    fp, note = None, ""
    g = b.geometry
    if g is None:
        note = "needs [bullet.geometry] (the firing-point variant uses the geometry estimates)"
    else:
        ratio, cla = _aero.firing_point_estimates(g, b.mass, b.diameter, b.length_cal, m.mach)
        f1, f2 = _stab.epicyclic_frequencies(m.spin, 1.0, ratio, st.sg)
        tn = 1.0 / (f1 - f2)
        cda2 = _aero.yaw_drag_estimate(g, b.length_cal, m.mach, cla)
        fp = _jump.firing_point_jump(
            cw, m.velocity, b.mass, st.ratio, tn, st.qs, cla, _aero.drag_cd0(b, m.mach), cda2, r.twist_sign
        )
        note = "geometry CLα and Iy/Ix, CD0 from the drag model, yaw drag at the first maximum yaw"
    return JumpResult(
        wind_speed=wind_speed,
        wind_from=wind_from,
        crosswind=cw,
        stability=st,
        coning=cj,
        firing_point=fp,
        firing_point_note=note,
        mccoy=mc,
        mccoy_adjusted=mca,
        litz=lz,
        twist_sign=r.twist_sign,
    )


# --- spin drift -----------------------------------------------------------------------------

SCF_FIT_START = 150 * YARD  # the paper's Eq 47 holds "beyond about 150 yd"
SCF_FIT_STEP = 50 * YARD  # the MPM flight is sampled at the solver's own steps for the ScF fit
SCF_FIT_END = 1000 * YARD  # to the paper's (and PRODAS's) reference range: one ScF per load


def drift_method_name(method: str) -> str:
    """The canonical name of a spin-drift method: ``coning`` is the paper's Eqs 66-69 as written (``paper``),
    the name it had before the modified point mass existed."""
    return DRIFT_METHOD_ALIASES.get(method, method)


@dataclass(frozen=True)
class DriftRow:
    range: float
    time: float
    drop_bore: float
    velocity: float
    scf: float | None  # ScF x |drop from the bore| with the result's ScF (signed, right positive)
    mpm: float | None  # modified point mass, from the bore line (signed); None when not flown
    paper: float | None  # the paper's Eqs 66-69 as written (signed)
    litz: float
    scf_local: float | None  # the MPM's SD/|drop from bore|: the paper's Eq 47 ratio at this range
    yaw_of_repose_mpm: float | None  # rad, the MPM's horizontal yaw of repose (signed)
    yaw_of_repose: float | None  # adjusted classic at this point, rad
    yaw_of_repose_classic: float | None  # paper Eq 55
    yaw_of_repose_mccoy: float | None  # McCoy MEB Eq 10.83 in full
    f2: float | None
    spin: float | None  # rev/s (MPM)

    @property
    def coning(self) -> float | None:
        """The paper's Eqs 66-69 (``paper``), under the method's old name."""
        return self.paper


@dataclass(frozen=True)
class ScfFit:
    """Paper Eq 47 tested on the MPM flight: the least-squares ScF over ``start``-``end`` and the range of the
    ratio SD/|drop from bore| at the sampled ranges (how constant the paper's ScF is for this bullet)."""

    value: float
    start: float
    end: float
    low: float
    high: float
    samples: int

    @property
    def spread(self) -> float:
        """(high - low)/value: the variation of SD/|drop| over the span, as a fraction of the fitted ScF."""
        return (self.high - self.low) / self.value


@dataclass(frozen=True)
class DriftResult:
    firing_point: _drift.FiringPointScF | None
    firing_point_note: str  # why the firing-point ScF is missing, if it is
    coning_note: str  # the paper's integration: how it was done or why it is missing
    transonic: _traj.Row | None
    coefficient_sources: dict[str, str]
    sg: float
    twist_sign: int
    rows: tuple[DriftRow, ...]
    sources: dict[str, str]
    scf: float | None  # the ScF the ``scf`` method multiplies |drop from the bore| by
    scf_source: str  # "mpm", "firing-point" or "given"
    scf_detail: str
    scf_fit: ScfFit | None  # the MPM fit, whatever the source
    zero: DriftRow | None = None  # at the zero range, level and calm (the rifle's zeroing), when asked for
    drag_note: str = ""  # a custom drag table held beyond its ends for this flight

    def value(self, row: DriftRow, method: str) -> float | None:
        return {"scf": row.scf, "mpm": row.mpm, "paper": row.paper, "litz": row.litz}[drift_method_name(method)]


def _equivalent_bc_g7(b, mach: float) -> tuple[float, str]:
    if b.drag_model == "G7":
        return b.bc, "profile G7 BC"
    g7 = _drag.cd_at(*_drag.standard_table("G7"), mach)
    bc = (b.mass / b.diameter**2) / (_aero.drag_cd0(b, mach) / g7)
    return bc, f"G7 BC equivalent to the {b.drag_model} drag at the muzzle Mach"


def _scf_fit_rows(sh: _traj.Shot, elevation: float, fallback: float | None) -> tuple[_traj.Row, ...]:
    """Point-mass rows where the ScF is fitted: every 50 yd from 150 to 1000 yd, the same for every table,
    card and Monte Carlo of a load; as far as the bullet gets if it stops short (``fallback``, the farthest
    range asked for, if it does not reach 150 yd; no rows when it does not and ``fallback`` is None)."""
    grid = [SCF_FIT_START + k * SCF_FIT_STEP for k in range(int((SCF_FIT_END - SCF_FIT_START) / SCF_FIT_STEP) + 1)]
    flat = replace(sh, step=_traj.DEFAULT_STEP)
    try:
        return _traj.solve(flat, grid, elevation, events=False).rows
    except RangeNotReached as exc:
        reached = [x for x in grid if x < exc.stopped_at]
        if not reached and fallback is None:
            return ()
        return _traj.solve(flat, reached or [fallback], elevation, events=False).rows


def _scf_fit_of(sh, calm, mdl, key_sh, key_mdl, elevation, flown, spin, sign, scale, fit_only, load_only=False):
    """(the ScF fitted to the modified point mass's drift, ``ScfFit`` or None; the MPM's rows by range) for
    ``drift``; ``load_only``: None for a bullet that stops before the fit's grid, whose fit depends on the
    ranges asked for (``flown``), not on the load alone."""
    # The fit's grid does not depend on the ranges asked for: one value per load; only a bullet that stops
    # before 150 yd falls back to the farthest range asked for, remembered with it.
    key_fit = f"{key_sh} {elevation!r}"
    fit_rows = _memo.remember("scf-fit-rows", key_fit, lambda: _scf_fit_rows(sh, elevation, None))
    if not fit_rows:
        if load_only:
            return None, {}
        fit_rows = _memo.remember(
            "scf-fit-rows", f"{key_fit} {flown[-1]!r}", lambda: _scf_fit_rows(sh, elevation, flown[-1])
        )
    fit_at = [row.range for row in fit_rows]
    # The ScF alone (the "mpm" method not asked for) needs the fit's ranges only: the same flight for every
    # table of the load, whatever its ranges.
    mpm_ranges = sorted(set(fit_at) if fit_only else set(flown) | set(fit_at))
    flight = _memo.remember(  # the file cache keeps the fit's own flight: one per load
        "mpm-fit" if mpm_ranges == fit_at else "mpm-rows",
        f"{calm!r} {key_mdl} {mpm_ranges!r} {spin!r} {sign!r} {elevation!r} {scale!r}",
        lambda: _fly_mpm(calm, mdl, mpm_ranges, spin, sign, elevation, scale),
    )
    flown_mpm = {row.range: row for row in flight.rows}
    fit_drops = [row.drop_bore for row in fit_rows]
    fit_drifts = [sign * flown_mpm[x].windage for x in fit_at]
    ratios = [sd / abs(d) for sd, d in zip(fit_drifts, fit_drops) if abs(d) > 1e-6]
    if not ratios:
        return None, flown_mpm
    fit = ScfFit(
        value=_drift.fit_scf(fit_drops, fit_drifts),
        start=fit_at[0],
        end=fit_at[-1],
        low=min(ratios),
        high=max(ratios),
        samples=len(ratios),
    )
    return fit, flown_mpm


def scf_source(scf) -> str:
    """The kind of an ScF choice, "mpm", "firing-point" or "given" (a number); InputError otherwise."""
    if isinstance(scf, str):
        if scf not in SCF_SOURCES:
            raise InputError(f"the ScF source must be {' or '.join(SCF_SOURCES)} or a number, got {scf!r}")
        return scf
    if not (isinstance(scf, (int, float)) and math.isfinite(scf) and 0 <= scf < 1):
        raise InputError(f"a given ScF must be a number from 0 to 1 (about 0.01-0.03), got {scf!r}")
    return "given"


def _fly_mpm(calm, mdl, ranges, spin, sign, elevation, scale):
    """The modified point mass's flight (``mpm.solve``), imported here: a jump, a drift without the MPM or one
    whose flight is remembered does not import it."""
    from . import mpm as _mpm

    return _mpm.solve(calm, mdl, ranges, spin0=spin, twist_sign=sign, elevation=elevation, sg_scale=scale)


@takes_case
def drift(
    resolved: Case | Profile,
    ranges,
    *,
    sg: float | None = None,
    stab: _stab.Stability | None = None,
    elevation: float | None = None,
    scf: str | float = "mpm",
    zero_reference: bool = False,
    methods=DRIFT_METHODS,
) -> DriftResult:
    """Spin drift at each range by every method of docs/physics.md §5 (no wind; right for RH twist), from the
    bore line.

    ``scf`` chooses the ScF of the ``scf`` method (paper Eq 47): ``"mpm"`` fits it to the modified point
    mass's drift from 150 to 1000 yd (``ScfFit``, ``_scf_fit_rows``), ``"firing-point"`` is Boatright & Ruiz's
    empirical ScF, a number is a measured ScF. ``zero_reference`` adds the drift at the zero range in the
    rifle's zeroing conditions (level, calm) as ``zero``, what a sight zeroed there has taken out.

    Only what ``methods`` need is flown: the modified point mass for "mpm" (and for "scf" with the fitted
    ScF), the paper's integration for "paper"; a row's values of a method not asked for are None."""
    source = scf_source(scf)
    methods = {drift_method_name(x) for x in methods}
    fly_mpm = "mpm" in methods or ("scf" in methods and source == "mpm")
    integrate = "paper" in methods
    st = stab or resolved.stability(sg)
    b, r = resolved.bullet, resolved.rifle
    m = resolved.muzzle
    mdl = resolved.model
    sign = r.twist_sign
    sh = resolved.calm_stepped(DENSE_STEP)
    # Each flight below is remembered by all its inputs (``memo``): a batch of requests on one load flies it once.
    key_sh = repr(sh)
    if elevation is None:
        elevation = _memo.remember("zero", key_sh, lambda: _traj.zero_elevation(replace(sh, step=_traj.DEFAULT_STEP)))
    stops = sorted({float(x) for x in ranges})
    x0 = r.zero_range
    level = resolved.profile.table.look_angle == 0.0
    flown = sorted(set(stops) | ({x0} if zero_reference and level else set()))
    key_prefix = f"{key_sh} {elevation!r} {integrate} "
    key_flight = f"{key_prefix}{flown!r}"

    def flight():
        if not integrate:  # a remembered flight to farther ranges holds this one (``trajectory.shortened``)
            for longer in _memo.recalled("drift-flight", key_prefix):
                traj = _traj.shortened(longer, flown, sh.step)
                if traj is not None:
                    return traj
        return _traj.solve(sh, flown, elevation, dense=integrate)

    traj = _memo.remember("drift-flight", key_flight, flight)
    drag_note = resolved.drag_coverage(
        min((x.mach for x in traj.rows), default=m.mach), m.mach, "the flight to the last range"
    )
    sources = {
        "sg": st.sg_source,
        "mpm": "modified point mass (MEB ch. 9): the point-mass drag and air, the "
        "aerodynamic model's CLα, CMα, Clp, inertias",
    }

    fp, fp_note = None, ""
    transonic = traj.event("transonic") or _memo.remember(
        "transonic", f"{key_sh} {elevation!r}", lambda: _traj.time_to_mach(sh, _traj.TRANSONIC_MACH, elevation)
    )
    g = b.geometry
    if transonic is None or m.mach <= _traj.TRANSONIC_MACH:
        fp_note = "the bullet starts below Mach 1.2: the firing-point procedure does not apply"
    else:
        if g is not None:
            ratio, cla = _aero.firing_point_estimates(g, b.mass, b.diameter, b.length_cal, m.mach)
            sources["firing_point"] = "geometry Iy/Ix and CLα (the procedure's own estimates)"
        else:
            c0 = st.coefficients
            ratio, cla = c0.iy_over_ix, c0.cl_alpha
            sources["firing_point"] = f"Iy/Ix {c0.sources['iy']}; CLα {c0.sources['cl_alpha']}"
        bc7, bc_src = _equivalent_bc_g7(b, m.mach)
        sources["bc_g7"] = bc_src
        fp = _drift.firing_point_scf(
            v0=m.velocity,
            v_t=transonic.velocity,
            t_ss=transonic.time,
            diameter=b.diameter,
            twist=r.twist,
            iy_over_ix=ratio,
            sg=st.sg,
            rho=m.rho,
            mass=b.mass,
            cl_alpha_muzzle=cla,
            bc_g7=bc7,
        )
        fp_note = ""

    # A given (measured) muzzle Sg rescales the model's Sg along the path; 1 when Sg is the model's own.
    scale = st.sg / _aero.linear_sg(
        st.coefficients.ix, st.coefficients.iy, m.spin, m.rho, b.area, b.diameter, m.velocity, st.coefficients.cm_alpha
    )
    mpm_at, scf_fit = {}, None
    key_mdl = resolved.model_key  # the model's inputs (``Case.model``)
    if fly_mpm:
        fit_only = "mpm" not in methods
        inputs = (sh, resolved.calm, mdl, key_sh, key_mdl, elevation, flown, m.spin, sign, scale, fit_only)
        if fit_only:  # the ScF alone: the fitted value remembered (one small value per load in the file cache)
            key = f"{key_sh} {elevation!r} {resolved.calm!r} {key_mdl} {m.spin!r} {sign!r} {scale!r}"
            scf_fit = _memo.remember("scf-fit", key, lambda: _scf_fit_of(*inputs, load_only=True)[0])
        if scf_fit is None:
            scf_fit, flown_mpm = _scf_fit_of(*inputs)
            mpm_at = {} if fit_only else flown_mpm
    if source == "mpm":
        scf_value = scf_fit.value if scf_fit else None
        scf_detail = (
            "fitted to the modified point mass's drift, paper Eq 47"
            if fly_mpm
            else "not computed (the ScF method was not asked for)"
        )
    elif source == "firing-point":
        scf_value = fp.scf if fp else None
        scf_detail = "Boatright & Ruiz's firing-point ScF" if fp else f"firing-point ScF: {fp_note}"
    else:
        scf_value, scf_detail = float(scf), "given"

    dense = list(traj.dense)
    samples, coning_note = None, "the paper's Eqs 66-69 as written (adjusted-classic yaw of repose)"
    if integrate:

        def integration():
            airs = _traj.airs_along(sh, dense)
            speeds = [row.mach * a for row, (_, a) in zip(dense, airs)]
            return tuple(
                _drift.paper_integration(
                    [row.time for row in dense],
                    speeds,
                    [row.mach for row in dense],
                    [rho for rho, _ in airs],
                    mdl,
                    m.spin,
                    sg_scale=scale,
                )
            )

        try:
            samples = _memo.remember("paper", f"{key_flight} {key_mdl} {m.spin!r} {scale!r}", integration)
        except UnstableError as exc:
            coning_note = f"not available: {exc}"
    else:
        coning_note = "not computed (the paper's method was not asked for)"
    by_range = {row.range: k for k, row in enumerate(dense)}

    def drift_row(row: _traj.Row) -> DriftRow:
        k = by_range.get(row.range)
        s = samples[k] if samples is not None and k is not None else None
        f = mpm_at.get(row.range)
        return DriftRow(
            range=row.range,
            time=row.time,
            drop_bore=row.drop_bore,
            velocity=row.velocity,
            scf=sign * scf_value * abs(row.drop_bore) if scf_value is not None else None,
            mpm=f.windage if f else None,
            paper=sign * s.drift if s else None,
            litz=sign * _drift.litz_drift(st.sg, row.time),
            scf_local=sign * f.windage / abs(row.drop_bore) if f and abs(row.drop_bore) > 1e-6 else None,
            yaw_of_repose_mpm=f.yaw_horizontal if f else None,
            yaw_of_repose=s.yaw_of_repose if s else None,
            yaw_of_repose_classic=s.yaw_of_repose_classic if s else None,
            yaw_of_repose_mccoy=s.yaw_of_repose_mccoy if s else None,
            f2=s.f2 if s else None,
            spin=f.spin if f else None,
        )

    wanted = set(stops)
    out = [drift_row(row) for row in traj.rows if row.range in wanted]
    zero = None
    if zero_reference:
        if level:
            zero = next(drift_row(row) for row in traj.rows if row.range == x0)
        else:
            profile = resolved.profile
            flat = replace(profile, table=replace(profile.table, look_angle=0.0))
            zero = drift(
                resolve(flat),
                [x0],
                stab=st,
                elevation=elevation,
                scf=scf_value if scf_value is not None else scf,
                methods=methods,
            ).rows[0]
    return DriftResult(
        firing_point=fp,
        firing_point_note=fp_note,
        coning_note=coning_note,
        transonic=transonic,
        coefficient_sources=dict(st.sources),
        sg=st.sg,
        twist_sign=sign,
        rows=tuple(out),
        sources=sources,
        scf=scf_value,
        scf_source=source,
        scf_detail=scf_detail,
        scf_fit=scf_fit,
        zero=zero,
        drag_note=drag_note or "",
    )


# --- twist ------------------------------------------------------------------------------------


@dataclass(frozen=True)
class TwistResult:
    e: float
    kx_inv2: float
    kx_source: str
    cs_alpha: float
    hyper_stable_cal: float
    hyper_stable: float  # m/turn
    helix_deg: float
    greenhill: float
    miller: tuple[tuple[float, float], ...]  # (Sg, twist m/turn)
    current: float
    sg_current: float  # at the current twist: given (measured) or computed
    sg_source: str
    muzzle_velocity: float
    max_spin: float | None
    coefficients: _aero.Coefficients
    diameter: float = 0.0  # m, the bullet's (for calibers per turn)

    def spin(self, twist: float) -> float:
        return self.muzzle_velocity / twist

    @property
    def spin_limit(self) -> tuple[float, str]:
        """(rev/s, where it comes from): the bullet's own limit, else coning's default (docs/physics.md §6)."""
        from .twist import DEFAULT_SPIN_LIMIT

        if self.max_spin is not None:
            return self.max_spin, "the bullet's limit (bullet.max_spin)"
        return DEFAULT_SPIN_LIMIT, "coning's default; set bullet.max_spin from the bullet maker"

    def impractical(self, twist: float) -> list[str]:
        """Why a twist (m/turn) cannot be used: faster than any production rifling, or spinning the bullet
        past its spin limit. Empty when it can."""
        from .twist import FASTEST_RIFLING_CAL

        why = []
        cal = twist / self.diameter
        if cal < FASTEST_RIFLING_CAL:
            why.append(
                f"{cal:.1f} calibers per turn is faster than any production rifling "
                f"({FASTEST_RIFLING_CAL:.1f} cal/turn)"
            )
        limit, source = self.spin_limit
        if self.spin(twist) > limit:
            why.append(
                f"it spins the bullet at {self.spin(twist) * 60:,.0f} rpm, above {limit * 60:,.0f} rpm ({source})"
            )
        return why

    @property
    def recommended(self) -> tuple[float, float]:
        """Miller's twists (m/turn) for the target Sg values, slowest and fastest: the recommendation."""
        twists = [t for _, t in self.miller]
        return max(twists), min(twists)

    def warnings(self) -> list[str]:
        """The twists shown that spin the bullet past its own limit (bullet.max_spin)."""
        if self.max_spin is None:
            return []
        out = []
        for name, tw in [
            ("hyper-stable", self.hyper_stable),
            ("Greenhill", self.greenhill),
            ("current", self.current),
        ] + [(f"Miller Sg {s:g}", t) for s, t in self.miller]:
            if self.spin(tw) > self.max_spin:
                out.append(
                    f"{name} twist spins the bullet at {self.spin(tw) * 60:,.0f} rpm, above the "
                    f"bullet's limit of {self.max_spin * 60:,.0f} rpm (bullet.max_spin)"
                )
        return out


@takes_case
def twist(
    resolved: Case | Profile, *, e: float = 0.002567, target_sgs=(1.5, 2.0, 2.5), sg: float | None = None
) -> TwistResult:
    """Paper Eqs 93 and 95 with muzzle-Mach coefficients; Miller's and Greenhill's rules beside them."""
    from . import twist as _tw

    b, r = resolved.bullet, resolved.rifle
    m = resolved.muzzle
    c = resolved.model.at(m.mach)
    if c.cd_alpha2 is None:
        raise _aero.AeroInputError(
            "the yaw-drag coefficient CDα² is unknown: give [bullet.aero] cd_alpha2 or [bullet.geometry]"
        )
    if b.inertia is not None:
        kx_inv2, kx_src = b.mass * b.diameter**2 / c.ix, "from [bullet.inertia] ix"
    else:
        kx_inv2, kx_src = _aero.KX_INV2_DEFAULT, "the typical value, no measured inertia (docs/physics.md §6)"
    cs = _tw.coefficient_of_stability(c.cl_alpha, c.cd0, c.cm_alpha, c.cd_alpha2)
    n = _tw.hyper_stable_twist_cal(cs, kx_inv2, e)
    miller = tuple(
        (sg, _tw.miller_twist(sg, b.mass, b.diameter, b.length, m.velocity, m.temperature, m.pressure))
        for sg in target_sgs
    )
    sg_now, sg_src, _, _ = _stab.choose_sg(
        resolved.model,
        c,
        velocity=m.velocity,
        spin=m.spin,
        rho=m.rho,
        temperature=m.temperature,
        pressure=m.pressure,
        sg_override=sg,
    )
    return TwistResult(
        e=e,
        kx_inv2=kx_inv2,
        kx_source=kx_src,
        cs_alpha=cs,
        hyper_stable_cal=n,
        hyper_stable=n * b.diameter,
        helix_deg=_tw.helix_angle_deg(n),
        greenhill=_tw.greenhill_twist(b.diameter, b.length),
        miller=miller,
        current=r.twist,
        sg_current=sg_now,
        sg_source=sg_src + ("; unstable: Sg <= 1" if sg_now <= 1 else ""),
        muzzle_velocity=m.velocity,
        max_spin=b.max_spin,
        coefficients=c,
        diameter=b.diameter,
    )
