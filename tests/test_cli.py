"""The installed ``coning`` command, run as a real process: contracts, numbers and bad input."""

import json
import math

import pytest

from support import REFERENCE

REF_ARGS = [
    "--mv",
    "2650",
    "--bc",
    "0.223",
    "--length",
    "1.215",
    "--sight-height",
    "1.5",
    "--zero",
    "100",
    "--wind",
    "10",
    "--wind-from",
    "9oclock",
    "--no-jump",
    "--no-spin-drift",
]
IMPERIAL_ROW_KEYS = {
    "range_yd",
    "drop_in",
    "elevation_moa",
    "elevation_mil",
    "windage_in",
    "windage_moa",
    "windage_mil",
    "velocity_fps",
    "mach",
    "energy_ftlb",
    "time_s",
}
METRIC_ROW_KEYS = {
    "range_m",
    "drop_cm",
    "elevation_moa",
    "elevation_mil",
    "windage_cm",
    "windage_moa",
    "windage_mil",
    "velocity_mps",
    "mach",
    "energy_j",
    "time_s",
}


def test_default_table_runs(coning):
    p = coning("table")
    assert p.returncode == 0, p.stderr
    assert "paper-308-168" in p.stdout and "\nrange " in p.stdout and "\n   yd " in p.stdout
    assert "\x1b[" not in p.stdout and "┃" not in p.stdout  # piped: no colour, no box drawing


def test_reference_trajectory_through_the_cli(coning_json):
    doc = coning_json("table", *REF_ARGS)
    assert doc["zero"]["bore_elevation_moa"] == pytest.approx(3.9233, abs=0.01)
    assert not doc["corrections"]["jump"]["applied"] and not doc["corrections"]["spin_drift"]["applied"]
    rows = {round(r["range_yd"]): r for r in doc["rows"]}
    assert set(rows) == set(REFERENCE)
    for yd, (drop, drop_moa, wind, v, energy, t) in REFERENCE.items():
        r = rows[yd]
        assert IMPERIAL_ROW_KEYS <= set(r)
        assert r["drop_in"] == pytest.approx(drop, abs=0.3)
        assert r["elevation_moa"] == pytest.approx(drop_moa, abs=0.02)
        assert r["windage_in"] == pytest.approx(wind, abs=0.3)
        assert r["windage_moa"] < 0 or yd == 0  # drift to the right: dial left
        assert r["velocity_fps"] == pytest.approx(v, abs=2)
        assert r["energy_ftlb"] == pytest.approx(energy, abs=1.5)
        assert r["time_s"] == pytest.approx(t, abs=0.002)


def test_metric_and_imperial_agree(coning_json):
    imp = coning_json("table", "--range", "100:1000:300")
    met = coning_json("table", "--units", "metric", "--range", "91.44:914.4:274.32")
    assert len(imp["rows"]) == len(met["rows"]) == 4
    for a, b in zip(imp["rows"], met["rows"]):
        assert METRIC_ROW_KEYS <= set(b)
        assert b["range_m"] == pytest.approx(a["range_yd"] * 0.9144, abs=1e-3)
        assert b["drop_cm"] == pytest.approx(a["drop_in"] * 2.54, abs=0.01)
        assert b["windage_cm"] == pytest.approx(a["windage_in"] * 2.54, abs=0.01)
        assert b["velocity_mps"] == pytest.approx(a["velocity_fps"] * 0.3048, abs=0.05)
        assert b["energy_j"] == pytest.approx(a["energy_ftlb"] * 1.3558179, rel=1e-3)
        assert b["elevation_moa"] == pytest.approx(a["elevation_moa"], abs=0.001)


def test_metric_bare_numbers(coning_json):
    a = coning_json("table", "--units", "metric", "--mv", "800", "--range", "300")
    b = coning_json("table", "--mv", "800 m/s", "--range", "300 m")
    assert a["rows"][0]["drop_cm"] == pytest.approx(b["rows"][0]["drop_in"] * 2.54, abs=0.01)


