"""Hunting and match columns of tables and cards (issue 15): moving-target lead, energy and velocity limits,
come-ups, danger space, ``coning pbr``; and every new flag and profile key refused cleanly."""

from __future__ import annotations

import json
import math
import re
from dataclasses import replace

import pytest

from coning import cli, hunting, table
from coning import profile as P
from coning import units as U


def run(capsys, *args):
    try:
        code = cli.main([str(a) for a in args])
    except SystemExit as exc:
        code = exc.code
    out = capsys.readouterr()
    return code, out.out, out.err


def table_json(capsys, *args):
    code, out, err = run(capsys, "table", *args, "--format", "json")
    assert code == 0, err
    return json.loads(out)


# --- lead -------------------------------------------------------------------------------------------


def test_lead_is_speed_times_time_of_flight(capsys):
    doc = table_json(capsys, "--range", "0:1000:100", "--target-speed", "3mph")
    speed = U.parse("3 mph", "velocity")
    assert doc["target"] == {"speed_mph": 3.0, "angle_deg": 90.0}
    for row in doc["rows"]:
        lead = speed * row["time_s"]
        assert row["lead_in"] == pytest.approx(lead / U.INCH, abs=0.005 + 1e-9), row["range_yd"]
        angle = math.atan2(lead, row["range_yd"] * U.YARD) if row["range_yd"] else 0.0
        assert row["lead_mil"] == pytest.approx(angle * 1e3, abs=5e-4 + 1e-9)
        assert row["lead_moa"] == pytest.approx(angle / U.MOA, abs=5e-4 + 1e-9)
    assert doc["rows"][-1]["lead_in"] > 50  # 3 mph for ~1.5 s


def test_lead_follows_the_sine_of_the_angle_and_is_zero_head_on(capsys):
    full = table_json(capsys, "--range", "200,500", "--target-speed", "6", "--units", "metric")
    head_on = table_json(
        capsys, "--range", "200,500", "--target-speed", "6", "--units", "metric", "--target-angle", "0"
    )
    half = table_json(
        capsys, "--range", "200,500", "--target-speed", "6", "--units", "metric", "--target-angle", "30deg"
    )
    for f, z, h in zip(full["rows"], head_on["rows"], half["rows"]):
        assert f["lead_cm"] == pytest.approx(6 * f["time_s"] * 100, abs=0.01)  # bare metric speed is m/s
        assert z["lead_cm"] == 0 and z["lead_mil"] == 0 and z["lead_moa"] == 0
        assert h["lead_cm"] == pytest.approx(f["lead_cm"] / 2, abs=0.01)


def test_lead_library_function():
    assert hunting.lead(2.0, math.pi / 2, 0.5) == pytest.approx(1.0)
    assert hunting.lead(2.0, 0.0, 0.5) == 0.0


def _card_rows(text: str) -> list[list[str]]:
    return [line.split() for line in text.splitlines() if re.match(r"^\s*\d+\*?\s+-?\d", line)]


def test_card_shows_two_lead_speeds_from_the_table(capsys):
    code, out, err = run(
        capsys, "card", "6.5cm-140-eldm", "--winds", "5", "--range", "100:600:100", "--target-speed", "3mph,6mph"
    )
    assert code == 0, err
    assert "lead 3 mph" in out and "lead 6 mph" in out and "Lead for a target moving 3 mph and 6 mph" in out
    rows = _card_rows(out)
    for speed in (3, 6):
        doc = table_json(
            capsys, "6.5cm-140-eldm", "--range", "100:600:100", "--wind", "0", "--target-speed", f"{speed}mph"
        )
        col = 8 if speed == 3 else 10  # range, elev, clicks, no wind, 2 x (hold, jump), then the leads
        for cells, row in zip(rows, doc["rows"]):
            assert float(cells[col]) == pytest.approx(row["lead_mil"], abs=0.05 + 1e-3), (speed, cells)
            assert float(cells[col + 1]) == pytest.approx(row["lead_in"], abs=0.5 + 1e-3), (speed, cells)


