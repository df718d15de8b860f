"""The bullet library: makers' published data (ammolytics/projectiles, MIT; docs/bullets.md), searchable.

``data/bullets.csv`` is built by ``tests/tools/build_bullets.py`` from the collected data (bulk-box duplicates
collapsed, Sierra's velocity bands parsed) and read once, on first use. Rows keep the data's own column
names. ``profile_dict`` turns a row into the [bullet] keys of a TOML profile.
"""

from __future__ import annotations

import csv
import re
from functools import cache
from importlib import resources

from .errors import InputError
from .records import dataclass

LICENCE = "data/bullets-LICENSE.txt"
ASM_MAKERS = ("Sierra",)  # publish BCs in the Army Standard Metro atmosphere (docs/bullets.md)

# Common names of calibers, so "6.5mm", "30 cal" or "9mm" find makers whose text gives only the diameter.
CALIBER_NAMES = {
    "17": (0.172,),
    "20": (0.204,),
    "22": (0.223, 0.224),
    "5.56": (0.224,),
    "6mm": (0.243,),
    "243": (0.243,),
    "25": (0.257,),
    "6.5": (0.264,),
    "6.5mm": (0.264,),
    "270": (0.277,),
    "6.8": (0.277,),
    "7mm": (0.284,),
    "30": (0.308,),
    "308": (0.308,),
    "7.62": (0.308, 0.31, 0.311),
    "303": (0.311, 0.312),
    "8mm": (0.323,),
    "338": (0.338,),
    "35": (0.358,),
    "9mm": (0.355, 0.356),
    "38": (0.357,),
    "357": (0.357,),
    "375": (0.375,),
    "10mm": (0.4,),
    "40": (0.4,),
    "41": (0.41,),
    "44": (0.429, 0.4295, 0.43),
    "45": (0.451, 0.4515, 0.452),
    "458": (0.458,),
    "50": (0.5, 0.51),
}
ALIASES = {"smk": ("matchking",), "tmk": ("tipped", "matchking"), "eldm": ("eld", "match"), "ttsx": ("tipped", "tsx")}
_UNIT_WORDS = {"gr", "grain", "grains", "gn", "cal", "caliber", "calibre", "mm", "in", "inch", "bullet", "bullets"}
_SPLIT = re.compile(r"[\s/(),\-®™\"'#]+")
_NUMBER_EDGE = re.compile(r"(?<=\d)(?=[a-z])|(?<=[a-z])(?=\d)")


class BulletDataError(InputError):
    """A library row that cannot become a profile (no weight, no BC)."""


@dataclass(frozen=True)
class Band:
    bc: float  # G1, lb/in^2
    above_fps: float  # the BC applies at and above this speed, ft/s


@dataclass(frozen=True)
class BulletRow:
    type: str
    company: str
    description: str
    sku: str
    other_skus: tuple[str, ...]
    diameter_in: float
    weight_gr: float | None
    sectional_density: float | None
    name: str
    product_name: str
    bc_g1: float | None
    bc_g7: float | None
    bc_g1_bands: tuple[Band, ...]

    def as_dict(self) -> dict:
        """The row under the data's own column names (bands as a list of {bc, above_fps})."""
        return {
            "company": self.company,
            "description": self.description,
            "sku": self.sku,
            "other_skus": list(self.other_skus),
            "type": self.type,
            "diameter_in": self.diameter_in,
            "weight_gr": self.weight_gr,
            "sectional_density": self.sectional_density,
            "name": self.name,
            "product_name": self.product_name,
            "bc_g1": self.bc_g1,
            "bc_g7": self.bc_g7,
            "bc_g1_bands": [{"bc": b.bc, "above_fps": b.above_fps} for b in self.bc_g1_bands],
        }


def _optional(s: str) -> float | None:
    return float(s) if s else None


def parse_bands(text: str) -> tuple[Band, ...]:
    """``"0.505>1850;0.496>0"`` -> bands, fastest first."""
    if not text:
        return ()
    out = []
    for part in text.split(";"):
        bc, above = part.split(">")
        out.append(Band(float(bc), float(above)))
    return tuple(out)


def parse_row(rec: dict[str, str]) -> BulletRow:
    return BulletRow(
        type=rec["type"],
        company=rec["company"],
        description=rec["description"],
        sku=rec["sku"],
        other_skus=tuple(rec["other_skus"].split()),
        diameter_in=float(rec["diameter_in"]),
        weight_gr=_optional(rec["weight_gr"]),
        sectional_density=_optional(rec["sectional_density"]),
        name=rec["name"],
        product_name=rec["product_name"],
        bc_g1=_optional(rec["bc_g1"]),
        bc_g7=_optional(rec["bc_g7"]),
        bc_g1_bands=parse_bands(rec["bc_g1_bands"]),
    )


@cache
def rows() -> tuple[BulletRow, ...]:
    """Every row of the shipped library, read on first use."""
    with resources.files("coning").joinpath("data/bullets.csv").open(encoding="utf-8", newline="") as fh:
        return tuple(parse_row(rec) for rec in csv.DictReader(fh))


def licence_text() -> str:
    return resources.files("coning").joinpath(LICENCE).read_text(encoding="utf-8")


def _words(text: str) -> list[str]:
    text = _NUMBER_EDGE.sub(" ", text.lower())
    return [w.strip(".") if not re.match(r"^\.\d", w) else w for w in _SPLIT.split(text) if w.strip(".")]


def _sku_key(sku: str) -> str:
    return re.sub(r"[\s/\-]+", "", sku.lower())


