"""The bullet library: every shipped row parses, known SKUs give their maker's values, shared SKUs give all."""

import csv
import importlib.util
import io
import json
import math
from pathlib import Path

import pytest

from coning import bullets as B
from coning import profile
from coning.drag import bc_si

ROOT = Path(__file__).resolve().parent.parent
SHIPPED = ROOT / "src" / "coning" / "data" / "bullets.csv"
SOURCE = ROOT.parent / "shared" / "data" / "projectiles" / "projectiles.csv"
MAKERS = {"Barnes", "Berger", "Hornady", "Lapua", "Sierra", "Speer"}

# Lines of the source data (ammolytics/projectiles projectiles.csv), copied verbatim.
RAW_HEADER = (
    '"type","company","description","sku","diameter_in","weight_gr","sectional_density","name",'
    '"product_name","bc_g1","bc_g7","bc_fn"'
)
RAW = {
    ("Sierra", "2275"): '"rifle","Sierra","Sierra .308 175gr MatchKing 2275","2275","0.308","175","0.264",".30 '
    'Caliber/7.62mm (.308) 175 gr. HPBT MatchKing","MatchKing","","","{"".505"": [2800, null], '
    '"".496"": [1800, 2800] , "".485"": [0, 1800]}"',
    ("Hornady", "2275"): '"rifle","Hornady","Hornady .224 60gr Varmint™ 2275","2275","0.224","60","0.171","22 Cal '
    '.224 60 gr HP","Varmint™","0.271","",""',
    ("Hornady", "26333"): '"rifle","Hornady","Hornady .264 147gr ELD®  Match 26333","26333","0.264","147","0.301",'
    '"6.5mm .264 147 gr ELD® Match","ELD®  Match","0.697","0.351",""',
    ("Barnes", "30502"): '"pistol","Barnes","Barnes .4 140gr TAC-XP 30502","30502","0.4","140","0.125","","TAC-XP",'
    '"0.128","",""',
    ("Hornady", "30502"): '"rifle","Hornady","Hornady .308 168gr A-MAX® 30502","30502","0.308","168","0.253","30 Cal '
    '.308 168 gr A-MAX®","A-MAX®","0.475","",""',
}


def raw(company: str, sku: str) -> dict:
    return next(csv.DictReader(io.StringIO(RAW_HEADER + "\n" + RAW[(company, sku)])))


def test_every_shipped_row_parses():
    with SHIPPED.open(encoding="utf-8", newline="") as fh:
        records = list(csv.DictReader(fh))
    rows = [B.parse_row(r) for r in records]
    assert rows == list(B.rows()) and len(rows) == 994
    for r in rows:
        assert r.company in MAKERS and r.description and r.sku
        assert 0.1 < r.diameter_in < 1 and (r.weight_gr is None or 10 <= r.weight_gr <= 1000)
        for bc in (r.bc_g1, r.bc_g7, *(b.bc for b in r.bc_g1_bands)):
            assert bc is None or 0.02 < bc < 1.2, r
        speeds = [b.above_fps for b in r.bc_g1_bands]
        assert speeds == sorted(speeds, reverse=True) and len(set(speeds)) == len(speeds), r
        assert all(math.isfinite(s) and s >= 0 for s in speeds)
        json.dumps(r.as_dict())  # JSON-ready


def _bands_from_raw(text: str) -> list[tuple[float, float]]:
    pairs = json.loads(text, object_pairs_hook=list)
    return sorted(((float(k), float(span[0])) for k, span in pairs), key=lambda b: -b[1])


@pytest.mark.parametrize("company, sku", sorted(RAW))
def test_known_sku_gives_its_makers_values(company, sku):
    src = raw(company, sku)
    found = [r for r in B.search(sku) if r.company == company]
    assert len(found) == 1
    r = found[0]
    assert (r.sku, r.diameter_in, r.weight_gr) == (src["sku"], float(src["diameter_in"]), float(src["weight_gr"]))
    assert r.bc_g1 == (float(src["bc_g1"]) if src["bc_g1"] else None)
    assert r.bc_g7 == (float(src["bc_g7"]) if src["bc_g7"] else None)
    assert [(b.bc, b.above_fps) for b in r.bc_g1_bands] == (_bands_from_raw(src["bc_fn"]) if src["bc_fn"] else [])
    assert r.description == " ".join(src["description"].split())