# --- limits -----------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "kind,flag,value,key",
    [("energy", "--min-energy", "1000ftlbf", "energy_ftlb"), ("velocity", "--min-velocity", "1800fps", "velocity_fps")],
)
def test_limit_crossing_brackets_the_rows(capsys, kind, flag, value, key):
    doc = table_json(capsys, "--range", "100:1000:50", flag, value)
    limit = doc["limits"][kind]
    at = limit["range_yd"]
    minimum = limit["minimum_ftlb" if kind == "energy" else "minimum_fps"]
    assert minimum == (1000 if kind == "energy" else 1800)
    below = [r for r in doc["rows"] if r["range_yd"] > at]
    above = [r for r in doc["rows"] if r["range_yd"] < at]
    assert above and below
    assert all(r[key] >= minimum for r in above) and all(r[key] < minimum for r in below)
    assert all(r["beyond_limit"] == kind for r in below) and all(r["beyond_limit"] is None for r in above)
    assert doc["limits"]["max_range_yd"] == at
    # the crossing is solved, not read off the 50 yd rows: 1 mm either side of it the bullet is above, below
    prof = P.load(None)
    rt = table.build(prof, [100.0])
    minimum_si = U.parse(value, kind)
    lim = hunting.limit_crossing(table._sol.shot(prof), rt.elevation, kind, minimum_si)
    assert lim.range / U.YARD == pytest.approx(at, abs=0.005)
    attr = "energy" if kind == "energy" else "velocity"
    before, after = table.build(prof, [lim.range - 1e-3, lim.range + 1e-3], jump=False, spin_drift=False).rows
    assert getattr(before, attr) >= minimum_si > getattr(after, attr), (lim.range, before, after)


def test_both_limits_and_the_nearest_is_the_maximum_range(capsys):
    doc = table_json(capsys, "--range", "100:1000:100", "--min-energy", "1500", "--min-velocity", "1800")
    e, v = doc["limits"]["energy"]["range_yd"], doc["limits"]["velocity"]["range_yd"]
    assert doc["limits"]["max_range_yd"] == min(e, v)
    for r in doc["rows"]:
        want = [k for k, at in (("energy", e), ("velocity", v)) if r["range_yd"] > at]
        assert r["beyond_limit"] == (", ".join(want) or None)


PLAIN = (
    '[bullet]\nweight = "150 gr"\ndiameter = "0.308 in"\nlength = "1.1 in"\ndrag_model = "G1"\nbc = 0.4\n'
    '[rifle]\nmuzzle_velocity = "2800 ft/s"\ntwist = "10 in"\ntwist_direction = "right"\n'
    'sight_height = "1.5 in"\nzero_range = "200 yd"\n[table]\n'
)


def test_limits_from_the_profile_and_in_metric(capsys, tmp_path):
    prof = tmp_path / "hunt.toml"
    prof.write_text(PLAIN + 'min_energy = "1356 J"\nmin_velocity = "550 m/s"\n')
    doc = table_json(capsys, prof, "--units", "metric", "--range", "100:1000:100")
    assert doc["limits"]["energy"]["minimum_j"] == 1356 and doc["limits"]["velocity"]["minimum_mps"] == 550
    assert doc["limits"]["energy"]["range_m"] > 0 and "max_range_m" in doc["limits"]
    # a flag wins over the profile key
    doc = table_json(capsys, prof, "--units", "metric", "--range", "100:1000:100", "--min-energy", "2000")
    assert doc["limits"]["energy"]["minimum_j"] == 2000


def test_limit_not_crossed_within_reach():
    prof = P.load(None)
    rt = table.build(prof, [100.0, 200.0])
    ex = hunting.compute(rt, hunting.Options(min_velocity=10.0))  # below the solver's 100 ft/s floor
    assert ex.limits[0].range is None and ex.limits[0].reach > 1000 and ex.max_range is None
    assert all(not r.beyond for r in ex.rows)


def test_limit_already_below_at_the_muzzle():
    prof = P.load(None)
    rt = table.build(prof, [0.0, 100.0])
    ex = hunting.compute(rt, hunting.Options(min_velocity=1000.0))  # m/s: above the 853 m/s muzzle velocity
    assert ex.limits[0].range == 0.0 and all(r.beyond == ("velocity",) for r in ex.rows)


def test_card_marks_rows_beyond_the_limits(capsys):
    code, out, err = run(
        capsys, "card", "--winds", "5", "--range", "100:800:100", "--min-energy", "1500", "--min-velocity", "2000"
    )
    assert code == 0, err
    doc = table_json(capsys, "--range", "100:800:100", "--min-energy", "1500", "--min-velocity", "2000")
    e, v = doc["limits"]["energy"]["range_yd"], doc["limits"]["velocity"]["range_yd"]
    for cells in _card_rows(out):
        rng = float(cells[0].rstrip("*"))
        want = [x for x, at in (("E", e), ("V", v)) if rng > at]
        assert cells[8:] == want, (rng, cells)
    assert f"energy below 1500 ft·lbf from {e:.0f} yd" in " ".join(out.split())


