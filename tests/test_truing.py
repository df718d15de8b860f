"""Truing (issue 14): round trips through `coning table`, coverage of the fit's standard errors, refusals,
and the [truing] section kept, applied, stated and removed. In-process: ``cli.main`` and the library."""

from __future__ import annotations

import json
import math
import tomllib

import numpy as np
import pytest

from coning import profile as P
from coning import truing as T
from coning import units as U
from support import run

PROFILE = "6.5cm-140-eldm"  # MV 2710 ft/s, G7 BC 0.326 (bundled); Mach 1.2 near 1140 yd
TRUE_MV = 2650.0  # ft/s: the "real" rifle, 60 ft/s slower than the box
RANGES = (300, 500, 700, 900, 1000)


@pytest.fixture(autouse=True)
def home(tmp_path, monkeypatch):
    """Every test a user with an empty profile folder of their own."""
    monkeypatch.setenv("XDG_CONFIG_HOME", str(tmp_path / "config"))
    monkeypatch.setenv("NO_COLOR", "1")
    return tmp_path


def run_json(*args) -> dict:
    code, out, err = run(*args, "--format", "json")
    assert code == 0, err
    return json.loads(out)


def table_mils(*args, ranges=RANGES) -> dict[float, float]:
    doc = run_json("table", *args, "--range", ",".join(str(r) for r in ranges))
    return {row["range_yd"]: row["elevation_mil"] for row in doc["rows"]}


def copy_profile(tmp_path, name=PROFILE) -> str:
    """A user's own file of a bundled profile."""
    source, text = P.read_text(name)
    path = tmp_path / f"{name}-mine.toml"
    path.write_text(text, encoding="utf-8")
    return str(path)


# --- round trips ----------------------------------------------------------------------------------


def test_true_mv_recovers_the_muzzle_velocity_and_the_table_reproduces_it(tmp_path):
    seen = table_mils(PROFILE, "--mv", TRUE_MV, ranges=(1000,))
    mine = copy_profile(tmp_path)
    doc = run_json("true", "mv", mine, "--at", "1000yd", "--observed", f"{seen[1000]}mil", "--write")
    assert doc["muzzle_velocity_fps"] == pytest.approx(TRUE_MV, abs=1.0), (
        f"trued MV {doc['muzzle_velocity_fps']} ft/s, truth {TRUE_MV} ft/s"
    )
    assert doc["start_muzzle_velocity_fps"] == 2710.0
    assert abs(doc["residuals"][0]["residual_mil"]) < 1e-4
    assert doc["mach"] > 1.2 and doc["warnings"] == []
    again = table_mils(mine, ranges=(1000,))
    assert again[1000] == pytest.approx(seen[1000], abs=0.01), "the trued table does not reproduce the observation"
    assert table_mils(mine, "--no-truing", ranges=(1000,))[1000] == table_mils(PROFILE, ranges=(1000,))[1000]


def test_true_mv_from_a_chronograph_at_15_ft():
    """The velocity the table gives at 15 ft for a known MV, back-solved."""
    doc = run_json("table", PROFILE, "--mv", TRUE_MV, "--range", "5")  # 5 yd = 15 ft
    at_15ft = doc["rows"][0]["velocity_fps"]
    assert at_15ft < TRUE_MV - 3, "a bullet loses several ft/s in 15 ft"
    trued = run_json("true", "mv", PROFILE, "--chrono", f"{at_15ft}fps", "--chrono-at", "15ft")
    assert trued["muzzle_velocity_fps"] == pytest.approx(TRUE_MV, abs=0.05)


@pytest.fixture
def drag_truth(tmp_path):
    """A profile file whose drag is 1 at Mach 1.2 and rises linearly to 1.08 at Mach 0.8."""
    source, text = P.read_text(PROFILE)
    path = tmp_path / "truth.toml"
    path.write_text(text + '\n[truing]\nmethod = "drag"\ndrag_scale = [[0.8, 1.08], [1.2, 1.0]]\n', encoding="utf-8")
    return str(path)


def truth_scale(mach: float) -> float:
    return 1.0 + 0.08 * min(max((1.2 - mach) / 0.4, 0.0), 1.0)


