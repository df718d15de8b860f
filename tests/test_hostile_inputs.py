"""Issue 23 items 3 and 7: a single-valued flag given twice, an empty list item and an --out of no known format
are refused naming the flag; a profile, drag table or observations file nested too deep or too large is
refused with one line and exit 2; the messages name the real culprit (a sigma, a band's `above`); CSV files
with a byte-order mark are read."""

from __future__ import annotations

from pathlib import Path

import pytest

BAND_PROFILE = """\
name = "bands"
[bullet]
weight = "168 gr"
diameter = "0.308 in"
length = "1.215 in"
drag_model = "G1"
bc_bands = [{ bc = 0.462, above = "2600 ft/s" }, { bc = 0.447 }, { bc = 0.424 }]
[rifle]
muzzle_velocity = "2650 ft/s"
twist = "10 in"
twist_direction = "right"
sight_height = "1.5 in"
zero_range = "100 yd"
"""


def _one_line_refusal(p, *says: str) -> str:
    assert p.returncode == 2, (p.stdout, p.stderr)
    assert "Traceback" not in p.stderr and p.stderr.count("\n") == 1, p.stderr
    for s in says:
        assert s in p.stderr, p.stderr
    return p.stderr


# --- item 3: repeated flags, empty list items, --out extensions ---------------------------------------------


@pytest.mark.parametrize(
    "args, flag",
    [
        (["table", "--range", "100", "--range", "300"], "--range/-r"),
        (["table", "-r100", "--range=300"], "--range/-r"),
        (["jump", "--wind", "10", "--wind", "5"], "--wind"),
        (["table", "--jump", "--no-jump"], "--jump/--no-jump"),
        (["card", "--units", "metric", "--units", "imperial"], "--units/-u"),
        (["drift", "--format", "json", "-f", "csv"], "--format/-f"),
        (["profile", "show", "--mv", "2700", "--mv", "2800"], "--mv"),
    ],
)
def test_a_single_valued_flag_given_twice_is_refused_naming_it(coning, args, flag):
    _one_line_refusal(coning(*args), f"{flag} is given more than once")


def test_repeatable_flags_still_repeat(coning):
    assert coning("-q", "table", "-q", "--quiet", "--range", "100").returncode == 0
    zones = ["--wind-zone", "300yd:10mph@3oclock", "--wind-zone", "600yd:5mph@9oclock"]
    assert coning("table", "--range", "700", *zones).returncode == 0


@pytest.mark.parametrize(
    "args, flag",
    [
        (["table", "--range", "100,,300"], "--range"),
        (["table", "--range", "100,300,"], "--range"),
        (["card", "--winds", "5,,10"], "--winds"),
        (["table", "--target-speed", "3,"], "--target-speed"),
        (["table", "--columns", "range_yd,,drop_in"], "--columns"),
    ],
)
def test_an_empty_list_item_is_refused(coning, args, flag):
    _one_line_refusal(coning(*args), flag, "empty item")


@pytest.mark.parametrize(
    "args, formats",
    [
        (["card", "--out", "card.xyz"], "html (.html, .htm)"),
        (["profile", "export", "m118lr-175", "--out", "m118.xyz"], "a7p (.a7p)"),
        (["profile", "new", "mine", "--from", "m118lr-175", "--out", "mine.xyz"], "toml (.toml)"),
        (["simulate", "--duration", "0.01", "--csv", "s.xyz"], "csv (.csv)"),
    ],
)
def test_an_out_file_of_no_known_format_is_refused_with_the_formats(coning, tmp_path, args, formats):
    _one_line_refusal(coning(*args), ".xyz is not a file format", formats)
    assert not list(tmp_path.glob("*.xyz"))


# --- item 7: too deep, too large ------------------------------------------------------------------------------


def test_a_profile_nested_1000_deep_is_refused_in_one_line(coning_process, tmp_path):
    deep = tmp_path / "deep.toml"
    deep.write_text("a = " + "[" * 1000 + "]" * 1000 + "\n", encoding="utf-8")
    for args in (["profile", "validate", deep], ["table", deep]):
        p = coning_process(*args)
        assert p.returncode == 2 and "Traceback" not in p.stderr and "RecursionError" not in p.stderr
        assert "nested too deeply" in p.stderr and len(p.stderr.splitlines()) == 1, p.stderr