# --- come-ups ---------------------------------------------------------------------------------------


def test_incremental_come_ups_add_up_to_the_absolute_dial(capsys):
    doc = table_json(capsys, "--range", "0:1000:100", "--come-ups", "incremental")
    assert doc["come_ups"] == "incremental"
    total_moa = total_mil = total_clicks = 0.0
    for row in doc["rows"]:
        total_moa += row["come_up_moa"]
        total_mil += row["come_up_mil"]
        total_clicks += row["come_up_clicks"]
        assert total_moa == pytest.approx(row["elevation_moa"], abs=1e-3)
        assert total_mil == pytest.approx(row["elevation_mil"], abs=1e-3)
        assert total_clicks == row["elevation_clicks"]
    first = doc["rows"][1]  # 100 yd: the zero, nothing to dial from the muzzle row
    assert first["come_up_moa"] == pytest.approx(first["elevation_moa"] - doc["rows"][0]["elevation_moa"], abs=1e-4)


def test_absolute_come_ups_add_nothing(capsys):
    plain = table_json(capsys, "--range", "100:300:100")
    same = table_json(capsys, "--range", "100:300:100", "--come-ups", "absolute")
    assert plain == same
    assert "come_up_moa" not in plain["rows"][0] and "lead_in" not in plain["rows"][0]


def test_card_come_ups(capsys):
    code, out, err = run(capsys, "card", "--winds", "5", "--range", "200:600:100", "--come-ups", "incremental")
    assert code == 0, err
    rows = _card_rows(out)
    clicks = [int(r[2]) for r in rows]
    assert [int(r[-1]) for r in rows] == [clicks[0]] + [b - a for a, b in zip(clicks, clicks[1:])]
    elev = [float(r[1]) for r in rows]
    for k, r in enumerate(rows):
        assert float(r[-2]) == pytest.approx(elev[k] - (elev[k - 1] if k else 0.0), abs=0.011)


# --- danger space -----------------------------------------------------------------------------------


def test_danger_space_limits_are_at_half_the_target_height(capsys):
    height = 20 * U.INCH
    doc = table_json(capsys, "--range", "200:800:200", "--target-height", "20in", "--wind", "0")
    assert doc["target_height_in"] == 20
    prof = P.load(None)
    for row in doc["rows"]:
        dial = row["elevation_moa"] * U.MOA
        near, far = row["danger_near_yd"], row["danger_far_yd"]
        assert near < row["range_yd"] < far
        assert row["danger_space_yd"] == pytest.approx(far - near, abs=0.02)
        ranges = [x * U.YARD for x in (near, far) if x > 0]
        at = table.build(replace(prof, wind=replace(prof.wind, speed=0.0)), ranges).rows
        offsets = [r.range * math.tan(dial) - r.drop for r in at]
        if near > 0:
            assert offsets[0] == pytest.approx(height / 2, abs=0.01 * U.INCH), (row, offsets)
        assert offsets[-1] == pytest.approx(-height / 2, abs=0.01 * U.INCH), (row, offsets)
    spaces = [r["danger_space_yd"] for r in doc["rows"]]
    assert spaces == sorted(spaces, reverse=True)  # the path steepens with range


def test_danger_space_includes_the_jump():
    prof = P.load(None)  # 10 mph from the left: the jump is on
    rt = table.build(prof, [600.0])
    assert rt.jump.applied
    ((near, far),) = hunting.danger_space(rt, 0.5)
    at = table.build(prof, [near, far]).rows
    dial = math.tan(rt.rows[0].elevation)
    assert at[0].range * dial - at[0].drop == pytest.approx(0.25, abs=1e-4)
    assert at[1].range * dial - at[1].drop == pytest.approx(-0.25, abs=1e-4)


# --- coning pbr -------------------------------------------------------------------------------------


