"""The batch solver against the single-shot solver (1e-6 relative) and docs/physics.md §2 on the batch path."""

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from coning import atmosphere as A
from coning import batch as B
from coning import drag
from coning import trajectory as T
from coning.units import FOOT, INCH, MOA, YARD
from support import REFERENCE, REL, compare, reference_shot


@pytest.fixture(scope="module")
def varied():
    """Shots differing in every per-shot input, with their single-shot counterparts."""
    rng = np.random.default_rng(7)
    base = reference_shot()
    n = 24
    mv = base.muzzle_velocity + rng.normal(0, 15, n)
    form = base.form_factor * (1 + rng.normal(0, 0.05, n))
    speed = rng.uniform(0, 12, n)
    wfrom = rng.uniform(0, 2 * math.pi, n)
    airs = [
        A.Air(temperature=t, pressure=p, humidity=h, altitude=0.0)
        for t, p, h in zip(rng.uniform(250, 315, n), rng.uniform(75000, 104000, n), rng.uniform(0, 1, n))
    ]
    airs[3] = airs[2]  # a repeated atmosphere goes through the cache
    singles = [
        dataclasses.replace(
            base, muzzle_velocity=mv[i], form_factor=form[i], wind_speed=speed[i], wind_from=wfrom[i], air=airs[i]
        )
        for i in range(n)
    ]
    sh = B.shots(base, muzzle_velocity=mv, form_factor=form, wind_speed=speed, wind_from=wfrom, air=airs)
    return sh, singles


RANGES = [0.0] + [r * YARD for r in range(100, 1001, 100)] + [123.456, 777.7]


def test_zero_matches_single(varied):
    sh, singles = varied
    got = B.zero_elevation(sh)
    for i, s in enumerate(singles):
        want = T.zero_elevation(s)
        assert abs(got[i] - want) <= REL * abs(want), f"shot {i}: zero {got[i]!r} vs {want!r}"


def test_rows_match_single(varied):
    sh, singles = varied
    rows = B.solve(sh, RANGES)
    assert rows.reached.all()
    for i, s in enumerate(singles):
        compare(rows, i, T.solve(s, RANGES, events=False), f"shot {i}")


def test_given_elevations_and_look_angle():
    base = reference_shot(look_angle=math.radians(12))
    elev = np.array([0.0, 1e-3, 3e-3, 8e-3])
    rows = B.solve(B.shots(base, n=4), RANGES, elevation=elev)
    for i, e in enumerate(elev):
        compare(rows, i, T.solve(base, RANGES, float(e), events=False), f"elevation {e}")


def test_custom_uneven_drag_table():
    """A Doppler-style table whose Machs share no even grid goes through np.interp, same result."""
    base = reference_shot(
        drag_mach=(0.0, 0.7, 0.93, 1.07, 1.31, 2.2, 3.3),
        drag_cd=(0.16, 0.17, 0.25, 0.42, 0.39, 0.30, 0.26),
        form_factor=1.0,
    )
    assert drag.uniform_segments(base.drag_mach, base.drag_cd) is None
    mv = np.array([700.0, 800.0, 900.0])
    rows = B.solve(B.shots(base, muzzle_velocity=mv), RANGES)
    for i, v in enumerate(mv):
        compare(
            rows,
            i,
            T.solve(dataclasses.replace(base, muzzle_velocity=float(v)), RANGES, events=False),
            f"custom table, {v} m/s",
        )


@pytest.mark.parametrize("model", drag.STANDARD_MODELS)
def test_drag_lookup_is_the_same_curve(model):
    machs, cds = drag.standard_table(model)
    scalar = drag.interpolator(machs, cds)
    vector = B.drag_function(machs, cds)
    probe = np.concatenate([np.linspace(-0.5, 6.0, 4001), np.array(machs)])
    got = vector(probe)
    want = np.array([scalar(float(m)) for m in probe])
    assert np.max(np.abs(got - want)) < 1e-12, f"{model}: off by {np.max(np.abs(got - want)):.2e}"


@given(
    machs=st.lists(st.floats(0.0, 5.0), min_size=2, max_size=12, unique=True),
    cds=st.lists(st.floats(0.1, 0.9), min_size=12, max_size=12),
    probe=st.lists(st.floats(-1.0, 7.0), min_size=1, max_size=20),
)
def test_drag_lookup_any_table(machs, cds, probe):
    machs = sorted(machs)
    if min(np.diff(machs)) < 1e-6:
        return
    cds = cds[: len(machs)]
    scalar = drag.interpolator(machs, cds)
    got = B.drag_function(machs, cds)(np.array(probe))
    for g, p in zip(got, probe):
        assert g == pytest.approx(scalar(p), abs=1e-9)


# --- docs/physics.md §2 on the batch path -------------------------------------------------------------