def test_csv_and_markdown(coning):
    csv = coning("table", "--format", "csv", "--range", "100,500")
    assert csv.returncode == 0
    lines = csv.stdout.strip().splitlines()
    assert lines[0].split(",")[:4] == ["range_yd", "drop_in", "elevation_moa", "elevation_mil"]
    assert len(lines) == 3
    md = coning("table", "--format", "markdown", "--range", "100,500")
    assert md.returncode == 0 and "| range yd |" in md.stdout


def test_jump_in_table_matches_the_jump_angle(coning_json):
    """Table with 10 mph from the left minus --no-jump, at 1000 yd = jump angle x (1000 yd - 10 yd)."""
    on = coning_json("table", "--wind", "10", "--wind-from", "9oclock", "--range", "1000", "--no-spin-drift")
    off = coning_json(
        "table", "--wind", "10", "--wind-from", "9oclock", "--range", "1000", "--no-spin-drift", "--no-jump"
    )
    angle = on["corrections"]["jump"]["angle_mrad"] * 1e-3
    diff = off["rows"][0]["drop_in"] - on["rows"][0]["drop_in"]
    assert diff == pytest.approx(angle * 990 * 36, abs=0.05), f"{diff:.3f} in vs {angle * 990 * 36:.3f}"
    assert angle * 1e3 == pytest.approx(-0.1020, abs=0.0005), "the table's default jump is McCoy's Eq 12.98"
    assert on["corrections"]["jump"]["method"] == "mccoy"


def test_spin_drift_in_table(coning_json):
    """The table's spin drift is ``coning drift``'s (from the bore line) less what the 100 yd zero took out:
    SD(1000) - 10 SD(100)."""
    on = coning_json("table", "--range", "1000", "--no-jump")
    off = coning_json("table", "--range", "1000", "--no-jump", "--no-spin-drift")
    at_zero, at_1000 = coning_json("drift", "--range", "100,1000")["rows"]
    sd = on["rows"][0]["windage_in"] - off["rows"][0]["windage_in"]
    assert sd == pytest.approx(at_1000["spin_drift_in"] - 10 * at_zero["spin_drift_in"], abs=0.01)
    assert sd == pytest.approx(on["rows"][0]["spin_drift_in"], abs=0.01)
    litz = coning_json("table", "--range", "1000", "--no-jump", "--drift-method", "litz")
    assert litz["rows"][0]["windage_in"] - off["rows"][0]["windage_in"] == pytest.approx(
        at_1000["spin_drift_litz_in"] - 10 * at_zero["spin_drift_litz_in"], abs=0.011
    )


def test_jump_command_contract(coning_json):
    doc = coning_json("jump", "--wind", "10")
    assert [r["wind_from_clock"] for r in doc["rows"]] == [9, 3]
    left, right = doc["rows"]
    for k in (
        "wind_from_clock",
        "crosswind_mph",
        "vertical_mrad",
        "vertical_moa",
        "horizontal_mrad",
        "firing_point_mrad",
        "mccoy_mrad",
        "mccoy_adjusted_mrad",
        "litz_mrad",
        "offsets",
    ):
        assert k in left
    assert left["vertical_mrad"] == pytest.approx(-0.1233, abs=0.002)
    assert right["vertical_mrad"] == -left["vertical_mrad"]
    assert left["crosswind_mph"] == pytest.approx(10)
    assert [o["range_yd"] for o in left["offsets"]] == [100, 200, 300, 600, 1000]
    off200 = next(o for o in left["offsets"] if o["range_yd"] == 200)
    # the offsets follow the method the tables apply (McCoy by default), the others beside it (issue 25 item 5)
    assert doc["applied_method"] == "mccoy" and left["applied_mrad"] == left["mccoy_mrad"]
    assert off200["vertical_in"] == off200["mccoy_in"] == pytest.approx(-0.70, abs=0.01)
    assert off200["coning_in"] == pytest.approx(-0.84, abs=0.01)
    assert off200["litz_in"] == pytest.approx(left["litz_mrad"] * 1e-3 * 190 * 36, abs=0.01)
    coning = coning_json("jump", "--wind", "10", "--jump-method", "coning")
    assert coning["applied_method"] == "coning"
    assert next(o for o in coning["rows"][0]["offsets"] if o["range_yd"] == 200)["vertical_in"] == off200["coning_in"]
    head = coning_json("jump", "--wind", "10", "--wind-from", "12oclock")  # no crosswind: said, not zeros
    assert head["crosswind"] is False and head["rows"] == [] and "no crosswind" in head["wind"][0]


