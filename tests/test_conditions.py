"""Shooting conditions in the solver (issue 13): the Earth's rotation, wind zones, zero conditions, cant,
BC bands, the drag scale; single shot and batch."""

import dataclasses
import math

import numpy as np
import pytest

from coning import atmosphere as A
from coning import batch as B
from coning import drag, powder, profile, table
from coning import solution as S
from coning import trajectory as T
from coning import units as U
from coning.constants import EARTH_ROTATION
from coning.output.notes import texts as note_texts
from coning.units import FOOT, INCH, MOA, YARD, parse, parse_wind_zone
from support import BASE, compare, load, reference_shot, setter

R1000 = [1000 * YARD]
RANGES = [r * YARD for r in (100, 300, 500, 700, 1000)]
LAT = math.radians(45)


def calm(**kw) -> T.Shot:
    return reference_shot(**{"wind_speed": 0.0, **kw})


def at_1000(shot: T.Shot) -> T.Row:
    return T.solve(shot, R1000).rows[0]


# --- Coriolis and Eötvös ------------------------------------------------------------------------


def test_closed_form_is_not_the_textbook_shortcut():
    """Z = 2 Ω sin λ (X T - ∫x dt) at 1000 yd; the shortcut Ω X T sin λ is the issue's 18 % high."""
    row = at_1000(calm(latitude=LAT))
    shortcut = EARTH_ROTATION * row.range * row.time * math.sin(LAT)
    assert row.coriolis_horizontal > 0  # northern hemisphere: to the right
    excess = shortcut / row.coriolis_horizontal - 1
    assert 0.15 < excess < 0.21, f"the shortcut is {excess:.1%} above the closed form, the issue says 18 %"
    assert row.coriolis_vertical == 0.0  # needs the azimuth


def test_closed_form_quadrature_is_converged():
    coarse = at_1000(calm(latitude=LAT)).coriolis_horizontal
    fine = at_1000(calm(latitude=LAT, step=T.DEFAULT_STEP / 16)).coriolis_horizontal
    assert abs(coarse - fine) < 1e-4 * INCH, f"{(coarse - fine) / INCH:+.2e} in"


@pytest.mark.parametrize("azimuth", [0, 45, 90, 180, 270, 315])
def test_3d_integration_matches_the_closed_form(azimuth):
    """Flat shot: the 3-D -2 Ω × v against the closed form within 0.05 in at 1000 yd (the difference is
    the Ω_x v_y term the closed form leaves out: ±0.023 in firing north or south at 45°)."""
    closed = at_1000(calm(latitude=LAT)).coriolis_horizontal
    row = at_1000(calm(latitude=LAT, azimuth=math.radians(azimuth)))
    assert abs(row.coriolis_horizontal - closed) < 0.05 * INCH, (
        f"azimuth {azimuth}: 3-D {row.coriolis_horizontal / INCH:.4f} in vs closed form {closed / INCH:.4f} in"
    )


def test_coriolis_is_part_of_drop_and_windage():
    still = at_1000(calm())
    row = at_1000(calm(latitude=LAT, azimuth=math.radians(60)))
    assert row.windage - still.windage == pytest.approx(row.coriolis_horizontal, abs=1e-12)
    assert still.drop - row.drop == pytest.approx(row.coriolis_vertical, abs=1e-12)
    closed = at_1000(calm(latitude=LAT))
    assert closed.windage - still.windage == pytest.approx(closed.coriolis_horizontal, abs=1e-12)


def test_eotvos_east_west_symmetry():
    east = at_1000(calm(latitude=LAT, azimuth=math.radians(90)))
    west = at_1000(calm(latitude=LAT, azimuth=math.radians(270)))
    assert east.coriolis_vertical > 0.5 * INCH  # fired east the bullet rises
    assert east.coriolis_vertical == pytest.approx(-west.coriolis_vertical, rel=1e-3), (
        f"east {east.coriolis_vertical / INCH:+.4f} in, west {west.coriolis_vertical / INCH:+.4f} in"
    )
    # North and south fire have no vertical term beyond the coupling through the cross velocity.
    north = at_1000(calm(latitude=LAT, azimuth=0.0))
    assert abs(north.coriolis_vertical) < 0.001 * INCH


def test_eotvos_equals_its_own_closed_form_firing_east():
    """Fired east the vertical term is the horizontal one's twin: 2 Ω cos λ ∫ t dx."""
    east = at_1000(calm(latitude=LAT, azimuth=math.radians(90)))
    horizontal = at_1000(calm(latitude=LAT)).coriolis_horizontal
    expected = horizontal * math.cos(LAT) / math.sin(LAT)
    assert abs(east.coriolis_vertical - expected) < 0.05 * INCH, (
        f"{east.coriolis_vertical / INCH:.4f} in vs {expected / INCH:.4f} in"
    )


