"""``coning profile import/export`` (a7p), ``coning bullets search`` and ``profile new --bullet``, in process."""

import csv
import io
import json
import tomllib

import pytest

from coning import a7p, bullets
from coning import profile as P
from coning.drag import bc_si
from support import HAND_FILE


@pytest.fixture
def run(monkeypatch, tmp_path, capsys):
    """``coning ARGS...`` through the real entry point (error mapping included): (exit status, stdout, stderr)."""
    monkeypatch.setenv("XDG_CONFIG_HOME", str(tmp_path / "config"))
    monkeypatch.chdir(tmp_path)

    def go(*args):
        from coning.cli import main

        try:
            code = main([str(a) for a in args])
        except SystemExit as exc:
            code = exc.code
        captured = capsys.readouterr()
        return code, captured.out, captured.err

    return go


@pytest.fixture
def hand(tmp_path):
    path = tmp_path / "hand built.a7p"
    path.write_bytes(HAND_FILE)
    return path


def test_import_writes_a_profile_that_loads_and_lists_what_it_left_out(run, hand, tmp_path):
    code, out, err = run("profile", "import", hand, "mine")
    dest = tmp_path / "config" / "coning" / "profiles" / "mine.toml"
    assert code == 0, err
    assert out == "" and err.startswith(f"wrote {dest}\n")  # every "wrote PATH" goes to stderr
    for what in ("switches", "distances", "zero offset", "device_uuid"):
        assert what in err
    prof = P.load("mine")
    assert prof.rifle.muzzle_velocity == pytest.approx(792.5, abs=1e-9)
    assert prof.bullet.mass == pytest.approx(175 * 0.45359237 / 7000, rel=1e-12)
    assert prof.rifle.twist_sign == -1 and prof.rifle.zero_range == pytest.approx(100.0)
    assert "Imported from" in dest.read_text() and "Traceback" not in err


def test_import_default_name_and_no_overwrite_without_force(run, hand, tmp_path):
    assert run("profile", "import", hand)[0] == 0
    dest = tmp_path / "config" / "coning" / "profiles" / "hand-built.toml"
    dest.write_text(dest.read_text() + "# my notes\n")
    before = dest.read_text()
    code, out, err = run("profile", "import", hand)
    assert code == 2 and err == f"coning: error: profile {dest}: file exists; add --force to replace it\n"
    assert dest.read_text() == before
    assert run("profile", "import", hand, "--force")[0] == 0
    assert "# my notes" not in dest.read_text()


@pytest.mark.parametrize(
    "data, reason",
    [
        (HAND_FILE[:-4], "checksum"),
        (HAND_FILE[:10], "truncated"),
        (b"not an a7p file at all, just some text here", "not start with 32 hexadecimal"),
    ],
)
def test_import_refuses_bad_files_in_one_line(run, tmp_path, data, reason):
    bad = tmp_path / "bad.a7p"
    bad.write_bytes(data)
    code, out, err = run("profile", "import", bad)
    assert code == 2 and out == ""
    assert err.startswith(f"coning: error: {bad}: ") and reason in err and err.count("\n") == 1
    assert not (tmp_path / "config" / "coning" / "profiles" / "bad.toml").exists()


def test_import_of_a_missing_file(run, tmp_path):
    code, _, err = run("profile", "import", tmp_path / "nothing.a7p")
    assert code == 2 and err == f"coning: error: {tmp_path / 'nothing.a7p'}: no such file\n"


def test_export_then_decode(run, tmp_path):
    out = tmp_path / "m118.a7p"
    code, stdout, err = run("profile", "export", "m118lr-175", "--format", "a7p", "--out", out)
    assert code == 0, err
    assert stdout == "" and err.startswith(f"wrote {out}\n") and "38.1 mm written as 38 mm" in err
    p = a7p.decode(out.read_bytes())
    assert (p.b_weight, p.b_diameter, p.b_length, p.c_muzzle_velocity, p.r_twist) == (1752, 308, 1240, 7925, 1150)
    assert a7p.BC_TYPES[p.bc_type] == "G7" and [(r.bc_cd, r.mv) for r in p.coef_rows] == [(2430, 0)]
    assert p.distances[p.c_zero_distance_idx] == 9144
    code, _, err = run("profile", "export", "m118lr-175", "--out", out)
    assert code == 2 and "file exists; add --force" in err


