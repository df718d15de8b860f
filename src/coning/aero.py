"""The bullet's aerodynamic model: one place every coning calculation asks for coefficients.

Sources, most trusted first:
1. measured data in the profile (``[bullet.inertia]``, ``[bullet.aero]`` vs Mach);
2. the geometry estimates of Boatright & Ruiz (docs/physics.md §3): Iy/Ix, CLα, CDα²;
   CD0 from the drag model and BC (docs/physics.md §2);
3. CMα backed out from Miller's Sg (docs/physics.md §3) when nothing better exists.

Every value carries the name of its source. Pure functions of SI inputs.
"""

from __future__ import annotations

import math
import weakref
from bisect import bisect_right
from dataclasses import field
from functools import cache
from typing import NamedTuple

from . import drag as _drag
from .errors import AeroInputError  # noqa: F401 (re-exported)
from .model import AeroTable, Bullet, Geometry
from .records import dataclass
from .units import FOOT, GRAIN, INCH, INHG

KX_INV2_DEFAULT = 9.00  # kx^-2 = m d^2 / Ix for a typical bullet (docs/physics.md §6)

SRC_MEASURED = "measured ([bullet.aero])"
SRC_INERTIA = "measured ([bullet.inertia])"
SRC_GEOMETRY = "geometry estimate (docs/physics.md §3)"
SRC_DRAG = "drag model x form factor"
SRC_MILLER = "backed out from Miller's Sg at the muzzle; Mach dependence of McCoy's .308 168 gr table"
SRC_KX_DEFAULT = "kx^-2 = 9.00 (docs/physics.md §6)"
SRC_TYPICAL_CLP = "estimate: Clp(M) of McCoy's .308 168 gr table, typical of jacketed rifle bullets"

# Spin damping is similar across jacketed rifle bullets; when a profile has no Clp the spin
# decay uses McCoy's measured curve for the paper's bullet (MEB Table 9.2) rather than a guess.
TYPICAL_CLP = (
    (0.0, 0.5, 0.8, 0.85, 0.9, 0.95, 1.0, 1.05, 1.1, 1.2, 1.4, 1.6, 1.8, 2.0, 2.2, 2.5),
    (
        -0.0150,
        -0.0125,
        -0.0108,
        -0.0107,
        -0.0105,
        -0.0103,
        -0.0100,
        -0.0099,
        -0.0098,
        -0.0095,
        -0.0088,
        -0.0083,
        -0.0080,
        -0.0075,
        -0.0073,
        -0.0068,
    ),
)
# Likewise the shape of CMα(M) when CMα is only known at the muzzle (from Miller's Sg).
TYPICAL_CM_ALPHA = (
    (0.0, 0.5, 0.8, 0.85, 0.9, 0.95, 1.0, 1.05, 1.1, 1.2, 1.4, 1.6, 1.8, 2.0, 2.2, 2.5),
    (3.05, 3.26, 3.38, 3.40, 3.43, 3.45, 3.24, 3.17, 3.15, 3.12, 3.06, 2.98, 2.88, 2.79, 2.69, 2.56),
)

