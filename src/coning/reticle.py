"""Reticles and holds: where on the reticle to put the target for a shot (issue 24).

A reticle is described in a small TOML format (docs/wez.md#reticles): its unit (mil or MOA), its focal
plane (first, FFP: the subtensions hold at every magnification; second, SFP: they are true at the design
magnification only), straight ``lines`` and rows of ``marks`` (dots or hashes) along an axis, every value in
the reticle's unit. This module reads the parsed TOML (a dict) into a :class:`Reticle` and computes holds;
SI in, SI out apart from the reticle's own unit.

The hold: the shot's ``coning table`` come-up E (up) and windage W (right), the angles one would dial.
Holding instead, the target goes on the reticle where the bullet lands relative to the centre: the mark
E below and W to the left of the centre (right, up) = (-W, -E). In a second-focal-plane reticle at
magnification m, a mark r units from the centre subtends r x design / m, so the mark to use is the angle
x m / design (the output says so).
"""

from __future__ import annotations

import math
import tomllib
from pathlib import Path

from . import table as _table
from . import units as U
from .errors import InputError
from .model import Profile
from .records import dataclass

BUNDLED_DIR = Path(__file__).absolute().parent / "data" / "reticles"
UNITS = {"mil": U.MIL, "moa": U.MOA}
PLANES = ("ffp", "sfp")
MAX_ELEMENTS = 2000


@dataclass(frozen=True)
class Line:
    x1: float
    y1: float
    x2: float
    y2: float


@dataclass(frozen=True)
class Mark:
    """A dot (``size`` its diameter) or a hash (``size`` its length, across the axis) at (x, y) right, up."""

    x: float
    y: float
    shape: str
    size: float
    axis: str


@dataclass(frozen=True)
class Reticle:
    name: str
    unit: str  # "mil" or "moa"
    focal_plane: str  # "ffp" or "sfp"
    design_magnification: float | None
    lines: tuple[Line, ...]
    marks: tuple[Mark, ...]
    source: str = ""

    @property
    def angle(self) -> float:
        """rad per reticle unit."""
        return UNITS[self.unit]

    @property
    def extent(self) -> float:
        """The largest distance of any element from the centre, in the reticle's unit."""
        values = [abs(v) for ln in self.lines for v in (ln.x1, ln.y1, ln.x2, ln.y2)]
        values += [max(abs(m.x), abs(m.y)) + m.size for m in self.marks]
        return max(values, default=1.0)

    @property
    def reach(self) -> tuple[float, float, float, float]:
        """How far the drawn reticle goes from the centre: (left, right, down, up) as signed coordinates in its
        unit (x right, y up): the box of its lines' ends and its marks' centres, 0 where nothing is drawn."""
        xs = [v for ln in self.lines for v in (ln.x1, ln.x2)] + [m.x for m in self.marks]
        ys = [v for ln in self.lines for v in (ln.y1, ln.y2)] + [m.y for m in self.marks]
        return min(xs, default=0.0), max(xs, default=0.0), min(ys, default=0.0), max(ys, default=0.0)

    def covers(self, right: float, up: float) -> bool:
        """Whether a mark ``right``, ``up`` of the centre (reticle units) is within the reticle's reach (a hold
        beyond it has nothing to hold on: dial instead)."""
        left_most, right_most, down_most, up_most = self.reach
        tol = 1e-9
        return left_most - tol <= right <= right_most + tol and down_most - tol <= up <= up_most + tol


def bundled_names() -> list[str]:
    return sorted(p.stem for p in BUNDLED_DIR.glob("*.toml"))


def load(ref: str) -> Reticle:
    """A bundled reticle by name, or a TOML file."""
    path = BUNDLED_DIR / f"{ref}.toml" if ref in bundled_names() else Path(ref)
    where = f"bundled:{ref}" if ref in bundled_names() else str(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError:
        raise InputError(
            f"reticle {ref!r}: not a bundled reticle ({', '.join(bundled_names())}) nor a readable file"
        ) from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"{where}: not valid TOML ({exc})") from None
    return from_dict(data, where)


def _num(d: dict, key: str, where: str, *, positive: bool = False) -> float:
    v = d.get(key)
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or (positive and v <= 0):
        raise InputError(f"{where}: {key}: expected a {'positive ' if positive else ''}number, got {v!r}")
    return float(v)


def _point(d: dict, key: str, where: str) -> tuple[float, float]:
    v = d.get(key)
    if not (isinstance(v, list) and len(v) == 2):
        raise InputError(f"{where}: {key}: expected [x, y] in the reticle's unit, got {v!r}")
    return _num({"x": v[0]}, "x", f"{where}: {key}"), _num({"y": v[1]}, "y", f"{where}: {key}")