def test_export_of_a_blank_template_profile_writes_the_conventional_sight_height_and_zero(run, tmp_path):
    """`profile new` writes no sight height nor zero range; every command flies 1.5 in and 100 yd (issue 20),
    and so does the export, saying so."""
    sets = ["bullet.weight=168 gr", "bullet.diameter=0.308 in", "bullet.drag_model=G7", "bullet.bc=0.218"]
    sets += ["rifle.muzzle_velocity=2700 ft/s", "rifle.twist=10 in"]
    code, _, err = run("profile", "new", "p1", *[a for s_ in sets for a in ("--set", s_)])
    assert code == 0, err
    written = tomllib.loads((tmp_path / "config" / "coning" / "profiles" / "p1.toml").read_text(encoding="utf-8"))
    assert "sight_height" not in written["rifle"] and "zero_range" not in written["rifle"]
    code, _, err = run("profile", "export", "p1", "--out", "p1.a7p")
    assert code == 0, err
    assert "rifle.sight_height: not in the profile; written as coning flies it, the conventional '1.5 in'" in err
    assert "rifle.zero_range: not in the profile; written as coning flies it, the conventional '100 yd'" in err
    p = a7p.decode((tmp_path / "p1.a7p").read_bytes())
    assert p.sc_height == 38  # 1.5 in = 38.1 mm, the format's step 1 mm
    assert p.distances[p.c_zero_distance_idx] == 9144  # 100 yd = 91.44 m, in cm
    assert p.twist_dir == 0  # right


def test_import_export_keeps_the_values_this_coning_reads(run, hand, tmp_path):
    assert run("profile", "import", hand, "mine")[0] == 0
    out = tmp_path / "again.a7p"
    assert run("profile", "export", "mine", "--out", out)[0] == 0
    before, after = a7p.decode(HAND_FILE), a7p.decode(out.read_bytes())
    for f in (
        "profile_name",
        "bullet_name",
        "b_weight",
        "b_diameter",
        "b_length",
        "c_muzzle_velocity",
        "r_twist",
        "twist_dir",
        "sc_height",
        "bc_type",
    ):
        assert getattr(after, f) == getattr(before, f), f
    assert after.distances[after.c_zero_distance_idx] == before.distances[before.c_zero_distance_idx]


@pytest.mark.parametrize(
    "args, reason",
    [
        (("--format", "strelok"), "--format: expected one of a7p"),
        ((), "--out: give the a7p file"),
    ],
)
def test_export_usage(run, args, reason):
    code, _, err = run("profile", "export", "m118lr-175", *args)
    assert code == 2 and reason in err and err.count("\n") == 1


def test_bullets_search_formats(run):
    code, out, _ = run("bullets", "search", "30502", "--format", "json")
    doc = json.loads(out)
    assert code == 0 and doc["count"] == 2
    assert {(r["company"], r["weight_gr"], r["bc_g1"]) for r in doc["rows"]} == {
        ("Barnes", 140, 0.128),
        ("Hornady", 168, 0.475),
    }
    assert set(doc["rows"][0]) >= {
        "company",
        "description",
        "sku",
        "diameter_in",
        "weight_gr",
        "bc_g1",
        "bc_g7",
        "bc_g1_bands",
    }
    code, out, _ = run("bullets", "search", "sierra", "2275", "--format", "json")
    (row,) = json.loads(out)["rows"]
    assert row["bc_g1_bands"] == [
        {"bc": 0.505, "above_fps": 2800},
        {"bc": 0.496, "above_fps": 1800},
        {"bc": 0.485, "above_fps": 0},
    ]
    code, out, _ = run("bullets", "search", "sierra", "2275", "--format", "csv")
    (rec,) = list(csv.DictReader(io.StringIO(out)))
    assert rec["bc_g1_bands"] == "0.505>2800 0.496>1800 0.485>0" and rec["bc_g1"] == ""
    code, out, _ = run("bullets", "search", "6.5", "eld", "match", "--format", "markdown")
    assert code == 0 and "| maker |" in out and "ELD® Match" in out
    code, out, err = run("bullets", "search", "xyzzy", "--format", "json")
    assert code == 0 and json.loads(out)["rows"] == [] and "no bullet matches" in err