def test_pbr_json_keys_and_table(capsys):
    code, out, err = run(capsys, "pbr", "--vital", "6in", "--format", "json")
    assert code == 0, err
    doc = json.loads(out)
    for k in ("zero_range_yd", "near_zero_yd", "apex_yd", "far_zero_yd", "max_point_blank_range_yd"):
        assert isinstance(doc[k], float), k
    assert doc["vital_zone_in"] == 6 and doc["apex_height_in"] == pytest.approx(3.0, abs=0.001)
    assert (
        doc["near_zero_yd"]
        < doc["apex_yd"]
        < doc["far_zero_yd"]
        == doc["zero_range_yd"]
        < doc["max_point_blank_range_yd"]
    )
    # the reported zero, given to `coning table`, flies the path it describes
    z, m = doc["zero_range_yd"], doc["max_point_blank_range_yd"]
    rows = table_json(capsys, "--zero", f"{z}yd", "--wind", "0", "--range", f"{doc['apex_yd']},{m}")["rows"]
    assert -rows[0]["drop_in"] == pytest.approx(3.0, abs=0.01) and -rows[1]["drop_in"] == pytest.approx(-3.0, abs=0.01)
    code, out, err = run(capsys, "pbr", "--vital", "6in")
    assert code == 0, err
    assert "maximum point-blank range" in out and "near zero" in out and "apex" in out


def test_pbr_metric(capsys):
    code, out, err = run(capsys, "pbr", "6.5cm-140-eldm", "--vital", "15", "--units", "metric", "--format", "json")
    assert code == 0, err
    doc = json.loads(out)
    assert doc["vital_zone_cm"] == 15 and doc["apex_height_cm"] == pytest.approx(7.5, abs=0.001)
    for k in ("zero_range_m", "near_zero_m", "apex_m", "far_zero_m", "max_point_blank_range_m"):
        assert doc[k] > 0, k


# --- bad input: exit 2, one line naming the flag or key, no traceback -------------------------------

BAD = [
    (["table", "--target-speed", "fast"], "--target-speed"),
    (["table", "--target-speed", "-3"], "--target-speed"),
    (["table", "--target-speed", "0"], "--target-speed"),
    (["table", "--target-speed", "200mph"], "--target-speed"),
    (["table", "--target-speed", "3kg"], "--target-speed"),
    (["table", "--target-speed", "3,6"], "--target-speed"),
    (["table", "--target-speed", ","], "--target-speed"),
    (["table", "--target-speed", "3", "--target-angle", "200"], "--target-angle"),
    (["table", "--target-speed", "3", "--target-angle", "-10"], "--target-angle"),
    (["table", "--target-speed", "3", "--target-angle", "north"], "--target-angle"),
    (["table", "--target-angle", "45"], "--target-angle"),
    (["table", "--min-energy", "0"], "--min-energy"),
    (["table", "--min-energy", "-1000"], "--min-energy"),
    (["table", "--min-energy", "1000fps"], "--min-energy"),
    (["table", "--min-energy", "lots"], "--min-energy"),
    (["table", "--min-energy", "nan"], "--min-energy"),
    (["table", "--min-velocity", "-5"], "--min-velocity"),
    (["table", "--min-velocity", "1000ftlbf"], "--min-velocity"),
    (["table", "--min-velocity", "inf"], "--min-velocity"),
    (["table", "--come-ups", "sideways"], "--come-ups"),
    (["table", "--target-height", "0"], "--target-height"),
    (["table", "--target-height", "20kg"], "--target-height"),
    (["table", "--target-height", "100m"], "--target-height"),
    (["card", "--target-speed", "1,2,3"], "--target-speed"),
    (["card", "--target-speed", "3mph,x"], "--target-speed"),
    (["card", "--min-energy", "x"], "--min-energy"),
    (["card", "--min-velocity", "0"], "--min-velocity"),
    (["card", "--come-ups", "both"], "--come-ups"),
    (["card", "--target-speed", "3", "--target-angle", "500"], "--target-angle"),
    (["pbr", "--vital", "0"], "--vital"),
    (["pbr", "--vital", "-6in"], "--vital"),
    (["pbr", "--vital", "6kg"], "--vital"),
    (["pbr", "--vital", "100in"], "--vital"),
    (["pbr", "--vital", "six"], "--vital"),
    (["pbr"], "--vital"),
    (["pbr", "--vital", "6", "--zero", "200"], "--zero"),
    (["pbr", "--vital", "6", "--wind", "10"], "--wind"),
    (["pbr", "--vital", "6", "--look-angle", "10"], "--look-angle"),
    (["pbr", "--vital", "6", "--cant", "5"], "--cant"),
    (["pbr", "--vital", "6", "--wind-zone", "300:5@3oclock"], "--wind-zone"),
    (["pbr", "--vital", "6", "--latitude", "45"], "--latitude"),
    (["pbr", "--vital", "6", "--wind-from", "9oclock"], "--wind-from"),
    (["pbr", "--vital", "6", "--wind", "0", "--wind-from", "noon"], "--wind-from"),
    (["pbr", "--vital", "6", "--format", "docx"], "--format"),
    (["pbr", "--vital", "6", "--units", "furlongs"], "--units"),
]