def test_stability_contract(coning_json):
    doc = coning_json("stability")
    for k in (
        "spin_rps",
        "spin_rpm",
        "sg",
        "sg_miller",
        "sg_linear",
        "R",
        "f1_hz",
        "f2_hz",
        "t2_ms",
        "tn_ms",
        "cone_apex_distance_in",
        "iy_over_ix",
        "sources",
    ):
        assert k in doc
    assert doc["sg"] == pytest.approx(1.750, abs=0.0005)
    assert doc["cone_apex_distance_in"] == pytest.approx(1.475, abs=0.0005)
    assert doc["sources"]["cm_alpha"].startswith("measured")
    given = coning_json("stability", "--sg", "1.74")
    assert given["sg"] == 1.74 and given["sg_source"] == "given (a measured Sg)"
    miller = coning_json("stability", "m118lr-175")
    assert miller["sg_linear"] is None and miller["sources"]["cm_alpha"].startswith("backed out")


def test_twist_contract(coning_json):
    doc = coning_json("twist")
    for k in ("hyper_stable_twist_cal", "hyper_stable_twist_in", "e", "cs_alpha", "greenhill_twist_in", "miller"):
        assert k in doc
    assert doc["hyper_stable_twist_cal"] == pytest.approx(37.70, abs=0.01)
    assert doc["hyper_stable_twist_in"] == pytest.approx(11.61, abs=0.01)
    assert [m["sg"] for m in doc["miller"]] == [1.5, 2.0, 2.5]
    assert coning_json("twist", "--target-sg", "3")["miller"][0]["sg"] == 3


def test_drift_contract(coning_json):
    doc = coning_json("drift", "--sg", "1.74", "--range", "1000")
    for k in ("scf", "yaw_of_repose_mrad", "t_ss_s", "rows"):
        assert k in doc
    for k in (
        "range_yd",
        "drop_bore_in",
        "spin_drift_in",
        "spin_drift_mpm_in",
        "spin_drift_paper_in",
        "spin_drift_coning_in",
        "spin_drift_litz_in",
    ):
        assert k in doc["rows"][0]
    assert doc["scf_source"] == "mpm" and doc["scf"] == pytest.approx(doc["scf_fit"]["scf"])
    assert doc["firing_point"]["scf"] == pytest.approx(0.01561, rel=0.025)
    fp = coning_json("drift", "--sg", "1.74", "--range", "1000", "--scf", "firing-point")
    assert fp["scf_source"] == "firing-point" and fp["scf"] == fp["firing_point"]["scf"]
    given = coning_json("drift", "--range", "1000", "--scf", "0.0156")
    assert given["scf_source"] == "given" and given["scf"] == 0.0156
    metric = coning_json("drift", "m118lr-175", "--method", "mpm", "--range", "914.4", "--units", "metric")
    assert metric["rows"][0]["spin_drift_mpm_cm"] == pytest.approx(9.37 * 2.54, rel=0.01)


@pytest.mark.parametrize("name", ["paper-308-168", "m118lr-175", "6.5cm-140-eldm", "223-77-smk", "338lm-300-smk"])
def test_bundled_profiles(coning_json, name):
    doc = coning_json("table", name)
    assert len(doc["rows"]) >= 10
    assert all(math.isfinite(v) for r in doc["rows"] for v in r.values())


def test_version_and_help(coning):
    assert coning("--version").stdout.strip().startswith("coning ")
    for cmd in ("table", "stability", "twist", "jump", "drift"):
        h = coning(cmd, "--help")
        assert h.returncode == 0 and "Example: coning" in h.stdout


# --- bad input: one line on stderr, exit 2, no traceback -------------------------------------