# And the shape of CLα(M) below Mach 1.2, where the geometry estimate (a supersonic fit) stops.
TYPICAL_CL_ALPHA = (
    (0.0, 0.5, 0.8, 0.85, 0.9, 0.95, 1.0, 1.05, 1.1, 1.2, 1.4, 1.6, 1.8, 2.0, 2.2, 2.5),
    (1.75, 1.63, 1.45, 1.40, 1.35, 1.30, 1.35, 1.55, 1.70, 1.90, 2.15, 2.32, 2.45, 2.58, 2.68, 2.85),
)
# McCoy's measured pitch-damping sum CMq + CMα̇ and Magnus moment CMpα of the same bullet (MEB Table 9.2, in the
# project's sign convention: a negative CMpα is destabilising in ``stability.dynamic_stability``), the curves an
# estimated bullet's moments are scaled from (``damping_estimate``; docs/estimation.md).
TYPICAL_CMQ_CMAD = (
    (0.0, 0.5, 0.8, 0.85, 0.9, 0.95, 1.0, 1.05, 1.1, 1.2, 1.4, 1.6, 1.8, 2.0, 2.2, 2.5),
    (1.2, 1.2, 1.2, 1.2, 1.2, 1.2, 1.2, 1.2, 0.5, -3.6, -7.3, -8.2, -8.2, -8.2, -8.2, -8.2),
)
TYPICAL_CMPA = (
    (0.0, 0.5, 0.8, 0.85, 0.9, 1.1, 1.4, 1.7, 1.8, 2.0, 2.2, 2.5),
    (-2.6, -2.6, -2.6, -2.6, -2.6, -1.35, -0.51, -0.33, -0.33, -0.33, -0.33, -0.33),
)
LIFT_ESTIMATE_FLOOR = 1.2  # Mach: the geometry CLα is Boatright & Ruiz's supersonic fit down to here


def _typical_cm_alpha_shape(mach: float, muzzle_mach: float) -> float:
    return _cm_alpha_shape_line(muzzle_mach)(mach)


def _cm_alpha_shape_line(muzzle_mach: float):
    """``mach -> _typical_cm_alpha_shape(mach, muzzle_mach)``, the value at the muzzle found once."""
    at_muzzle = _column_at(*TYPICAL_CM_ALPHA, muzzle_mach)
    return lambda mach: _column_at(*TYPICAL_CM_ALPHA, mach) / at_muzzle


@dataclass(frozen=True)
class Coefficients:
    mach: float
    cd0: float
    cl_alpha: float
    cm_alpha: float
    cd_alpha2: float | None
    cmq_cmad: float | None
    clp: float | None
    cmpa: float | None
    cnpa: float
    ix: float
    iy: float
    sources: dict[str, str] = field(default_factory=dict)

    @property
    def iy_over_ix(self) -> float:
        return self.iy / self.ix


# --- geometry estimates (Boatright & Ruiz; docs/physics.md §3) -----------------------------------


def full_nose_length(g: Geometry) -> float:
    """``L_FN = RTR sqrt(R_T - 1/4) + (1 - RTR) L_N/(1 - D_M)``, ``R_T = (L_N^2 + ((1-D_M)/2)^2)/(1-D_M)``
    (calibers)."""
    one_m = 1.0 - g.meplat_diameter
    r_t = (g.ogive_length**2 + (one_m / 2.0) ** 2) / one_m
    if not r_t >= 0.25:
        raise AeroInputError(
            "the ogive is too short for its meplat: check bullet.geometry.ogive_length and "
            "bullet.geometry.meplat_diameter (calibers)"
        )
    return g.rtr * math.sqrt(r_t - 0.25) + (1.0 - g.rtr) * g.ogive_length / one_m


def inertia_ratio_estimate(g: Geometry, mass: float, diameter: float, length_cal: float) -> float:
    """Iy/Ix from ogive/boat-tail geometry and average density (docs/physics.md §3):
    ``LL = L - L_N + L_FN``, ``h = L_FN/LL``, ``W_calc = (pi/4) rho_avg d^3 LL (1 - 2h/3)``,
    ``F1 = 15 - 12h + LL^2 (60 - 160h + 180h^2 - 96h^3 + 19h^4)/(3 - 2h)``,
    ``Iy/Ix = (W/W_calc)^0.894 F1 / (30 (1 - 4h/5))``."""
    lfn = full_nose_length(g)
    ll = length_cal - g.ogive_length + lfn
    h = lfn / ll if ll > 0 else math.inf
    if not (h < 1.25 and ll > 0):  # beyond this the estimate's volume and F1 lose their meaning
        raise AeroInputError(
            f"the geometry does not fit the bullet: its nose ({lfn:.2f} cal) is too long for "
            f"bullet.length ({length_cal:.2f} cal); check bullet.length and "
            "bullet.geometry.ogive_length"
        )
    w_calc = math.pi / 4.0 * g.average_density * diameter**3 * ll * (1.0 - 2.0 * h / 3.0)
    f1 = 15.0 - 12.0 * h + ll**2 * (60.0 - 160.0 * h + 180.0 * h**2 - 96.0 * h**3 + 19.0 * h**4) / (3.0 - 2.0 * h)
    return (mass / w_calc) ** 0.894 * f1 / (30.0 * (1.0 - 4.0 * h / 5.0))


