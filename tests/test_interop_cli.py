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
    lines = err.splitlines()
    assert code == 2 and out == ""
    assert lines[0].startswith("coning: error: --bullet '30502': 2 bullets match")
    assert lines[1:] == [
        "  Barnes 30502: Barnes .4 140gr TAC-XP 30502",
        "  Hornady 30502: Hornady .308 168gr A-MAX® 30502",
    ]
    code, _, err = run("profile", "new", "mine", "--bullet", "xyzzy")
    assert code == 2 and "no bullet in the library matches" in err
    assert not (tmp_path / "config" / "coning" / "profiles" / "mine.toml").exists()


def test_profile_new_with_a_bullet_asks_for_its_length(run):
    code, _, err = run("profile", "new", "mine", "--bullet", "hornady 26333")
    assert code == 2 and "bullet.length" in err and "Sg" in err and err.count("\n") == 1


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
    assert prof.bullet.geometry is None and prof.bullet.inertia is None  # nothing left of the base's bullet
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