def test_shared_skus_return_every_maker():
    assert {(r.company, r.weight_gr, r.bc_g1) for r in B.search("30502")} == {
        ("Barnes", 140, 0.128),
        ("Hornady", 168, 0.475),
    }
    assert {r.company for r in B.search("2275")} == {"Hornady", "Sierra"}


def test_bulk_boxes_collapse_but_their_skus_still_find_the_bullet():
    rows = B.search("2266B")
    assert [(r.sku, r.other_skus) for r in rows] == [("2266", ("2266B",))]
    assert len(B.search("Hornady .224 55gr Varmint 2266")) == 1


@pytest.mark.parametrize(
    "query, check",
    [
        ("sierra 175gr smk .308", lambda r: r.company == "Sierra" and r.weight_gr == 175 and r.diameter_in == 0.308),
        ("6.5 eld match", lambda r: r.diameter_in == 0.264 and "ELD" in r.product_name and "Match" in r.product_name),
        ("30 cal 168 amax", lambda r: r.sku == "30502" and r.company == "Hornady"),
        ("berger 140 grain 6.5mm", lambda r: r.company == "Berger" and r.weight_gr == 140 and r.diameter_in == 0.264),
        ("4PL6046", lambda r: r.company == "Lapua" and r.sku == "4 PL/HL 6046"),
    ],
)
def test_search(query, check):
    found = B.search(query)
    assert found and all(check(r) for r in found), [r.description for r in found]


def test_search_without_a_match():
    assert B.search("xyzzy") == [] and B.search("   ") == []


def test_profile_from_library_has_the_library_bc_and_weight():
    (row,) = [r for r in B.search("26333") if r.company == "Hornady"]
    keys, notes = B.profile_dict(row)
    assert "length" not in keys and any("estimated from the weight and the construction" in n for n in notes)
    assert keys["construction"] == "vld"  # an ELD Match: the name says
    assert keys["drag_model"] == "G7" and keys["bc"] == 0.351 and keys["bc_atmosphere"] == "icao"
    bullet = {k: v for k, v in keys.items() if k != "bc_atmosphere"} | {"length": "1.43 in"}
    data = {
        "schema": 1,
        "bullet": bullet,
        "rifle": {
            "muzzle_velocity": "2700 ft/s",
            "twist": "8 in",
            "twist_direction": "right",
            "sight_height": "1.5 in",
            "zero_range": "100 yd",
        },
    }
    p = profile.parse_profile(data, "test")
    assert p.bullet.bc == pytest.approx(bc_si(0.351), rel=1e-12)
    assert p.bullet.mass == pytest.approx(147 * 0.45359237 / 7000, rel=1e-12)


def test_sierra_bands_and_atmosphere():
    (row,) = [r for r in B.search("2275") if r.company == "Sierra"]
    keys, _ = B.profile_dict(row)
    assert keys["bc_bands"] == [
        {"bc": 0.505, "above": "2800 ft/s"},
        {"bc": 0.496, "above": "1800 ft/s"},
        {"bc": 0.485, "above": "0 ft/s"},
    ]
    assert keys["bc_atmosphere"] == "asm" and "bc" not in keys


def test_rows_without_bc_or_weight_are_refused_by_name():
    for r in B.rows():
        if r.weight_gr is None or not (r.bc_g1 or r.bc_g7 or r.bc_g1_bands):
            with pytest.raises(B.BulletDataError, match=r.description.split()[0]):
                B.profile_dict(r)
        else:
            B.profile_dict(r)


def test_licence_ships_with_the_data():
    text = B.licence_text()
    assert "MIT License" in text and "Copyright (c) 2018 ammolytics" in text and "ammolytics/projectiles" in text


@pytest.mark.skipif(not SOURCE.is_file(), reason="the source data is not beside this checkout")
def test_build_is_reproducible(tmp_path):
    spec = importlib.util.spec_from_file_location("build_bullets", ROOT / "tests" / "tools" / "build_bullets.py")
    tool = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(tool)
    out = tmp_path / "bullets.csv"
    assert tool.main([str(SOURCE), "--out", str(out)]) == 0
    assert out.read_bytes() == SHIPPED.read_bytes()