def firing_point_estimates(
    g: Geometry, mass: float, diameter: float, length_cal: float, mach: float
) -> tuple[float, float]:
    """(Iy/Ix, CLα) from the geometry alone: the two estimates Boatright & Ruiz's firing-point procedures
    (jump and ScF) use, docs/physics.md §3."""
    return inertia_ratio_estimate(g, mass, diameter, length_cal), lift_slope_estimate(g, mach)


def lift_slope_estimate(g: Geometry, mach: float) -> float:
    """Boatright & Ruiz's ``CLα = 1.974 + 0.921 sqrt(M^2 - 1)/L_FN`` (docs/physics.md §3), a fit for supersonic
    flight: their firing-point procedures stop at Mach 1.2 (V_T). Below Mach 1.2 the estimate follows the Mach
    dependence of McCoy's measured CLα for the .308 168 gr SMK (MEB Table 9.2, ``TYPICAL_CL_ALPHA``: the
    transonic dip to 1.30 at Mach 0.95, 1.75 at Mach 0), scaled to the estimate at Mach 1.2, as CMα and Clp
    borrow that bullet's curves when nothing is measured."""
    return lift_slope_line(g)(mach)


def lift_slope_line(g: Geometry):
    """``mach -> lift_slope_estimate(g, mach)``, the shape's constants (L_FN, the value at Mach 1.2) found once."""
    lfn = full_nose_length(g)
    floor_value = 1.974 + 0.921 * math.sqrt(LIFT_ESTIMATE_FLOOR * LIFT_ESTIMATE_FLOOR - 1.0) / lfn
    floor_shape = _column_at(*TYPICAL_CL_ALPHA, LIFT_ESTIMATE_FLOOR)

    def cl_alpha(mach: float) -> float:
        if mach >= LIFT_ESTIMATE_FLOOR:
            return 1.974 + 0.921 * math.sqrt(mach * mach - 1.0) / lfn
        return floor_value * (_column_at(*TYPICAL_CL_ALPHA, mach) / floor_shape)

    return cl_alpha


def aspect_ratio(g: Geometry, length_cal: float) -> float:
    """``AR = L - (2/3)(L_FN + L_BT (1 - D_B))`` (calibers)."""
    return length_cal - 2.0 / 3.0 * (full_nose_length(g) + g.boattail_length * (1.0 - g.base_diameter))


def yaw_drag_estimate(g: Geometry, length_cal: float, mach: float, cl_alpha: float) -> float:
    """``CDα² = 1.33 (1.41 - 0.18M)(9.825 - 3.95M + (0.1458M - 0.1594) CLα^2 AR)``."""
    return yaw_drag_line(g, length_cal)(mach, cl_alpha)


def yaw_drag_line(g: Geometry, length_cal: float):
    """``(mach, CLα) -> yaw_drag_estimate(g, length_cal, mach, CLα)``, the aspect ratio found once."""
    ar = aspect_ratio(g, length_cal)

    def cd_alpha2(mach: float, cl_alpha: float) -> float:
        return 1.33 * (1.41 - 0.18 * mach) * (9.825 - 3.95 * mach + (0.1458 * mach - 0.1594) * cl_alpha**2 * ar)

    return cd_alpha2