def test_true_drag_reproduces_the_come_up_and_writes_its_covariance(tmp_path, drag_truth):
    """`coning table`'s come-up at 1500 yd (Mach 0.94) from a profile with a known drag scale: the fitted curve
    reproduces it within its sigma and the [truing] written keeps the covariance for --truing-uncertainty."""
    seen = table_mils(drag_truth, ranges=(1500,))
    mine = copy_profile(tmp_path)
    doc = run_json("true", "drag", mine, "--at", "1500yd", "--observed", f"{seen[1500]}mil", "--write")
    knots = doc["drag_scale"]
    assert knots[-1] == {"mach": 1.2, "factor": 1.0} and [k["mach"] for k in knots] == [0.9, 1.0, 1.1, 1.2]
    assert all(k["factor"] > 1.0 for k in knots[:-1])  # more drag than the model: the curve rises
    res = doc["residuals"][0]
    assert abs(res["residual_mil"]) < 0.03 and doc["fitted"][0] == "drag_scale@1.10"
    assert table_mils(mine, ranges=(1500,))[1500] == pytest.approx(seen[1500], abs=0.03)
    t = P.load(mine).truing
    assert t.covariance_parameters == ("drag_scale@1.10", "drag_scale@1.00", "drag_scale@0.90")
    rows = run_json("table", mine, "--range", "1500", "--truing-uncertainty")["rows"]
    assert 0 < rows[0]["elevation_sd_mil"] < 0.1  # no more than the 0.1 mil sigma the come-up was given


def test_true_fit_recovers_muzzle_velocity_and_bc(tmp_path):
    true_bc = 0.326 * 0.97  # 3 % below the published G7 BC: drag scale 1/0.97
    seen = table_mils(PROFILE, "--mv", TRUE_MV, "--bc", true_bc, ranges=(300, 600, 800, 1000, 1100))
    csv = tmp_path / "range-day.csv"
    csv.write_text(
        "range,come_up,unit,sigma\n" + "".join(f"{r},{m},mil,0.05\n" for r, m in seen.items()), encoding="utf-8"
    )
    mine = copy_profile(tmp_path)
    doc = run_json("true", "fit", mine, "--observations", csv, "--write")
    assert doc["muzzle_velocity_fps"] == pytest.approx(TRUE_MV, abs=1.0)
    scale = doc["drag_scale_global"]
    assert scale == pytest.approx(1 / 0.97, rel=0.005), f"drag scale {scale}, truth {1 / 0.97:.5f}"
    assert doc["bc_equivalent"] == pytest.approx(true_bc, rel=0.005)
    assert set(doc["standard_errors"]) == {"muzzle_velocity_fps", "drag_scale", "correlation"}
    assert all(abs(r["residual_mil"]) < 1e-3 for r in doc["residuals"])
    again = table_mils(mine, ranges=tuple(seen))
    for r, m in seen.items():
        assert again[r] == pytest.approx(m, abs=0.01), f"the trued table misses {r} yd by {again[r] - m:+.4f} mil"


def test_one_observation_is_under_determined_and_fits_the_muzzle_velocity_only(tmp_path):
    seen = table_mils(PROFILE, "--mv", TRUE_MV, ranges=(1000,))
    csv = tmp_path / "one.csv"
    csv.write_text(f"range,come_up,unit,sigma\n1000,{seen[1000]},mil,0.1\n", encoding="utf-8")
    code, out, err = run("true", "fit", PROFILE, "--observations", csv)
    assert code == 0, err
    assert "under-determined" in out
    doc = run_json("true", "fit", PROFILE, "--observations", csv)
    assert doc["fitted"] == ["muzzle_velocity"] and doc["drag_scale"] == []
    assert "drag_scale" in doc["held"]
    assert doc["muzzle_velocity_fps"] == pytest.approx(TRUE_MV, abs=1.0)