def _one_clear_line(p, *needles):
    assert p.returncode == 2, (p.returncode, p.stdout, p.stderr)
    assert "Traceback" not in p.stderr
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1, p.stderr
    for n in needles:
        assert n in lines[0], (n, lines[0])
    return lines[0]


def write(tmp_path, text, name="p.toml"):
    f = tmp_path / name
    f.write_text(text)
    return str(f)


GOOD = """
schema = 1
[bullet]
weight = "168 gr"
diameter = "0.308 in"
length = "1.226 in"
drag_model = "G7"
bc = 0.218
[rifle]
muzzle_velocity = "2800 ft/s"
twist = "12 in"
twist_direction = "right"
sight_height = "1.5 in"
zero_range = "100 yd"
"""


def test_good_minimal_profile(coning, tmp_path):
    f = write(tmp_path, GOOD)
    p = coning("table", f, "--format", "json")
    assert p.returncode == 0, p.stderr
    # Without geometry or measured aero data the bullet is estimated from its construction (docs/estimation.md),
    # the default corrections apply and say so; Litz's rules need only Miller's Sg.
    doc = json.loads(p.stdout)
    assert doc["corrections"]["spin_drift"]["applied"] and doc["corrections"]["spin_drift"]["method"] == "scf"
    assert doc["sg"] == pytest.approx(1.695, abs=0.001)
    assert doc["estimates"]["construction"] == "match-boattail"  # the default for a G7 BC
    assert doc["estimates"]["construction_source"] == "default for a G7 BC"
    assert doc["estimates"]["sources"]["bullet.inertia"].startswith("estimated from construction")
    windy = json.loads(
        coning("table", f, "--wind", "10", "--wind-from", "9oclock", "--jump-method", "litz", "--format", "json").stdout
    )
    assert windy["corrections"]["jump"]["method"] == "litz"
    assert windy["corrections"]["jump"]["angle_moa"] == pytest.approx(
        -(0.01 * 1.695 - 0.0024 * 3.98 + 0.032) * 10, abs=0.002
    )


def test_invalid_toml(coning, tmp_path):
    text = GOOD + "\n[wind\nspeed = 3\n"
    line = text.splitlines().index("[wind") + 1
    f = write(tmp_path, text)
    _one_clear_line(coning("table", f), f, "invalid TOML", f"line {line}, column 6")


def test_unreadable_file(coning, tmp_path):
    d = tmp_path / "dir.toml"
    d.mkdir()
    _one_clear_line(coning("table", str(d)), str(d), "is a directory")


def test_missing_required_key(coning, tmp_path):
    f = write(tmp_path, GOOD.replace('muzzle_velocity = "2800 ft/s"\n', ""))
    _one_clear_line(coning("table", f), f, "rifle.muzzle_velocity", "missing required key", "2800 ft/s")


def test_unknown_key_did_you_mean(coning, tmp_path):
    f = write(tmp_path, GOOD.replace("bc = 0.218", 'bc = 0.218\nweigth = "1 gr"'))
    _one_clear_line(coning("table", f), f, "bullet.weigth", "did you mean 'weight'")


@pytest.mark.parametrize(
    "old,new,needles",
    [
        ('weight = "168 gr"', 'weight = "168"', ["bullet.weight", "missing unit", "168 gr"]),
        ('weight = "168 gr"', 'weight = "168 grams"', ["bullet.weight", "unknown mass unit"]),
        ('twist = "12 in"', 'twist = "12 mph"', ["rifle.twist", "unknown length unit"]),
        ('weight = "168 gr"', "weight = 168", ["bullet.weight", "missing unit"]),
    ],
)
def test_wrong_or_missing_unit(coning, tmp_path, old, new, needles):
    f = write(tmp_path, GOOD.replace(old, new))
    _one_clear_line(coning("table", f), f, *needles)


