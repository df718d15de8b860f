"""Point-mass solver against the reference trajectory of docs/physics.md §2, and its properties."""

import dataclasses
import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from coning import atmosphere as A
from coning import drag
from coning import trajectory as T
from coning.units import FOOT, GRAIN, INCH, LBF, MOA, YARD
from support import REFERENCE, reference_shot


@pytest.fixture(scope="module")
def reference():
    return T.solve(reference_shot(), [r * YARD for r in REFERENCE])


def test_zero_elevation(reference):
    got = reference.elevation / MOA
    assert got == pytest.approx(3.9233, abs=0.01), f"bore elevation {got:.4f} MOA vs 3.9233"


@pytest.mark.parametrize("yd", list(REFERENCE))
def test_reference_row(reference, yd):
    row = next(r for r in reference.rows if abs(r.range - yd * YARD) < 1e-9)
    drop, drop_moa, wind, v, energy, t = REFERENCE[yd]
    assert row.range == yd * YARD  # exact, not the nearest step
    assert row.drop / INCH == pytest.approx(drop, abs=0.3), f"{yd} yd drop {row.drop / INCH:.3f} vs {drop}"
    assert math.atan2(row.drop, row.range) / MOA == pytest.approx(drop_moa, abs=0.02)
    assert row.windage / INCH == pytest.approx(wind, abs=0.3), f"{yd} yd wind {row.windage / INCH:.3f} vs {wind}"
    assert row.velocity / FOOT == pytest.approx(v, abs=2.0), f"{yd} yd v {row.velocity / FOOT:.2f} vs {v}"
    assert row.energy / (FOOT * LBF) == pytest.approx(energy, abs=1.5)
    assert row.time == pytest.approx(t, abs=0.002), f"{yd} yd t {row.time:.4f} vs {t}"


def test_step_convergence():
    """The default step is converged: halving it four times moves nothing by 0.01 in."""
    coarse = T.solve(reference_shot(), [1000 * YARD])
    fine = T.solve(reference_shot(step=T.DEFAULT_STEP / 16), [1000 * YARD])
    assert abs(coarse.rows[0].drop - fine.rows[0].drop) < 0.01 * INCH
    assert abs(coarse.rows[0].windage - fine.rows[0].windage) < 0.01 * INCH


def test_rows_at_odd_ranges_are_exact():
    traj = T.solve(reference_shot(), [123.456, 777.7])
    assert [r.range for r in traj.rows] == [123.456, 777.7]


def test_events_are_exact(reference):
    trans = reference.event("transonic")
    sub = reference.event("subsonic")
    assert trans is not None and sub is not None
    assert trans.mach == pytest.approx(1.2, abs=1e-8)
    assert sub.mach == pytest.approx(1.0, abs=1e-8)
    assert 700 * YARD < trans.range < sub.range < 1000 * YARD
    assert trans.kind == "transonic" and all(r.kind == "range" for r in reference.rows)


def test_range_not_reached():
    with pytest.raises(T.RangeNotReached) as exc:
        T.solve(reference_shot(min_velocity=1200 * FOOT), [r * YARD for r in (100, 500, 1000)])
    assert exc.value.last_reached == pytest.approx(500 * YARD)


def test_long_zero_is_robust():
    """A 1000 yd zero lands on the sight line, and its bore angle is the 100 yd zero's plus the
    1000 yd come-up (the trajectory is nearly linear in the launch angle)."""
    near = T.solve(reference_shot(wind_speed=0.0), [1000 * YARD])
    far = T.solve(reference_shot(zero_range=1000 * YARD, wind_speed=0.0), [1000 * YARD])
    assert abs(far.rows[0].drop) < 1e-4
    expected = near.elevation + math.atan2(near.rows[0].drop, 1000 * YARD)
    assert far.elevation / MOA == pytest.approx(expected / MOA, abs=0.05)


def test_vacuum_parabola():
    shot = reference_shot(form_factor=0.0, wind_speed=0.0)
    traj = T.solve(shot, [300.0], elevation=0.0)
    t = 300.0 / shot.muzzle_velocity
    row = traj.rows[0]
    assert row.time == pytest.approx(t, rel=1e-12)
    assert row.drop - shot.sight_height == pytest.approx(0.5 * T.G * t * t, rel=1e-9)


def test_look_angle_reduces_drop():
    level = T.solve(reference_shot(wind_speed=0.0), [600 * YARD])
    uphill = T.solve(reference_shot(wind_speed=0.0, look_angle=math.radians(30)), [600 * YARD])
    assert uphill.rows[0].drop < level.rows[0].drop


# --- properties ----------------------------------------------------------------------------

RANGES = [r * YARD for r in (100, 300, 600, 900)]
settings.register_profile("coning", max_examples=30, deadline=None)
settings.load_profile("coning")


@given(bc=st.floats(0.15, 0.5), factor=st.floats(1.02, 1.5))
def test_higher_bc_less_drop_more_velocity(bc, factor):
    m, d = 168 * GRAIN, 0.308 * INCH
    lo = T.solve(reference_shot(form_factor=drag.form_factor(m, d, drag.bc_si(bc))), RANGES)
    hi = T.solve(reference_shot(form_factor=drag.form_factor(m, d, drag.bc_si(bc * factor))), RANGES)
    for a, b in zip(lo.rows[1:], hi.rows[1:]):
        assert b.drop < a.drop and b.velocity > a.velocity


@given(mv=st.floats(2200, 3200), dv=st.floats(20, 400))
def test_higher_mv_shorter_time(mv, dv):
    a = T.solve(reference_shot(muzzle_velocity=mv * FOOT), RANGES)
    b = T.solve(reference_shot(muzzle_velocity=(mv + dv) * FOOT), RANGES)
    for ra, rb in zip(a.rows, b.rows):
        assert rb.time < ra.time


@given(speed=st.floats(0.5, 30), clock=st.sampled_from([1, 2, 3, 4, 5]))
def test_wind_mirrors(speed, clock):
    right = T.solve(reference_shot(wind_speed=speed, wind_from=math.radians(30 * clock)), RANGES)
    left = T.solve(reference_shot(wind_speed=speed, wind_from=math.radians(360 - 30 * clock)), RANGES)
    for a, b in zip(right.rows, left.rows):
        assert a.windage == pytest.approx(-b.windage, rel=1e-12, abs=1e-12)
        assert a.drop == pytest.approx(b.drop, rel=1e-12, abs=1e-12)


@given(
    mv=st.floats(1500, 4000),
    bc=st.floats(0.1, 0.8),
    speed=st.floats(0, 40),
    deg=st.floats(0, 360),
    temp=st.floats(240, 320),
    alt=st.floats(0, 3000),
)
def test_no_row_is_nan(mv, bc, speed, deg, temp, alt):
    m, d = 168 * GRAIN, 0.308 * INCH
    base = A.icao(alt)
    shot = reference_shot(
        muzzle_velocity=mv * FOOT,
        form_factor=drag.form_factor(m, d, drag.bc_si(bc)),
        wind_speed=speed,
        wind_from=math.radians(deg),
        air=dataclasses.replace(base, temperature=temp),
    )
    try:
        traj = T.solve(shot, RANGES)
    except T.RangeNotReached:
        return
    for r in traj.rows:
        for v in (r.drop, r.windage, r.velocity, r.mach, r.energy, r.time, r.drop_bore):
            assert math.isfinite(v)