def test_fit_with_a_chronograph_reading(tmp_path):
    seen = table_mils(PROFILE, "--mv", TRUE_MV, ranges=(800, 1000))
    v15 = run_json("table", PROFILE, "--mv", TRUE_MV, "--range", "5")["rows"][0]["velocity_fps"]
    csv = tmp_path / "obs.csv"
    csv.write_text(
        "range,come_up,unit,sigma\n" + "".join(f"{r},{m},mil,0.05\n" for r, m in seen.items()) + f"15ft,{v15},fps,5\n",
        encoding="utf-8",
    )
    doc = run_json("true", "fit", PROFILE, "--observations", csv)
    assert doc["muzzle_velocity_fps"] == pytest.approx(TRUE_MV, abs=1.0)
    assert doc["drag_scale_global"] == pytest.approx(1.0, abs=0.005)
    kinds = [r["kind"] for r in doc["residuals"]]
    assert kinds == ["come_up", "come_up", "velocity"]


# --- the fit's standard errors ---------------------------------------------------------------------


def test_fit_standard_errors_cover_the_truth_at_the_stated_rate():
    """150 seeded range days, 5 come-ups each with sigma 0.05 mil: the 1-sigma and 2-sigma intervals of the
    muzzle velocity and the drag scale must contain the truth about 68 % and 95 % of the time, and the joint
    Mahalanobis distance be under chi2(2, 95 %) = 5.99 about 95 % of the time. Bounds: 3 binomial SDs."""
    prof = P.load(PROFILE)
    v_true, s_true = TRUE_MV * U.FOOT, 1.03
    ranges = [r * U.YARD for r in (300, 600, 800, 1000, 1100)]
    sigma = 0.05 * U.MIL
    exact = T.come_ups(T.trued(prof, v_true, ((1.0, s_true),)), ranges)
    rng = np.random.default_rng(20260501)
    n = 150
    inside1 = np.zeros(2)
    inside2 = np.zeros(2)
    joint = 0
    for _ in range(n):
        noisy = [T.ComeUp(r, c + sigma * rng.standard_normal(), sigma) for r, c in zip(ranges, exact)]
        f = T.fit(prof, noisy, spec=T.Spec(drag_scale=True, curve=False))
        se_v, se_s = f.se("muzzle_velocity"), f.se("drag_scale")
        z = np.array([(f.muzzle_velocity - v_true) / se_v, (f.scale - s_true) / se_s])
        inside1 += np.abs(z) < 1.0
        inside2 += np.abs(z) < 1.96
        rho = f.correlation("muzzle_velocity", "drag_scale")
        joint += (z[0] ** 2 - 2 * rho * z[0] * z[1] + z[1] ** 2) / (1 - rho**2) < 5.991
    for rate, p in ((inside1 / n, 0.6827), (inside2 / n, 0.95), (np.array([joint / n]), 0.95)):
        band = 3 * math.sqrt(p * (1 - p) / n)
        assert np.all(np.abs(rate - p) < band), f"coverage {rate} for a stated {p} (allowed ± {band:.3f})"


# --- refusals --------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "args, reason",
    [
        (
            ("drag", PROFILE, "--at", "1400yd", "--observed", "17.5mil", "--at", "1600yd", "--observed", "17mil"),
            "not monotone",
        ),
        (
            ("drag", PROFILE, "--at", "1400yd", "--observed", "17.5mil", "--at", "1400yd", "--observed", "17.6mil"),
            "--at 1400yd --observed 17.5mil and --at 1400yd --observed 17.6mil: the same range twice",
        ),
        (("mv", PROFILE, "--at", "800yd", "--at", "1000yd", "--observed", "9.3mil"), "--at 800yd --at 1000yd"),
        (("fit", PROFILE, "--at", "800yd", "--at", "1000yd", "--observed", "9.3mil"), "--at 1000yd has no --observed"),
        (("drag", PROFILE, "--at", "1400yd", "--observed", "17mil", "--observed", "18mil"), "--observed 18mil has no"),
        (("mv", PROFILE, "--at", "12000yd", "--observed", "300mil"), "out of reach"),
        (("mv", PROFILE, "--at", "1000yd", "--observed", "33.5mil"), "is the unit right"),
        (("mv", PROFILE, "--at", "1000yd", "--observed", "9.8"), "missing unit"),
        (("mv", PROFILE, "--at", "1000yd", "--observed", "9.8 ft/s"), "is a velocity, not a come-up"),
        (("mv", PROFILE, "--at", "100yd", "--observed", "0.1mil"), "not beyond the zero range"),
        (("mv", PROFILE, "--at", "1000yd"), "--at 1000yd has no --observed"),
        (("mv", PROFILE, "--chrono", "2650fps"), "go together"),
        (("mv", PROFILE, "--chrono", "2650fps", "--chrono-at", "15"), "needs its unit"),
        (("drag", PROFILE, "--at", "1400yd"), "--at 1400yd has no --observed"),
    ],
)
def test_refusals_exit_2_with_the_reason(args, reason):
    code, out, err = run("true", *args)
    assert code == 2, (code, out, err)
    assert reason in err, err
    assert "Traceback" not in err and err.count("\n") == 1, err


