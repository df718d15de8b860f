"""Truing on range data (issue 21): the least-squares drag curve recovers a drag shape the model lacks, predicts
held-out ranges within its stated uncertainty, never refuses, and chronograph files read as the device reads them.

The truth: the M118LR's G7 drag as a custom CD table with 10 % more drag below Mach 1.0 (a shape no global BC has);
the come-ups are `coning table`'s for it, exact or with seeded Gaussian noise."""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pytest

from coning import drag as D
from coning import profile as P
from coning import truing as T
from coning import units as U
from coning.truing import chrono as C
from support import run

NAME = "m118lr-175"  # 2600 ft/s, G7 0.243: Mach 1.0 near 990 yd, Mach 0.80 at 1500 yd
YD = U.YARD
DATA = Path(__file__).parent / "data" / "chrono"


@pytest.fixture(autouse=True)
def home(tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_CONFIG_HOME", str(tmp_path / "config"))
    monkeypatch.setenv("NO_COLOR", "1")
    return tmp_path


@pytest.fixture(scope="module")
def truth(tmp_path_factory):
    """The profile with its G7 drag written as a custom CD table, x1.1 at every table Mach below 1.0."""
    _, text = P.read_text(NAME)
    b = P.load(NAME).bullet
    i7 = D.form_factor(b.mass, b.diameter, b.bc)
    machs, cds = D.standard_table("G7")
    rows = [(m, c * i7 * (1.1 if m < 1.0 else 1.0)) for m, c in zip(machs, cds)]
    text = re.sub(r'drag_model = "G7"\nbc = [0-9.]+', 'drag_model = "custom"', text)
    assert 'drag_model = "custom"' in text
    text += "\n[bullet.drag_table]\nmach = [" + ", ".join(f"{m:g}" for m, _ in rows) + "]\n"
    text += "cd = [" + ", ".join(f"{c:.6f}" for _, c in rows) + "]\n"
    path = tmp_path_factory.mktemp("truth") / "truth.toml"
    path.write_text(text, encoding="utf-8")
    return P.load(str(path))


def mil(x: float) -> float:
    return x / U.MIL


@pytest.mark.parametrize("observed, held, within", [((1300, 1500), 1400, 0.05), ((1200, 1400, 1600), 1700, 0.1)])
def test_the_fit_reproduces_consistent_come_ups_and_predicts_the_held_out_range(truth, observed, held, within):
    prof = P.load(NAME)
    seen = T.come_ups(truth, [r * YD for r in observed])
    assert mil(seen[-1] - T.come_ups(prof, [observed[-1] * YD])[0]) > 0.1, "the truth should differ from the model"
    res = T.true_drag(prof, [T.ComeUp(r * YD, c) for r, c in zip(observed, seen)])
    again = T.come_ups(res.profile, [r * YD for r in observed])
    worst = max(abs(mil(a - b)) for a, b in zip(again, seen))
    assert worst < 0.03, f"the fit misses an observation by {worst:.4f} mil"
    miss = mil(T.come_ups(res.profile, [held * YD])[0] - T.come_ups(truth, [held * YD])[0])
    assert abs(miss) < within, f"{held} yd predicted {miss:+.4f} mil off"
    assert not res.warnings


def test_seeded_noise_the_held_out_prediction_is_within_its_stated_2_sigma(truth):
    """40 seeded range days (200 measured once, 95.5 %: docs/truing.md), 0.05 mil noise at 1200/1400/1600 yd:
    the come-up at 1700 yd lies within 2 stated SDs at least 90 % of the time; no day is refused."""
    prof = P.load(NAME)
    ranges = [r * YD for r in (1200, 1400, 1600)]
    exact = T.come_ups(truth, ranges)
    target = T.come_ups(truth, [1700 * YD])[0]
    sigma = 0.05 * U.MIL
    rng = np.random.default_rng(2026)
    n, inside = 40, 0
    for _ in range(n):
        obs = [T.ComeUp(r, c + sigma * rng.standard_normal(), sigma) for r, c in zip(ranges, exact)]
        res = T.true_drag(prof, obs)
        predicted = T.come_ups(res.profile, [1700 * YD])[0]
        sd = T.elevation_sd(res.profile, [1700 * YD])[0]
        inside += abs(predicted - target) <= 2 * sd
    assert inside / n >= 0.9, f"within 2σ {inside}/{n}"


def test_two_come_ups_rounded_to_a_click_are_fitted_not_refused(truth):
    """1000 and 1200 yd, each rounded to 0.1 mil (the earlier knot-per-observation solve refused these)."""
    prof = P.load(NAME)
    ranges = [r * YD for r in (1000, 1200)]
    seen = [round(c / U.MIL, 1) * U.MIL for c in T.come_ups(truth, ranges)]
    res = T.true_drag(prof, [T.ComeUp(r, c) for r, c in zip(ranges, seen)])
    assert res.names and all(abs(r.residual) < 0.05 * U.MIL for r in res.residuals)


def test_the_mv_prior_is_applied_and_stated():
    args = ("true", "fit", NAME, "--at", "1000yd", "--observed", "12.2mil", "--at", "1300yd", "--observed", "21mil")
    free = json.loads(run(*args, "-f", "json")[1])
    tight = json.loads(run(*args, "--mv-sd", "2", "-f", "json")[1])
    p = {q["name"]: q for q in tight["parameters"]}["muzzle_velocity"]
    assert p["prior"] == pytest.approx(2600.0, abs=0.1) and p["prior_sd"] == 2.0 and p["se"] <= 2.0
    assert abs(tight["muzzle_velocity_fps"] - p["prior"]) <= abs(free["muzzle_velocity_fps"] - p["prior"])


def test_one_come_up_far_subsonic_and_two_rounded_to_a_click_are_fitted_not_refused():
    prof = P.load(NAME)
    for obs in ([(1000, 12.1)], [(1000, 12.1), (1200, 17.6)]):
        res = T.true_drag(prof, [T.ComeUp(r * YD, c * U.MIL, 0.05 * U.MIL) for r, c in obs])
        assert res.names and all(abs(r.normalised) < 3 for r in res.residuals)


def test_an_unexplainable_come_up_is_reported_with_its_residual_and_the_bound():
    code, out, err = run("true", "drag", NAME, "--at", "1000yd", "--observed", "30mil")
    assert code == 0, err
    flat = " ".join(out.split())
    assert "stopped at its bound 2" in flat and "residual" in flat and "implausibly large" in flat


def test_chi2_warns_when_the_observations_cannot_all_be_fitted(truth):
    """Come-ups of the truth from 300 to 1500 yd, sigma 0.05 mil: chi^2 is plausible; with the 900 yd one 0.5 mil
    off (10 sigma) it is implausible, said so, and the fit still returns."""
    prof = P.load(NAME)
    ranges = [r * YD for r in (300, 600, 900, 1200, 1500)]
    seen = T.come_ups(truth, ranges)
    sigma = 0.05 * U.MIL
    good = T.fit(prof, [T.ComeUp(r, c, sigma) for r, c in zip(ranges, seen)])
    assert good.p_value is not None and good.p_value > 0.01 and not good.warnings
    seen[2] += 0.5 * U.MIL
    bad = T.fit(prof, [T.ComeUp(r, c, sigma) for r, c in zip(ranges, seen)])
    assert bad.p_value < 0.01 and any("implausibly large" in w for w in bad.warnings)
    assert f"{bad.dof:.1f} degrees of freedom" in " ".join(bad.warnings)


def test_smoothness_is_settable_and_stated():
    doc = json.loads(
        run("true", "drag", NAME, "--at", "1300yd", "--observed", "20.6mil", "--smoothness", "0.05", "-f", "json")[1]
    )
    assert doc["priors"]["smoothness"] == 0.05 and doc["priors"]["curve_sd"] == 0.25
    code, _, err = run("true", "drag", NAME, "--at", "1300yd", "--observed", "20.6mil", "--smoothness", "0")
    assert code == 2 and "--smoothness" in err


def test_sigma_one_for_all_or_one_per_pair():
    base = ("true", "fit", NAME, "--at", "1000yd", "--observed", "12mil", "--at", "1300yd", "--observed", "20.6mil")
    doc = json.loads(run(*base, "--sigma", "0.05mil", "--sigma", "0.2mil", "-f", "json")[1])
    assert [r["sigma_mil"] for r in doc["residuals"]] == [0.05, 0.2]
    doc = json.loads(run(*base, "-f", "json")[1])
    assert [r["sigma_mil"] for r in doc["residuals"]] == [0.1, 0.1]  # the stated default
    code, _, err = run(*base, "--sigma", "0.1mil", "--sigma", "0.1mil", "--sigma", "0.1mil")
    assert code == 2 and "--sigma" in err


# --- chronograph files -----------------------------------------------------------------------------


def test_a_labradar_report_gives_the_devices_own_statistics():
    series = C.read((DATA / "labradar-sr0007.csv").read_text(encoding="utf-8"), "sr0007", U.System("imperial"))
    m = series.muzzle()
    dev = series.device_stats
    assert m.count == 5 and m.lost == 1 and dev["shots"] == 6  # shot 3 a lost track: dropped, not averaged
    assert U.to(m.mean, "ft/s", "velocity") == pytest.approx(U.to(dev["average"], "ft/s", "velocity"), abs=0.005)
    assert U.to(m.sd, "ft/s", "velocity") == pytest.approx(U.to(dev["sd"], "ft/s", "velocity"), abs=0.005)
    assert U.to(m.es, "ft/s", "velocity") == pytest.approx(U.to(dev["spread"], "ft/s", "velocity"), abs=0.005)
    code, out, err = run("chrono", "import", DATA / "labradar-sr0007.csv", "-f", "json")
    assert code == 0, err
    doc = json.loads(out)
    assert doc["matches_device"] is True and doc["distances"][0]["count"] == 5
    assert doc["distances"][0]["mean_fps"] == 2701.6 and doc["distances"][0]["sd_fps"] == pytest.approx(9.18, abs=0.005)
    assert [d["distance_yd"] for d in doc["distances"]] == [0, 10, 20, 30, 40, 50]


def test_a_semicolon_labradar_report_and_a_plain_csv(tmp_path):
    text = (DATA / "labradar-sr0007.csv").read_text(encoding="utf-8").replace(",", ";").replace("sep=;", "sep=;")
    semi = tmp_path / "semi.csv"
    semi.write_text(text, encoding="utf-8")
    assert json.loads(run("chrono", "import", semi, "-f", "json")[1])["matches_device"] is True
    plain = tmp_path / "plain.csv"
    plain.write_text("velocity\n2690\n2700\n0\n2710\n", encoding="utf-8")
    doc = json.loads(run("chrono", "import", plain, "-f", "json")[1])
    d = doc["distances"][0]
    assert (d["count"], d["mean_fps"], d["sd_fps"], d["es_fps"]) == (3, 2700.0, 10.0, 20.0)
    bad = tmp_path / "bad.csv"
    bad.write_text("velocity\n2690\nfast\n", encoding="utf-8")
    code, _, err = run("chrono", "import", bad)
    assert code == 2 and "bad.csv:3" in err and err.count("\n") == 1


def test_a_plain_csv_of_velocities_at_distances_counts_only_its_zeros_as_lost():
    """One reading a row, at several distances: a row's other distances were not measured, not lost; a 0 is
    a lost track at its own distance only."""
    text = "distance,velocity\n0yd,2702\n0yd,2698\n0yd,0\n50yd,2647\n100yd,2593\n"
    stats = C.read(text, "track.csv", U.System("imperial")).stats()
    assert [(round(s.distance / YD), s.count, s.lost) for s in stats] == [(0, 2, 1), (50, 1, 0), (100, 1, 0)]


def test_chrono_write_keeps_the_mv_and_never_overwrites_without_force(tmp_path):
    _, text = P.read_text("6.5cm-140-eldm")
    mine = tmp_path / "mine.toml"
    mine.write_text(text, encoding="utf-8")
    code, out, err = run("chrono", "import", DATA / "labradar-sr0007.csv", "--write", mine)
    assert code == 0, err
    t = P.load(str(mine)).truing
    assert U.to(t.muzzle_velocity, "ft/s", "velocity") == pytest.approx(2701.6, abs=0.05)
    assert U.to(t.standard_errors["muzzle_velocity"], "ft/s", "velocity") == pytest.approx(9.18 / 5**0.5, rel=0.02)
    assert "SD 9.2 ft/s" in t.observations[0].given
    before = mine.read_text(encoding="utf-8")
    code, _, err = run("chrono", "import", DATA / "labradar-sr0007.csv", "--write", mine)
    assert code == 2 and "--force" in err and mine.read_text(encoding="utf-8") == before


def _metric_copy(tmp_path, name="mine") -> Path:
    _, text = P.read_text("6.5cm-140-eldm")
    assert "[table]" not in text
    text += '\n[table]\nunits = "metric"\n'
    mine = tmp_path / f"{name}.toml"
    mine.write_text(text, encoding="utf-8")
    assert P.load(str(mine)).table.units == "metric"
    return mine


def test_a_reading_outside_the_profiles_velocity_bounds_is_refused_naming_its_row(tmp_path):
    """2700 and 27000 read as m/s (a metric profile): beyond what coning models (profile.BOUNDS, 2000 m/s),
    refused at the first such row, and nothing is written into the profile."""
    mine = _metric_copy(tmp_path)
    before = mine.read_text(encoding="utf-8")
    big = tmp_path / "big.csv"
    big.write_text("velocity\n2700\n27000\n", encoding="utf-8")
    code, out, err = run("chrono", "import", big, "--write", mine)
    assert code == 2 and err.count("\n") == 1 and "Traceback" not in err
    assert "big.csv:2: velocity: '2700' (read as m/s)" in err and "30 to 2000 m/s" in err
    assert mine.read_text(encoding="utf-8") == before
    lo, hi, _ = P.BOUNDS["rifle.muzzle_velocity"]
    assert C._plausible(hi, "x", "x", None) == hi and C._plausible(lo, "x", "x", None) == lo
    # a Labradar row: the same bounds, the row and the column named
    text = (DATA / "labradar-sr0007.csv").read_text(encoding="utf-8")
    lines = text.splitlines()
    k = next(i for i, line in enumerate(lines) if line.lower().startswith("shot id")) + 1
    cells = lines[k].split(",")
    cells[1] = "27000"
    lines[k] = ",".join(cells)
    lab = tmp_path / "lab.csv"
    lab.write_text("\n".join(lines) + "\n", encoding="utf-8")
    code, _, err = run("chrono", "import", lab)
    assert code == 2 and f"lab.csv:{k + 1}: V0: '27000'" in err and err.count("\n") == 1


def test_chrono_write_refuses_a_muzzle_velocity_fit_stopped_at_its_bound(tmp_path):
    """1800 m/s is a velocity coning models, but 2.2 times the profile's 2710 ft/s (826 m/s): the MV fit stops at its bound
    (150 %), which is no measurement: refused, the profile unchanged; the statistics alone still print."""
    mine = _metric_copy(tmp_path)
    before = mine.read_text(encoding="utf-8")
    fast = tmp_path / "fast.csv"
    fast.write_text("velocity\n1800\n1820\n", encoding="utf-8")
    code, _, err = run("chrono", "import", fast, "--write", mine)
    assert code == 2 and err.count("\n") == 1 and "Traceback" not in err
    assert "fast.csv" in err and "stopped at its bound" in err and "nothing written" in err
    assert mine.read_text(encoding="utf-8") == before
    code, out, err = run("chrono", "import", fast, "--units", "metric", "-f", "json")
    assert code == 0 and json.loads(out)["distances"][0]["mean_mps"] == 1810.0


def test_distance_is_refused_for_a_file_that_gives_its_own_distances(tmp_path):
    """--distance places a velocity-only string; a Labradar report or a distance column gives its own: refused in
    one line rather than silently ignored."""
    code, _, err = run("chrono", "import", DATA / "labradar-sr0007.csv", "--distance", "15ft")
    assert code == 2 and err.count("\n") == 1 and "--distance:" in err and "Labradar report" in err, err
    dv = tmp_path / "dv.csv"
    dv.write_text("distance,velocity\n0,2700\n10,2690\n", encoding="utf-8")
    code, _, err = run("chrono", "import", dv, "--distance", "15ft")
    assert code == 2 and "--distance:" in err and "has a distance column" in err, err
    v = tmp_path / "v.csv"
    v.write_text("velocity\n2690\n2710\n", encoding="utf-8")
    code, out, err = run("chrono", "import", v, "--distance", "15ft", "-f", "json")
    assert code == 0, err
    assert json.loads(out)["distances"][0]["distance_yd"] == pytest.approx(5.0, abs=0.01)


def test_a_labradar_track_feeds_the_drag_to_true_fit():
    """0-50 yd of Doppler track: the global drag scale to a few percent, the MV to the mean's SE."""
    code, out, err = run("true", "fit", "6.5cm-140-eldm", "--chrono-file", DATA / "labradar-sr0007.csv", "-f", "json")
    assert code == 0, err
    doc = json.loads(out)
    se = {p["name"]: p["se"] for p in doc["parameters"]}
    assert 0.005 < se["drag_scale"] < 0.05 and se["muzzle_velocity"] < 6
    assert [r["kind"] for r in doc["residuals"]] == ["velocity"] * 6
