"""Monte Carlo: the shot model against ``coning table``, the statistics against closed forms, and the CLI."""

import dataclasses
import json
import math
import os
import pty
import select
import subprocess

import numpy as np
import pytest

from coning import cli, table
from coning import montecarlo as M
from coning import profile as P
from coning.units import FOOT, INCH, MILE, MOA, YARD

MPH = MILE / 3600
R = 1000 * YARD


@pytest.fixture(scope="module")
def prof():
    return P.load(None)  # the paper's .308, 10 mph from 9 o'clock: jump and spin drift both apply


def problem(prof, unc=M.Uncertainty(), target=M.Target(10 * INCH, 10 * INCH, True), distance=R, **kw):
    return M.prepare(prof, distance, unc, target, **kw)


def one_shot(pr, unc, **draws):
    h, v = M.impacts(pr, 1, {k: np.array(d, dtype=float) for k, d in draws.items()}, unc)
    return float(h[0]), float(v[0])


# --- the shot model is the range table's ---------------------------------------------------------


def test_no_uncertainty_lands_on_the_aim_point(prof):
    pr = problem(prof, target=M.Target(0.01 * INCH, 0.01 * INCH, True))
    assert pr.corrections[0].applied and pr.corrections[1].applied
    res = M.simulate(pr, 500, seed=1)
    t = res.total
    assert t.hit_probability == 1.0 and t.lost == 0
    assert abs(t.mean_vertical) < 1e-6 and abs(t.mean_horizontal) < 1e-6, (t.mean_vertical, t.mean_horizontal)
    assert t.sd_vertical < 1e-9 and t.sd_horizontal < 1e-9 and t.extreme_spread < 1e-9
    assert res.sources == ()


def test_no_uncertainty_lands_on_the_aim_point_with_the_litz_rules():
    """A profile with no aerodynamic data (estimated from its construction) and Litz's corrections: the
    table holds them, so must every shot."""
    source, text = P.read_text(None)
    data = P.decode(source, text)
    for key in ("geometry", "inertia", "aero"):
        del data["bullet"][key]
    data["corrections"] = {"jump_method": "litz", "drift_method": "litz"}
    bare = P.parse_profile(data, source)
    assert bare.bullet.estimated("geometry") and bare.bullet.estimated("inertia") and bare.bullet.aero is None
    pr = problem(bare, target=M.Target(0.01 * INCH, 0.01 * INCH, True))
    assert [c.method for c in pr.corrections] == ["litz", "litz"]
    t = M.simulate(pr, 200, seed=1).total
    assert t.hit_probability == 1.0
    assert abs(t.mean_vertical) < 1e-6 and abs(t.mean_horizontal) < 1e-6, (t.mean_vertical, t.mean_horizontal)


@pytest.mark.parametrize("wind_mph", [7.0, 13.0])
def test_a_wind_error_moves_the_impact_as_the_table_says(prof, wind_mph):
    """A shot in a 7 or 13 mph wind, holding for the profile's 10 mph: it lands where the two range
    tables (jump and spin drift included) differ."""
    unc = M.Uncertainty(wind_speed=1 * MPH)
    pr = problem(prof, unc)
    h, v = one_shot(pr, unc, wind=[wind_mph - 10.0])
    held = table.build(prof, [R]).rows[0]
    real = table.build(dataclasses.replace(prof, wind=dataclasses.replace(prof.wind, speed=wind_mph * MPH)), [R]).rows[
        0
    ]
    assert v == pytest.approx(-(real.drop - held.drop), abs=1e-4 * INCH), (
        f"vertical {v / INCH:.5f} in vs {-(real.drop - held.drop) / INCH:.5f} in"
    )
    assert h == pytest.approx(real.windage - held.windage, abs=1e-4 * INCH), (
        f"horizontal {h / INCH:.5f} in vs {(real.windage - held.windage) / INCH:.5f} in"
    )
    assert real.jump != held.jump  # the jump did change with the wind


def test_a_range_error_is_the_table_at_the_true_range(prof):
    """Holding for 1000 yd on a target at 1020 yd: the drop and windage of the 1020 yd row, less the hold
    line d tan(hold) (within the 0.01 in step error of the per-shot grid)."""
    unc = M.Uncertainty(range=10 * YARD)
    pr = problem(prof, unc)
    h, v = one_shot(pr, unc, range=[2.0])
    rows = table.build(prof, [R, R + 20 * YARD]).rows
    d = R + 20 * YARD
    want_v = -rows[1].drop + d * math.tan(rows[0].elevation)
    want_h = rows[1].windage + d * math.tan(rows[0].windage_dial)
    assert abs(v - want_v) < 0.01 * INCH, f"vertical {v / INCH:.4f} in vs {want_v / INCH:.4f} in"
    assert abs(h - want_h) < 0.01 * INCH, f"horizontal {h / INCH:.4f} in vs {want_h / INCH:.4f} in"


