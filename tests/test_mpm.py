"""The modified point mass (MEB ch. 9) against PRODAS, the project's 6-DoF and McCoy's P G/M."""

import math
from dataclasses import replace

import pytest

from coning import aero, drift, mpm, profile, simulation, solution, stability, trajectory
from coning.units import FOOT, INCH, YARD

PRODAS_M118_1000 = 9.54  # in, the 6-DoF (PRODAS) spin drift of M118LR at 1000 yd quoted in the paper


def _fly(p, ranges, **kw):
    m = solution.muzzle(p)
    return mpm.solve(
        kw.pop("shot", None) or solution.shot(p, wind=False),
        solution.model(p),
        ranges,
        spin0=m.spin,
        twist_sign=p.rifle.twist_sign,
        **kw,
    )


@pytest.fixture(scope="module")
def m118():
    return profile.load("m118lr-175")


@pytest.fixture(scope="module")
def m118_flight(m118):
    return _fly(m118, [r * YARD for r in range(100, 1001, 100)])


def test_yaw_of_repose_is_mccoys_p_g_over_m():
    """Without the lift and Magnus terms the vector form is McCoy's P G/M = (g/V)(1/ω1 + 1/ω2) (MEB Eq 10.83)."""
    p = profile.load(None)
    c = solution.model(p).at(2.5)
    v, rho, spin = 850.0, 1.225, 2800.0
    area = p.bullet.area
    alpha = mpm.yaw_of_repose(
        (v, 0.0, 0.0),
        (0.0, -9.80665, 0.0),
        ix=c.ix,
        spin=2 * math.pi * spin,
        rho=rho,
        area=area,
        diameter=p.bullet.diameter,
        cm_alpha=c.cm_alpha,
        lift_per_rad=0.0,
        magnus_per_rad=0.0,
    )
    sg = aero.linear_sg(c.ix, c.iy, spin, rho, area, p.bullet.diameter, v, c.cm_alpha)
    f1, f2 = stability.epicyclic_frequencies(spin, c.ix, c.iy, sg)
    assert alpha[2] == pytest.approx(drift.mccoy_yaw_of_repose(9.80665, f1, f2, v), rel=1e-12)
    assert alpha[0] == 0.0 and alpha[1] == 0.0, "gravity alone: the nose sits to the right, level"


def test_yaw_of_repose_solves_its_own_acceleration():
    """The exact solution satisfies α = K (du/dt × u) with du/dt including the lift and Magnus it makes."""
    u, g = (700.0, 15.0, 2.0), (0.0, -9.8, 0.0)
    kw = dict(ix=7e-8, spin=15000.0, rho=1.1, area=4.8e-5, diameter=7.8e-3, cm_alpha=2.9)
    lift, magnus = 40.0, 3.0
    a = mpm.yaw_of_repose(u, g, lift_per_rad=lift, magnus_per_rad=magnus, **kw)
    v2 = sum(x * x for x in u)
    k = 2 * kw["ix"] * kw["spin"] / (kw["rho"] * kw["area"] * kw["diameter"] * v2 * v2 * kw["cm_alpha"])
    cross = lambda p, q: (p[1] * q[2] - p[2] * q[1], p[2] * q[0] - p[0] * q[2], p[0] * q[1] - p[1] * q[0])  # noqa: E731
    ua = cross(u, a)
    acc = tuple(gi + lift * ai + magnus * ci for gi, ai, ci in zip(g, a, ua))
    expect = tuple(k * x for x in cross(acc, u))
    for got, want in zip(a, expect):
        assert got == pytest.approx(want, rel=1e-10, abs=1e-15)


def test_m118lr_spin_drift_against_prodas(m118_flight):
    sd = m118_flight.rows[-1].windage / INCH
    gap = sd / PRODAS_M118_1000 - 1
    assert abs(gap) < 0.05, f"MPM SD(1000 yd) {sd:.3f} in vs PRODAS 9.54 in ({gap:+.2%})"


def test_m118lr_spin_drift_against_the_6dof(m118, m118_flight):
    """The same bullet, aerodynamic model, drag and air in the rigid-body 6-DoF (``coning simulate``)."""
    v = simulation.validate(replace(m118, wind=replace(m118.wind, speed=0.0)), to_range=1000 * YARD)
    sd, six = m118_flight.rows[-1].windage / INCH, v.spin_drift / INCH
    gap = sd / six - 1
    assert abs(gap) < 0.03, f"MPM {sd:.3f} in vs 6-DoF {six:.3f} in at 1000 yd ({gap:+.2%})"
    drop_gap = (m118_flight.rows[-1].drop - v.drop_6dof) / INCH
    assert abs(drop_gap) < 0.5, (
        f"MPM drop {m118_flight.rows[-1].drop / INCH:.2f} in vs 6-DoF {v.drop_6dof / INCH:.2f} in ({drop_gap:+.2f} in)"
    )


def test_spin_decays_as_the_spin_damping_says(m118, m118_flight):
    """The MPM's spin against ``stability.spin_history`` along the point-mass path (same Clp, air)."""
    sh = solution.shot(m118, wind=False, step=solution.DENSE_STEP)
    traj = trajectory.solve(sh, [1000 * YARD], m118_flight.elevation, dense=True, events=False)
    airs = trajectory.airs_along(sh, traj.dense)
    spins = stability.spin_history(
        [r.time for r in traj.dense],
        [r.mach * a for r, (_, a) in zip(traj.dense, airs)],
        [r.mach for r in traj.dense],
        [rho for rho, _ in airs],
        solution.model(m118),
        solution.muzzle(m118).spin,
    )
    assert m118_flight.rows[-1].spin == pytest.approx(spins[-1], rel=2e-4)