def damping_estimate(bullet: Bullet) -> tuple[float, float] | None:
    """(scale of CMq + CMα̇, scale of CMpα) for a bullet whose shape is estimated from its construction, or
    None: McCoy's measured curves of the 168 gr SMK (``TYPICAL_CMQ_CMAD``, ``TYPICAL_CMPA``) times the ratio of
    the two shapes' ``construction.damping_factors`` (slender-body pitch damping, Martin's boundary-layer Magnus
    moment; the Magnus ratio times ``(d/d_ref)^-0.2``, the displacement thickness's Reynolds number), so that
    the SMK's own shape gives McCoy's curves (docs/estimation.md). Their relative SDs: ``AeroModel.damping_rsd``."""
    from . import construction as C
    from .constants import DAMPING_REFERENCE_DIAMETER, DAMPING_REFERENCE_LENGTH_CAL, DAMPING_REFERENCE_SHAPE

    if not bullet.estimated("geometry") or bullet.geometry is None:
        return None
    t = C.CONSTRUCTIONS[bullet.construction]
    smk_tip = C.tip_of(C.CONSTRUCTIONS["match-boattail"])
    ref = _reference_damping(DAMPING_REFERENCE_SHAPE, DAMPING_REFERENCE_LENGTH_CAL, smk_tip)
    f_q, f_p = C.damping_factors(bullet.geometry, bullet.length_cal, C.tip_of(t))
    return f_q / ref[0], f_p / ref[1] * (bullet.diameter / DAMPING_REFERENCE_DIAMETER) ** -0.2


@cache
def _reference_damping(shape: tuple, length_cal: float, tip: tuple[float, float]) -> tuple[float, float]:
    from . import construction as C

    ln, dm, db, lbt, rtr = shape
    return C.damping_factors(Geometry(ln, dm, db, lbt, rtr, 0.0), length_cal, tip)


SRC_DAMPING_ESTIMATE = (
    "estimated from construction ({construction}): McCoy's .308 168 gr SMK curve scaled to the shape (slender-body pitch "
    "damping, Martin's Magnus moment), ± {rsd:.0f} % (1 SD; one measured bullet, docs/estimation.md)"
)


# --- Miller's rule and linear theory (docs/physics.md §3) ----------------------------------------


def miller_sg(
    mass: float, diameter: float, length: float, twist: float, velocity: float, temperature: float, pressure: float
) -> float:
    """Miller's rule (Precision Shooting, March 2005), SI in:
    ``Sg = 30 m / (t^2 d^3 l (1 + l^2))`` (m gr, d in, t and l in calibers)
    ``x (V/2800)^(1/3) x ((T_F + 460)/519) (29.92/P_inHg)``."""
    m_gr = mass / GRAIN
    d_in = diameter / INCH
    t_cal = twist / diameter
    l_cal = length / diameter
    sg = 30.0 * m_gr / (t_cal**2 * d_in**3 * l_cal * (1.0 + l_cal**2))
    v_fps = velocity / FOOT
    t_f = (temperature - 273.15) * 9.0 / 5.0 + 32.0
    p_inhg = pressure / INHG
    return sg * (v_fps / 2800.0) ** (1.0 / 3.0) * ((t_f + 460.0) / 519.0) * (29.92 / p_inhg)


def linear_sg(
    ix: float, iy: float, spin: float, rho: float, area: float, diameter: float, velocity: float, cm_alpha: float
) -> float:
    """McCoy MEB ch. 10: ``Sg = Ix^2 p^2 / (2 rho S d Iy V^2 CMα)``, p in rad/s (spin in rev/s here)."""
    p = 2.0 * math.pi * spin
    return ix**2 * p**2 / (2.0 * rho * area * diameter * iy * velocity**2 * cm_alpha)


def cm_alpha_from_sg(
    sg: float, ix: float, iy: float, spin: float, rho: float, area: float, diameter: float, velocity: float
) -> float:
    """The linear-theory Sg solved for CMα (source 3 of the model)."""
    p = 2.0 * math.pi * spin
    return ix**2 * p**2 / (2.0 * rho * area * diameter * iy * velocity**2 * sg)


# --- interpolation of measured tables -------------------------------------------------------