def test_clicks_need_the_profiles_click_value(tmp_path):
    source, text = P.read_text("paper-308-168")
    path = tmp_path / "noclick.toml"
    path.write_text(text.replace('click = "0.25 MOA"', ""), encoding="utf-8")
    assert P.load(str(path)).rifle.click is None
    code, _, err = run("true", "mv", path, "--at", "1000yd", "--observed", "120clicks")
    assert code == 2 and "rifle.click" in err


@pytest.mark.parametrize(
    "body, reason",
    [
        ("range,come_up,unit,sigma\n300,1.3,mil,0.1\n600,0.9,mil,0.1\n", "not monotone"),
        ("range,come_up,unit,sigma\n300,1.3,,0.1\n", "has no unit"),
        ("300,1.3,mil,0.1\n", "header"),
        ("range,come_up,unit,sigma\n300,1.3,fathoms,0.1\n", "unknown come-up unit"),
    ],
)
def test_observation_files_with_mistakes_are_refused(tmp_path, body, reason):
    csv = tmp_path / "bad.csv"
    csv.write_text(body, encoding="utf-8")
    code, _, err = run("true", "fit", PROFILE, "--observations", csv)
    assert code == 2 and reason in err, err
    assert str(csv) in err


# --- the [truing] section --------------------------------------------------------------------------


def test_write_copies_a_bundled_profile_and_never_replaces_truing_without_force(home):
    code, _, err = run(
        "true", "mv", PROFILE, "--at", "1000yd", "--observed", "9.5mil", "--write", "--date", "2026-05-01"
    )
    assert code == 0, err
    user = home / "config" / "coning" / "profiles" / f"{PROFILE}.toml"
    assert "copied the bundled profile" in err and user.is_file()
    data = tomllib.loads(user.read_text(encoding="utf-8"))
    t = data["truing"]
    assert t["method"] == "mv" and t["date"] == "2026-05-01"
    ob = t["observations"][0]
    assert ob["range"] == "1000.000 yd" and ob["come_up"] == "9.50000 mil" and ob["given"] == "9.5 mil"
    assert {"temperature", "pressure", "humidity", "altitude", "date"} <= set(ob)
    before = user.read_text(encoding="utf-8")
    code, _, err = run("true", "mv", PROFILE, "--at", "1000yd", "--observed", "9.6mil", "--write")
    assert code == 2 and "--force" in err and user.read_text(encoding="utf-8") == before
    # MV, then the drag: the second keeps the first's muzzle velocity and observation
    code, _, err = run(
        "true", "drag", PROFILE, "--at", "1400yd", "--observed", "17.5mil", "--write", "--force", "--date", "2026-05-02"
    )
    assert code == 0, err
    t = tomllib.loads(user.read_text(encoding="utf-8"))["truing"]
    assert t["method"] == "mv+drag" and t["muzzle_velocity"].startswith("2624.")
    assert [o["used_for"] for o in t["observations"]] == ["mv", "drag"]
    prof = P.load(PROFILE)
    assert prof.truing.drag_scale[-1] == (1.2, 1.0) and [m for m, _ in prof.truing.drag_scale] == [0.9, 1.0, 1.1, 1.2]
    assert prof.truing.covariance_parameters[0] == "muzzle_velocity"  # the kept MV's, beside the drag's
    code, _, err = run("true", "clear", PROFILE)
    assert code == 0 and "removed [truing]" in err
    assert "truing" not in tomllib.loads(user.read_text(encoding="utf-8"))
    assert P.load(PROFILE).truing is None


