"""coning compare: each load's cells are exactly `coning table`'s (issue 24)."""

from __future__ import annotations

import pytest

LOADS = ["paper-308-168", "m118lr-175", "6.5cm-140-eldm"]


@pytest.mark.parametrize("units", ["imperial", "metric"])
def test_every_cell_is_the_tables(coning_json, units):
    rng = "300:900:300" if units == "imperial" else "200:800:300"
    doc = coning_json("compare", *LOADS, "--range", rng, "--wind", "8", "--units", units)
    wind = ("1", "9oclock")
    for k, name in enumerate(LOADS):
        table = coning_json("table", name, "--range", rng, "--wind", "8", "--units", units)["rows"]
        per = coning_json("table", name, "--range", rng, "--wind", wind[0], "--wind-from", wind[1], "--units", units)
        assert doc["loads"][k]["profile"] == name
        for i, row in enumerate(doc["rows"]):
            cell = row["loads"][k]
            for key in ("elevation_moa", "elevation_mil", "windage_moa", "windage_mil"):
                assert cell[key] == table[i][key]
            rk = "range_yd" if units == "imperial" else "range_m"
            vk, ek = ("velocity_fps", "energy_ftlb") if units == "imperial" else ("velocity_mps", "energy_j")
            assert cell[rk] == table[i][rk] and cell[vk] == table[i][vk] and cell[ek] == table[i][ek]
            assert cell["wind_per_mil"] == per["rows"][i]["windage_mil"]
            assert cell["wind_per_moa"] == per["rows"][i]["windage_moa"]


def test_a_target_adds_the_hit_probability_and_one_load_is_refused(coning, coning_json):
    doc = coning_json("compare", "paper-308-168", "m118lr-175", "--range", "600", "--target", "18x30in")
    cells = doc["rows"][0]["loads"]
    assert all(0 < c["hit_probability"] <= 1 and c["hit_probability_se"] > 0 for c in cells)
    p = coning("compare", "paper-308-168", "--range", "600")
    assert p.returncode == 2 and "two to eight" in p.stderr


def test_the_overlay_plot_is_written(coning_json, tmp_path):
    out = tmp_path / "cmp.svg"
    doc = coning_json("compare", "paper-308-168", "m118lr-175", "--range", "100:600:100", "--plot", str(out))
    assert doc["plot"] == str(out) and "<svg" in out.read_text(encoding="utf-8")
