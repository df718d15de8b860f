"""``coning card``: the card's numbers are ``coning table``'s, its HTML is self-contained, it prints on one page."""

import json
import re
import struct
from html.parser import HTMLParser

import pytest

from coning import files

VOID = {"meta", "br", "hr", "img", "input", "link", "col", "area", "base", "wbr", "source"}


def _json(coning, *args):
    p = coning("table", *args, "--format", "json")
    assert p.returncode == 0, p.stderr
    return json.loads(p.stdout)


def _signed(hold: str) -> float:
    """``L1.6`` -> -1.6 (dial left), ``R0.7`` -> +0.7, ``0.0`` -> 0."""
    if hold[0] in "LR":
        return (-1 if hold[0] == "L" else 1) * float(hold[1:])
    return float(hold)


def _text_rows(stdout: str) -> list[list[str]]:
    """The card's rows, each with every cell: a card wider than 80 columns continues its winds in further
    blocks below, each row keyed by its range."""
    rows: dict[str, list[str]] = {}
    for line in stdout.splitlines():
        if re.match(r"^\s*\d+\*?\s+(-?\d|[LR]\d)", line):
            cells = line.split()
            if cells[0] in rows:
                rows[cells[0]] += cells[1:]
            else:
                rows[cells[0]] = cells
    return list(rows.values())


def test_text_card_fits_80_columns(coning):
    for args in ([], ["--winds", "5,10,15,20"], ["338lm-300-smk", "--size", "index"], ["--units", "metric"]):
        p = coning("card", *args)
        assert p.returncode == 0, p.stderr
        widest = max(len(line) for line in p.stdout.splitlines())
        assert widest <= 80, f"card {args}: {widest} columns"


def _check_against_tables(coning, rows, profile_args, winds, unit, wind_unit, has_clicks=True):
    """Every card cell against `coning table --format json` for the same inputs."""
    ranges = ",".join(r[0].rstrip("*") for r in rows)
    key = f"elevation_{unit}"
    wkey = f"windage_{unit}"
    base = _json(coning, *profile_args, "--wind", "0", "--range", ranges)["rows"]
    assert len(base) == len(rows)
    per_wind = {}
    for w in winds:
        for side in ("9oclock", "3oclock"):
            per_wind[w, side] = _json(
                coning, *profile_args, "--wind", f"{w} {wind_unit}", "--wind-from", side, "--range", ranges
            )["rows"]
    for k, cells in enumerate(rows):
        b = base[k]
        elev = float(cells[1])
        assert elev == pytest.approx(b[key], abs=0.005 + 1e-9), f"{cells[0]}: elevation {elev} vs {b[key]}"
        col = 2
        if has_clicks:
            assert int(cells[2]) == b["elevation_clicks"], f"{cells[0]}: clicks {cells[2]} vs {b['elevation_clicks']}"
            col = 3
        assert _signed(cells[col]) == pytest.approx(b[wkey], abs=0.05 + 1e-4), f"{cells[0]}: no-wind hold"
        col += 1
        for w in winds:
            for side in ("9oclock", "3oclock"):
                t = per_wind[w, side][k]
                hold, delta = cells[col], float(cells[col + 1])
                col += 2
                assert _signed(hold) == pytest.approx(t[wkey], abs=0.05 + 1e-4), (
                    f"{cells[0]} {w} from {side}: hold {hold} vs {t[wkey]}"
                )
                assert delta == pytest.approx(t[key] - b[key], abs=0.05 + 2e-4), (
                    f"{cells[0]} {w} from {side}: jump elevation {delta} vs {t[key] - b[key]:.4f}"
                )
        assert col == len(cells)


def test_text_card_rows_are_the_table_numbers(coning):
    p = coning("card", "--format", "text")
    assert p.returncode == 0, p.stderr
    rows = _text_rows(p.stdout)
    assert [int(r[0]) for r in rows] == list(range(50, 50 * len(rows) + 1, 50))
    _check_against_tables(coning, rows, [], (5, 10, 15), "moa", "mph")
    # the crosswind jump of a RH twist: wind from the left jumps down (dial more up), from the right up
    assert all(float(r[5]) > 0 and float(r[7]) < 0 for r in rows)