def test_every_reader_of_a_deep_profile_or_value_answers_in_one_line(coning, tmp_path):
    deep = tmp_path / "deep.toml"
    deep.write_text("a = " + "[" * 1000 + "]" * 1000 + "\n", encoding="utf-8")
    for args in (
        ["true", "mv", deep, "--at", "600yd", "--observed", "4mil", "--write"],  # the [truing] check reads it first
        ["profile", "new", "x", "--from", deep, "--out", tmp_path / "x.toml"],
        ["profile", "new", "x", "--from", "m118lr-175", "--set", "rifle.zero_range=" + "[" * 1000 + "]" * 1000],
    ):
        p = coning(*args)
        assert p.returncode == 2 and "Traceback" not in p.stderr and len(p.stderr.splitlines()) == 1, p.stderr
    assert not (tmp_path / "x.toml").exists()


def test_a_profile_nested_deeper_than_any_profile_key_is_refused_naming_the_key(coning, tmp_path):
    deep = tmp_path / "deep.toml"
    deep.write_text("[bullet]\nbc = " + "[" * 20 + "0.3" + "]" * 20 + "\n", encoding="utf-8")
    _one_line_refusal(coning("table", deep), "bullet.bc", "nested more than 16 levels deep")


def test_a_profile_too_large_is_refused(coning, tmp_path):
    big = tmp_path / "big.toml"
    big.write_text("# padding\n" * 200_000, encoding="utf-8")  # 2 MB of comments
    _one_line_refusal(coning("table", big), "big.toml: too large", "at most 1 MiB")


def test_an_observations_file_too_large_is_refused(coning, tmp_path):
    big = tmp_path / "obs.csv"
    big.write_text("range,come_up,unit,sigma\n" + "1000yd,9.3,mil,0.1\n" * 80_000, encoding="utf-8")
    _one_line_refusal(coning("true", "fit", "6.5cm-140-eldm", "--observations", big), "--observations", "too large")


def test_a_drag_table_too_large_is_refused(coning, tmp_path):
    (tmp_path / "cd.csv").write_text("mach,cd\n" + "".join(f"{k / 1e5:.5f},0.3\n" for k in range(100_000)))
    prof = tmp_path / "custom.toml"
    prof.write_text(
        BAND_PROFILE.replace('drag_model = "G1"\n', 'drag_model = "custom"\n')
        .replace('bc_bands = [{ bc = 0.462, above = "2600 ft/s" }, { bc = 0.447 }, { bc = 0.424 }]\n', "")
        .replace("[rifle]", '[bullet.drag_table]\nfile = "cd.csv"\n[rifle]')
    )
    _one_line_refusal(coning("table", prof), "cd.csv", "too large")


# --- item 7: the real culprit --------------------------------------------------------------------------------


def test_a_bc_band_missing_above_is_named(coning, tmp_path):
    prof = tmp_path / "bands.toml"
    prof.write_text(BAND_PROFILE, encoding="utf-8")
    err = _one_line_refusal(coning("table", prof))
    assert "bullet.bc_bands[2].above: missing" in err and "bullet.bc_bands[1] leaves out `above` too" in err
    assert "same velocity" not in err


def test_two_bands_at_the_same_velocity_are_named(coning, tmp_path):
    prof = tmp_path / "bands.toml"
    prof.write_text(BAND_PROFILE.replace("{ bc = 0.447 }", '{ bc = 0.447, above = "2600 ft/s" }'))
    _one_line_refusal(coning("table", prof), "bullet.bc_bands[0] and bullet.bc_bands[1] both start")


HEADER = "range,come_up,unit,sigma\n"