def test_a_slow_shot_drops_more(prof):
    unc = M.Uncertainty(muzzle_velocity=10 * FOOT)
    pr = problem(prof, unc, jump=False, spin_drift=False)
    h, v = one_shot(pr, unc, mv=[-1.0])
    slow = dataclasses.replace(
        prof, rifle=dataclasses.replace(prof.rifle, muzzle_velocity=prof.rifle.muzzle_velocity - 10 * FOOT)
    )
    # The rifle stays zeroed for the nominal load, so compare with the slow load's own trajectory
    # flown at the nominal zero.
    from coning import solution, trajectory

    row = trajectory.solve(solution.shot(slow), [R], pr.zero, events=False).rows[0]
    held = table.build(prof, [R], jump=False, spin_drift=False).rows[0]
    assert v == pytest.approx(-(row.drop - held.drop), abs=1e-6 * INCH)
    assert v < -3 * INCH  # about 0.37 in per ft/s at 1000 yd


# --- statistics against closed forms -------------------------------------------------------------


def test_aiming_error_is_rayleigh(prof):
    """Aim error only: impacts are a circular normal of SD d*sigma, so a circle of radius a is hit with
    1 - exp(-a^2 / 2 s^2) and a W x H rectangle with erf(W/2 s sqrt2) erf(H/2 s sqrt2)."""
    sigma = 0.5 * MOA
    unc = M.Uncertainty(aim=sigma)
    s = R * sigma
    n = 40_000
    for tgt, want in [
        (M.Target(10 * INCH, 10 * INCH, True), 1 - math.exp(-((5 * INCH) ** 2) / (2 * s * s))),
        (
            M.Target(6 * INCH, 12 * INCH, False),
            math.erf(3 * INCH / (s * math.sqrt(2))) * math.erf(6 * INCH / (s * math.sqrt(2))),
        ),
    ]:
        d = M.simulate(problem(prof, unc, target=tgt), n, seed=11, sources=False).total
        assert abs(d.hit_probability - want) < 4 * d.hit_probability_se, (
            f"hit {d.hit_probability:.4f} vs {want:.4f} ({(d.hit_probability - want) / d.hit_probability_se:+.1f} SE)"
        )
        for got in (d.sd_vertical, d.sd_horizontal):
            assert got == pytest.approx(s, rel=4 / math.sqrt(2 * n)), f"SD {got / INCH:.3f} in vs {s / INCH:.3f} in"
        assert abs(d.mean_vertical) < 4 * s / math.sqrt(n) and abs(d.mean_horizontal) < 4 * s / math.sqrt(n)


def test_accumulator_matches_numpy_over_chunks():
    rng = np.random.default_rng(5)
    h, v = rng.normal(3.0, 0.2, 10_001), rng.normal(-1.0, 0.05, 10_001)
    acc = M._Accumulator(M.Target(0.4, 0.4, True))
    for a in range(0, h.size, 3000):
        acc.add(h[a : a + 3000], v[a : a + 3000])
    d = acc.result()
    assert d.mean_horizontal == pytest.approx(h.mean(), rel=1e-12)
    assert d.mean_vertical == pytest.approx(v.mean(), rel=1e-12)
    assert d.sd_horizontal == pytest.approx(h.std(ddof=1), rel=1e-9)
    assert d.sd_vertical == pytest.approx(v.std(ddof=1), rel=1e-9)
    assert d.hits == int(((h * h + v * v) <= 0.04).sum())


@pytest.mark.parametrize("shape", ["cloud", "line", "curve", "same"])
def test_extreme_spread(shape):
    rng = np.random.default_rng(2)
    t = rng.uniform(-1, 1, 1500)
    pts = {
        "cloud": rng.normal(size=(1500, 2)) * [3.0, 1.0],
        "line": np.column_stack([t, 0.3 * t]),
        "curve": np.column_stack([t, t * t]),
        "same": np.ones((1500, 2)),
    }[shape]
    brute = max(float(np.sqrt(((pts - p) ** 2).sum(axis=1)).max()) for p in pts)
    got = M._diameter(M._extremes(pts))
    assert got <= brute + 1e-12
    assert got >= brute * (1 - 4e-5), f"{shape}: {got} vs {brute}"