def test_default_rows_stop_at_the_transonic_range(coning):
    p = coning("card")
    rows = _text_rows(p.stdout)
    probe = _json(coning, "--wind", "0", "--range", "50:3000:50")
    transonic = next(e for e in probe["events"] if e["kind"] == "transonic")["range_yd"]
    last = int(rows[-1][0])
    assert last <= transonic < last + 50, f"last row {last} yd, transonic {transonic} yd"
    marker = [line for line in p.stdout.splitlines() if line.startswith("-- transonic")]
    assert marker and f"{transonic:.0f} yd" in marker[0]
    assert "*" not in " ".join(r[0] for r in rows)


def test_markdown_card_metric_mil(coning):
    args = ["m118lr-175", "--units", "metric"]
    p = coning("card", *args, "--format", "markdown", "--winds", "3,6")
    assert p.returncode == 0, p.stderr
    assert "| m | elev mil | clicks | no wind | 3 m/s from L |" in p.stdout
    rows = []
    for line in p.stdout.splitlines():
        cells = [c.strip().strip("*") for c in line.strip().strip("|").split("|")]
        if line.startswith("|") and re.match(r"^\d+$", cells[0].rstrip("*")):
            flat = cells[:4]
            for c in cells[4:]:
                flat += c.split()
            rows.append(flat)
    assert len(rows) >= 10
    _check_against_tables(coning, rows, args, (3, 6), "mil", "m/s")


def test_rows_past_transonic_are_marked(coning):
    p = coning("card", "--range", "600:1000:100")
    assert p.returncode == 0, p.stderr
    rows = _text_rows(p.stdout)
    assert [r[0] for r in rows] == ["600", "700", "800", "900*", "1000*"]
    lines = p.stdout.splitlines()
    at = [k for k, line in enumerate(lines) if line.startswith("-- transonic")]
    sub = [k for k, line in enumerate(lines) if line.startswith("-- subsonic")]
    assert at and sub and at[0] < sub[0]
    assert lines[at[0] - 1].split()[0] == "800" and lines[at[0] + 1].split()[0] == "900*"
    assert "past the transonic range" in p.stdout


class _Checker(HTMLParser):
    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.stack, self.errors, self.tags, self.urls = [], [], [], []

    def handle_starttag(self, tag, attrs):
        self.tags.append(tag)
        for name, value in attrs:
            if value and (value.startswith("//") or "://" in value):
                self.urls.append((tag, name, value))
        if tag not in VOID:
            self.stack.append(tag)

    def handle_startendtag(self, tag, attrs):
        self.handle_starttag(tag, attrs)
        if tag not in VOID:
            self.stack.pop()

    def handle_endtag(self, tag):
        if not self.stack or self.stack[-1] != tag:
            self.errors.append(f"</{tag}> closes {self.stack[-1] if self.stack else 'nothing'}")
        else:
            self.stack.pop()


@pytest.mark.parametrize("size", ["page", "index"])
def test_html_is_well_formed_and_self_contained(coning, tmp_path, size):
    out = tmp_path / "card.html"
    p = coning("card", "--size", size, "--out", out)
    assert p.returncode == 0, p.stderr
    doc = out.read_text(encoding="utf-8")
    assert doc.startswith("<!DOCTYPE html>")
    c = _Checker()
    c.feed(doc)
    c.close()
    assert not c.errors and not c.stack, (c.errors, c.stack)
    assert "link" not in c.tags and "script" not in c.tags and "img" not in c.tags and "iframe" not in c.tags
    assert not c.urls
    assert "http://" not in doc and "https://" not in doc and "//" not in doc
    assert "url(" not in doc and "@import" not in doc
    assert "@media print" in doc and "@page" in doc
    if size == "index":
        assert "size: 5in 3in" in doc
    assert doc.count("<tr") - doc.count('<tr class="event"') - 2 == len(
        _text_rows(coning("card", "--size", size).stdout)
    )


