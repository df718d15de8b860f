"""``coning profile new / show / validate / list``: complete profiles, exact round trips, no lost files."""

import json
import os
import tomllib

import pytest

from coning import files
from coning import profile as P
from coning.profile_write import profile_values

SECTIONS = {"schema", "name", "description", "bullet", "rifle", "atmosphere", "wind", "table"}


def _body(text: str) -> str:
    """The TOML without the header comment (which names the source file and the date)."""
    return "\n".join(line for line in text.splitlines() if not line.startswith("#"))


@pytest.mark.parametrize("name", P.bundled_names())
def test_round_trip_of_every_bundled_profile(coning, tmp_path, name):
    out = tmp_path / f"{name}.toml"
    p = coning("profile", "new", name, "--from", name, "--out", out)
    assert p.returncode == 0, p.stderr
    written = out.read_text(encoding="utf-8")
    assert SECTIONS <= set(tomllib.loads(written))
    original, loaded = P.load(name), P.load(str(out))
    assert profile_values(loaded) == profile_values(original)
    assert loaded.defaults == () or set(loaded.defaults) <= {"atmosphere.temperature", "atmosphere.pressure"}
    again = tmp_path / "again.toml"
    p = coning("profile", "new", name, "--from", out, "--out", again)
    assert p.returncode == 0, p.stderr
    assert _body(again.read_text(encoding="utf-8")) == _body(written)


def test_round_trip_notices_a_difference():
    """The comparison itself can fail: a changed value is a different profile."""
    a = P.load("paper-308-168")
    b = P.load("paper-308-168", {"rifle.muzzle_velocity": ("--mv", "2801 ft/s")})
    assert profile_values(a) != profile_values(b)
    c = P.load("paper-308-168", {"bullet.bc": ("--bc", 0.218)})
    assert profile_values(a) == profile_values(c)


def test_new_writes_to_the_user_directory_and_names_resolve_there_first(coning, tmp_path):
    p = coning("profile", "new", "paper-308-168", "--from", "paper-308-168", "--set", "rifle.muzzle_velocity=2700 ft/s")
    assert p.returncode == 0, p.stderr
    path = tmp_path / "config" / "coning" / "profiles" / "paper-308-168.toml"
    assert p.stdout == "" and p.stderr.startswith(f"wrote {path}\n")  # every "wrote PATH" goes to stderr
    assert "bundled one of that name is hidden" in p.stderr
    table = coning("table", "paper-308-168", "--format", "json", "--range", "100")
    assert json.loads(table.stdout)["source"] == str(path)
    assert "2700 ft/s" in coning("table", "paper-308-168").stdout
    listed = json.loads(coning("profile", "list", "--format", "json").stdout)["profiles"]
    assert {"name": "paper-308-168", "kind": "user"} == {k: listed[0][k] for k in ("name", "kind")}


def test_new_refuses_to_overwrite(coning, tmp_path):
    assert coning("profile", "new", "mine", "--from", "paper-308-168").returncode == 0
    path = tmp_path / "config" / "coning" / "profiles" / "mine.toml"
    path.write_text(path.read_text() + "# my own notes\n")
    before = path.read_text()
    p = coning("profile", "new", "mine", "--set", "rifle.zero_range=200 yd")
    assert p.returncode == 2
    assert p.stderr == f"coning: error: profile {path}: file exists; add --force to replace it\n"
    assert path.read_text() == before
    out = tmp_path / "elsewhere.toml"
    out.write_text("keep me")
    p = coning("profile", "new", "mine", "--from", "paper-308-168", "--out", out)
    assert p.returncode == 2 and out.read_text() == "keep me"
    p = coning("profile", "new", "mine", "--from", "paper-308-168", "--set", "rifle.zero_range=200 yd", "--force")
    assert p.returncode == 0, p.stderr
    assert 'zero_range = "200 yd"' in path.read_text()


def test_interrupted_write_leaves_the_original(tmp_path):
    path = tmp_path / "mine.toml"
    path.write_text("original = 1\n")

    def crash(fh):
        fh.write(b"schema = 1\n[bul")
        raise KeyboardInterrupt  # the user pressed Ctrl-C half-way

    with pytest.raises(KeyboardInterrupt):
        files.write_atomic(path, crash, force=True)
    assert path.read_text() == "original = 1\n"
    assert os.listdir(tmp_path) == ["mine.toml"]


def test_failing_rename_leaves_the_original(tmp_path, monkeypatch):
    path = tmp_path / "mine.toml"
    path.write_text("original = 1\n")

    def no_space(src, dst):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(files.os, "replace", no_space)
    with pytest.raises(files.IOFailure, match="No space left on device"):  # the environment failed: exit 1
        files.write_text(path, "schema = 1\n", force=True)
    assert path.read_text() == "original = 1\n"
    assert os.listdir(tmp_path) == ["mine.toml"]