# --- reproducibility and the share of each source ------------------------------------------------

FULL = M.Uncertainty(
    muzzle_velocity=10 * FOOT,
    bc=0.02,
    wind_speed=2 * MPH,
    wind_direction=math.radians(10),
    range=10 * YARD,
    aim=0.5 * MOA,
)


@pytest.fixture(scope="module")
def full_run(prof):
    return M.simulate(problem(prof, FULL), 6000, seed=42, source_shots=3000)


def test_seeded_runs_repeat_and_do_not_depend_on_the_chunk(prof, full_run):
    again = M.simulate(problem(prof, FULL), 6000, seed=42, source_shots=3000, chunk=1700)
    for a, b in zip(
        [again.total] + [s.dispersion for s in again.sources],
        [full_run.total] + [s.dispersion for s in full_run.sources],
    ):
        assert (a.shots, a.hits, a.lost) == (b.shots, b.hits, b.lost)
        for f in ("mean_vertical", "mean_horizontal", "sd_vertical", "sd_horizontal", "extreme_spread"):
            assert getattr(a, f) == pytest.approx(getattr(b, f), rel=1e-9, abs=1e-12), f  # summation order only
    other = M.simulate(problem(prof, FULL), 6000, seed=43, sources=False).total
    assert other.sd_vertical != full_run.total.sd_vertical


def test_shares(prof, full_run):
    shares = {s.source: s for s in full_run.sources}
    assert set(shares) == set(M.SOURCES)
    assert sum(s.share for s in shares.values()) == pytest.approx(1.0, abs=1e-12)
    assert sum(s.share_vertical for s in shares.values()) == pytest.approx(1.0, abs=1e-12)
    assert max(shares, key=lambda k: shares[k].share_horizontal) == "wind"
    # A source alone is the run with only that uncertainty, on the same draws.
    pr = dataclasses.replace(full_run.problem, uncertainty=FULL.only("mv"))
    assert M.simulate(pr, 3000, seed=42, sources=False).total == shares["mv"].dispersion
    # Independent sources: their variances add up to the combined run's, to sampling error.
    var = sum(s.dispersion.sd_vertical**2 + s.dispersion.sd_horizontal**2 for s in shares.values())
    total = full_run.total.sd_vertical**2 + full_run.total.sd_horizontal**2
    assert var == pytest.approx(total, rel=0.1), f"sum of variances {var:.3e} vs combined {total:.3e}"


def test_lost_shots_are_misses(prof):
    unc = M.Uncertainty(muzzle_velocity=40 * FOOT)
    pr = problem(prof, unc, target=M.Target(100 * INCH, 100 * INCH, True))
    pr = dataclasses.replace(pr, base=dataclasses.replace(pr.base, min_velocity=pr.nominal.velocity - 10 * FOOT))
    d = M.simulate(pr, 4000, seed=3, sources=False).total
    assert 0 < d.lost < d.shots
    assert d.hits <= d.shots - d.lost
    assert d.hit_probability == d.hits / d.shots
    slow = dataclasses.replace(pr, base=dataclasses.replace(pr.base, min_velocity=5000 * FOOT))
    with pytest.raises(Exception, match="no shot reaches"):
        M.simulate(slow, 100, seed=3, sources=False)


# --- the command ---------------------------------------------------------------------------------


def run(capsys, *args):
    try:
        code = cli.main(list(args))
    except SystemExit as exc:
        code = exc.code
    out = capsys.readouterr()
    return code, out.out, out.err


def test_json_contract(capsys):
    code, out, err = run(
        capsys,
        "montecarlo",
        "--range",
        "600yd",
        "--shots",
        "3000",
        "--mv-sd",
        "10",
        "--wind-sd",
        "1.5",
        "--target",
        "12x18in",
        "--seed",
        "7",
        "--format",
        "json",
    )
    assert code == 0, err
    doc = json.loads(out)
    for key in (
        "hit_probability",
        "mean_vertical_in",
        "mean_horizontal_in",
        "sd_vertical_in",
        "sd_horizontal_in",
        "shots",
        "extreme_spread_in",
        "seed",
        "sources",
    ):
        assert key in doc
    assert doc["shots"] == 3000 and doc["seed"] == 7 and doc["range_yd"] == pytest.approx(600)
    assert doc["target"] == {"shape": "rectangle", "text": "12x18in", "width_in": 12.0, "height_in": 18.0}
    assert [s["source"] for s in doc["sources"]] == ["mv", "wind"]
    assert 0 < doc["hit_probability"] < 1
    code, out2, _ = run(
        capsys,
        "montecarlo",
        "--range",
        "600yd",
        "--shots",
        "3000",
        "--mv-sd",
        "10",
        "--wind-sd",
        "1.5",
        "--target",
        "12x18in",
        "--seed",
        "7",
        "--format",
        "json",
    )
    assert json.loads(out2) == doc