def _png_size(data: bytes) -> tuple[int, int]:
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    assert data[12:16] == b"IHDR"
    return struct.unpack(">II", data[16:24])


def _pdf_pages(data: bytes) -> int:
    assert data.startswith(b"%PDF-")
    return len(re.findall(rb"/Type\s*/Page(?![s\w])", data))


@pytest.mark.parametrize(
    "size,units,inches",
    [
        ("page", "imperial", (8.5, 11.0)),
        ("page", "metric", (210 / 25.4, 297 / 25.4)),
        ("index", "imperial", (5.0, 3.0)),
    ],
)
def test_png_card_has_the_paper_size(coning, tmp_path, size, units, inches):
    pytest.importorskip("matplotlib")
    out = tmp_path / "card.png"
    p = coning("card", "--size", size, "--units", units, "--out", out)
    assert p.returncode == 0, p.stderr
    w, h = _png_size(out.read_bytes())
    assert abs(w - inches[0] * 150) < 1 and abs(h - inches[1] * 150) < 1, (w, h)  # 150 dpi, whole pixels


@pytest.mark.parametrize("size", ["page", "index"])
def test_pdf_card_is_one_page(coning, tmp_path, size):
    pytest.importorskip("matplotlib")
    out = tmp_path / "card.pdf"
    p = coning("card", "338lm-300-smk", "--size", size, "--out", out)
    assert p.returncode == 0, p.stderr
    assert _pdf_pages(out.read_bytes()) == 1


def test_format_follows_the_extension_and_must_agree_with_the_flag(coning, tmp_path):
    md = tmp_path / "card.md"
    assert coning("card", "--out", md).returncode == 0
    assert md.read_text().startswith("**Dope card:")
    txt = tmp_path / "card.md.txt"
    p = coning("card", "--out", txt, "--format", "html")  # a .txt of HTML: refused, nothing written
    assert p.returncode == 2 and "the extension says text" in p.stderr and not txt.exists()
    for flags in ([], ["--format", "html"]):  # an extension coning does not know: refused, the formats listed
        other = tmp_path / "card.xyz"
        p = coning("card", "--out", other, *flags)
        assert p.returncode == 2 and not other.exists(), p.stderr
        assert p.stderr.count("\n") == 1 and ".xyz is not a file format" in p.stderr
        assert "html (.html, .htm)" in p.stderr and "pdf (.pdf)" in p.stderr
    bare = tmp_path / "card"  # no extension: the flag decides
    assert coning("card", "--out", bare, "--format", "html").returncode == 0
    assert bare.read_text().startswith("<!DOCTYPE html>")


def test_out_never_overwrites_without_force(coning, tmp_path):
    out = tmp_path / "card.html"
    out.write_text("my notes")
    p = coning("card", "--out", out)
    assert p.returncode == 2
    assert p.stderr.startswith("coning: error: --out") and "--force" in p.stderr and "Traceback" not in p.stderr
    assert out.read_text() == "my notes"
    p = coning("card", "--out", out, "--force")
    assert p.returncode == 0, p.stderr
    assert out.read_text().startswith("<!DOCTYPE html>")
    assert sorted(x.name for x in tmp_path.iterdir() if x.name.startswith(".")) == []  # no temp file left


def test_failing_renderer_leaves_the_old_card(tmp_path):
    out = tmp_path / "card.png"
    out.write_bytes(b"old card")

    def half_then_crash(fh):
        fh.write(b"\x89PNG half a picture")
        raise RuntimeError("renderer crashed")

    with pytest.raises(RuntimeError):
        files.write_atomic(out, half_then_crash, force=True)
    assert out.read_bytes() == b"old card"
    assert [x.name for x in tmp_path.iterdir()] == ["card.png"]