@pytest.mark.parametrize("args,flag", BAD, ids=[" ".join(a) for a, _ in BAD])
def test_bad_flags(capsys, args, flag):
    code, out, err = run(capsys, *args)
    assert code == 2, (out, err)
    assert err.startswith("coning: error: ") and flag in err, err
    assert err.count("\n") == 1 and "Traceback" not in err, err
    assert out == ""


BAD_KEYS = [
    ('min_energy = "0 J"', "table.min_energy"),
    ('min_energy = "1000 fps"', "table.min_energy"),
    ("min_energy = 1000", "table.min_energy"),
    ('min_energy = "lots"', "table.min_energy"),
    ('min_velocity = "-1800 fps"', "table.min_velocity"),
    ('min_velocity = "1800 J"', "table.min_velocity"),
    ("min_velocity = true", "table.min_velocity"),
    ('min_energie = "1000 J"', "table.min_energie"),
]


@pytest.mark.parametrize("line,key", BAD_KEYS, ids=[k for k, _ in BAD_KEYS])
def test_bad_profile_keys(capsys, tmp_path, line, key):
    prof = tmp_path / "bad.toml"
    prof.write_text(PLAIN + line + "\n")
    for command in ("table", "card"):
        code, out, err = run(capsys, command, prof)
        assert code == 2, (command, out, err)
        assert key in err and err.count("\n") == 1 and "Traceback" not in err, err


def test_good_profile_keys_load(tmp_path):
    prof = tmp_path / "good.toml"
    prof.write_text(PLAIN + 'min_energy = "1000 ft*lbf"\nmin_velocity = "1800 ft/s"\n')
    p = P.load(str(prof))
    assert p.table.min_energy == pytest.approx(1000 * U.FOOT * U.LBF)
    assert p.table.min_velocity == pytest.approx(1800 * U.FOOT)


@pytest.mark.parametrize(
    "kwargs",
    [
        {"target_speeds": (-1.0,)},
        {"target_angle": 4.0},
        {"min_energy": 0.0},
        {"min_velocity": math.nan},
        {"come_ups": "x"},
        {"target_height": 0.0},
    ],
)
def test_bad_library_options(kwargs):
    from coning.errors import InputError

    with pytest.raises(InputError):
        hunting.Options(**kwargs)


@pytest.mark.parametrize(
    "args",
    [
        ["pbr", "--vital", "6in", "--wind", "0"],
        ["pbr", "--vital", "6in", "--wind", "0mph", "--wind-from", "9oclock"],
        ["card", "--wind", "0", "--format", "json"],
        ["card", "--wind", "0 m/s", "--wind-from", "3oclock", "--format", "json"],
    ],
    ids=lambda a: " ".join(a),
)
def test_wind_0_is_accepted_where_the_wind_has_no_meaning(capsys, args):
    """A script passes --wind 0 to every command (issue 23 item 6): the commands that use no wind take it."""
    code, out, err = run(capsys, *args)
    assert code == 0, err
    assert out


def test_pbr_lists_no_condition_it_does_not_apply(capsys, tmp_path):
    """pbr flies a level, calm, upright shot on a still Earth: a profile's cant, wind zones and site are not
    listed as applied (issue 23 item 6)."""
    source, text = P.read_text("m118lr-175")
    path = tmp_path / "windy.toml"
    path.write_text(
        text.split("[wind]")[0]
        + '[wind]\nspeed = "10 mph"\nfrom = "9 oclock"\n[[wind.zones]]\nstart = "300 yd"\nspeed = "5 mph"\n'
        + 'from = "3 oclock"\n[site]\nlatitude = "45 deg"\nazimuth = "90 deg"\n[shot]\ncant = "3 deg"\n'
    )
    code, out, err = run(capsys, "pbr", str(path), "--vital", "6in", "--format", "json")
    assert code == 0, err
    cond = json.loads(out)["conditions"]
    assert cond["wind_speed_mph"] == 0 and cond["wind_zones"] == []
    assert cond["latitude_deg"] is None and cond["azimuth_deg"] is None and cond["cant_deg"] == 0
    code, out, err = run(capsys, "pbr", str(path), "--vital", "6in")
    assert code == 0 and "cant" not in out and "wind zone" not in out and "latitude" not in out