@pytest.mark.parametrize("azimuth", [30, 90, 200])
def test_hemisphere_symmetry_of_the_horizontal_term(azimuth):
    """λ -> -λ mirrors the horizontal term (sin λ changes sign); what is left is the Ω_x v_y term,
    which depends on cos λ and does not (under 0.05 in at 1000 yd)."""
    north = at_1000(calm(latitude=LAT, azimuth=math.radians(azimuth)))
    south = at_1000(calm(latitude=-LAT, azimuth=math.radians(azimuth)))
    assert north.coriolis_horizontal > 0 > south.coriolis_horizontal
    assert abs(north.coriolis_horizontal + south.coriolis_horizontal) < 0.05 * INCH, (
        f"{north.coriolis_horizontal / INCH:+.4f} in north vs {south.coriolis_horizontal / INCH:+.4f} in south"
    )
    assert north.coriolis_vertical == pytest.approx(south.coriolis_vertical, rel=1e-3)
    closed_n = at_1000(calm(latitude=LAT)).coriolis_horizontal
    closed_s = at_1000(calm(latitude=-LAT)).coriolis_horizontal
    assert closed_n == pytest.approx(-closed_s, rel=1e-12)


def test_equator_east_and_west():
    """At the equator Ω lies along north: no horizontal term, the whole rotation is Eötvös."""
    east = at_1000(calm(latitude=0.0, azimuth=math.radians(90)))
    west = at_1000(calm(latitude=0.0, azimuth=math.radians(270)))
    assert abs(east.coriolis_horizontal) < 1e-9 and abs(west.coriolis_horizontal) < 1e-9
    assert east.coriolis_vertical > 0 > west.coriolis_vertical
    assert east.coriolis_vertical == pytest.approx(-west.coriolis_vertical, rel=1e-3)
    at_45 = at_1000(calm(latitude=LAT, azimuth=math.radians(90))).coriolis_vertical
    assert east.coriolis_vertical == pytest.approx(at_45 / math.cos(LAT), rel=1e-3)


def test_only_the_vertical_term_depends_on_azimuth():
    rows = [at_1000(calm(latitude=LAT, azimuth=math.radians(a))) for a in range(0, 360, 30)]
    horizontal = [r.coriolis_horizontal for r in rows]
    vertical = [r.coriolis_vertical for r in rows]
    assert max(horizontal) - min(horizontal) < 0.05 * INCH, (
        f"horizontal spread {(max(horizontal) - min(horizontal)) / INCH:.4f} in over the azimuths"
    )
    assert max(vertical) - min(vertical) > 5.0 * INCH  # ± 2.87 in at 45°, 1000 yd


def test_no_latitude_changes_nothing():
    a, b = T.solve(calm(), RANGES), T.solve(calm(azimuth=math.radians(90)), RANGES)
    assert a.rows == b.rows  # an azimuth alone does nothing: the rotation needs the latitude


def test_batch_earth_rotation_matches_single():
    for kw in (dict(latitude=LAT), dict(latitude=LAT, azimuth=math.radians(75))):
        base = reference_shot(**kw)
        mv = base.muzzle_velocity + np.array([-10.0, 0.0, 12.0])
        rows = B.solve(B.shots(base, muzzle_velocity=mv), RANGES)
        for i, v in enumerate(mv):
            compare(
                rows,
                i,
                T.solve(dataclasses.replace(base, muzzle_velocity=float(v)), RANGES, events=False),
                f"{kw}, {v:.1f} m/s",
            )
        hit = B.impact(B.shots(base, muzzle_velocity=mv), 1000 * YARD)
        for i, v in enumerate(mv):
            compare(
                hit,
                i,
                T.solve(dataclasses.replace(base, muzzle_velocity=float(v)), R1000, events=False),
                f"impact {kw}, {v:.1f} m/s",
            )


# --- profiles: the conditions through the schema ---------------------------------------------------


def rows(p, **kw):
    return table.build(p, jump=False, spin_drift=False, **kw).rows


def same_rows(a, b, tol=1e-9):
    for ra, rb in zip(a, b):
        for f in ("drop", "windage", "velocity", "time", "elevation", "windage_dial"):
            assert abs(getattr(ra, f) - getattr(rb, f)) <= tol, (ra.range, f, getattr(ra, f), getattr(rb, f))


