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
        calm = coning_json("table", name, "--range", rng, "--wind", "0", "--units", units)
        assert doc["loads"][k]["profile"] == name
        for i, row in enumerate(doc["rows"]):
            cell = row["loads"][k]
            for key in ("elevation_moa", "elevation_mil", "windage_moa", "windage_mil"):
                assert cell[key] == table[i][key]
            rk = "range_yd" if units == "imperial" else "range_m"
            vk, ek = ("velocity_fps", "energy_ftlb") if units == "imperial" else ("velocity_mps", "energy_j")
            assert cell[rk] == table[i][rk] and cell[vk] == table[i][vk] and cell[ek] == table[i][ek]
            # the wind's own hold: the windage at 1 mph (1 m/s) less the calm windage (its spin drift), each
            # table cell rounded to 1e-4, so their difference is within 2e-4 of the unrounded one
            for u in ("mil", "moa"):
                own = per["rows"][i][f"windage_{u}"] - calm["rows"][i][f"windage_{u}"]
                assert cell[f"wind_per_{u}"] == pytest.approx(own, abs=2e-4)
                assert abs(calm["rows"][i][f"windage_{u}"]) > 1e-3  # spin drift there, so the test can fail


def test_wind_per_mph_does_not_count_spin_drift(coning_json):
    """Review E, item 2: at 300 yd the m118lr-175's 1 mph windage is -0.25 MOA, -0.08 of it spin drift."""
    doc = coning_json("compare", "m118lr-175", "paper-308-168", "--range", "300")
    cell = doc["rows"][0]["loads"][0]
    at1 = coning_json("table", "m118lr-175", "--range", "300", "--wind", "1", "--wind-from", "9oclock")["rows"][0]
    calm = coning_json("table", "m118lr-175", "--range", "300", "--wind", "0")["rows"][0]
    assert calm["windage_moa"] < -0.05  # the right-hand twist's spin drift
    assert cell["wind_per_moa"] == pytest.approx(at1["windage_moa"] - calm["windage_moa"], abs=2e-4)
    assert cell["wind_per_moa"] > at1["windage_moa"] + 0.05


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


def test_range_zero_has_an_empty_hit_cell(coning, coning_json):
    """The WEZ flies no range 0: its hit cell is "-" / null, not a crash (review E, item 1)."""
    doc = coning_json("compare", "paper-308-168", "m118lr-175", "--range", "0,100", "--target", "18x30in")
    at0, at100 = doc["rows"][0]["loads"], doc["rows"][1]["loads"]
    assert all(c["hit_probability"] is None and c["hit_probability_se"] is None for c in at0)
    assert all(0 < c["hit_probability"] <= 1 for c in at100)
    p = coning("compare", "paper-308-168", "m118lr-175", "--range", "0,100", "--target", "18x30in")
    assert p.returncode == 0 and "Traceback" not in p.stderr