def test_metric_keys_and_bare_numbers(capsys):
    code, out, err = run(
        capsys,
        "montecarlo",
        "--units",
        "metric",
        "--range",
        "548.64",
        "--shots",
        "2000",
        "--mv-sd",
        "3.048",
        "--target",
        "25.4",
        "--seed",
        "7",
        "--format",
        "json",
        "--no-sources",
    )
    assert code == 0, err
    met = json.loads(out)
    code, out, err = run(
        capsys,
        "montecarlo",
        "--range",
        "600",
        "--shots",
        "2000",
        "--mv-sd",
        "10",
        "--target",
        "10",
        "--seed",
        "7",
        "--format",
        "json",
        "--no-sources",
    )
    imp = json.loads(out)
    for key in ("mean_vertical", "mean_horizontal", "sd_vertical", "sd_horizontal"):
        assert met[f"{key}_cm"] == pytest.approx(imp[f"{key}_in"] * 2.54, abs=2e-3)
    assert met["hit_probability"] == imp["hit_probability"]
    assert met["target"]["diameter_cm"] == pytest.approx(25.4)


def test_table_output(capsys):
    code, out, err = run(
        capsys,
        "montecarlo",
        "--range",
        "800yd",
        "--shots",
        "2000",
        "--aim-sd",
        "1in",
        "--bc-sd",
        "0.004",
        "--wind-dir-sd",
        "1oclock",
        "--range-sd",
        "5",
        "--seed",
        "1",
    )
    assert code == 0, err
    assert "hit probability" in out and "ballistic coefficient" in out and "aiming" in out
    assert "seed 1" in out and "nan" not in out.lower()
    assert "0.1194 MOA" in out  # 1 in at 800 yd


@pytest.mark.parametrize(
    "args, flag",
    [
        (["--shots", "0"], "--shots"),
        (["--target", "0in"], "--target"),
        (["--target", "big"], "--target"),
        (["--target", "1x2x3in"], "--target"),
        (["--mv-sd", "-3"], "--mv-sd"),
        (["--mv-sd", "fast"], "--mv-sd"),
        (["--mv-sd", "900"], "--mv-sd"),
        (["--bc-sd", "x"], "--bc-sd"),
        (["--bc-sd", "40%"], "--bc-sd"),
        (["--wind-sd", "3 parsecs"], "--wind-sd"),
        (["--wind-dir-sd", "north"], "--wind-dir-sd"),
        (["--range-sd", "300"], "--range-sd"),
        (["--aim-sd", "3 furlongs"], "--aim-sd"),
        (["--seed", "-1"], "--seed"),
        (["--jump-method", "guess"], "--jump-method"),
    ],
)
def test_bad_flags_name_the_flag(capsys, args, flag):
    code, out, err = run(capsys, "montecarlo", "--range", "600", "--shots", "100", *args)
    assert code == 2 and out == ""
    assert err.startswith("coning: error: ") and flag in err and "Traceback" not in err, err


@pytest.mark.parametrize("rng", [None, "5yd", "100,200"])
def test_bad_range(capsys, rng):
    code, out, err = run(capsys, "montecarlo", *(["--range", rng] if rng else []), "--shots", "10")
    assert code == 2 and "--range" in err and "Traceback" not in err, err


def _in_terminal(args, env):
    """Run with stderr on a pseudo-terminal: (return code, stdout, what the terminal saw)."""
    from conftest import _command

    primary, secondary = pty.openpty()
    try:
        proc = subprocess.Popen(_command() + args, stdout=subprocess.PIPE, stderr=secondary, env=env)
        os.close(secondary)
        seen = b""
        while select.select([primary], [], [], 60)[0]:
            try:
                chunk = os.read(primary, 4096)
            except OSError:  # the child closed the terminal
                break
            if not chunk:
                break
            seen += chunk
        out, _ = proc.communicate(timeout=60)
    finally:
        os.close(primary)
    return proc.returncode, out, seen