@cache
def _tabulated(machs: tuple[float, ...], values: tuple[float, ...]):
    """The drag tables' broken line (``drag._segments``) through the tabulated, non-NaN points; None if none."""
    pts = [(m, v) for m, v in zip(machs, values) if not math.isnan(v)]
    return _drag._segments([p[0] for p in pts], [p[1] for p in pts]) if pts else None


def _column_at(machs: tuple[float, ...], values: tuple[float, ...], mach: float) -> float | None:
    """Linear in Mach over the tabulated (non-NaN) points, held at the ends."""
    line = _tabulated(machs, values)
    return line(mach) if line is not None else None


_LINES: dict[int, dict] = {}  # id(table) -> its columns' broken lines, while the table lives


def _table_lines(table: AeroTable) -> dict:
    """Each column's broken line, made once per table: ``AeroModel.at`` asks for eight columns at every
    step of a flight, and finding a line by the table's contents would hash them each time."""
    lines = _LINES.get(id(table))
    if lines is None:
        lines = {name: _tabulated(table.mach, values) for name, values in table.columns.items()}
        _LINES[id(table)] = lines
        weakref.finalize(table, _LINES.pop, id(table), None)
    return lines


def drag_cd0(bullet: Bullet, mach: float) -> float:
    """Zero-yaw drag from the drag model: ``i CD_G(M)`` or the custom table (docs/physics.md §2)."""
    return drag_cd0_line(bullet)(mach)


def drag_cd0_line(bullet: Bullet):
    """``mach -> drag_cd0(bullet, mach)``, the drag table's interpolator found once."""
    if bullet.drag_table is not None and bullet.drag_model == "CUSTOM":
        return _drag.interpolator(*bullet.drag_table)
    machs, cds = _drag.standard_table(bullet.drag_model)
    return _drag.interpolator(machs, cds, _drag.form_factor(bullet.mass, bullet.diameter, bullet.bc))


def inertias(bullet: Bullet) -> tuple[float, float, dict[str, str]]:
    """(Ix, Iy, sources): measured, else Ix from kx^-2 = 9.00 and Iy from the geometry Iy/Ix."""
    if bullet.inertia is not None:
        why = bullet.estimated("inertia")
        src = f"{why} (docs/estimation.md)" if why else SRC_INERTIA
        return bullet.inertia.ix, bullet.inertia.iy, {"ix": src, "iy": src}
    if bullet.geometry is None:
        raise AeroInputError(
            "the moments of inertia are unknown: give [bullet.inertia] ix and iy, or [bullet.geometry] "
            "(ogive_length, meplat_diameter, base_diameter, boattail_length, rtr) to estimate them"
        )
    ix = bullet.mass * bullet.diameter**2 / KX_INV2_DEFAULT
    ratio = inertia_ratio_estimate(bullet.geometry, bullet.mass, bullet.diameter, bullet.length_cal)
    return (
        ix,
        ix * ratio,
        {"ix": SRC_KX_DEFAULT, "iy": "from Ix and the geometry estimate of Iy/Ix (docs/physics.md §3)"},
    )


@dataclass(frozen=True)
class AeroModel:
    """A bullet's aerodynamics, ready to be asked ``at(mach)``.

    Built once per shot: the inertias are fixed, and a CMα backed out of Miller's
    Sg is computed at the muzzle (Miller's rule is a muzzle rule) and carried to other Mach
    numbers with the shape of McCoy's measured curve; the sources say so.
    """

    bullet: Bullet
    ix: float
    iy: float
    inertia_sources: dict[str, str]
    cm_alpha_miller: float | None  # at the muzzle Mach
    muzzle_mach: float = 0.0

    def at(self, mach: float) -> Coefficients:
        values = _values_fn(self)(mach)
        return Coefficients(mach=mach, **values._asdict(), sources=_sources(self)[1])

    def damping_rsd(self) -> tuple[float, float] | None:
        """(relative SD of CMq + CMα̇, of CMpα) when the model estimates them (``damping_estimate``), else None:
        ``DAMPING_ESTIMATE_RSD`` (one measured bullet) and the scaling's own change of the SMK's value, taken
        as an unvalidated correction whose uncertainty is its size, in quadrature (docs/estimation.md)."""
        scale = damping_estimate(self.bullet)
        if scale is None:
            return None
        from .constants import DAMPING_ESTIMATE_RSD

        lines, _ = _sources(self)
        return tuple(
            None if col in lines else math.hypot(DAMPING_ESTIMATE_RSD, k - 1.0)
            for col, k in zip(("cmq_cmad", "cmpa"), scale)
        )

    def values(self):
        """``mach -> AeroValues``: the coefficients of ``at`` without their sources, made once per model
        (the 6-DoF and the modified point mass ask for them at every integration stage)."""
        return _values_fn(self)


