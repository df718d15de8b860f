"""Physics to the last hundredth (issue 25): BC-band edges as exact step ends, inclined holds solved on the
slant line, gravity by latitude, the drag held beyond its table. Each against a reference built here: an
independent integration (scipy's solve_ivp in time, with events at the band edges) or the published formula."""

import dataclasses
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from coning import atmosphere as A
from coning import batch as B
from coning import drag, table
from coning import solution as S
from coning import trajectory as T
from coning.constants import DENSITY_EXPONENT, G0, LAPSE
from coning.units import FOOT, INCH, YARD
from support import load, reference_shot, setter

R1000 = 1000 * YARD

# Sierra-style stepped BCs for the reference bullet (G7 0.223): a BC above each velocity, as form-factor
# multipliers BC_ref/BC_band (drag.modulated); the bullet crosses every edge before 1000 yd (1049 ft/s).
SIERRA = (
    (0.0, 0.223 / 0.205),
    (1400 * FOOT, 0.223 / 0.214),
    (1800 * FOOT, 0.223 / 0.223),
    (2200 * FOOT, 0.223 / 0.231),
)


def independent(shot: T.Shot, elevation: float, x_end: float, *, gravity: float = G0, look: float = 0.0):
    """(drop m at ``x_end`` along the LOS, events) by solve_ivp (DOP853, rtol 1e-12) in time: calm air,
    the ICAO lapse from the firing point, the band factor constant between events where the speed M a0
    crosses an edge (each integration ends exactly there and the next starts with the new factor)."""
    air = shot.air
    rho0, a0, t0 = A.density(air), A.speed_of_sound(air), air.temperature
    cd = drag.interpolator(shot.drag_mach, shot.drag_cd)
    k = shot.area * shot.form_factor * rho0 / (2 * shot.mass)
    sin_l, cos_l = math.sin(look), math.cos(look)
    gx, gy = -gravity * sin_l, -gravity * cos_l
    bands = sorted(shot.bc_bands)

    def factor(speed):
        f = bands[0][1] if bands else 1.0
        for v, g in bands:
            if speed > v:
                f = g
        return f

    def ratio(x, y):
        return 1.0 - LAPSE / t0 * (x * sin_l + y * cos_l)

    def band_speed(s):
        return math.hypot(s[2], s[3]) / math.sqrt(ratio(s[0], s[1]))

    v0 = shot.muzzle_velocity
    s = np.array([0.0, -shot.sight_height, v0 * math.cos(elevation), v0 * math.sin(elevation)])
    f = factor(band_speed(s))
    edges = [v for (v, g), (_, below) in zip(bands[1:], bands) if g != below]
    crossed, t = [], 0.0
    while True:

        def rhs(_t, s, fixed=f):
            r = ratio(s[0], s[1])
            u = math.hypot(s[2], s[3])
            kk = k * fixed * r**DENSITY_EXPONENT * cd(u / (a0 * math.sqrt(r))) * u
            return [s[2], s[3], gx - kk * s[2], gy - kk * s[3]]

        def at_end(_t, s):
            return s[0] - x_end

        at_end.terminal = True
        below = [e for e in edges if e < band_speed(s) - 1e-9]
        events = [at_end]
        if below:
            edge = max(below)

            def at_edge(_t, s, edge=edge):
                return band_speed(s) - edge

            at_edge.terminal = True
            events.append(at_edge)
        sol = solve_ivp(rhs, (t, t + 10.0), s, method="DOP853", rtol=1e-12, atol=1e-12, events=events)
        if sol.t_events[0].size:
            return -sol.y_events[0][0][1], crossed
        t, s = sol.t_events[1][0], sol.y_events[1][0]
        crossed.append((edge, s[0]))
        f = factor(edge - 1e-6)


def banded(**kw) -> T.Shot:
    return reference_shot(wind_speed=0.0, bc_bands=SIERRA, **kw)


def test_independent_integration_is_the_point_mass_without_bands():
    """The reference itself: one BC, it is coning's point mass within 0.01 in at 1000 yd (docs/conditions.md:
    0.007 in at the 50 yd step, the kinks of the G7 table's linear segments inside the steps)."""
    sh = reference_shot(wind_speed=0.0)
    e = T.zero_elevation(sh)
    ref, _ = independent(sh, e, R1000)
    got = T.solve(sh, [R1000], e).rows[0].drop
    assert abs(got - ref) < 0.01 * INCH, f"{(got - ref) / INCH:+.4f} in"