@pytest.mark.parametrize(
    "row, says",
    [
        # a come-up in mil, MOA, clicks, a drop in inches, a chronograph row: a bad sigma names the sigma
        ("1000yd,9.3,mil,nan", "sigma: expected a positive finite number (in the row's unit, mil)"),
        ("1000yd,32,moa,inf", "sigma: expected a positive finite number (in the row's unit, moa)"),
        ("1000yd,93,clicks,x", "sigma: expected a positive finite number (in the row's unit, clicks)"),
        ("1000yd,335,in,-", "sigma: expected a positive finite number (in the row's unit, in)"),
        ("15ft,2650,fps,nan", "sigma: expected a positive finite number (in the row's unit, fps)"),
        ("1000yd,9.3,mil,-0.1", "sigma must be positive, got '-0.1'"),
        ("15ft,2650,fps,0", "sigma must be positive, got '0'"),
        ("1000yd,9.3,mil,10fps", "sigma: 10 fps is a velocity, not a come-up"),
        ("15ft,2650,fps,0.1mil", "sigma: unknown velocity unit 'mil'"),
        # and a bad value names the value
        ("1000yd,9.3,parsec,0.1", "come_up: unknown come-up unit 'parsec'"),
        ("1000yd,9.3,,0.1", "come_up '9.3' has no unit"),
        ("-5yd,9.3,mil,0.1", "range must be positive"),
    ],
)
def test_every_row_kind_of_an_observations_file_names_its_culprit(coning, tmp_path, row, says):
    obs = tmp_path / "obs.csv"
    obs.write_text(HEADER + row + "\n", encoding="utf-8")
    err = _one_line_refusal(coning("true", "fit", "6.5cm-140-eldm", "--observations", obs), f"{obs}:2", says)
    assert ("unknown come-up unit 'mil'" not in err) and ("unknown come-up unit 'fps'" not in err)


def test_an_observations_file_with_a_byte_order_mark_is_read(coning, tmp_path):
    rows = "600yd,4.1,mil,0.1\n800yd,6.4,mil,0.1\n1000yd,9.3,mil,0.1\n"
    plain, marked = tmp_path / "plain.csv", tmp_path / "marked.csv"
    plain.write_text(HEADER + rows, encoding="utf-8")
    marked.write_bytes(b"\xef\xbb\xbf" + (HEADER + rows).encode())
    a = coning("true", "fit", "6.5cm-140-eldm", "--observations", plain, "--format", "json")
    b = coning("true", "fit", "6.5cm-140-eldm", "--observations", marked, "--format", "json")
    assert a.returncode == 0 and b.returncode == 0, b.stderr
    assert a.stdout == b.stdout


def test_a_drag_table_with_a_byte_order_mark_is_read(coning, tmp_path):
    table = "mach,cd\n0.0,0.12\n0.8,0.125\n1.0,0.36\n1.2,0.39\n2.0,0.30\n3.0,0.24\n5.0,0.18\n"
    prof = BAND_PROFILE.replace('drag_model = "G1"\n', 'drag_model = "custom"\n').replace(
        'bc_bands = [{ bc = 0.462, above = "2600 ft/s" }, { bc = 0.447 }, { bc = 0.424 }]\n', ""
    )
    results = []
    for name, data in (("plain", table.encode()), ("marked", b"\xef\xbb\xbf" + table.encode())):
        (tmp_path / f"{name}.csv").write_bytes(data)
        path = tmp_path / f"{name}.toml"
        path.write_text(prof.replace("[rifle]", f'[bullet.drag_table]\nfile = "{name}.csv"\n[rifle]'))
        p = coning("table", path, "--range", "1000", "--format", "csv")
        assert p.returncode == 0, p.stderr
        results.append(p.stdout)
    assert results[0] == results[1]


@pytest.mark.parametrize(
    "name, says", [("/dev/zero", "not a regular file (a pipe or a device)"), (".", "is a directory")]
)
def test_a_drag_table_that_is_a_device_or_a_folder_is_refused_without_reading_it(coning, tmp_path, name, says):
    prof = tmp_path / "custom.toml"
    prof.write_text(
        BAND_PROFILE.replace('drag_model = "G1"\n', 'drag_model = "custom"\n')
        .replace('bc_bands = [{ bc = 0.462, above = "2600 ft/s" }, { bc = 0.447 }, { bc = 0.424 }]\n', "")
        .replace("[rifle]", f'[bullet.drag_table]\nfile = "{name}"\n[rifle]')
    )
    _one_line_refusal(coning("table", prof), "bullet.drag_table.file: cannot read", says)