def test_site_in_the_table():
    p = load(setter(site__latitude=45, site__azimuth="90 deg"))
    last = table.build(p).rows[-1]
    assert last.coriolis_vertical > 2.0 * INCH and last.coriolis_horizontal > 2.0 * INCH
    closed = table.build(load(setter(site__latitude="45 deg")))
    assert closed.rows[-1].coriolis_vertical == 0.0 and closed.rows[-1].coriolis_horizontal > 2.0 * INCH
    assert [n.code for n in closed.notes] == ["earth.no_azimuth"]
    assert any("Eötvös" in n for n in note_texts(closed.notes, U.System("metric")))
    no_latitude = table.build(load(setter(site__azimuth=90))).notes
    assert [n.code for n in no_latitude] == ["earth.no_latitude"]
    assert any("needs the latitude" in n for n in note_texts(no_latitude, U.System("imperial")))


# --- powder temperature ----------------------------------------------------------------------------


def sensitivity(text, powder_t="20 degF", **more):
    return load(
        setter(
            rifle__mv_temperature="59 degF", rifle__powder_sensitivity=text, rifle__powder_temperature=powder_t, **more
        )
    )


def test_mv_at_the_reference_temperature_is_unchanged():
    plain = load()
    at_ref = sensitivity("1.2 ft/s/degF", powder_t="59 degF")
    assert at_ref.rifle.muzzle_velocity == pytest.approx(plain.rifle.muzzle_velocity, rel=1e-12)
    same_rows(rows(plain), rows(at_ref))
    assert plain.conditions.reason.code == "mv.as_given"


def test_the_linear_forms_agree():
    """1.2 ft/s/degF = 2.16 ft/s/degC = 0.6584 m/s/degC; in % of 2600.07 ft/s per 15 degC: 1.2 * 27 / 2600.07."""
    mv0 = 2600.07
    want = (mv0 - 1.2 * (59 - 20)) * FOOT
    percent = 1.2 * 27 / mv0 * 100
    for text in (
        "1.2 ft/s/degF",
        "2.16 ft/s/degC",
        f"{1.2 * FOOT * 9 / 5!r} m/s/degC",
        f"{percent!r} %/15degC",
        f"{percent / 15!r} %/1K",
    ):
        p = sensitivity(text)
        assert p.rifle.muzzle_velocity == pytest.approx(want, rel=1e-12), text
    reason = p.conditions.reason
    assert reason.code == "mv.sensitivity" and "rifle.powder_sensitivity" in reason.keys
    assert reason["source"] == "rifle.powder_temperature"


def test_the_table_agrees_with_the_linear_form_and_warns_outside():
    table_rows = [
        {"temperature": "0 degF", "velocity": f"{2600.07 - 59 * 1.2!r} ft/s"},
        {"temperature": "100 degF", "velocity": f"{2600.07 + 41 * 1.2!r} ft/s"},
    ]

    def with_table(data):
        del data["rifle"]["muzzle_velocity"]
        data["rifle"]["mv_table"] = table_rows

    for temp in ("20 degF", "59 degF", "99 degF", "-20 degF", "120 degF"):
        linear = sensitivity("1.2 ft/s/degF", powder_t=temp)
        tabled = load(with_table, **{"rifle.powder_temperature": ("--powder-temperature", temp)})
        assert tabled.rifle.muzzle_velocity == pytest.approx(linear.rifle.muzzle_velocity, rel=1e-12), temp
        outside = parse(temp, "temperature") < parse("0 degF", "temperature") or parse(temp, "temperature") > parse(
            "100 degF", "temperature"
        )
        assert (tabled.conditions.warning is not None) == outside, (temp, tabled.conditions.warning)
        if outside:
            assert tabled.conditions.reason.code == "mv.table_extrapolated"
            assert tabled.conditions.warning in table.build(tabled).notes
        assert tabled.conditions.reason["source"] == "--powder-temperature"


def test_powder_defaults_to_the_air_temperature():
    cold = load(
        setter(
            rifle__mv_temperature="59 degF",
            rifle__powder_sensitivity="1.2 ft/s/degF",
            atmosphere__temperature="39 degF",
        )
    )
    assert cold.rifle.muzzle_velocity == pytest.approx((2600.07 - 20 * 1.2) * FOOT, rel=1e-12)
    assert cold.conditions.powder_temperature == pytest.approx(cold.air.temperature)
    assert cold.conditions.reason["source"] == "the air temperature"


def test_powder_functions():
    assert powder.linear(800.0, 288.15, 298.15, sensitivity=0.5) == pytest.approx(805.0)
    assert powder.linear(800.0, 288.15, 278.15, relative=0.001) == pytest.approx(792.0)
    tab = ((270.0, 780.0), (290.0, 800.0), (310.0, 830.0))
    assert powder.from_table(tab, 300.0) == (pytest.approx(815.0), True)
    assert powder.from_table(tab, 320.0) == (pytest.approx(845.0), False)  # along the end segment
    assert powder.from_table(tab, 260.0) == (pytest.approx(770.0), False)
    assert powder.from_table(tab, 270.0) == (pytest.approx(780.0), True)