def test_progress_bar_only_on_a_terminal(tmp_path):
    """stderr a terminal: a progress bar (here with no delay); a pipe or --quiet: nothing on stderr."""
    from conftest import _command

    args = ["montecarlo", "--range", "600", "--shots", "20000", "--mv-sd", "5", "--seed", "1", "--format", "json"]
    env = dict(os.environ, CONING_PROGRESS_DELAY="0", XDG_CONFIG_HOME=str(tmp_path), COLUMNS="80", TERM="xterm")
    piped = subprocess.run(_command() + args, capture_output=True, text=True, env=env, timeout=60)
    assert piped.returncode == 0 and piped.stderr == ""
    code, out, seen = _in_terminal(args, env)
    assert code == 0 and b"shots" in seen, seen[:300]
    assert json.loads(out)["shots"] == 20000  # stdout stays clean JSON
    code, out, seen = _in_terminal(["--quiet"] + args, env)
    assert code == 0 and seen == b"" and json.loads(out)["shots"] == 20000


# --- a wind-speed SD without a wind direction (issue 23 item 4) ------------------------------------


def _calm(direction: str | None):
    """The M118LR profile calm, with its [wind] from as given (None: no direction at all)."""
    source, text = P.read_text("m118lr-175")
    data = P.decode(source, text)
    data["wind"] = {"speed": "0 mph"} if direction is None else {"speed": "0 mph", "from": direction}
    return P.parse_profile(data, source)


def test_a_wind_sd_without_a_direction_is_a_crosswind_error():
    """Calm and no direction: the speed error is a crosswind from 9 o'clock (stated), not along the head wind a
    missing direction defaults to (which gave 0.00 mil horizontal and a 100 % hit at 1000 yd)."""
    unc = M.Uncertainty(wind_speed=2 * MPH)
    target = M.Target(10 * INCH, 10 * INCH, True)
    bare = M.prepare(_calm(None), R, unc, target)
    nine = M.prepare(_calm("9 oclock"), R, unc, target)
    head = M.prepare(_calm("12 oclock"), R, unc, target)
    assert not bare.wind_error_from_stated and bare.wind_error_from == pytest.approx(1.5 * math.pi)
    assert nine.wind_error_from_stated and head.wind_error_from_stated
    t_bare, t_nine = M.simulate(bare, 4000, seed=3).total, M.simulate(nine, 4000, seed=3).total
    assert t_bare.sd_horizontal == pytest.approx(t_nine.sd_horizontal, rel=1e-9)
    # The windage is close to linear in the crosswind: SD = |windage of a 2 mph crosswind| within 3 %.
    windy = _calm("9 oclock")
    windy = dataclasses.replace(windy, wind=dataclasses.replace(windy.wind, speed=2 * MPH))
    row = table.build(windy, [R], jump=False, spin_drift=False).rows[0]
    assert t_bare.sd_horizontal == pytest.approx(abs(row.windage), rel=0.03)
    assert t_bare.sd_horizontal > 0.3 * MOA * R  # about 0.4 mil, not 0
    t_head = M.simulate(head, 4000, seed=3).total  # stated as a head wind: it says so, and moves no shot sideways
    assert t_head.sd_horizontal < 0.02 * t_bare.sd_horizontal


def test_the_output_states_the_wind_sd_direction(capsys, tmp_path):
    path = tmp_path / "calm.toml"
    source, text = P.read_text("m118lr-175")
    path.write_text(text.split("[wind]")[0])
    args = ["montecarlo", str(path), "--range", "1000yd", "--wind-sd", "2", "--shots", "2000", "--seed", "1"]
    code, out, err = run(capsys, *args, "--no-sources")
    assert code == 0, err
    assert "wind-speed SD as a crosswind from 9 o'clock (270°): the profile gives no wind" in out
    code, out, err = run(capsys, *args, "--format", "json")
    doc = json.loads(out)["uncertainty"]
    assert (doc["wind_sd_from_clock"], doc["wind_sd_from_deg"], doc["wind_sd_from_stated"]) == (9.0, 270.0, False)
    assert "crosswind from 9 o'clock" in doc["wind_sd_direction"]
    code, out, err = run(capsys, *args, "--wind-from", "3oclock", "--format", "json")
    doc = json.loads(out)["uncertainty"]
    assert (doc["wind_sd_from_clock"], doc["wind_sd_from_stated"]) == (3.0, True)
    assert doc["wind_sd_direction"] == "wind-speed SD along the wind from 3 o'clock (90°)"