def from_dict(data: dict, where: str = "reticle") -> Reticle:
    """The parsed TOML -> a Reticle; one clear message naming the key on bad input."""
    known = {"name", "unit", "focal_plane", "design_magnification", "lines", "marks"}
    for key in data:
        if key not in known:
            raise InputError(f"{where}: {key}: unknown key (expected {', '.join(sorted(known))})")
    unit = data.get("unit")
    if unit not in UNITS:
        raise InputError(f"{where}: unit: expected mil or moa, got {unit!r}")
    plane = data.get("focal_plane", "ffp")
    if plane not in PLANES:
        raise InputError(f"{where}: focal_plane: expected ffp or sfp, got {plane!r}")
    design = None
    if plane == "sfp":
        design = _num(data, "design_magnification", where, positive=True)
    elif "design_magnification" in data:
        design = _num(data, "design_magnification", where, positive=True)
    lines = []
    for k, ln in enumerate(data.get("lines", [])):
        w = f"{where}: lines[{k}]"
        if not isinstance(ln, dict):
            raise InputError(f"{w}: expected a table with from = [x, y] and to = [x, y]")
        (x1, y1), (x2, y2) = _point(ln, "from", w), _point(ln, "to", w)
        lines.append(Line(x1, y1, x2, y2))
    marks = []
    for k, m in enumerate(data.get("marks", [])):
        w = f"{where}: marks[{k}]"
        if not isinstance(m, dict):
            raise InputError(f"{w}: expected a table with axis, from, to, step, shape and size")
        axis = m.get("axis")
        if axis not in ("horizontal", "vertical"):
            raise InputError(f"{w}: axis: expected horizontal or vertical, got {axis!r}")
        shape = m.get("shape", "hash")
        if shape not in ("dot", "hash"):
            raise InputError(f"{w}: shape: expected dot or hash, got {shape!r}")
        lo, hi = _num(m, "from", w), _num(m, "to", w)
        step, size = _num(m, "step", w, positive=True), _num(m, "size", w, positive=True)
        if hi < lo or (hi - lo) / step > MAX_ELEMENTS:
            raise InputError(f"{w}: expected from <= to and at most {MAX_ELEMENTS} marks")
        n = int(math.floor((hi - lo) / step + 1e-9))
        for i in range(n + 1):
            v = lo + i * step
            if abs(v) < 1e-12 and m.get("skip_zero", True):
                continue
            x, y = (v, 0.0) if axis == "horizontal" else (0.0, v)
            marks.append(Mark(x, y, shape, size, axis))
    if not lines and not marks:
        raise InputError(f"{where}: expected at least one of [[lines]] or [[marks]]")
    return Reticle(
        name=str(data.get("name", where)),
        unit=unit,
        focal_plane=plane,
        design_magnification=design,
        lines=tuple(lines),
        marks=tuple(marks),
        source=where,
    )


def subtension_scale(reticle: Reticle, magnification: float | None) -> float:
    """What one reticle unit subtends, in units of the reticle's angle: 1 for FFP (or SFP at its design
    magnification); design / m for SFP at magnification m."""
    if reticle.focal_plane == "ffp" or magnification is None:
        return 1.0
    if not (math.isfinite(magnification) and magnification > 0):
        raise InputError("magnification: expected a positive number")
    return reticle.design_magnification / magnification


@dataclass(frozen=True)
class Hold:
    range: float  # m
    elevation: float  # rad, the table's come-up (up positive)
    windage: float  # rad, the table's windage to dial (right positive)
    mark_right: float  # the mark to put on the target, right of the centre, in reticle units as marked
    mark_up: float  # up of the centre (negative: below), in reticle units as marked
    on_reticle: bool = True  # False: the mark is beyond the drawn reticle (Reticle.covers): dial instead


def holds(
    profile: Profile, ranges, reticle: Reticle, magnification: float | None = None, **corrections
) -> tuple[tuple[Hold, ...], _table.RangeTable]:
    """The hold of each range, from ``table.build`` (the same come-up and windage as ``coning table``)."""
    rt = _table.build(profile, list(ranges), **corrections)
    scale = subtension_scale(reticle, magnification)
    out = []
    for r in rt.rows:
        per = reticle.angle * scale
        right, up = -r.windage_dial / per, -r.elevation / per
        out.append(
            Hold(
                range=r.range,
                elevation=r.elevation,
                windage=r.windage_dial,
                mark_right=right,
                mark_up=up,
                on_reticle=reticle.covers(right, up),
            )
        )
    return tuple(out), rt