def test_profile_new_with_an_ambiguous_bullet_lists_the_candidates(run, tmp_path):
    code, out, err = run("profile", "new", "mine", "--bullet", "30502")
    assert code == 2 and out == ""
    assert err == (
        "coning: error: --bullet '30502': ambiguous: 2 bullets match '30502' (Barnes 30502: Barnes .4 140gr TAC-XP "
        "30502; Hornady 30502: Hornady .308 168gr A-MAX® 30502); give one SKU (with its maker if several share it) "
        "or more words\n"
    )
    code, _, err = run("profile", "new", "mine", "--bullet", "eld")  # many: the first three, and where the rest are
    n = len(bullets.search("eld"))
    assert n > 3 and code == 2 and err.count("\n") == 1
    assert f"ambiguous: {n} bullets match 'eld' (first: " in err and err.count("ELD") >= 3
    assert err.endswith("; `coning bullets search eld` lists them\n")
    code, _, err = run("profile", "new", "mine", "--bullet", "xyzzy")
    assert code == 2 and "no bullet in the library matches" in err and err.count("\n") == 1
    assert not (tmp_path / "config" / "coning" / "profiles" / "mine.toml").exists()


def test_profile_new_with_a_bullet_asks_for_what_has_no_default_at_once(run):
    code, _, err = run("profile", "new", "mine", "--bullet", "hornady 26333")
    assert code == 2 and err.count("\n") == 1, err
    assert "a new profile needs rifle.muzzle_velocity and rifle.twist: --set 'rifle.muzzle_velocity=" in err
    assert "--set 'rifle.twist=" in err and "--from NAME" in err
    assert "bullet.length" not in err and "sight_height" not in err and "zero_range" not in err


def test_profile_new_with_a_bullet_has_the_library_bc_and_weight(run, tmp_path):
    code, _, err = run(
        "profile",
        "new",
        "mine",
        "--from",
        "paper-308-168",
        "--bullet",
        "hornady 26333",
        "--set",
        "bullet.length=1.43 in",
    )
    assert code == 0, err
    prof = P.load("mine")
    (row,) = [r for r in bullets.search("26333") if r.company == "Hornady"]
    assert prof.bullet.drag_model == "G7" and prof.bullet.bc == pytest.approx(bc_si(row.bc_g7), rel=1e-12)
    assert prof.bullet.mass == pytest.approx(row.weight_gr * 0.45359237 / 7000, rel=1e-12)
    assert prof.bullet.diameter == pytest.approx(row.diameter_in * 0.0254, rel=1e-12)
    # nothing left of the base's bullet: the shape and inertias are estimated from the construction
    assert prof.bullet.estimated("geometry") and prof.bullet.estimated("inertia") and prof.bullet.aero is None
    assert prof.bullet.construction == "vld" and not prof.bullet.estimated("length")
    assert "G1 0.697" in err


def test_profile_new_with_sierra_bands(run, tmp_path):
    code, _, err = run(
        "profile", "new", "mine", "--from", "paper-308-168", "--bullet", "sierra 2275", "--set", "bullet.length=1.24 in"
    )
    assert code == 0, err
    text = (tmp_path / "config" / "coning" / "profiles" / "mine.toml").read_text()
    data = tomllib.loads(text)
    prof = P.load("mine")
    if P.known_key("bullet.bc_bands"):  # banded BCs read: the profile holds Sierra's bands
        assert data["bullet"]["bc_bands"][0] == {"bc": 0.505, "above": "2800 ft/s"}
        assert data["bullet"]["bc_atmosphere"] == "asm"
    else:  # until then one BC: the band holding the base profile's 2800 ft/s, the bands kept as a comment
        assert prof.bullet.bc == pytest.approx(bc_si(0.505), rel=1e-12)
        assert '# [bullet] bc_bands = [{ bc = 0.505, above = "2800 ft/s" }' in text
        assert "bc_atmosphere" in err


