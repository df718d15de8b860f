"""The card's hold column on a reticle and its WEZ column are `coning reticle`'s and `coning wez`'s (issue 24)."""

from __future__ import annotations

import pytest


def _column(card: dict, name: str) -> list[str]:
    k = card["columns"].index(name)
    return [line["cells"][k] for line in card["lines"] if line["kind"] != "event"]


def test_the_hold_column_is_the_reticles_hold(coning_json):
    card = coning_json("card", "--reticle", "moa-hash", "--magnification", "5", "--range", "200:800:200")
    ret = coning_json(
        "reticle", "--reticle", "moa-hash", "--magnification", "5", "--range", "200:800:200", "--wind", "0"
    )
    holds = _column(card, "MOA")
    assert [float(h) for h in holds] == pytest.approx([r["hold_elevation_moa"] for r in ret["rows"]], abs=0.006)
    assert any("second focal plane, scaled to 5x" in n for n in card["notes"])


def test_the_wez_column_is_wezs_hit_probability_without_wind(coning_json):
    card = coning_json("card", "--wez-target", "18x30in", "--range", "300:900:300")
    wez = coning_json("wez", "--range", "300:900:300", "--wind", "0", "--target", "18x30in")
    assert [int(c) for c in _column(card, "hit %")] == [round(r["hit_probability"] * 100) for r in wez["rows"]]
    assert any(n.startswith("Hit %: first-round hit probability on a 18x30in target") for n in card["notes"])