def test_bc_band_edges_are_exact_step_ends():
    """Sierra-style bands: within 0.05 in at 1000 yd of an integration that switches exactly at the edges
    (issue 25: 50 yd RK4 steps over the edges were 0.76 in off)."""
    sh = banded()
    e = T.zero_elevation(sh)
    ref, crossed = independent(sh, e, R1000)
    assert len(crossed) == 3, crossed
    got = T.solve(sh, [R1000], e).rows[0].drop
    assert abs(got - ref) < 0.05 * INCH, f"single shot {(got - ref) / INCH:+.4f} in"
    # The batch path (Monte Carlo, WEZ) crosses the edges the same way.
    rows = B.solve(B.shots(sh, n=2), [R1000], elevation=np.full(2, e))
    drop = float(np.asarray(rows.drop)[0, -1])
    assert abs(drop - ref) < 0.05 * INCH, f"batch {(drop - ref) / INCH:+.4f} in"
    hits = B.impact(B.shots(sh, n=2), np.full(2, R1000), elevation=np.full(2, e))  # the Monte Carlo's path
    assert np.all(np.abs(np.asarray(hits.drop).ravel() - ref) < 0.05 * INCH)
    assert np.allclose(B.zero_elevation(B.shots(sh, n=2)), e, rtol=1e-9, atol=0)


def test_bc_band_edges_with_a_coarse_step():
    """The edges end the steps whatever the step: 100 yd steps agree as well as 50 yd ones."""
    sh = banded(step=2 * T.DEFAULT_STEP)
    e = T.zero_elevation(banded())
    ref, _ = independent(sh, e, R1000)
    got = T.solve(sh, [R1000], e).rows[0].drop
    assert abs(got - ref) < 0.05 * INCH, f"{(got - ref) / INCH:+.4f} in"


def test_bc_band_zero_crosses_an_edge():
    """A zero range beyond an edge: the zero's flight ends its steps at the edge too (the zero puts the
    independent integration on the sight line within 0.01 in)."""
    sh = banded(zero_range=300 * YARD)
    e = T.zero_elevation(sh)
    drop, crossed = independent(sh, e, 300 * YARD)
    assert crossed, "the zero's flight should cross the 2200 ft/s edge"
    assert abs(drop) < 0.01 * INCH, f"{drop / INCH:+.4f} in at the zero"


def test_equal_bands_have_no_edges():
    assert T.band_edges(((0.0, 1.0), (500.0, 1.0)), 340.0) == ()
    assert dataclasses.replace(banded()).bc_bands == SIERRA


# --- inclined fire: the hold solved on the slant line ---------------------------------------------


def sloped_table(angle: float, ranges):
    p = load(setter(table__look_angle=f"{angle} deg", wind__speed="0 mph"))
    return p, table.build(p, ranges=ranges, jump=False, spin_drift=False)


@pytest.mark.parametrize("angle", [30, -30])
def test_solved_hold_lands_on_the_target(angle):
    """±30° look angle: the table's hold, flown by the independent integration at the slant range along the
    sight line, puts the bullet within 0.1 in of the target at 500 and 1000 yd (issue 25: atan(drop/R) was
    0.24 MOA, 2.5 in, off at 1000 yd)."""
    p, t = sloped_table(angle, [500 * YARD, 1000 * YARD])
    sh = S.shot(p)
    for row in t.rows:
        bore = t.elevation + row.elevation * table.sight_scale(p)
        miss, _ = independent(sh, bore, row.range, gravity=sh.gravity, look=sh.look_angle)
        assert abs(miss) < 0.1 * INCH, f"{angle}° {row.range / YARD:.0f} yd: {miss / INCH:+.3f} in"
        # the straight-line hold atan(drop/R) of the rows is measurably off on the slant line
        naive, _ = independent(sh, t.elevation + math.atan2(row.drop, row.range), row.range, look=sh.look_angle)
        if row.range > 900 * YARD:
            assert abs(naive) > 1 * INCH, f"{angle}°: atan(drop/R) misses by only {naive / INCH:+.3f} in"


def test_inclined_rules_are_comparisons():
    """The rifleman's rule and the cosine rule ride beside the solved hold, never instead of it; the
    rifleman's rule holds less than the solved hold at ±30° (by ~10 %), the cosine rule within 5 %, and on
    a level LOS there are no comparisons."""
    for angle in (30, -30):
        _, t = sloped_table(angle, [1000 * YARD])
        slant, by_rule, solved, by_cosine = t.rifleman_rule
        row = t.rows[0]
        assert solved == pytest.approx(row.elevation, abs=1e-12)
        assert row.elevation_rifleman == by_rule and row.elevation_cosine == by_cosine
        assert by_rule < solved and abs(by_cosine / solved - 1) < 0.05
    _, flat = sloped_table(0, [1000 * YARD])
    assert flat.rifleman_rule is None and flat.rows[0].elevation_rifleman is None


# --- gravity by latitude ---------------------------------------------------------------------------


def somigliana_reference(lat_deg: float) -> float:
    """Somigliana's closed form from the WGS-84 defining parameters (NIMA TR8350.2 Eq 4-1, Table 3.4),
    computed here from a and f: e² = f (2 - f), b = a (1 - f), k = b γp/(a γe) - 1."""
    a, f = 6378137.0, 1 / 298.257223563
    ge, gp = 9.7803253359, 9.8321849378
    e2, b = f * (2 - f), a * (1 - f)
    k = b * gp / (a * ge) - 1
    s2 = math.sin(math.radians(lat_deg)) ** 2
    return ge * (1 + k * s2) / math.sqrt(1 - e2 * s2)