def test_new_file_gets_the_usual_mode_and_force_keeps_the_old_one(tmp_path):
    new = files.write_text(tmp_path / "a.toml", "x = 1\n")
    mask = os.umask(0)
    os.umask(mask)
    assert new.stat().st_mode & 0o777 == 0o666 & ~mask
    os.chmod(new, 0o600)
    files.write_text(new, "x = 2\n", force=True)
    assert new.stat().st_mode & 0o777 == 0o600 and new.read_text() == "x = 2\n"


def test_set_and_unset(coning, tmp_path):
    out = tmp_path / "mine.toml"
    p = coning(
        "profile",
        "new",
        "mine",
        "--from",
        "paper-308-168",
        "--out",
        out,
        "--set",
        "rifle.muzzle_velocity=2650 ft/s",
        "--set",
        "bullet.bc=0.243",
        "--set",
        'table.ranges=["100 yd", "600 yd"]',
        "--set",
        "atmosphere.altitude=5000 ft",
        "--set",
        "description=my rifle",
        "--unset",
        "bullet.aero",
    )
    assert p.returncode == 0, p.stderr
    data = tomllib.loads(out.read_text())
    assert data["rifle"]["muzzle_velocity"] == "2650 ft/s" and data["bullet"]["bc"] == 0.243
    assert data["table"]["ranges"] == ["100 yd", "600 yd"] and "aero" not in data["bullet"]
    assert data["description"] == "my rifle" and data["name"] == "mine"
    assert "start" not in data["table"]  # explicit ranges replace start/stop/step
    assert P.load(str(out)).table.ranges == pytest.approx((91.44, 548.64))
    # the atmosphere stays ICAO at the altitude, so editing the altitude later still changes it
    assert data["atmosphere"]["standard"] == "icao" and "temperature" not in data["atmosphere"]
    prof = P.load(str(out))
    assert prof.rifle.muzzle_velocity == pytest.approx(2650 * 0.3048)
    assert prof.air.temperature == pytest.approx(P.icao(5000 * 0.3048).temperature)
    assert "but [bullet.inertia], [bullet.geometry] still describe" in p.stderr  # the BC changed; aero is gone


def test_changing_the_bullet_drops_its_measured_data(coning, tmp_path):
    """A 6.5 mm bullet given over the paper's .308 keeps none of the .308's measured aerodynamics."""
    out = tmp_path / "m.toml"
    p = coning(
        "profile",
        "new",
        "mine",
        "--from",
        "paper-308-168",
        "--set",
        "bullet.weight=140 gr",
        "--set",
        "bullet.diameter=0.264 in",
        "--set",
        "bullet.length=1.422 in",
        "--set",
        "rifle.twist=8 in",
        "--out",
        out,
    )
    assert p.returncode == 0, p.stderr
    assert "dropped [bullet.aero], [bullet.inertia], [bullet.geometry]" in p.stderr and "--keep-aero" in p.stderr
    data = tomllib.loads(out.read_text())
    assert not {"aero", "inertia", "geometry"} & set(data["bullet"])
    kept = tmp_path / "k.toml"
    p = coning(
        "profile",
        "new",
        "mine",
        "--from",
        "paper-308-168",
        "--set",
        "bullet.weight=175 gr",
        "--keep-aero",
        "--out",
        kept,
    )
    assert p.returncode == 0, p.stderr
    assert {"aero", "inertia", "geometry"} <= set(tomllib.loads(kept.read_text())["bullet"])
    assert "[bullet.aero], [bullet.inertia], [bullet.geometry] still describe" in p.stderr
    assert "--unset bullet.aero --unset bullet.inertia --unset bullet.geometry" in p.stderr