class AeroValues(NamedTuple):
    """The numbers of ``Coefficients`` at one Mach (``AeroModel.values``): a tuple, cheap to make."""

    cd0: float
    cl_alpha: float
    cm_alpha: float
    cd_alpha2: float | None
    cmq_cmad: float | None
    clp: float | None
    cmpa: float | None
    cnpa: float
    ix: float
    iy: float


_VALUES: dict[int, object] = {}  # id(model) -> its values function, while the model lives


def merged_lines(lines: list):
    """``mach -> [line(mach) for line in lines]`` for broken lines of ``drag._segments`` (``.knots``), with one
    search for all: the union of their Mach points cuts the axis into intervals on each of which every line is
    one of its own segments (or held at an end value), found once here. Each value is the line's own
    ``c[k] + slope[k] (M - m[k])`` (or end value), so the same number to the last bit. None if a line has no
    knots."""
    if not lines or any(getattr(line, "knots", None) is None for line in lines):
        return None
    cuts = sorted({x for line in lines for x in line.knots[0]})
    table = []
    for j in range(-1, len(cuts)):
        left = cuts[j] if j >= 0 else -math.inf
        right = cuts[j + 1] if j + 1 < len(cuts) else math.inf
        specs = []
        for line in lines:
            m, c, slope = line.knots
            if right <= m[0]:  # below the line's first point: held (``mach <= lo``)
                specs.append((c[0], None, 0.0))
            elif left >= m[-1]:  # at or beyond its last: held
                specs.append((c[-1], None, 0.0))
            else:  # m[0] <= left < right <= m[-1]: one segment
                k = min(bisect_right(m, left) - 1, len(m) - 2)
                specs.append((c[k], slope[k], m[k]))
        table.append(tuple(specs))

    def at(mach: float) -> list[float]:
        out = []
        for c, s, m0 in table[bisect_right(cuts, mach)]:
            out.append(c if s is None else c + s * (mach - m0))
        return out

    return at


def measured_columns(model: AeroModel, names: tuple[str, ...]):
    """``mach -> [each of names' value]`` when every one of ``names`` is a measured column of the model's table
    (``merged_lines``: each value its own column's, to the bit, as ``AeroModel.values`` gives it), else None
    (an integrator that asks at every stage takes only what it needs, in one search)."""
    lines, _ = _sources(model)
    if not all(lines.get(n) is not None for n in names):
        return None
    return merged_lines([lines[n] for n in names])