def test_the_rest_of_the_file_is_kept_as_written(tmp_path):
    mine = copy_profile(tmp_path)
    text = open(mine, encoding="utf-8").read() + "\n# my own note at the end\n"
    open(mine, "w", encoding="utf-8").write(text)
    assert run("true", "mv", mine, "--at", "1000yd", "--observed", "9.5mil", "--write")[0] == 0
    assert run("true", "clear", mine)[0] == 0
    assert open(mine, encoding="utf-8").read().rstrip("\n") == text.rstrip("\n")


def test_tables_cards_montecarlo_and_profile_show_state_the_truing(tmp_path):
    mine = copy_profile(tmp_path)
    assert run("true", "mv", mine, "--at", "1000yd", "--observed", "9.5mil", "--write", "--date", "2026-05-01")[0] == 0
    line = "trued (mv, 2026-05-01) from 1 observation: muzzle velocity 2624.5 ft/s (the profile's 2710.0)"
    for args in (
        ("table", mine),
        ("card", mine),
        ("montecarlo", mine, "--range", "600", "--shots", "200", "--mv-sd", "10", "--seed", "1"),
        ("profile", "show", mine),
    ):
        code, out, err = run(*args)
        assert code == 0, err
        assert line.lower() in " ".join(out.split()).lower(), f"{args[0]}: {out[-600:]}"
        code, out, err = run(*args, "--no-truing")
        assert code == 0 and "trued" not in out, args
    doc = run_json("table", mine)
    assert doc["truing"]["muzzle_velocity_fps"] == pytest.approx(2624.476, abs=0.001)
    shown = run_json("profile", "show", mine)["values"]
    assert shown["rifle.muzzle_velocity"]["value"] == 2710 and shown["truing.muzzle_velocity"]["value"] > 2624
    # a flag on the command line wins over the trued value, and says so
    code, out, _ = run("table", mine, "--mv", "2700")
    assert "trued muzzle velocity not applied (--mv given)" in " ".join(out.split())


def test_sight_scale_divides_dial_values_and_clicks_but_not_the_trajectory(tmp_path):
    mine = copy_profile(tmp_path)
    plain = run_json("table", mine, "--range", "600,1000")["rows"]
    code, out, err = run("true", "sight", mine, "--dialed", "10mil", "--moved", "9.8mil", "--write")
    assert code == 0, err
    assert P.load(mine).truing.sight_scale == pytest.approx(0.98)
    scaled = run_json("table", mine, "--range", "600,1000")["rows"]
    for a, b in zip(plain, scaled):
        assert b["elevation_mil"] == pytest.approx(a["elevation_mil"] / 0.98, abs=1e-4)
        assert b["windage_mil"] == pytest.approx(a["windage_mil"] / 0.98, abs=1e-4)
        assert b["elevation_clicks"] == round(b["elevation_mil"] / 0.1)
        assert b["drop_in"] == a["drop_in"] and b["velocity_fps"] == a["velocity_fps"]
    # the Monte Carlo holds what is dialed, and the rifle moves sight_scale x that: still centred
    doc = run_json("montecarlo", mine, "--range", "1000", "--shots", "100", "--seed", "3")
    assert doc["hold"]["elevation_mil"] == pytest.approx(scaled[1]["elevation_mil"], abs=1e-4)
    assert abs(doc["mean_vertical_in"]) < 0.01
    # a size on a tall target at 100 yd
    code, out, _ = run("true", "sight", mine, "--dialed", "10mil", "--moved", "35.28in", "--at", "100yd")
    assert code == 0 and "0.97997" in out  # atan(35.28 in / 100 yd) / 10 mil
    # truing the MV on a scaled scope: the observation is a dial value, the table reproduces it
    code, _, err = run("true", "mv", mine, "--at", "1000yd", "--observed", "9.5mil", "--write", "--force")
    assert code == 0, err
    assert table_mils(mine, ranges=(1000,))[1000] == pytest.approx(9.5, abs=0.01)
    assert P.load(mine).truing.sight_scale == pytest.approx(0.98)