# --- zero conditions -------------------------------------------------------------------------------


def test_zero_equal_to_current_changes_nothing():
    plain = load()
    air = plain.air
    same = load(
        setter(
            zero__temperature=f"{air.temperature!r} K",
            zero__pressure=f"{air.pressure!r} Pa",
            zero__humidity=0,
            zero__look_angle="0 deg",
            zero__altitude=f"{air.altitude!r} m",
        )
    )
    assert same.zero is not None
    t0, t1 = table.build(plain), table.build(same)
    assert t1.elevation == t0.elevation
    same_rows(t0.rows, t1.rows, tol=0.0)
    assert t0.rows == t1.rows
    empty = load(setter(zero={}))  # [zero] with no keys: every key the current conditions
    assert table.build(empty).rows == t0.rows


def test_zeroed_in_the_cold_shoots_high_in_the_heat():
    """The bore angle is solved in the zero conditions and flown in the current ones."""

    def edit(data):
        setter(
            rifle__mv_temperature="59 degF",
            rifle__powder_sensitivity="1.2 ft/s/degF",
            atmosphere__temperature="90 degF",
            zero__temperature="30 degF",
        )(data)

    p = load(edit)
    assert p.zero.muzzle_velocity.velocity == pytest.approx((2600.07 - 29 * 1.2) * FOOT, rel=1e-12)
    assert p.rifle.muzzle_velocity == pytest.approx((2600.07 + 31 * 1.2) * FOOT, rel=1e-12)
    t = table.build(p, ranges=[100 * YARD, 1000 * YARD], jump=False, spin_drift=False)
    current_zero = table.build(
        load(
            setter(
                rifle__mv_temperature="59 degF",
                rifle__powder_sensitivity="1.2 ft/s/degF",
                atmosphere__temperature="90 degF",
            )
        ),
        ranges=[100 * YARD, 1000 * YARD],
        jump=False,
        spin_drift=False,
    )
    assert t.elevation > current_zero.elevation  # slower and in denser air at the zero: more bore angle
    assert t.rows[0].drop < -0.05 * INCH, f"{t.rows[0].drop / INCH:+.3f} in at the zero range"


def test_zero_offset():
    p = load(setter(zero__offset_up="1.5 in", zero__offset_right="-0.5 in"))
    r = rows(p, ranges=[100 * YARD, 1000 * YARD])
    assert r[0].drop == pytest.approx(-1.5 * INCH, abs=1e-6)
    assert r[0].windage == pytest.approx(-0.5 * INCH, abs=1e-6)
    assert r[1].windage == pytest.approx(-5.0 * INCH, abs=1e-5)  # a straight line in calm air
    plain = rows(load(), ranges=[1000 * YARD])
    # A zero 1.5 in high at 100 yd raises the 1000 yd impact by about ten times as much.
    assert plain[0].drop - r[1].drop == pytest.approx(15.0 * INCH, rel=0.01)


def test_zero_look_angle():
    level = table.build(load(), jump=False, spin_drift=False).elevation
    uphill = table.build(load(setter(zero__look_angle="20 deg")), jump=False, spin_drift=False).elevation
    assert uphill < level  # gravity across the sight line is g cos 20°: less bore angle


# --- wind zones ------------------------------------------------------------------------------------

MPH = 0.44704
WINDY = dict(wind_speed=10 * MPH, wind_from=math.radians(270))


def test_one_zone_from_zero_is_the_plain_wind():
    plain = T.solve(calm(**WINDY), RANGES)
    zoned = T.solve(calm(wind_zones=((0.0, 10 * MPH, math.radians(270), 0.0),)), RANGES)
    for a, b in zip(plain.rows, zoned.rows):
        assert abs(a.windage - b.windage) < 0.01 * INCH and abs(a.drop - b.drop) < 0.01 * INCH
    assert plain.rows == zoned.rows  # the same equations on the same grid: identical
    p_plain = load(setter(wind__speed="10 mph", wind__from="9 oclock"))
    p_zone = load(setter(wind__zones=[{"start": "0 yd", "speed": "10 mph", "from": "9 oclock"}]))
    assert table.build(p_plain).rows == table.build(p_zone).rows  # the jump too: the wind at the muzzle


def test_a_zone_beyond_the_last_range_changes_nothing():
    plain = T.solve(calm(**WINDY), RANGES)
    beyond = T.solve(calm(**WINDY, wind_zones=((1200 * YARD, 20 * MPH, math.radians(90), 3.0),)), RANGES)
    assert plain.rows == beyond.rows