def _values_fn(model: AeroModel):
    """The function behind ``AeroModel.at`` and ``AeroModel.values``: each coefficient from its one source
    (a measured column's broken line, else the estimate), the lookups done once."""
    known = _VALUES.get(id(model))
    if known is not None:
        return known
    bullet, g = model.bullet, model.bullet.geometry
    lines, _ = _sources(model)
    ix, iy = model.ix, model.iy
    line_cd0, line_cla, line_cma = lines.get("cd0"), lines.get("cl_alpha"), lines.get("cm_alpha")
    line_cda2, line_cmq, line_clp = lines.get("cd_alpha2"), lines.get("cmq_cmad"), lines.get("clp")
    line_cmpa, line_cnpa = lines.get("cmpa"), lines.get("cnpa")
    measured = [c for c in _COLUMNS if lines.get(c) is not None]
    merged = merged_lines([lines[c] for c in measured])
    if merged is not None:  # the measured columns in one search (``merged_lines``); the same numbers
        fast = _merged_values(merged, measured, model, bullet)
        if fast is not None:
            _VALUES[id(model)] = fast
            weakref.finalize(model, _VALUES.pop, id(model), None)
            return fast
    scale = damping_estimate(bullet)
    if scale is not None:  # an estimated shape: the SMK's measured damping moments scaled to it
        typical_cmq, typical_cmpa = _tabulated(*TYPICAL_CMQ_CMAD), _tabulated(*TYPICAL_CMPA)
        if line_cmq is None:
            line_cmq = lambda m: scale[0] * typical_cmq(m)  # noqa: E731
        if line_cmpa is None:
            line_cmpa = lambda m: scale[1] * typical_cmpa(m)  # noqa: E731
    cd0_line = line_cd0 if line_cd0 is not None else drag_cd0_line(bullet)
    cm_miller = model.cm_alpha_miller
    typical_clp = _tabulated(*TYPICAL_CLP)
    # the estimates' constants of the shape found once (each estimate is still its own function, above)
    cla_estimate = lift_slope_line(g) if line_cla is None and g is not None else None
    cda2_estimate = yaw_drag_line(g, bullet.length_cal) if line_cda2 is None and g is not None else None
    cma_shape = _cm_alpha_shape_line(model.muzzle_mach) if line_cma is None else None
    make = tuple.__new__  # as the named tuple's own __new__ makes it, without its call (once a stage)

    def values(mach: float) -> AeroValues:
        if line_cla is not None:
            cla = line_cla(mach)
        elif cla_estimate is not None:
            cla = cla_estimate(mach)
        else:
            raise AeroInputError(
                "the lift slope CLα is unknown: give [bullet.aero] mach and cl_alpha, or [bullet.geometry] "
                "(ogive_length, meplat_diameter, base_diameter, boattail_length, rtr)"
            )
        cma = line_cma(mach) if line_cma is not None else cm_miller * cma_shape(mach)
        cda2 = (
            line_cda2(mach)
            if line_cda2 is not None
            else cda2_estimate(mach, cla)
            if cda2_estimate is not None
            else None
        )
        return make(
            AeroValues,
            (
                cd0_line(mach),
                cla,
                cma,
                cda2,
                line_cmq(mach) if line_cmq is not None else None,
                line_clp(mach) if line_clp is not None else typical_clp(mach),
                line_cmpa(mach) if line_cmpa is not None else None,
                line_cnpa(mach) if line_cnpa is not None else 0.0,
                ix,
                iy,
            ),
        )

    _VALUES[id(model)] = values
    weakref.finalize(model, _VALUES.pop, id(model), None)
    return values


_COLUMNS = ("cd0", "cl_alpha", "cm_alpha", "cd_alpha2", "cmq_cmad", "clp", "cmpa", "cnpa")


def _merged_values(merged, measured: list[str], model: AeroModel, bullet: Bullet):
    """``_values_fn``'s function when every coefficient it needs comes from a measured column or needs no
    Mach lookup of its own: the measured ones in one search. None (the general function) when CLα, CMα or
    CDα² would be estimated."""
    if not {"cl_alpha", "cm_alpha", "cd_alpha2"} <= set(measured) or damping_estimate(bullet) is not None:
        return None
    at = {c: k for k, c in enumerate(measured)}
    i_cla, i_cma, i_cda2 = at["cl_alpha"], at["cm_alpha"], at["cd_alpha2"]
    i_cd0, i_cmq, i_clp = at.get("cd0", -1), at.get("cmq_cmad", -1), at.get("clp", -1)
    i_cmpa, i_cnpa = at.get("cmpa", -1), at.get("cnpa", -1)
    cd0_line = drag_cd0_line(bullet) if i_cd0 < 0 else None
    typical_clp = _tabulated(*TYPICAL_CLP)
    ix, iy = model.ix, model.iy

    make = tuple.__new__  # as the named tuple's own __new__ makes it, without its call (the 6-DoF: once a stage)

    def values(mach: float) -> AeroValues:
        v = merged(mach)
        return make(
            AeroValues,
            (
                v[i_cd0] if i_cd0 >= 0 else cd0_line(mach),
                v[i_cla],
                v[i_cma],
                v[i_cda2],
                v[i_cmq] if i_cmq >= 0 else None,
                v[i_clp] if i_clp >= 0 else typical_clp(mach),
                v[i_cmpa] if i_cmpa >= 0 else None,
                v[i_cnpa] if i_cnpa >= 0 else 0.0,
                ix,
                iy,
            ),
        )

    return values