def test_without_matplotlib_pdf_says_how_to_install(coning_process, tmp_path):
    coning = coning_process  # PYTHONPATH must hide matplotlib from a fresh interpreter
    fake = tmp_path / "nompl"
    (fake / "matplotlib").mkdir(parents=True)
    (fake / "matplotlib" / "__init__.py").write_text("raise ImportError('matplotlib is not installed')\n")
    for fmt in ("pdf", "png"):
        out = tmp_path / f"card.{fmt}"
        p = coning("card", "--out", out, env_extra={"PYTHONPATH": str(fake)})
        assert p.returncode == 2
        assert p.stderr == "coning: error: pdf and png cards need matplotlib: pip install 'coning[plot]'\n"
        assert not out.exists()
    p = coning("card", "--format", "html", env_extra={"PYTHONPATH": str(fake)})
    assert p.returncode == 0, p.stderr  # the text formats do not need it


@pytest.mark.parametrize(
    "args,flag",
    [
        (["--winds", "0"], "--winds"),
        (["--winds", "fast"], "--winds"),
        (["--winds", "1,2,3,4,5"], "--winds"),
        (["--size", "poster"], "--size"),
        (["--format", "pdf"], "--format pdf"),
        (["--format", "docx"], "--format"),
        (["--wind", "10"], "--wind"),
        (["--range", "50:2000:25"], "--range"),
        (["--units", "furlongs"], "--units"),
    ],
)
def test_bad_card_flags(coning, args, flag):
    p = coning("card", *args)
    assert p.returncode == 2
    assert p.stderr.startswith(f"coning: error: {flag}"), p.stderr
    assert p.stderr.count("\n") == 1 and "Traceback" not in p.stderr


def test_index_card_fits(coning):
    p = coning("card", "338lm-300-smk", "--size", "index")
    assert p.returncode == 0, p.stderr
    rows = _text_rows(p.stdout)
    assert 1 < len(rows) <= 14
    assert int(rows[1][0]) - int(rows[0][0]) == 100  # 50 yd steps do not fit: the step widens


def test_profile_without_click_or_aero(coning, tmp_path):
    prof = tmp_path / "plain.toml"
    prof.write_text(
        '[bullet]\nweight = "150 gr"\ndiameter = "0.308 in"\nlength = "1.1 in"\ndrag_model = "G1"\n'
        'bc = 0.4\n[rifle]\nmuzzle_velocity = "2800 ft/s"\ntwist = "10 in"\ntwist_direction = "right"\n'
        'sight_height = "1.5 in"\nzero_range = "200 yd"\n'
    )
    p = coning("card", prof)
    assert p.returncode == 0, p.stderr
    header = next(line for line in p.stdout.splitlines() if "elev MOA" in line)
    assert "clicks" not in header and "click value not set" in p.stdout
    # no aerodynamic data: the bullet is estimated from its construction (docs/estimation.md), and the card
    # says so with the uncertainty
    text = " ".join(p.stdout.split())
    assert "mccoy method" in text and "Estimated from construction (tangent-boattail, default for a G1 BC)" in text
    assert "spin drift ± 5 %" in text
    rows = _text_rows(p.stdout)
    assert all(len(r) == 3 + 12 for r in rows)  # range, elev, no wind, then hold and jump per wind and side
    assert float(rows[3][1]) == 0.0  # the 200 yd zero


def test_card_json_cells_never_show_negative_zero(coning):
    """The 50 m row of the metric M118LR card rounds a tiny negative elevation: JSON shows it as printed."""
    p = coning("card", "m118lr-175", "--units", "metric", "--format", "json")
    assert p.returncode == 0, p.stderr
    cells = [c for line in json.loads(p.stdout)["lines"] for c in line.get("cells", [])]
    assert cells and not [c for c in cells if c.startswith("-") and not c.strip("-0.")], cells