def test_mirrored_zones_mirror_windage():
    zones = (
        (0.0, 8 * MPH, math.radians(300), 0.0),
        (300 * YARD, 12 * MPH, math.radians(60), 0.0),
        (700 * YARD, 5 * MPH, math.radians(250), 0.0),
    )
    mirror = tuple((x, v, 2 * math.pi - d, w) for x, v, d, w in zones)
    a, b = T.solve(calm(wind_zones=zones), RANGES), T.solve(calm(wind_zones=mirror), RANGES)
    for ra, rb in zip(a.rows, b.rows):
        assert ra.windage == pytest.approx(-rb.windage, rel=1e-12, abs=1e-12)
        assert ra.drop == pytest.approx(rb.drop, rel=1e-12, abs=1e-12)
    assert abs(a.rows[-1].windage) > 5 * INCH


def test_zones_split_the_drift():
    """A crosswind only beyond 500 yd drifts less than the same wind all the way, more than none."""
    near = T.solve(calm(), RANGES).rows
    late = T.solve(calm(wind_zones=((500 * YARD, 10 * MPH, math.radians(90), 0.0),)), RANGES).rows
    full = T.solve(calm(wind_speed=10 * MPH, wind_from=math.radians(90)), RANGES).rows
    assert late[2].windage == near[2].windage  # at 500 yd the zone has not begun
    assert full[-1].windage < late[-1].windage < 0  # from the right: blown left


def test_vertical_wind_lifts():
    up = T.solve(calm(wind_zones=((0.0, 0.0, 0.0, 2.0),)), R1000).rows[0]
    still = at_1000(calm())
    assert up.drop < still.drop - 1 * INCH


def test_zones_on_the_batch_path():
    base = calm(wind_speed=4.0, wind_from=1.0, wind_zones=((250 * YARD, 6.0, 4.0, 0.5), (650 * YARD, 3.0, 2.0, -0.5)))
    mv = base.muzzle_velocity + np.array([-15.0, 0.0, 9.0])
    got = B.solve(B.shots(base, muzzle_velocity=mv), RANGES)
    for i, v in enumerate(mv):
        single = dataclasses.replace(base, muzzle_velocity=float(v))
        compare(got, i, T.solve(single, RANGES, events=False), f"zones, {v:.1f} m/s")
        hit = B.impact(B.shots(single, n=1), [1000 * YARD])
        compare(hit, 0, T.solve(single, R1000, events=False), f"impact through zones, {v:.1f} m/s")
    # A wind read wrong: the change applies to every zone.
    changed = B.solve(
        B.shots(base, n=2, zone_speed_change=np.array([0.0, 1.0]), zone_direction_change=np.array([0.0, 0.1])), RANGES
    )
    moved = dataclasses.replace(base, wind_zones=tuple((x, v + 1.0, d + 0.1, w) for x, v, d, w in base.wind_zones))
    compare(changed, 1, T.solve(moved, RANGES, events=False), "zone change")


def test_impact_at_odd_distances_through_zones():
    base = calm(wind_zones=((300 * YARD, 8.0, math.radians(90), 0.0),))
    d = np.array([250 * YARD, 301.0, 987.6])
    got = B.impact(B.shots(base, n=3), d)
    for i, x in enumerate(d):
        want = T.solve(dataclasses.replace(base, step=base.step / 16), [float(x)]).rows[0]
        assert abs(got.windage[i, 0] - want.windage) < 0.01 * INCH, f"{x} m: {(got.windage[i, 0] - want.windage):+.2e}"
        assert abs(got.drop[i, 0] - want.drop) < 0.01 * INCH


def test_zone_strings():
    assert parse_wind_zone("300yd:8mph@10oclock") == pytest.approx((300 * YARD, 8 * MPH, math.radians(300)))
    assert parse_wind_zone("100:5@90deg", "m", "m/s") == pytest.approx((100.0, 5.0, math.radians(90)))
    p = load(
        setter(
            wind__zones=[
                "300yd:8mph@10oclock",
                {"start": "600 yd", "speed": "4 mph", "from": "90 deg", "vertical": "-1 mph"},
            ]
        )
    )
    assert p.wind.zones[0] == pytest.approx((300 * YARD, 8 * MPH, math.radians(300), 0.0))
    assert p.wind.zones[1].vertical == pytest.approx(-1 * MPH)
    assert p.wind.at_muzzle() == (p.wind.speed, p.wind.direction)


def test_the_jump_uses_the_wind_at_the_muzzle():
    late = load(setter(wind__zones=["300yd:10mph@3oclock"]))
    assert not table.build(late).jump.applied  # calm at the muzzle
    early = load(setter(wind__zones=["0yd:10mph@3oclock"]))
    assert table.build(early).jump.applied


# --- cant --------------------------------------------------------------------------------------------


def test_cant_zero_changes_nothing():
    assert table.build(load(setter(shot__cant="0 deg"))).rows == table.build(load()).rows