@pytest.mark.parametrize(
    "old,new,key",
    [
        ('weight = "168 gr"', 'weight = "0 gr"', "bullet.weight"),
        ('diameter = "0.308 in"', 'diameter = "-0.308 in"', "bullet.diameter"),
        ("bc = 0.218", "bc = 0", "bullet.bc"),
        ('muzzle_velocity = "2800 ft/s"', 'muzzle_velocity = "-2800 ft/s"', "rifle.muzzle_velocity"),
        ('twist = "12 in"', 'twist = "0 in"', "rifle.twist"),
    ],
)
def test_non_positive(coning, tmp_path, old, new, key):
    f = write(tmp_path, GOOD.replace(old, new))
    _one_clear_line(coning("table", f), f, key, "must be positive")


def test_unknown_drag_model(coning, tmp_path):
    f = write(tmp_path, GOOD.replace('drag_model = "G7"', 'drag_model = "G9"'))
    _one_clear_line(coning("table", f), f, "bullet.drag_model", "G1, G2, G5, G6, G7, G8, GI, GS")


def test_range_not_reached(coning):
    line = _one_clear_line(coning("table", "--range", "1000,9000"), "9000 yd is not reached")
    assert "last requested range reached is 1000 yd" in line


def test_unknown_profile_lists_bundled(coning):
    line = _one_clear_line(coning("table", "m118lr"), "no such profile", "m118lr-175", "paper-308-168")
    assert "did you mean" in line.lower()


def test_bad_flags(coning):
    _one_clear_line(coning("table", "--mv", "fast"), "--mv", "velocity")
    _one_clear_line(coning("table", "--bc", "x"), "--bc", "expected a number")
    _one_clear_line(coning("table", "--mv", "-5"), "--mv", "must be positive")
    _one_clear_line(coning("table", "--range", "1:2"), "--range", "START:STOP:STEP")
    _one_clear_line(coning("table", "--format", "yaml"), "--format", "table, csv, json, markdown")
    _one_clear_line(coning("table", "--frmat", "json"), "No such option")
    _one_clear_line(coning("jump", "--wind-from", "13oclock"), "--wind-from")
    _one_clear_line(coning("stability", "--sg", "0.8"), "unstable")


def test_validate_lists_every_problem(coning, tmp_path):
    f = write(
        tmp_path,
        GOOD.replace('weight = "168 gr"', 'weight = "168"')
        .replace("bc = 0.218", "bc = -1")
        .replace('twist_direction = "right"', 'twist_direction = "up"'),
    )
    p = coning("profile", "validate", f)
    assert p.returncode == 2
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 3 and "Traceback" not in p.stderr
    assert any("bullet.weight" in x for x in lines) and any("bullet.bc" in x for x in lines)
    assert any("rifle.twist_direction" in x for x in lines)
    ok = coning("profile", "validate", write(tmp_path, GOOD, "good.toml"))
    assert ok.returncode == 0


def test_missing_aero_input_is_estimated_and_said(coning, tmp_path):
    f = write(tmp_path, GOOD)
    for cmd in ("stability", "table"):
        p = coning(cmd, f)
        text = " ".join(p.stdout.split())
        assert p.returncode == 0 and "estimated from construction (match-boattail, default for a G7 BC)" in text
        assert "Sg 1.69 ± 0.06" in text  # Miller's Sg with the 3.5 % of docs/estimation.md


def test_left_hand_twist_flag(coning_json):
    rh = coning_json("jump", "--wind", "10", "--wind-from", "9oclock")
    lh = coning_json("jump", "--wind", "10", "--wind-from", "9oclock", "--twist-direction", "left")
    assert lh["rows"][0]["vertical_mrad"] == -rh["rows"][0]["vertical_mrad"]
    assert lh["sign_convention"].startswith("left-hand twist")


@pytest.mark.parametrize(
    "flag,value,needle",
    [
        ("--weight", "1e308", "1 to 2000 gr"),
        ("--diameter", "5", "0.1 to 1 in"),
        ("--twist", "0.5", "5 to 400"),
        ("--temperature", "500", "-80 to 70 degC"),
        ("--pressure", "0.001", "3 to 35 inHg"),
        ("--length", "0.01", "0.5 to 10"),
        ("--wind", "1e308", "224 mph"),
        ("--mv", "9000", "2000 m/s"),
    ],
)
def test_values_outside_what_coning_models(coning, flag, value, needle):
    _one_clear_line(coning("table", flag, value), flag, needle)
