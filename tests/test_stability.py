"""Stability, epicyclic rates and coning geometry: docs/physics.md §3 with the paper's bullet."""

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from coning import aero, profile, solution
from coning import stability as S
from coning.errors import ConingError
from coning.units import GRAIN, INCH, LBF, YARD


@pytest.fixture(scope="module")
def paper():
    return profile.load(None)


@pytest.fixture(scope="module")
def muzzle(paper):
    return solution.stability(paper)[0]


def test_paper_numbers(muzzle):
    st = muzzle
    assert st.sg == pytest.approx(1.750, abs=0.0005), f"Sg {st.sg:.4f} vs 1.750"
    assert st.sg_source.startswith("linear theory")
    assert st.ratio == pytest.approx(4.792, abs=0.0005)
    assert st.spin == pytest.approx(2800.0)
    assert st.f2 == pytest.approx(64.97, abs=0.005)
    assert st.f1 == pytest.approx(311.3, abs=0.05)
    assert st.t2 * 1e3 == pytest.approx(15.39, abs=0.005)
    assert st.tn * 1e3 == pytest.approx(4.059, abs=0.0005)
    assert st.qs / LBF == pytest.approx(4.821, abs=0.0005)
    assert st.apex_distance / INCH == pytest.approx(1.475, abs=0.0005), (
        f"D {st.apex_distance / INCH:.4f} in vs 1.475 (the paper's 1.25 does not reproduce)"
    )


def test_eq22_is_low(muzzle):
    """Paper Eq 22 neglects Iy ω2: ~17 % below the linear-theory slow rate (docs/physics.md §3)."""
    assert 1 - muzzle.eq22_f2 / muzzle.f2 == pytest.approx(0.17, abs=0.01)


def test_miller(paper, muzzle):
    assert muzzle.sg_miller == pytest.approx(1.695, abs=0.0005)
    assert aero.miller_sg(
        168 * GRAIN, 0.308 * INCH, 3.98 * 0.308 * INCH, 12 * INCH, 2800 * 0.3048, 288.15, 101325.0
    ) == pytest.approx(1.695, abs=0.001)


def test_mccoy_example_at_2600():
    p = profile.load(None, {"rifle.muzzle_velocity": ("--mv", "2600 ft/s")})
    st = solution.stability(p)[0]
    assert st.sg == pytest.approx(1.70, abs=0.01), f"Sg {st.sg:.3f} vs McCoy's 1.70 (his bullet table is at M 2.5)"


def test_dynamic_stability(muzzle):
    dyn = muzzle.dynamic
    assert dyn.sd == pytest.approx(-0.03, abs=0.005), f"Sd {dyn.sd:.4f} vs the paper's about -0.03"
    assert not dyn.stable
    assert "dynamically unstable" in muzzle.verdict


def test_geometry_estimates(paper):
    g = paper.bullet.geometry
    assert aero.full_nose_length(g) == pytest.approx(2.639, abs=0.0005)
    ratio = aero.inertia_ratio_estimate(g, paper.bullet.mass, paper.bullet.diameter, paper.bullet.length_cal)
    assert ratio == pytest.approx(7.775, abs=0.0005)
    cla = aero.lift_slope_estimate(g, 2800 * 0.3048 / 340.294)
    assert cla * math.sqrt(0.2720 / 0.218) == pytest.approx(3.1015, abs=0.0005)


def test_sources_fall_back(paper):
    """Without measured data, the model says which estimate each coefficient came from."""
    import dataclasses

    b = dataclasses.replace(paper.bullet, inertia=None, aero=None)
    m = aero.build(b, paper.rifle.twist, 853.44, 1.225, 288.15, 101325.0, 340.294)
    c = m.at(2.5)
    assert c.sources["cd0"].startswith("drag model")
    assert c.sources["cl_alpha"] == aero.SRC_GEOMETRY
    assert c.sources["cm_alpha"].startswith("backed out from Miller")
    assert "geometry estimate of Iy/Ix" in c.sources["iy"]
    bare = dataclasses.replace(b, geometry=None)
    with pytest.raises(aero.AeroInputError, match=r"\[bullet.inertia\]"):
        aero.build(bare, paper.rifle.twist, 853.44, 1.225, 288.15, 101325.0, 340.294)