def test_cant_mirrors_and_drops():
    left, right = (table.build(load(setter(shot__cant=f"{c} deg"))).rows for c in (-2, 2))
    plain = table.build(load()).rows
    for a, b, c in zip(left, right, plain):
        assert a.cant == pytest.approx(-b.cant, rel=1e-12)
        assert b.cant > 0 and b.cant_vertical < 0 and a.cant_vertical == pytest.approx(b.cant_vertical, rel=1e-12)
        assert b.windage - c.windage == pytest.approx(b.cant, abs=1e-12)
        assert (a.windage - c.windage) == pytest.approx(-(b.windage - c.windage), rel=1e-9)
        assert b.drop - c.drop == pytest.approx(-b.cant_vertical, abs=1e-12)


def test_one_degree_at_1000_yd():
    """1° of cant with about 46 MOA between bore and sight line at 1000 yd moves the shot about 8.5 in
    (issue 13): D sin 1° with D = 1000 yd tan(46 MOA) - 1.5 in gives 8.38 in."""
    right, up = T.cant_offset(1000 * YARD * math.tan(46 * MOA) - 1.5 * INCH, math.radians(1))
    assert right / INCH == pytest.approx(8.5, abs=0.2), f"{right / INCH:.3f} in vs the issue's 'about 8.5 in'"
    assert -0.1 * INCH < up < 0
    t = table.build(load(setter(shot__cant="1 deg")), ranges=[1000 * YARD])
    plain = table.build(load(), ranges=[1000 * YARD]).rows[0]
    total = t.elevation + plain.elevation  # the zero's bore angle plus the row's dial
    assert 44 * MOA < total < 48 * MOA, f"{total / MOA:.2f} MOA between bore and sight line"
    expected = (1000 * YARD * math.tan(total) - 1.5 * INCH) * math.sin(math.radians(1))
    assert t.rows[0].cant == pytest.approx(expected, rel=1e-12)


# --- BC bands, their atmosphere, drag tables from a file -----------------------------------------


def bands(*pairs):
    return setter(bullet__bc_bands=[{"bc": bc, "above": above} for bc, above in pairs])


def drop_bc(data):
    del data["bullet"]["bc"]


def test_bands_all_equal_are_one_bc():
    def edit(data):
        drop_bc(data)
        bands((0.243, "2800 ft/s"), (0.243, "1800 ft/s"), (0.243, "0 ft/s"))(data)

    banded, plain = load(edit), load()
    assert banded.bullet.bc == plain.bullet.bc
    same_rows(rows(banded), rows(plain), tol=0.0)


def test_bands_apply_above_their_velocity():
    """Sierra's rule: a band's BC applies above its velocity. Bands that differ only below 1500 ft/s leave
    the rows where the bullet is faster untouched and slow it after."""

    def edit(data):
        drop_bc(data)
        bands((0.243, "1500 ft/s"), (0.200, "0 ft/s"))(data)

    banded, plain = rows(load(edit)), rows(load())
    for a, b in zip(banded, plain):
        if b.velocity > 1500 * FOOT + 1:
            assert a.velocity == b.velocity
        else:
            assert a.velocity < b.velocity
    assert load(edit).bullet.bc == load().bullet.bc  # the muzzle's band


def test_asm_bc_is_the_converted_icao_bc():
    ratio = A.asm_to_icao_bc()
    assert ratio == pytest.approx(0.982, abs=0.0005), f"rho_ASM/rho_ICAO = {ratio:.5f}"
    gap = A.asm_density() / parse("0.0751265 lb/ft^3", "density") - 1
    assert abs(gap) < 0.001, f"the ASM density from its definition is {gap:+.3%} off the tabulated 0.0751265 lb/ft^3"
    asm = load(setter(bullet__bc_atmosphere="asm", bullet__bc=0.250))
    icao = load(setter(bullet__bc=0.250 * ratio))
    assert asm.bullet.bc == pytest.approx(icao.bullet.bc, rel=1e-12)
    same_rows(rows(asm), rows(icao))


def write_csv(tmp_path, text, name="cd.csv"):
    (tmp_path / name).write_text(text, encoding="utf-8")
    src, toml = profile.read_text(BASE)
    path = tmp_path / "p.toml"
    path.write_text(toml, encoding="utf-8")
    return str(path)


def custom(data, **table_keys):
    data["bullet"]["drag_model"] = "custom"
    data["bullet"].pop("bc", None)
    data["bullet"]["drag_table"] = table_keys