@pytest.mark.parametrize("lat, expected", [(0, 9.7803253359), (45, 9.8061978), (90, 9.8321849378)])
def test_somigliana_at_the_equator_45_and_the_pole(lat, expected):
    from coning import gravity as Gr

    got = Gr.somigliana(math.radians(lat))
    assert got == pytest.approx(somigliana_reference(lat), abs=1e-4)
    assert got == pytest.approx(expected, abs=1e-6)


def test_free_air_correction():
    """TR8350.2 Eq 4-3: about -3.086e-6 m/s² per metre at 45° (the free-air gradient)."""
    from coning import gravity as Gr

    lat = math.radians(45)
    per_m = (Gr.normal_gravity(lat, 1000.0) - Gr.normal_gravity(lat, 0.0)) / 1000.0
    assert per_m == pytest.approx(-3.086e-6, rel=2e-3)
    assert Gr.site_gravity(None, 1000.0)[0] == G0 and "standard gravity" in Gr.site_gravity(None)[1]


def test_the_come_up_scales_with_gravity():
    """The 1000 yd come-up changes by the expected amount between the equator, no latitude (standard
    gravity) and the pole. Small angles, a drag that does not depend on g: drop(x) = h + g F(x) - e x with
    the bore angle e = (h + g F(z))/z, so the come-up drop(R)/R = g (F(R)/R - F(z)/z) + h (1/R - 1/z): its
    gravity part scales with g and its sight-height part does not. For the M118LR, ∓0.033 mil (the issue's
    number) of 12.0 mil."""
    p0 = load()
    std = table.build(p0, ranges=[R1000], jump=False, spin_drift=False).rows[0].elevation
    h, z = p0.rifle.sight_height, p0.rifle.zero_range
    sight_part = h * (1 / R1000 - 1 / z)
    for lat, mil in ((0, -0.0332), (90, +0.0321)):
        p = load(setter(site__latitude=lat))
        g = S.shot(p).gravity
        assert g == pytest.approx(somigliana_reference(lat), abs=1e-4)
        got = table.build(p, ranges=[R1000], jump=False, spin_drift=False).rows[0].elevation
        expected = (std - sight_part) * (g / G0 - 1)
        assert (got - std) == pytest.approx(expected, rel=0.01), f"{lat}°: {(got - std) * 1e3:+.4f} mil"
        assert (got - std) * 1e3 == pytest.approx(mil, abs=0.001)
    assert S.shot(p0).gravity == G0


# --- the drag held beyond its table; humidity at altitude -----------------------------------------


def test_drag_held_beyond_mach_5_is_said():
    """G7 is tabulated to Mach 5: a flight faster than that holds CD there, and the table says so (no error);
    within Mach 0 to 5 nothing is said."""
    fast = table.build(load(setter(rifle__muzzle_velocity="6000 ft/s")), ranges=[100 * YARD])
    assert any("tabulated for Mach 0 to 5" in n and "held" in n for n in fast.notes), fast.notes
    plain = table.build(load(), ranges=[100 * YARD])
    assert not any("tabulated for Mach" in n for n in plain.notes)


def test_humidity_is_the_moist_gas_law_at_altitude():
    """ρ = (p/(R T))(1 - 0.378 e/p) with the station pressure (McCoy's 29.92 inHg is sea level's): at
    5000 ft the humidity lowers the density by 0.378 e/p, 17 % more than 0.378 e/29.92 inHg would."""
    from coning.constants import R_AIR

    std = A.icao(5000 * FOOT)
    wet = dataclasses.replace(std, humidity=1.0)
    e = A.saturation_vapour_pressure(std.temperature)
    assert A.density(wet) == pytest.approx(std.pressure / (R_AIR * std.temperature) * (1 - 0.378 * e / std.pressure))
    sea = A.Air(temperature=288.15, pressure=101325.0, humidity=0.5)
    mccoy = 1 - 0.00378 * 50 * A.saturation_vapour_pressure(288.15) / 101325.0
    assert A.density(sea) == pytest.approx(101325.0 / (R_AIR * 288.15) * mccoy, rel=1e-12)


def test_a_band_edge_crossed_back_by_a_wind_change_is_flown_in_its_band():
    """A tail wind that turns into a head wind lifts the airspeed back above an edge it had crossed: the
    single shot flies each stretch in the band of its airspeed, as the batch solver (which reads the band at
    every step) does; the stale band was 4.6 m/s and 1.7 cm off at 700 m."""
    bands = ((0.0, 1.10), (420.0, 1.0), (521.0, 0.92))
    zones = ((0.0, 20.0, math.radians(180), 0.0), (500.0, 20.0, 0.0, 0.0))  # from behind, then from ahead
    sh = reference_shot(wind_speed=0.0, bc_bands=bands, wind_zones=zones)
    e = T.zero_elevation(sh)
    one = T.solve(sh, [700.0], e).rows[0]
    rows = B.solve(B.shots(sh, n=2), [700.0], elevation=np.full(2, e))
    assert abs(one.drop - float(np.asarray(rows.drop)[0, -1])) < 0.05 * INCH
    assert abs(one.velocity - float(np.asarray(rows.velocity)[0, -1])) < 0.01