# --- a trued profile out to a7p, and profile new --from it (issue 23 item 5) -------------------------------


def _trued(run, tmp_path, drag: bool = True) -> str:
    """The 6.5 Creedmoor trued to 9.50 mil at 1000 yd (its box MV 2710 ft/s gives 9.16) and, with ``drag``, to
    23.00 mil at 1600 yd."""
    path = tmp_path / "trued.toml"
    assert run("profile", "new", "trued", "--from", "6.5cm-140-eldm", "--out", path)[0] == 0
    assert run("true", "mv", path, "--at", "1000yd", "--observed", "9.5mil", "--write")[0] == 0
    if drag:
        code, _, err = run("true", "drag", path, "--at", "1600yd", "--observed", "23.0mil", "--write", "--force")
        assert code == 0, err
    return str(path)


def _come_ups(run, profile, ranges="1000,1600") -> list[float]:
    code, out, err = run("table", profile, "--range", ranges, "--format", "json")
    assert code == 0, err
    return [r["elevation_mil"] for r in json.loads(out)["rows"]]


def test_export_of_a_trued_profile_carries_its_muzzle_velocity_and_drag(run, tmp_path):
    trued = _trued(run, tmp_path)
    code, _, err = run("profile", "export", trued, "--out", "t.a7p")
    assert code == 0, err
    p = a7p.decode((tmp_path / "t.a7p").read_bytes())
    doc = tomllib.loads((tmp_path / "trued.toml").read_text())
    assert p.c_muzzle_velocity / 10 == pytest.approx(P.parse_profile(doc, trued).truing.muzzle_velocity, abs=0.05)
    assert p.c_muzzle_velocity / 10 < 810  # not the box 2710 ft/s (826 m/s)
    assert a7p.BC_TYPES[p.bc_type] == "CUSTOM" and "truing.drag_scale: the trued drag written as a CD table" in err
    assert "truing.muzzle_velocity" not in err.split("not carried")[-1]  # carried, so not listed as left out
    assert run("profile", "import", "t.a7p", "back", "--out", "back.toml")[0] == 0
    # the device's holds are coning's trued ones, within the format's steps (0.1 m/s, 1 mm of sight height)
    assert _come_ups(run, "back.toml") == pytest.approx(_come_ups(run, trued), abs=0.02)
    assert _come_ups(run, "back.toml")[0] == pytest.approx(9.50, abs=0.02)


def test_export_warns_once_of_what_changes_the_holds_and_is_not_carried(run, tmp_path):
    trued = _trued(run, tmp_path, drag=False)
    text = (tmp_path / "trued.toml").read_text().replace('method = "mv"\n', 'method = "mv"\nsight_scale = 1.02\n')
    (tmp_path / "trued.toml").write_text(text)
    code, _, err = run("profile", "export", trued, "--out", "t.a7p")
    assert code == 0, err
    warnings = [line for line in err.splitlines() if line.startswith("coning: warning:")]
    assert len(warnings) == 1 and "truing.sight_scale" in warnings[0] and "change the holds" in warnings[0]
    code, _, err = run("-q", "profile", "export", "paper-308-168", "--out", "p.a7p")
    assert code == 0 and err.count("\n") == 1 and "bullet.aero" in err and "spin drift and jump" in err
    code, _, err = run("profile", "export", "m118lr-175", "--out", "m.a7p")
    assert code == 0 and "warning" not in err