def test_reference_trajectory_on_the_batch_path():
    """The reference table of docs/physics.md §2, every row, by the batch solver (five identical shots)."""
    sh = B.shots(reference_shot(), n=5)
    rows = B.solve(sh, [yd * YARD for yd in REFERENCE])
    elev = rows.elevation / MOA
    assert np.allclose(elev, 3.9233, atol=0.01), f"bore elevation {elev[0]:.4f} MOA vs 3.9233"
    for j, (yd, (drop, _, wind, v, _, t)) in enumerate(REFERENCE.items()):
        for i in range(sh.size):
            d_in, w_in = rows.drop[i, j] / INCH, rows.windage[i, j] / INCH
            v_fps, t_s = rows.velocity[i, j] / FOOT, rows.time[i, j]
            assert abs(d_in - drop) <= 0.3, f"{yd} yd drop {d_in:.3f} in vs {drop} ({d_in - drop:+.3f})"
            assert abs(w_in - wind) <= 0.3, f"{yd} yd windage {w_in:.3f} in vs {wind} ({w_in - wind:+.3f})"
            assert abs(v_fps - v) <= 2.0, f"{yd} yd velocity {v_fps:.2f} ft/s vs {v} ({v_fps - v:+.2f})"
            assert abs(t_s - t) <= 0.002, f"{yd} yd time {t_s:.4f} s vs {t} ({(t_s - t) * 1e3:+.2f} ms)"


# --- per-shot distances -------------------------------------------------------------------------


def test_impact_on_the_step_grid_is_the_single_solver():
    """1000 yd is a whole number of steps: the per-shot grid is then trajectory.solve's grid."""
    base = reference_shot()
    rows = B.impact(B.shots(base, muzzle_velocity=np.array([2600.0, 2650.0]) * FOOT), 1000 * YARD)
    for i, v in enumerate((2600.0, 2650.0)):
        single = T.solve(dataclasses.replace(base, muzzle_velocity=v * FOOT), [1000 * YARD], events=False)
        compare(rows, i, single, f"{v} ft/s")


def test_impact_at_odd_distances_is_within_step_error():
    """Off the step grid the batch takes its own equal steps: both sit within the step error
    (0.01 in) of the converged trajectory."""
    base = reference_shot()
    d = np.array([987.6, 812.3, 401.0, 95.5])
    rows = B.impact(B.shots(base, n=4), d)
    elevation = T.zero_elevation(base)
    for i, x in enumerate(d):
        r = T.solve(dataclasses.replace(base, step=base.step / 16), [float(x)], elevation, events=False).rows[0]
        assert abs(rows.drop[i, 0] - r.drop) < 0.01 * INCH, f"{x} m drop {rows.drop[i, 0] - r.drop:+.2e} m"
        assert abs(rows.windage[i, 0] - r.windage) < 0.01 * INCH
        assert rows.range[i, 0] == x


# --- shots that fail ----------------------------------------------------------------------------


def test_a_slow_shot_is_flagged_not_fatal():
    base = reference_shot()
    form = np.array([base.form_factor, base.form_factor * 60.0])  # the second is a brick
    sh = B.shots(base, form_factor=form)
    elev = T.zero_elevation(base)
    ranges = [r * YARD for r in (100, 500, 1000)]
    rows = B.solve(sh, ranges, elevation=elev)
    assert rows.reached[0].all()
    with pytest.raises(T.RangeNotReached) as exc:
        T.solve(dataclasses.replace(base, form_factor=float(form[1])), ranges, elev)
    last = exc.value.last_reached
    reached = [r for r, ok in zip(ranges, rows.reached[1]) if ok]
    assert (reached[-1] if reached else None) == last
    assert np.isnan(rows.drop[1][~rows.reached[1]]).all()


def test_a_shot_that_cannot_be_zeroed_is_nan():
    base = reference_shot(zero_range=1500 * YARD, min_velocity=1000 * FOOT)
    sh = B.shots(base, muzzle_velocity=np.array([2650 * FOOT, 4000 * FOOT]))
    with pytest.raises(T.TrajectoryError):
        T.zero_elevation(base)
    got = B.zero_elevation(sh)
    assert np.isnan(got[0])
    assert got[1] == pytest.approx(T.zero_elevation(dataclasses.replace(base, muzzle_velocity=4000 * FOOT)), rel=REL)
    rows = B.solve(sh, [1000 * YARD])
    assert not rows.reached[0, 0] and rows.reached[1, 0]


def test_bad_batches_are_refused():
    base = reference_shot()
    with pytest.raises(ValueError, match="disagree"):
        B.shots(base, muzzle_velocity=np.ones(3), form_factor=np.ones(4))
    with pytest.raises(ValueError, match="disagree"):
        B.shots(base, n=3, air=[base.air] * 2)
    with pytest.raises(T.TrajectoryError):
        B.solve(B.shots(base, n=2), [-1.0])
    with pytest.raises(T.TrajectoryError):
        B.impact(B.shots(base, n=2), [100.0, 0.0])


def test_take_selects_shots(varied):
    sh, singles = varied
    sub = sh.take(np.array([5, 1]))
    rows = B.solve(sub, RANGES)
    compare(rows, 0, T.solve(singles[5], RANGES, events=False), "shot 5 of a subset")
    compare(rows, 1, T.solve(singles[1], RANGES, events=False), "shot 1 of a subset")