_SOURCES: dict[int, tuple[dict, dict]] = {}  # id(model) -> (measured lines, sources), while the model lives


def _sources(model: AeroModel) -> tuple[dict, dict]:
    """The measured columns' broken lines and the source of every coefficient, made once per model."""
    known = _SOURCES.get(id(model))
    if known is not None:
        return known
    bullet, g = model.bullet, model.bullet.geometry
    lines = {k: v for k, v in _table_lines(bullet.aero).items() if v is not None} if bullet.aero is not None else {}
    src = dict(model.inertia_sources)
    shape = bullet.estimated("geometry")
    geometry_src = f"{SRC_GEOMETRY} on the shape {shape}" if shape else SRC_GEOMETRY
    src["cd0"] = (
        SRC_MEASURED
        if "cd0" in lines
        else SRC_DRAG + (f" ({bullet.drag_model})" if bullet.drag_model != "CUSTOM" else " (custom table)")
    )
    if "cl_alpha" in lines:
        src["cl_alpha"] = SRC_MEASURED
    elif g is not None:
        src["cl_alpha"] = geometry_src
    src["cm_alpha"] = SRC_MEASURED if "cm_alpha" in lines else SRC_MILLER
    src["cd_alpha2"] = (
        SRC_MEASURED
        if "cd_alpha2" in lines
        else geometry_src
        if g is not None
        else "unknown (needs [bullet.aero] cd_alpha2 or [bullet.geometry])"
    )
    for col in ("cmq_cmad", "clp", "cmpa"):
        src[col] = SRC_MEASURED if col in lines else f"not given (needs [bullet.aero] {col})"
    if "clp" not in lines:
        src["clp"] = SRC_TYPICAL_CLP
    scale = damping_estimate(bullet)
    if scale is not None:
        from .constants import DAMPING_ESTIMATE_RSD

        for col, k in zip(("cmq_cmad", "cmpa"), scale):
            if col not in lines:
                src[col] = SRC_DAMPING_ESTIMATE.format(
                    construction=bullet.construction, rsd=100 * math.hypot(DAMPING_ESTIMATE_RSD, k - 1.0)
                )
    src["cnpa"] = SRC_MEASURED if "cnpa" in lines else "not given: taken as 0"
    known = _SOURCES[id(model)] = (lines, src)
    weakref.finalize(model, _SOURCES.pop, id(model), None)
    return known


def build(
    bullet: Bullet,
    twist: float,
    muzzle_velocity: float,
    rho: float,
    temperature: float,
    pressure: float,
    speed_of_sound: float,
) -> AeroModel:
    """The aerodynamic model of a bullet fired at ``muzzle_velocity`` from ``twist`` (m/turn)."""
    ix, iy, src = inertias(bullet)
    cma = None
    if bullet.aero is None or "cm_alpha" not in bullet.aero.columns:
        area = bullet.area
        sg_m = miller_sg(bullet.mass, bullet.diameter, bullet.length, twist, muzzle_velocity, temperature, pressure)
        cma = cm_alpha_from_sg(sg_m, ix, iy, muzzle_velocity / twist, rho, area, bullet.diameter, muzzle_velocity)
    return AeroModel(bullet, ix, iy, src, cma, muzzle_velocity / speed_of_sound)