def test_sg_override(paper):
    st = solution.stability(paper, sg=2.2)[0]
    assert st.sg == 2.2 and st.sg_source == "given (a measured Sg)"
    assert st.ratio == pytest.approx(S.stability_ratio(2.2))


def test_along_trajectory(paper, muzzle):
    st, row = solution.stability(paper, at_range=600 * YARD)
    assert row.range == pytest.approx(600 * YARD)
    assert st.spin < muzzle.spin  # spin decays with Clp
    assert st.sg > muzzle.sg  # and velocity falls faster: Sg grows downrange


@given(sg=st.floats(1.0001, 50))
def test_ratio_inverts(sg):
    r = S.stability_ratio(sg)
    assert S.sg_from_ratio(r) == pytest.approx(sg, rel=1e-9)


@given(spin=st.floats(500, 6000), sg=st.floats(1.01, 20))
def test_frequencies_match_linear_theory(spin, sg):
    ix, iy = 7.2e-8, 5.4e-7
    f1, f2 = S.epicyclic_frequencies(spin, ix, iy, sg)
    assert f1 + f2 == pytest.approx(ix / iy * spin, rel=1e-12)
    # linear theory: f1 f2 = (f1 + f2)^2 / (4 Sg)
    assert f1 * f2 == pytest.approx((f1 + f2) ** 2 / (4 * sg), rel=1e-9)


@given(spin=st.floats(1000, 5000), rho=st.floats(0.8, 1.4), k=st.floats(1.01, 2))
def test_sg_grows_with_spin_and_falls_with_density(spin, rho, k):
    args = dict(ix=7.2e-8, iy=5.4e-7, area=4.8e-5, diameter=0.0078, velocity=850.0, cm_alpha=2.56)
    base = aero.linear_sg(spin=spin, rho=rho, **args)
    assert aero.linear_sg(spin=spin * k, rho=rho, **args) > base
    assert aero.linear_sg(spin=spin, rho=rho * k, **args) < base


def test_unstable_is_an_error(paper):
    with pytest.raises(ConingError, match="unstable"):
        solution.stability(paper, sg=0.9)


# --- dynamic stability along the flight (issue 25) ------------------------------------------------


def test_the_papers_bullet_is_dynamically_unstable_along_the_flight():
    """MEB ch. 10 with McCoy's table: T < 0 from the muzzle (kx⁻² CMpα -3.0 against CLα 2.85 at Mach 2.5),
    Sd ≈ -0.03 there and negative all the way to the transonic range; the slow mode grows about ×1300 by
    Mach 1.2 (issue 25's audit), here by the trapezoid of λ_slow over the flight."""
    p = profile.load("paper-308-168")
    rows = solution.dynamic_along(p, [r * YARD for r in (100, 400, 800, 900)])
    assert [round(r.range / YARD) for r in rows] == [0, 100, 400, 800, 900]  # the muzzle always
    assert rows[0].sd == pytest.approx(-0.03, abs=0.005) and rows[0].growth == 1.0
    assert all(not r.stable and r.sd < 0 for r in rows)
    assert all(r.slow_rate > 0 and r.fast_rate < 0 for r in rows)
    at_800 = rows[3]
    assert at_800.mach == pytest.approx(1.2, abs=0.02)
    assert 700 < at_800.growth < 2000, f"×{at_800.growth:.0f} by Mach {at_800.mach:.2f}"
    assert [r.growth for r in rows] == sorted(r.growth for r in rows)


def test_the_m118lr_is_not_flagged():
    """Without the pitch damping and the Magnus moment linear theory cannot tell: no rows, no warning."""
    from coning import table

    p = profile.load("m118lr-175")
    assert not solution.dynamic_along(p, p.table.ranges)
    rt = table.build(p)
    assert rt.dynamic == () and not any("dynamically unstable" in n for n in rt.notes)


def test_the_warning_in_table_card_drift_and_stability(capsys):
    from coning import cli

    for args in (["table"], ["card"], ["drift"], ["stability"], ["stability", "--at", "800yd"]):
        assert cli.main([*args, "paper-308-168"]) == 0
        text = " ".join(capsys.readouterr().out.split())
        assert "WARNING dynamically unstable from" in text, args
        assert "Magnus moment" in text, args
    assert cli.main(["stability", "m118lr-175"]) == 0
    assert "WARNING dynamically unstable" not in capsys.readouterr().out