def test_drag_table_from_a_file_is_the_inline_table(tmp_path):
    machs, cds = drag.standard_table("G7")
    form = drag.form_factor(load().bullet.mass, load().bullet.diameter, load().bullet.bc)
    scaled = [c * form for c in cds]
    body = "# a G7 table scaled to the M118LR\nmach,cd\n" + "".join(f"{m!r},{c!r}\n" for m, c in zip(machs, scaled))
    source = write_csv(tmp_path, body)
    from_file = load(lambda d: custom(d, file="cd.csv"), source=source)
    inline = load(lambda d: custom(d, mach=list(machs), cd=scaled))
    assert from_file.bullet.drag_table == inline.bullet.drag_table
    assert from_file.bullet.drag_table_file == "cd.csv"
    same_rows(rows(from_file), rows(inline), tol=0.0)
    # ... and the G7 BC it came from, within the rounding of CD * i against CD and i apart.
    same_rows(rows(from_file), rows(load()), tol=1e-9)


@pytest.mark.parametrize(
    "body, fragment",
    [
        ("mach,cd\n0.5,0.2\n0.4,0.3\n3.0,0.3\n", "strictly increasing (data row 2)"),
        ("mach,cd\n0.5,0.2\n1.0,-0.3\n3.0,0.3\n", "CD must be positive (data row 2)"),
        ("mach,cd\n0.5,0.2\n1.0,x\n", "data row 2 is not two numbers"),
        ("speed,drag\n0.5,0.2\n", "the header must name the columns mach and cd"),
        ("mach,cd\n0.5,0.2\n", "needs at least two rows"),
        ("mach,cd\n0.5,0.2\n1.5,0.3\n", "covers Mach 0.5 to 1.5, but the muzzle needs Mach"),
    ],
)
def test_bad_drag_files(tmp_path, body, fragment):
    source = write_csv(tmp_path, body)
    with pytest.raises(profile.ProfileError) as exc:
        load(lambda d: custom(d, file="cd.csv"), source=source)
    line = exc.value.problems[0]
    assert line.startswith(f"{source}: bullet.drag_table") and fragment in line, line


def test_missing_drag_file(tmp_path):
    source = write_csv(tmp_path, "mach,cd\n0,0.2\n5,0.3\n")
    with pytest.raises(profile.ProfileError, match="bullet.drag_table.file: cannot read"):
        load(lambda d: custom(d, file="nope.csv"), source=source)


# --- the drag scale (issue 14's truing hook) -------------------------------------------------------


def test_no_drag_scale_is_exactly_the_current_solver():
    base = reference_shot()
    assert T.solve(base, RANGES).rows == T.solve(dataclasses.replace(base, drag_scale=()), RANGES).rows
    ones = dataclasses.replace(base, drag_scale=((0.5, 1.0), (1.2, 1.0), (3.0, 1.0)))
    for a, b in zip(T.solve(base, RANGES).rows, T.solve(ones, RANGES).rows):
        assert a.drop == pytest.approx(b.drop, rel=1e-13) and a.velocity == pytest.approx(b.velocity, rel=1e-13)


def test_a_constant_drag_scale_is_a_form_factor():
    base = reference_shot()
    scaled = dataclasses.replace(base, drag_scale=((1.0, 1.04), (2.0, 1.04)))
    form = dataclasses.replace(base, form_factor=base.form_factor * 1.04)
    for a, b in zip(T.solve(scaled, RANGES).rows, T.solve(form, RANGES).rows):
        assert a.drop == pytest.approx(b.drop, rel=1e-12) and a.time == pytest.approx(b.time, rel=1e-12)


def test_a_subsonic_drag_scale_acts_below_its_knots():
    """Fixed at 1 at and above Mach 1.2, 1.1 at Mach 0.9: the rows before the bullet slows to 1.2 stay."""
    base = reference_shot()
    knots = ((0.9, 1.1), (1.2, 1.0))
    a, b = T.solve(base, RANGES).rows, T.solve(dataclasses.replace(base, drag_scale=knots), RANGES).rows
    for ra, rb in zip(a, b):
        if ra.mach > 1.2:
            assert ra.velocity == rb.velocity
    assert b[-1].velocity < a[-1].velocity and b[-1].drop > a[-1].drop


def test_drag_scale_and_bands_on_the_batch_path():
    base = reference_shot(drag_scale=((0.9, 1.08), (1.2, 1.0)), bc_bands=((0.0, 1.05), (500.0, 1.0), (700.0, 0.97)))
    form = base.form_factor * np.array([0.97, 1.0, 1.03])
    got = B.solve(B.shots(base, form_factor=form), RANGES)
    for i, f in enumerate(form):
        compare(got, i, T.solve(dataclasses.replace(base, form_factor=float(f)), RANGES, events=False), f"form {f}")
    zeroed = B.zero_elevation(B.shots(base, n=2))
    assert zeroed[0] == pytest.approx(T.zero_elevation(base), rel=1e-6)