def test_new_without_from_starts_blank_and_asks(coning, tmp_path):
    out = tmp_path / "blank.toml"
    p = coning("profile", "new", "mine", "--out", out)
    assert p.returncode == 2 and not out.exists() and p.stderr.count("\n") == 1, p.stderr
    keys = (
        "bullet.weight",
        "bullet.diameter",
        "bullet.drag_model",
        "bullet.bc",
        "rifle.muzzle_velocity",
        "rifle.twist",
    )
    assert f"needs {', '.join(keys[:-1])} and {keys[-1]}: " in p.stderr, p.stderr
    for key in keys:
        assert f"--set '{key}=" in p.stderr, key
    for key in ("bullet.length", "rifle.sight_height", "rifle.zero_range", "rifle.twist_direction"):
        assert key not in p.stderr, key  # estimated, or a conventional default (issue 20)
    sets = [
        f"{k}={v}"
        for k, v in {
            "bullet.weight": "140 gr",
            "bullet.diameter": "0.264 in",
            "bullet.length": "1.422 in",
            "bullet.drag_model": "G7",
            "bullet.bc": "0.326",
            "rifle.muzzle_velocity": "2710 ft/s",
            "rifle.twist": "1:8",
            "rifle.twist_direction": "right",
            "rifle.sight_height": "1.75 in",
            "rifle.zero_range": "100 yd",
        }.items()
    ]
    p = coning("profile", "new", "mine", "--out", out, *[a for s in sets for a in ("--set", s)])
    assert p.returncode == 0, p.stderr
    data = tomllib.loads(out.read_text())
    assert not {"aero", "inertia", "geometry", "max_spin"} & set(data["bullet"])  # nothing of another bullet
    assert data["wind"]["speed"] == "0 mph" and "paper" not in out.read_text().lower()


def test_new_lists_every_problem_and_writes_nothing(coning, tmp_path):
    out = tmp_path / "bad.toml"
    p = coning(
        "profile",
        "new",
        "bad",
        "--from",
        "paper-308-168",
        "--out",
        out,
        "--set",
        "rifle.velocity=3000 ft/s",
        "--set",
        "wind.speed=10 furlongs",
        "--set",
        "bullet.drag_model=G9",
    )
    assert p.returncode == 2 and p.stderr.count("\n") == 1, p.stderr  # every problem, in the one line
    assert p.stderr.startswith("coning: error: --set wind.speed: unknown velocity unit"), p.stderr
    assert "; --set rifle.velocity: unknown key; did you mean 'muzzle_velocity'" in p.stderr, p.stderr
    assert "; --set bullet.drag_model: unknown drag model" in p.stderr, p.stderr
    assert not out.exists() and "Traceback" not in p.stderr


@pytest.mark.parametrize(
    "args,start",
    [
        (["../evil"], "coning: error: NAME '../evil'"),
        (["x.toml"], "coning: error: NAME 'x.toml'"),
        (["x", "--set", "novalue"], "coning: error: --set 'novalue': expected KEY=VALUE"),
        (["x", "--unset", "bullet.nope"], "coning: error: --unset bullet.nope: no such key"),
        (["x", "--from", "nosuch"], "coning: error: nosuch: no such profile"),
        (["x", "--out", "/nonexistent/dir/x.toml"], "coning: error: --out /nonexistent/dir/x.toml: folder"),
    ],
)
def test_bad_new_arguments(coning, args, start):
    p = coning("profile", "new", *args)
    assert p.returncode == 2
    assert p.stderr.startswith(start), p.stderr
    assert "Traceback" not in p.stderr


def test_show_gives_units_and_sources(coning):
    doc = json.loads(coning("profile", "show", "--format", "json").stdout)["values"]
    assert doc["rifle.muzzle_velocity"] == {"value": 2800.0, "unit": "ft/s", "source": "profile"}
    assert doc["atmosphere.temperature"]["value"] == pytest.approx(59.0)
    assert doc["atmosphere.temperature"]["source"].startswith("default: ICAO")
    assert doc["atmosphere.pressure"]["unit"] == "inHg" and doc["atmosphere.pressure"]["source"].startswith("default")
    assert doc["rifle.scope_unit"]["source"].startswith("default")
    assert doc["bullet.weight"] == {"value": 168.0, "unit": "gr", "source": "profile"}
    assert doc["table.ranges"]["value"] == "100 to 1000 every 100"
    flagged = json.loads(coning("profile", "show", "--mv", "2700 ft/s", "--units", "metric", "--format", "json").stdout)
    v = flagged["values"]["rifle.muzzle_velocity"]
    assert v["source"] == "--mv" and v["unit"] == "m/s" and v["value"] == pytest.approx(2700 * 0.3048, rel=1e-6)
    assert flagged["values"]["bullet.weight"] == {
        "value": pytest.approx(168 * 0.06479891, rel=1e-5),
        "unit": "g",
        "source": "profile",
    }


def test_show_of_a_written_profile_has_no_hidden_defaults(coning, tmp_path):
    out = tmp_path / "m.toml"
    assert coning("profile", "new", "m", "--from", "m118lr-175", "--out", out).returncode == 0
    doc = json.loads(coning("profile", "show", out, "--format", "json").stdout)["values"]
    for key in (
        "atmosphere.altitude",
        "atmosphere.humidity",
        "wind.speed",
        "table.units",
        "table.look_angle",
        "rifle.scope_unit",
    ):
        assert doc[key]["source"] == "profile", key
    table = coning("profile", "show", out)
    assert table.returncode == 0 and "rifle.muzzle_velocity" in table.stdout and "ft/s" in table.stdout


