"""Maximum point-blank range (``coning.pbr``) against a trajectory flown independently in this file."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from coning import drag, pbr
from coning import profile as P
from coning import units as U

TOL = 0.05 * U.INCH  # the check: apex at +r and the far crossing at -r within 0.05 in
R_AIR, GAMMA, G = 287.05287, 1.4, 9.80665


class Independent:
    """A time-stepped RK4 of dv/dt = -(rho S i CD(M) / 2m) |v| v + g in a level frame, written from the
    equation alone (dry air as an ideal gas at the firing point; the project's solver steps in range)."""

    def __init__(self, prof):
        b, rf, air = prof.bullet, prof.rifle, prof.air
        assert air.humidity == 0 and b.drag_model == "G7"
        self.rho = air.pressure / (R_AIR * air.temperature)
        self.a = math.sqrt(GAMMA * R_AIR * air.temperature)
        self.mach, self.cd = (np.asarray(v, float) for v in drag.standard_table("G7"))
        self.i = (b.mass / b.diameter**2) / b.bc
        self.k = self.rho * math.pi * b.diameter**2 / 4 * self.i / (2 * b.mass)
        self.v0, self.sight = rf.muzzle_velocity, rf.sight_height

    def _acc(self, vx, vy):
        v = math.hypot(vx, vy)
        c = self.k * float(np.interp(v / self.a, self.mach, self.cd)) * v
        return -c * vx, -c * vy - G

    def path(self, elevation: float, stop: float, dt: float = 2e-4):
        """(x, y) samples every dt until x passes stop; y above the sight line."""
        x, y, vx, vy = 0.0, -self.sight, self.v0 * math.cos(elevation), self.v0 * math.sin(elevation)
        xs, ys = [x], [y]
        while x < stop:
            a1 = self._acc(vx, vy)
            a2 = self._acc(vx + 0.5 * dt * a1[0], vy + 0.5 * dt * a1[1])
            a3 = self._acc(vx + 0.5 * dt * a2[0], vy + 0.5 * dt * a2[1])
            a4 = self._acc(vx + dt * a3[0], vy + dt * a3[1])
            x += dt * (vx + dt / 6 * (a1[0] + a2[0] + a3[0]))
            y += dt * (vy + dt / 6 * (a1[1] + a2[1] + a3[1]))
            vx += dt / 6 * (a1[0] + 2 * a2[0] + 2 * a3[0] + a4[0])
            vy += dt / 6 * (a1[1] + 2 * a2[1] + 2 * a3[1] + a4[1])
            xs.append(x)
            ys.append(y)
        return np.array(xs), np.array(ys)

    def height(self, elevation: float, at: float) -> float:
        xs, ys = self.path(elevation, at)
        return float(np.interp(at, xs, ys))

    def zero(self, at: float) -> float:
        """The elevation that puts the path on the sight line at ``at``, by bisection."""
        lo, hi = 0.0, 0.02
        for _ in range(50):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if self.height(mid, at) < 0 else (lo, mid)
        return 0.5 * (lo + hi)


@pytest.fixture(scope="module")
def paper():
    return P.load("paper-308-168")


@pytest.mark.parametrize("vital_in", [4.0, 6.0, 10.0])
def test_zero_puts_the_apex_at_plus_r_and_leaves_the_zone_at_minus_r(paper, vital_in):
    res = pbr.point_blank(paper, vital_in * U.INCH)
    r = vital_in / 2 * U.INCH
    ind = Independent(paper)
    elevation = ind.zero(res.zero_range)
    xs, ys = ind.path(elevation, res.max_range + 10.0)
    apex = ys.max()
    assert abs(apex - r) < TOL, (
        f"apex {apex / U.INCH:.4f} in, not +{r / U.INCH:.2f} in (off by {(apex - r) / U.INCH:+.4f})"
    )
    at_max = float(np.interp(res.max_range, xs, ys))
    assert abs(at_max + r) < TOL, f"at the point-blank range {at_max / U.INCH:.4f} in, not -{r / U.INCH:.2f} in"
    near = float(np.interp(res.near_zero, xs, ys))
    assert abs(near) < TOL, f"at the near zero the path is {near / U.INCH:+.4f} in off the sight line"
    assert abs(xs[ys.argmax()] - res.apex_range) < 2 * U.YARD  # a flat top: its range is loosely defined
    # the library's own numbers agree with themselves
    assert res.apex_height == pytest.approx(r, abs=1e-6) and res.far_zero == res.zero_range
    assert 0 < res.near_zero < res.apex_range < res.far_zero < res.max_range
    assert res.min_range == 0.0  # a 1.5 in sight height is inside each of these zones


def test_the_zero_is_the_best_one(paper):
    """A zero a little farther puts the apex above the zone; a little nearer loses point-blank range."""
    vital = 6 * U.INCH
    res = pbr.point_blank(paper, vital)
    shot = pbr._level_still(paper)
    farther = pbr._trial(shot, res.zero_range + 5 * U.YARD)[0]
    assert pbr._apex(shot, farther, res.zero_range + 5 * U.YARD)[1] > vital / 2 + 0.05 * U.INCH
    ind = Independent(paper)
    nearer = ind.zero(res.zero_range - 5 * U.YARD)
    xs, ys = ind.path(nearer, res.max_range + 10)
    crossing = xs[np.argmax((xs > res.zero_range) & (ys < -vital / 2))]
    assert crossing < res.max_range - 1 * U.YARD


def test_sight_height_above_half_the_zone_starts_the_zone_later(paper):
    high = replace(paper, rifle=replace(paper.rifle, sight_height=2.5 * U.INCH))
    res = pbr.point_blank(high, 4 * U.INCH)
    assert res.min_range > 0
    ind = Independent(high)
    elevation = ind.zero(res.zero_range)
    assert ind.height(elevation, res.min_range) == pytest.approx(-2 * U.INCH, abs=TOL)


@settings(max_examples=25, deadline=None)
@given(st.floats(1.0, 24.0), st.floats(0.01, 12.0))
def test_a_larger_vital_zone_never_gives_a_shorter_range(vital_in, more_in):
    prof = P.load("paper-308-168")
    small = pbr.point_blank(prof, vital_in * U.INCH)
    large = pbr.point_blank(prof, (vital_in + more_in) * U.INCH)
    # the crossings are exact to crossings.XTOL (0.1 mm): that is the only slack
    assert large.max_range >= small.max_range - 1e-3, (vital_in, more_in, small.max_range, large.max_range)


@pytest.mark.parametrize("vital", [0.0, -0.1, math.nan, 2.0])
def test_bad_vital_zone(paper, vital):
    from coning.errors import InputError

    with pytest.raises(InputError, match="vital zone"):
        pbr.point_blank(paper, vital)


def test_a_compass_wind_is_not_listed_by_the_calm_pbr(coning, tmp_path):
    """A profile whose wind is a true bearing (wind.reference = "compass", [site] azimuth): pbr flies no wind,
    so neither its text nor its JSON states the bearing (it was a traceback on the missing azimuth)."""
    text = P.read_text("m118lr-175")[1].replace(
        '[wind]\nspeed = "0 mph"\nfrom = "9 oclock"',
        '[wind]\nreference = "compass"\nspeed = "10 mph"\nfrom = "250 deg"\n\n[site]\nazimuth = "340 deg"',
    )
    assert 'reference = "compass"' in text
    (tmp_path / "compass.toml").write_text(text, encoding="utf-8")
    p = coning("pbr", str(tmp_path / "compass.toml"), "--vital", "6in")
    assert p.returncode == 0, p.stderr
    assert "true" not in p.stdout and "no wind" in p.stdout
    p = coning("pbr", str(tmp_path / "compass.toml"), "--vital", "6in", "--format", "json")
    assert p.returncode == 0, p.stderr
    import json

    assert json.loads(p.stdout)["conditions"]["wind_from_true_deg"] is None