def test_zero_conditions_on_the_batch_path():
    base = reference_shot(
        zero_air=A.Air(263.15, 95000.0, 0.3), zero_velocity=790.0, zero_offset_up=0.02, zero_offset_right=-0.01
    )
    got = B.solve(B.shots(base, n=2), RANGES)
    assert got.elevation[0] == pytest.approx(T.zero_elevation(base), rel=1e-6)
    compare(got, 1, T.solve(base, RANGES, events=False), "zero conditions")


def test_solution_shot_carries_the_conditions():
    p = load(
        setter(
            site__latitude=40,
            site__azimuth=10,
            wind__zones=["300yd:5mph@3oclock"],
            zero__temperature="40 degF",
            zero__offset_up="1 in",
        )
    )
    sh = S.shot(p)
    assert sh.latitude == pytest.approx(math.radians(40)) and sh.azimuth == pytest.approx(math.radians(10))
    assert sh.wind_zones == p.wind.zones and sh.zero_air == p.zero.air and sh.zero_offset_up == pytest.approx(INCH)
    calm_shot = S.shot(p, wind=False)
    assert calm_shot.wind_zones == () and calm_shot.latitude is None


# --- Monte Carlo ------------------------------------------------------------------------------------


def test_monte_carlo_with_every_condition_lands_on_the_aim_point():
    from coning import montecarlo as M

    zones = ["0yd:6mph@9oclock", "400yd:12mph@4oclock"]
    p = load(
        setter(
            site__latitude=45,
            site__azimuth=90,
            wind__zones=zones,
            zero__temperature="30 degF",
            zero__offset_up="1 in",
            shot__cant="2 deg",
            rifle__mv_temperature="59 degF",
            rifle__powder_sensitivity="1.0 %/15degC",
        )
    )
    pr = M.prepare(p, 800 * YARD, M.Uncertainty(), M.Target(0.01 * INCH, 0.01 * INCH, True))
    assert pr.nominal.cant > 1 * INCH and pr.nominal.coriolis_vertical > 0.5 * INCH
    t = M.simulate(pr, 100, seed=3).total
    assert abs(t.mean_vertical) < 1e-6 and abs(t.mean_horizontal) < 1e-6, (t.mean_vertical, t.mean_horizontal)


def test_monte_carlo_wind_error_applies_to_every_zone():
    from coning import montecarlo as M

    p = load(setter(wind__zones=["0yd:6mph@9oclock", "400yd:12mph@3oclock"]))
    pr = M.prepare(p, 800 * YARD, M.Uncertainty(wind_speed=1 * MPH), M.Target(1 * INCH, 1 * INCH, True))
    h, _ = M.impacts(pr, 1, {"wind": np.array([1.0])}, M.Uncertainty(wind_speed=1 * MPH))
    stronger = load(setter(wind__zones=["0yd:7mph@9oclock", "400yd:13mph@3oclock"]))
    moved = (
        table.build(stronger, ranges=[800 * YARD]).rows[0].windage - table.build(p, ranges=[800 * YARD]).rows[0].windage
    )
    assert float(h[0]) == pytest.approx(moved, abs=0.02 * INCH), f"{float(h[0]) / INCH:+.3f} in vs {moved / INCH:+.3f}"


def test_a_drag_table_short_of_the_flight_says_so():
    """Short of the flight: an input error naming both Mach ranges, or, held at its ends on request, a note."""
    from coning.errors import InputError

    p = load(lambda d: custom(d, mach=[1.5, 3.0], cd=[0.3, 0.25]))
    with pytest.raises(InputError, match="covers Mach 1.5 to 3, but the flight to the last range needs Mach 1.17"):
        table.build(p)

    def held(d):
        custom(d, mach=[1.5, 3.0], cd=[0.3, 0.25])
        d["bullet"]["drag_table"]["extrapolate"] = "hold"

    notes = table.build(load(held)).notes
    assert any("covers Mach 1.5 to 3" in n and "held beyond it" in n for n in notes), notes


def test_look_angle_rows_and_the_rifleman_rule():
    """Rows at slant range with the slant range's hold; at 30° and 1000 yd the rifleman's rule (the level
    hold at R cos θ) holds less than the point mass does, at 10° nearly the same."""
    for angle, low, high in ((30, 0.05, 0.20), (-30, 0.05, 0.20), (10, 0.0, 0.03)):
        t = table.build(
            load(setter(table__look_angle=f"{angle} deg")), ranges=[1000 * YARD], jump=False, spin_drift=False
        )
        slant, by_rule, hold, _ = t.rifleman_rule
        assert slant == t.rows[0].range == pytest.approx(1000 * YARD)
        assert hold == pytest.approx(t.rows[0].elevation, abs=1e-12)
        assert low <= 1 - by_rule / hold <= high, f"{angle}°: the rule holds {1 - by_rule / hold:.1%} less"
    assert table.build(load()).rifleman_rule is None