@pytest.mark.parametrize(
    "args, flag",
    [
        (["true", "fit", "6.5cm-140-eldm", "--observations"], "--observations"),
        (["true", "fit", "6.5cm-140-eldm", "--chrono-file"], "--chrono-file"),
        (["chrono", "import"], "FILE"),
    ],
)
@pytest.mark.parametrize(
    "name, says", [("/dev/zero", "not a regular file (a pipe or a device)"), (".", "is a directory")]
)
def test_an_observations_or_chronograph_file_that_is_a_device_or_a_folder_is_refused_unread(
    coning, tmp_path, args, flag, name, says
):
    """``profile.read_small_text`` reads them: /dev/zero would never end, a folder is no file."""
    _one_line_refusal(coning(*args, name), f"{flag} {name}: {says}")


def test_a_chronograph_file_too_large_is_refused(coning, tmp_path):
    big = tmp_path / "big.csv"
    big.write_text("distance,velocity\n" + "0,2700\n" * 200_000, encoding="utf-8")
    _one_line_refusal(coning("chrono", "import", big), f"FILE {big}: too large", "a chronograph file is at most 1 MiB")


def test_the_truing_writers_read_a_deep_profile_bounded(coning, tmp_path):
    """``chrono import --write`` and ``true clear`` check the [truing] section as the profile is decoded."""
    deep = tmp_path / "deep.toml"
    deep.write_text("a = " + "[" * 1000 + "]" * 1000 + "\n", encoding="utf-8")
    chrono = Path(__file__).parent / "data" / "chrono" / "labradar-sr0007.csv"
    for args in (["chrono", "import", chrono, "--write", deep], ["true", "clear", deep]):
        _one_line_refusal(coning(*args), "deep.toml", "nested too deeply")
    assert deep.read_text(encoding="utf-8").startswith("a = [[")


def test_an_a7p_import_too_large_a_device_or_a_folder_is_refused_unread(coning, tmp_path):
    big = tmp_path / "big.a7p"
    big.write_bytes(b"\x0a" * (2 << 20))
    (tmp_path / "folder.a7p").mkdir()
    out = tmp_path / "x.toml"
    cases = ((big, "too large"), ("/dev/zero", "not a regular file"), (tmp_path / "folder.a7p", "is a directory"))
    for path, says in cases:
        _one_line_refusal(coning("profile", "import", path, "--out", out), says)
    assert not out.exists()


# --- review: a [truing] muzzle_velocity_sd bounded in the parser, named by its key ---------------------------


@pytest.mark.parametrize("command", [["wez", "--range", "500yd"], ["montecarlo", "--range", "500yd"], ["table"]])
def test_an_absurd_truing_mv_sd_is_named_by_its_key_not_a_flag(coning, tmp_path, command):
    """Over 10 % of the MV (constants.MAX_MV_SD_FRACTION, the Monte Carlo's limit too): the profile's key is
    named, never --mv-sd (not given); 10 % itself is still a spread."""
    from coning import constants

    assert constants.MAX_MV_SD_FRACTION == 0.1
    good = BAND_PROFILE.replace(
        'bc_bands = [{ bc = 0.462, above = "2600 ft/s" }, { bc = 0.447 }, { bc = 0.424 }]', "bc = 0.462"
    )
    assert good != BAND_PROFILE
    path = tmp_path / "sd.toml"
    path.write_text(good + '\n[truing]\nmethod = "mv"\nmuzzle_velocity_sd = "266 ft/s"\n', encoding="utf-8")
    err = _one_line_refusal(coning(*command, path), f"{path}: truing.muzzle_velocity_sd: '266 ft/s' is over 10 %")
    assert "--mv-sd" not in err
    path.write_text(good + '\n[truing]\nmethod = "mv"\nmuzzle_velocity_sd = "265 ft/s"\n', encoding="utf-8")
    assert coning("profile", "validate", path).returncode == 0