@pytest.mark.parametrize(
    "section, key",
    [
        ("[truing]\ndrag_scale = [[1.0, 1.1], [0.9, 1.2]]\n", "strictly increasing"),
        ("[truing]\ndrag_scale = [[1.0, 9.0]]\n", "factor"),
        ('[truing]\ndrag_scale = "1.05"\n', "[[mach, factor]"),
        ("[truing]\nsight_scale = 2.0\n", "tracking error"),
        ('[truing]\nmuzzle_velocity = "2650"\n', "missing unit"),
        ('[truing]\nmethod = "magic"\n', "truing.method"),
        ('[truing]\nmuzzel_velocity = "2650 ft/s"\n', "did you mean 'muzzle_velocity'"),
        ('[[truing.observations]]\nrange = "1000 yd"\n', "either come_up"),
    ],
)
def test_a_broken_truing_section_is_a_profile_error_that_no_truing_skips(tmp_path, section, key):
    source, text = P.read_text(PROFILE)
    path = tmp_path / "broken.toml"
    path.write_text(text + "\n" + section, encoding="utf-8")
    code, _, err = run("table", path)
    assert code == 2 and key in err, err
    assert run("table", path, "--no-truing")[0] == 0


def test_an_old_profile_without_truing_reads_as_before():
    for name in P.bundled_names():
        prof = P.load(name)
        assert prof.truing is None
        sh = __import__("coning.solution", fromlist=["shot"]).shot(prof)
        assert sh.drag_scale == ()


def test_an_inline_truing_table_is_left_to_the_user(tmp_path):
    """`truing = {...}` cannot be removed line by line: clear and --write --force refuse, the file unchanged."""
    mine = copy_profile(tmp_path)
    original = open(mine, encoding="utf-8").read()
    inline = original.replace("[bullet]", "truing = { sight_scale = 0.99 }\n\n[bullet]", 1)
    open(mine, "w", encoding="utf-8").write(inline)
    code, _, err = run("true", "clear", mine)
    assert code == 2 and "by hand" in err
    code, _, err = run("true", "mv", mine, "--at", "1000yd", "--observed", "9.5mil", "--write", "--force")
    assert code == 2 and "by hand" in err
    assert open(mine, encoding="utf-8").read() == inline


def test_the_documented_section_is_a_valid_profile_section(tmp_path):
    import re
    from pathlib import Path

    page = (Path(__file__).resolve().parents[1] / "docs" / "truing.md").read_text(encoding="utf-8")
    block = re.search(r"```toml\n(\[truing\].*?)```", page, re.S).group(1)
    source, text = P.read_text(PROFILE)
    path = tmp_path / "documented.toml"
    path.write_text(text + "\n" + block, encoding="utf-8")
    t = P.load(str(path)).truing
    assert t.method == "mv+drag" and t.drag_scale == ((0.897, 1.04), (1.2, 1.0)) and t.sight_scale == 0.98
    assert len(t.observations) == 1 and t.observations[0].used_for == "mv"
    assert t.standard_errors["muzzle_velocity"] == pytest.approx(9.7 * U.FOOT)


def test_truing_in_a_crosswind_includes_the_jump_the_table_applies():
    """With wind the table adds the crosswind jump to the elevation; truing predicts with it too."""
    wind = ("--wind", "15", "--wind-from", "9oclock")
    doc = run_json("table", PROFILE, "--mv", TRUE_MV, *wind, "--range", "1000")
    assert doc["corrections"]["jump"]["applied"]
    seen = doc["rows"][0]["elevation_mil"]
    trued = run_json("true", "mv", PROFILE, "--at", "1000yd", "--observed", f"{seen}mil", *wind)
    assert trued["muzzle_velocity_fps"] == pytest.approx(TRUE_MV, abs=1.0)
    without = run_json("true", "mv", PROFILE, "--at", "1000yd", "--observed", f"{seen}mil", *wind, "--no-jump")
    assert abs(without["muzzle_velocity_fps"] - TRUE_MV) > 1.0, "the jump should matter at 15 mph"


def test_metric_units_throughout(tmp_path):
    seen = run_json("table", PROFILE, "--units", "metric", "--mv", "810", "--range", "900")["rows"][0]["elevation_mil"]
    doc = run_json("true", "mv", PROFILE, "--units", "metric", "--at", "900", "--observed", f"{seen}mil")
    assert doc["muzzle_velocity_mps"] == pytest.approx(810.0, abs=0.3)
    assert doc["residuals"][0]["range_m"] == 900.0