def test_profile_new_from_a_trued_profile_drops_its_truing(run, tmp_path):
    trued = _trued(run, tmp_path, drag=False)
    code, _, err = run(
        "profile", "new", "n", "--from", trued, "--set", "rifle.muzzle_velocity=2800 ft/s", "--out", "n.toml"
    )
    assert code == 0, err
    assert "dropped [truing]" in err and "--keep-truing" in err
    assert "truing" not in tomllib.loads((tmp_path / "n.toml").read_text())
    code, out, _ = run("profile", "show", "n.toml", "--format", "json")
    assert P.load(str(tmp_path / "n.toml")).rifle.muzzle_velocity == pytest.approx(2800 * 0.3048)
    code, _, err = run("profile", "new", "k", "--from", trued, "--keep-truing", "--out", "k.toml")
    assert code == 0 and "dropped [truing]" not in err
    assert "muzzle_velocity" in tomllib.loads((tmp_path / "k.toml").read_text())["truing"]


# --- a7p import: what the written profile holds, and what a refused file holds (issue 23 item 6) ----------


def _device_file(path, **fields) -> str:
    """An a7p file of a plain .308 profile with ``fields`` replaced (A7pProfile names)."""
    p = a7p.A7pProfile(
        profile_name="X",
        bullet_name="B",
        c_muzzle_velocity=8000,
        r_twist=1000,
        b_diameter=308,
        b_weight=1750,
        b_length=1240,
        sc_height=40,
        distances=[10000, 20000],
        coef_rows=[a7p.CoefRow(bc_cd=2430, mv=0)],
        user_note="\n",
    )
    for k, v in fields.items():
        setattr(p, k, v)
    path.write_bytes(a7p.encode(p))
    return str(path)


def test_import_writes_no_machine_path_no_empty_description_and_a_plain_bc(run, tmp_path):
    folder = tmp_path / "deep" / "folder"
    folder.mkdir(parents=True)
    src = _device_file(folder / "dev.a7p", coef_rows=[a7p.CoefRow(bc_cd=2430, mv=8000)])
    code, _, err = run("profile", "import", src, "dev", "--out", "dev.toml")
    assert code == 0, err
    text = (tmp_path / "dev.toml").read_text()
    assert str(folder) not in text and "deep" not in text and "Imported from dev.a7p" in text
    doc = tomllib.loads(text)
    assert doc["description"].strip() and doc["description"] == "X: imported from dev.a7p"
    assert doc["bullet"]["bc"] == 0.243 and "bc_bands" not in doc["bullet"]  # one BC row: a plain bc
    assert "one BC applies at every velocity" in err


def test_import_of_a_metric_device_shows_metric(run, tmp_path):
    metric = _device_file(tmp_path / "m.a7p")  # distances 100 and 200 m
    yards = _device_file(tmp_path / "y.a7p", distances=[9144, 18288])  # 100 and 200 yd
    assert run("profile", "import", metric, "m", "--out", "m.toml")[0] == 0
    assert run("profile", "import", yards, "y", "--out", "y.toml")[0] == 0
    assert P.load(str(tmp_path / "m.toml")).table.units == "metric"
    assert P.load(str(tmp_path / "y.toml")).table.units == "imperial"
    code, out, _ = run("table", "m.toml", "--format", "json")
    assert code == 0 and "range_m" in json.loads(out)["rows"][0]


def test_a_legacy_cdm_file_is_refused_saying_it_holds_mach_times_10(run, tmp_path):
    rows = [a7p.CoefRow(bc_cd=3000, mv=m) for m in (5, 8, 10, 12, 20, 40)]  # Mach 0.5 to 4.0, x 10
    src = _device_file(tmp_path / "cdm.a7p", bc_type=2, coef_rows=rows)
    code, _, err = run("profile", "import", src, "cdm", "--out", "cdm.toml")
    assert code == 2 and err.count("\n") == 1
    assert "Mach 0.5 to 4 read as Mach x 10 (the legacy CDM layout)" in err and "0.0005" in err


def test_a_file_holding_an_unusable_profile_says_what_it_holds(run, tmp_path):
    src = _device_file(tmp_path / "broken.a7p", c_muzzle_velocity=500000, r_twist=1, sc_height=100000)
    code, _, err = run("profile", "import", src, "b", "--out", "b.toml")
    assert code == 2 and err.count("\n") == 1 and "profile validate" not in err
    for what in ("'50000 m/s'", "c_muzzle_velocity", "sc_height", "r_twist", "the a7p file decodes"):
        assert what in err, what