def test_validate_lists_every_problem_at_once(coning, tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text(
        'schema = 1\n[bullet]\nweight = "168"\ndiameter = "0.308 in"\nlength = "1.2 in"\n'
        'drag_model = "G9"\nbc = 0.2\ncolour = "red"\n'
        '[rifle]\nmuzzle_velocity = "-2800 ft/s"\ntwist = "12 in"\ntwist_direction = "up"\n'
        'sight_height = "1.5 in"\n[wind]\nspeed = "10 mph"\n'
    )
    good = tmp_path / "good.toml"
    assert coning("profile", "new", "good", "--from", "paper-308-168", "--out", good).returncode == 0
    p = coning("profile", "validate", good, bad)
    assert p.returncode == 2
    assert p.stdout == f"{good}: ok\n"
    problems = p.stderr.splitlines()
    expected = [
        "bullet.weight",
        "bullet.drag_model",
        "bullet.colour",
        "rifle.muzzle_velocity",
        "rifle.twist_direction",
        "wind.from",
    ]
    for key in expected:
        assert any(line.startswith(f"{bad}: {key}") for line in problems), (key, p.stderr)
    assert len(problems) >= len(expected) and "Traceback" not in p.stderr
    ok = coning("profile", "validate", good, "m118lr-175")
    assert ok.returncode == 0 and ok.stdout.splitlines() == [f"{good}: ok", "m118lr-175: ok"]


def test_validate_bad_toml_and_missing_file(coning, tmp_path):
    broken = tmp_path / "broken.toml"
    broken.write_text("[bullet\nweight = 1\n")
    p = coning("profile", "validate", broken, tmp_path / "missing.toml")
    assert p.returncode == 2
    lines = p.stderr.splitlines()
    assert lines[0].startswith(f"{broken}: invalid TOML") and lines[1] == f"{tmp_path / 'missing.toml'}: no such file"


BLANK = [
    *("--set", "bullet.weight=168 gr", "--set", "bullet.diameter=0.308 in", "--set", "bullet.drag_model=G7"),
    *("--set", "bullet.bc=0.218", "--set", "rifle.muzzle_velocity=2700 ft/s", "--set", "rifle.twist=10 in"),
]


def _new(coning, name, *more):
    """A profile from `profile new`'s blank template (no wind.from, no sight height or zero range)."""
    p = coning("profile", "new", name, *BLANK, *more)
    assert p.returncode == 0, p.stderr
    return p


def test_a_wind_speed_flag_without_a_direction_names_the_flag_not_the_file(coning, tmp_path):
    _new(coning, "p1")
    text = (tmp_path / "config" / "coning" / "profiles" / "p1.toml").read_text(encoding="utf-8")
    assert "from" not in tomllib.loads(text)["wind"]
    p = coning("table", "p1", "--wind", "10")
    assert p.returncode == 2 and p.stderr.count("\n") == 1, p.stderr
    assert p.stderr.startswith("coning: error: --wind: '10 mph': a wind speed needs its direction"), p.stderr
    assert "p1.toml" not in p.stderr and "--wind-from" in p.stderr
    assert coning("table", "p1", "--wind", "10", "--wind-from", "9oclock").returncode == 0
    # the speed in the file: the file's key is named
    (tmp_path / "w.toml").write_text(text.replace('speed = "0 mph"', 'speed = "10 mph"'), encoding="utf-8")
    assert 'speed = "10 mph"' in (tmp_path / "w.toml").read_text(encoding="utf-8")
    p = coning("table", tmp_path / "w.toml")
    assert p.returncode == 2 and "w.toml: wind.from: missing" in p.stderr, p.stderr


@pytest.mark.parametrize(
    "units, sight, zero",
    [("metric", "38.1 mm (a scope in low rings)", "91.44 m zero"), ("imperial", "1.5 in", "100 yd")],
)
def test_profile_show_words_the_conventional_values_in_the_documents_units(coning, units, sight, zero):
    _new(coning, "q2", "--set", f"table.units={units}")
    p = coning("profile", "show", "q2", "-f", "json")
    assert p.returncode == 0, p.stderr
    text = p.stdout
    assert f"default: the conventional {sight}" in text and f"default: the conventional {zero}" in text, text
    if units == "metric":
        assert "conventional 1.5 in" not in text and "conventional 100 yd" not in text
    # the table wraps its source column where the profile's path is long: compare its words
    table = " ".join(coning("profile", "show", "q2").stdout.split())
    assert "default:" in table and "conventional" in table