@cache
def _index() -> tuple[tuple[BulletRow, frozenset[str]], ...]:
    by_diameter: dict[float, list[str]] = {}
    for name, diameters in CALIBER_NAMES.items():
        for d in diameters:
            by_diameter.setdefault(d, []).append(name)
    out = []
    for r in rows():
        text = " ".join(
            (
                r.company,
                r.description,
                r.name,
                r.product_name,
                r.sku,
                *r.other_skus,
                f"{r.diameter_in:.3f}".lstrip("0"),
                f"{r.diameter_in:g}",
            )
        )
        joined = {re.sub(r"[^0-9a-z]+", "", w) for w in text.lower().split()}  # "A-MAX®" is also "amax"
        words = set(_words(text)) | joined | {_sku_key(s) for s in (r.sku, *r.other_skus)}
        words |= set(by_diameter.get(r.diameter_in, ()))
        out.append((r, frozenset(words)))
    return tuple(out)


def _number(token: str) -> float | None:
    try:
        return float(token)
    except ValueError:
        return None


def _token_matches(token: str, row: BulletRow, words: frozenset[str]) -> bool:
    value = _number(token)
    if value is not None:
        if token in words:
            return True
        if row.weight_gr is not None and value >= 1 and abs(row.weight_gr - value) < 0.05:
            return True
        if value < 1 and abs(row.diameter_in - value) < 0.0005:
            return True
        return "." in token and any(w.startswith(token) for w in words)  # ".30" finds .308
    return any(w.startswith(token) for w in words)


def search(text: str) -> list[BulletRow]:
    """Rows matching ``text``: an exact SKU gives every maker's row with it; otherwise every word of the
    query must match the company, description, name, caliber, diameter, weight or SKU (word prefixes:
    "match" finds MatchKing; "175gr", "175 gr" and "175" the weight; ".308" or "30 cal" the diameter)."""
    key = _sku_key(text.strip())
    if not key:
        return []
    exact = [r for r, _ in _index() if key in {_sku_key(s) for s in (r.sku, *r.other_skus)}]
    if exact:
        return _ordered(exact)
    tokens = []
    for w in _words(text):
        if w in _UNIT_WORDS:
            continue
        tokens += ALIASES.get(w, (w,))
    if not tokens:
        return []
    return _ordered([r for r, words in _index() if all(_token_matches(t, r, words) for t in tokens)])


def _ordered(found: list[BulletRow]) -> list[BulletRow]:
    return sorted(found, key=lambda r: (r.company, r.diameter_in, r.weight_gr or 0.0, r.sku))


def profile_dict(row: BulletRow) -> tuple[dict, list[str]]:
    """The [bullet] keys of a TOML profile for ``row`` and notes for the user.

    G7 when the maker publishes it (the better model for the long boat-tail bullets it is given for), else
    G1, else Sierra's G1 bands as ``bc_bands`` (each BC applies above its speed). ``bc_atmosphere`` is "asm"
    for Sierra, who state their BCs in the Army Standard Metro atmosphere, else "icao". The library has no
    bullet lengths, so ``length`` is absent (estimated from the weight and ``construction``, which the maker's
    product name or the BC type gives) and a note says so.
    """
    if row.weight_gr is None:
        raise BulletDataError(
            f"{row.description}: the library has no weight for this bullet; give the weight in the profile yourself"
        )
    from .construction import default_construction

    keys: dict = {"name": row.description, "weight": f"{row.weight_gr:g} gr", "diameter": f"{row.diameter_in:g} in"}
    construction, why = default_construction(
        "G7" if row.bc_g7 is not None else "G1", f"{row.company} {row.product_name} {row.description}"
    )
    if why.startswith("from the bullet's name"):
        why = f"from the bullet's name, {row.description}"
    keys["construction"] = construction
    notes = [
        f"bullet.length: the makers do not publish it; estimated from the weight and the construction "
        f"({construction}, {why}), with its uncertainty (docs/estimation.md): measure a bullet and set "
        "[bullet] length to replace the estimate"
    ]
    if row.bc_g7 is not None:
        keys |= {"drag_model": "G7", "bc": row.bc_g7}
        if row.bc_g1 is not None:
            notes.append(f"bullet.bc: {row.company} also publishes G1 {row.bc_g1:g}; G7 is used")
    elif row.bc_g1 is not None:
        keys |= {"drag_model": "G1", "bc": row.bc_g1}
    elif row.bc_g1_bands:
        keys["drag_model"] = "G1"
        if len(row.bc_g1_bands) == 1:
            keys["bc"] = row.bc_g1_bands[0].bc
        else:
            bands = list(row.bc_g1_bands)
            if bands[-1].above_fps > 0:
                notes.append(
                    f"bullet.bc_bands: {row.company} gives no BC below {bands[-1].above_fps:g} ft/s; "
                    f"the slowest band's {bands[-1].bc:g} is used there"
                )
                bands[-1] = Band(bands[-1].bc, 0.0)
            keys["bc_bands"] = [{"bc": b.bc, "above": f"{b.above_fps:g} ft/s"} for b in bands]
    else:
        raise BulletDataError(
            f"{row.description}: the library has no BC for this bullet; give drag_model and bc in the profile yourself"
        )
    keys["bc_atmosphere"] = "asm" if row.company in ASM_MAKERS else "icao"
    if row.company not in ASM_MAKERS:
        notes.append(
            f"bullet.bc_atmosphere: the data does not state {row.company}'s reference atmosphere; "
            "coning reads the BC as ICAO (were it ASM, the ICAO BC would be 1.8 % lower)"
        )
    return keys, notes
