"""coning reticle: the hold drawn on the reticle is the table's come-up and wind hold (issue 24)."""

from __future__ import annotations

import re

import pytest

from coning import reticle as RT


def _marks(svg: str) -> dict[int, tuple[float, float]]:
    root = re.search(r"<svg [^>]*>", svg).group(0)
    scale = float(re.search(r'data-px-per-unit="([^"]+)"', root).group(1))
    cx0 = float(re.search(r'data-centre-x="([^"]+)"', root).group(1))
    cy0 = float(re.search(r'data-centre-y="([^"]+)"', root).group(1))
    found = {}
    for k, cx, cy in re.findall(r'<circle id="hold-(\d+)" cx="([^"]+)" cy="([^"]+)"', svg):
        found[int(k)] = ((float(cx) - cx0) / scale, (cy0 - float(cy)) / scale)
    return found


@pytest.mark.parametrize(
    "reticle, unit, key", [("mil-hash", "mil", "elevation_mil"), ("moa-hash", "moa", "elevation_moa")]
)
def test_the_hold_read_back_from_the_svg_is_the_tables_come_up_and_wind_hold(
    coning, coning_json, tmp_path, reticle, unit, key
):
    table = coning_json("table", "--range", "400,800", "--wind", "10", "--wind-from", "8oclock")
    out = tmp_path / "hold.svg"
    doc = coning_json(
        "reticle",
        "--reticle",
        reticle,
        "--range",
        "400,800",
        "--wind",
        "10",
        "--wind-from",
        "8oclock",
        "--out",
        str(out),
    )
    marks = _marks(out.read_text(encoding="utf-8"))
    rows = {r["range_yd"]: r for r in table["rows"]}
    assert len(marks) == 2
    for k, row in enumerate(doc["rows"]):
        t = rows[row["range_yd"]]
        right, up = marks[k]
        # the mark to put on the target is the come-up below and the windage to the other side of the centre
        assert -up == pytest.approx(t[key], abs=0.01)
        assert -right == pytest.approx(t[key.replace("elevation", "windage")], abs=0.01)
        assert row[f"hold_elevation_{unit}"] == pytest.approx(t[key], abs=0.01)
        assert row[f"hold_windage_{unit}"] == pytest.approx(t[key.replace("elevation", "windage")], abs=0.01)


def test_a_second_focal_plane_hold_scales_by_magnification_over_design(coning_json, tmp_path):
    design = coning_json("reticle", "--reticle", "moa-hash", "--range", "700", "--wind", "5")
    low = coning_json("reticle", "--reticle", "moa-hash", "--range", "700", "--wind", "5", "--magnification", "4")
    assert design["reticle"]["design_magnification"] == 10
    assert low["rows"][0]["hold_elevation_moa"] == pytest.approx(
        design["rows"][0]["hold_elevation_moa"] * 4 / 10, abs=1e-3
    )
    assert low["rows"][0]["elevation_moa"] == design["rows"][0]["elevation_moa"]  # the angle itself is the same
    assert "second focal plane" in low["focal_plane_note"] and "4x" in low["focal_plane_note"]


def test_a_reticle_file_is_read_and_bad_keys_are_named(coning, tmp_path):
    good = tmp_path / "mine.toml"
    good.write_text(
        'name = "mine"\nunit = "mil"\n[[lines]]\nfrom = [-3, 0]\nto = [3, 0]\n'
        '[[marks]]\naxis = "vertical"\nfrom = -4\nto = 0\nstep = 0.5\nshape = "dot"\nsize = 0.1\n',
        encoding="utf-8",
    )
    r = RT.load(str(good))
    assert r.unit == "mil" and len(r.marks) == 8 and r.focal_plane == "ffp"
    bad = tmp_path / "bad.toml"
    bad.write_text('unit = "mil"\nfocal_plane = "sfp"\n[[lines]]\nfrom = [0, 0]\nto = [1, 0]\n', encoding="utf-8")
    p = coning("reticle", "--reticle", str(bad), "--range", "500")
    assert p.returncode == 2 and "design_magnification" in p.stderr and p.stderr.count("\n") == 1
    p = coning("reticle", "--reticle", "nosuch", "--range", "500")
    assert p.returncode == 2 and "mil-dot" in p.stderr


def test_an_existing_picture_is_kept_without_force(coning, tmp_path):
    out = tmp_path / "h.svg"
    out.write_text("mine", encoding="utf-8")
    p = coning("reticle", "--range", "500", "--out", str(out))
    assert p.returncode == 2 and "--force" in p.stderr
    assert out.read_text(encoding="utf-8") == "mine"


def test_a_hold_beyond_the_reticle_says_dial_instead(coning, coning_json):
    """Review E, item 5: mil-hash goes 10 mil down; a longer come-up is flagged, in text and JSON, not drawn
    silently off the tree; the card's hold column says "dial" there."""
    ret = RT.load("mil-hash")
    assert ret.reach == (-6.0, 6.0, -10.0, 3.0)
    assert ret.covers(0.5, -9.99) and not ret.covers(0.0, -10.5) and not ret.covers(6.5, 0.0)
    doc = coning_json("reticle", "m118lr-175", "--reticle", "mil-hash", "--range", "500,1200")
    near, far = doc["rows"]
    assert near["mark_up_mil"] > -10 and near["beyond_reticle"] is False
    assert far["mark_up_mil"] < -10 and far["beyond_reticle"] is True
    text = " ".join(coning("reticle", "m118lr-175", "--reticle", "mil-hash", "--range", "500,1200").stdout.split())
    assert "beyond the reticle at 1200 yd" in text and "dial the come-up instead" in text
    card = coning_json("card", "m118lr-175", "--reticle", "mil-dot")
    holds = [ln["cells"][-1] for ln in card["lines"] if ln["kind"] != "event"]
    dial = [h for h in holds if h == "dial"]
    shown = [float(h) for h in holds if h != "dial"]
    assert dial and shown and max(shown) <= 5.5  # mil-dot's tree reaches 5.5 mil down
    assert any('Hold "dial"' in n for n in card["notes"])