def test_step_converged(m118, m118_flight):
    fine = _fly(m118, [1000 * YARD], step=4.572).rows[-1]
    assert m118_flight.rows[-1].windage == pytest.approx(fine.windage, abs=0.005 * INCH)
    assert m118_flight.rows[-1].drop == pytest.approx(fine.drop, abs=0.01 * INCH)


def test_drift_falls_with_the_look_angle(m118, m118_flight):
    """g cos θ: the drift falls as the line of sight tilts either way (zeroed level, the same bore angle)."""
    level = m118_flight.rows[-1].windage
    prev = {1: level, -1: level}
    for deg in (15, 30, 45):
        for sign in (1, -1):
            sh = replace(solution.shot(m118, wind=False), look_angle=math.radians(sign * deg))
            sd = _fly(m118, [1000 * YARD], shot=sh, elevation=m118_flight.elevation).rows[-1].windage
            assert 0 < sd < prev[sign], f"{sign * deg}°: SD {sd / INCH:.3f} in, not below {prev[sign] / INCH:.3f}"
            prev[sign] = sd
    at30 = (
        _fly(
            m118,
            [1000 * YARD],
            shot=replace(solution.shot(m118, wind=False), look_angle=math.radians(30)),
            elevation=m118_flight.elevation,
        )
        .rows[-1]
        .windage
    )
    ratio = at30 / level
    assert 0.8 < ratio < 0.95, f"SD at 30° is {ratio:.3f} of level (cos 30° = 0.866 on gravity)"


def test_subsonic_flight_drifts(m118):
    sub = profile.load("m118lr-175", {"rifle.muzzle_velocity": ("--mv", "1050 ft/s")})
    rows = _fly(sub, [100 * YARD, 200 * YARD, 300 * YARD]).rows
    assert rows[0].mach < 1.0
    sds = [r.windage for r in rows]
    assert 0 < sds[0] < sds[1] < sds[2], f"subsonic SD {[round(s / INCH, 3) for s in sds]} in"


def test_left_hand_twist_mirrors(m118, m118_flight):
    lh = profile.load("m118lr-175", {"rifle.twist_direction": ("--twist-direction", "left")})
    rows = _fly(lh, [r * YARD for r in range(100, 1001, 100)]).rows
    for a, b in zip(m118_flight.rows, rows):
        assert a.windage == pytest.approx(-b.windage, rel=1e-12)
        assert a.drop == pytest.approx(b.drop, rel=1e-12)


def test_given_sg_scales_the_yaw_of_repose(m118, m118_flight):
    """α_R ∝ Sg at fixed spin: a measured Sg 10 % above the model's raises the drift about 10 %."""
    up = _fly(m118, [1000 * YARD], sg_scale=1.1).rows[-1].windage
    assert up / m118_flight.rows[-1].windage == pytest.approx(1.1, rel=0.01)


def test_geometry_lift_slope_below_mach_1_2_against_mccoy():
    """The geometry CLα follows McCoy's measured Mach dependence below Mach 1.2 (MEB Table 9.2), scaled to
    the estimate at Mach 1.2. For the paper's bullet it is 16 % above McCoy's measured 1.30-1.75 at every
    subsonic Mach (the estimate is 16 % high at Mach 1.2); held at its Mach-1 value, it was 13-52 % high."""
    g = profile.load(None).bullet.geometry
    measured = {0.0: 1.75, 0.5: 1.63, 0.8: 1.45, 0.9: 1.35, 0.95: 1.30, 1.0: 1.35, 1.1: 1.70, 1.2: 1.90}
    for mach, cla in measured.items():
        got = aero.lift_slope_estimate(g, mach)
        assert got == pytest.approx(cla, rel=0.20), f"CLα({mach}) {got:.3f} vs McCoy {cla} ({got / cla - 1:+.1%})"
    assert aero.lift_slope_estimate(g, 0.95) < aero.lift_slope_estimate(g, 0.5), "the transonic dip"
    assert aero.lift_slope_estimate(g, 1.2 - 1e-9) == pytest.approx(aero.lift_slope_estimate(g, 1.2), rel=1e-6)
    v = 2800 * FOOT
    assert aero.lift_slope_estimate(g, v / 340.294) == pytest.approx(
        1.974 + 0.921 * math.sqrt((v / 340.294) ** 2 - 1) / aero.full_nose_length(g), rel=1e-12
    ), "unchanged above Mach 1.2"


@pytest.mark.parametrize(
    "change",
    [
        {"drag_scale": ((0.8, 1.1), (1.2, 1.1))},  # a trued drag scale
        {"bc_bands": ((0.0, 1.08), (1800 * FOOT, 1.0))},  # Sierra-style bands
        {"gravity": 9.7803253359},  # the equator's normal gravity (WGS-84)
    ],
)
def test_the_mpm_flies_the_point_mass_s_drag_and_gravity(m118, change):
    """The MPM's drop moves with the point mass's when the drag scale, the BC bands or the gravity change
    (the ScF fit divides the one by the other): flown at the same elevation, the MPM's drop changes by the
    point mass's change within a tenth of it (it ignored all three before: its drop did not move)."""
    r = 1000 * YARD
    sh = replace(solution.shot(m118, wind=False), **change)
    e = trajectory.zero_elevation(sh)
    pm = trajectory.solve(sh, [r], e).rows[0].drop
    got = _fly(m118, [r], shot=sh, elevation=e).rows[0].drop
    plain = solution.shot(m118, wind=False)
    base = trajectory.solve(plain, [r], e).rows[0].drop
    mpm_base = _fly(m118, [r], shot=plain, elevation=e).rows[0].drop
    assert abs(pm - base) > 0.002 * abs(base)  # the change is visible in the point mass
    assert abs((got - mpm_base) - (pm - base)) < 0.1 * abs(pm - base)
