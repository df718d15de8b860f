"""Chronograph and Doppler-radar files: a string of shots, the velocity of each at one or more distances.

Read here (SI out):

- a **Labradar** report CSV: header lines ``Device ID``, ``Series No``, ``Total number of shots``, ``Units velocity``,
  ``Units distances``, ``Stats - Average``, ``Stats - Highest``, ``Stats - Lowest``, ``Stats - Ext. Spread``,
  ``Stats - Std. Dev`` (the device's statistics of the muzzle velocities V0), then ``Shot ID,V0,V10,...`` with one
  row per shot (``Ke...``, ``PF...``, ``Proj. Weight``, ``Date``, ``Time`` columns are ignored). Separated by commas
  or semicolons (``sep=;``). A velocity of 0 is a lost track: dropped, never averaged.
- a plain CSV of ``distance,velocity`` rows (a header naming the columns, units in it such as ``distance (ft)``
  or in each cell) or one ``velocity`` a row (at the muzzle, or a given distance).

The statistics: mean, sample standard deviation (n - 1; the population SD (n) when the file's own SD line is
that), extreme spread (highest - lowest) and count at each
distance. As observations for the fit, a Labradar string is one :class:`fit.Track`: the means at each distance
share the shots, so their covariance is the shots' sample covariance / n, plus each reading's stated accuracy
(0.1 %) / n, over the shots seen at every distance; a plain file's distances are independent, each mean's SD
the SD / sqrt(n).
"""

from __future__ import annotations

import csv
import io
import math
import re

import numpy as np

from .. import units as U
from ..errors import InputError
from ..records import dataclass
from .core import Chrono
from .fit import VELOCITY_SIGMA, Track

READING_FLOOR = 0.001  # of the velocity: a Doppler reading's stated accuracy (Labradar: ±0.1 %), per reading
MAX_FILE = 5_000_000  # characters: a chronograph file is a few kB
_V_COLUMN = re.compile(r"^v\s*(\d+(?:\.\d+)?)$", re.I)


@dataclass(frozen=True)
class Stats:
    distance: float  # m from the muzzle
    mean: float  # m/s
    sd: float | None  # m/s, sample SD (None: one shot)
    es: float  # m/s
    count: int
    lost: int  # readings of 0 (lost tracks) dropped


@dataclass(frozen=True)
class Series:
    """One string of shots. ``shots[i][k]`` is shot i's velocity (m/s) at ``distances[k]``, None when lost."""

    kind: str  # "labradar" or "plain"
    distances: tuple[float, ...]
    shots: tuple[tuple[float | None, ...], ...]
    linked: bool  # each row is one shot at every distance (a Doppler track): the means are correlated
    device: dict  # the file's own header lines, as written (Device ID, Series No, Units ...)
    device_stats: dict  # "average", "highest", "lowest", "spread", "sd" (m/s) and "shots" (int) when given
    own_distances: bool = False  # the file gives each reading's distance (a Labradar report, a distance column)
    # Lost readings (a 0) by distance, for a file of readings that are not linked into shots (a plain CSV):
    # there a shot row holds one reading, and its other distances were not measured, not lost.
    lost_at: tuple[tuple[float, int], ...] = ()

    def stats(self, ddof: int | None = None) -> list[Stats]:
        """Each distance's statistics; the SD with ``ddof`` (default :meth:`sd_ddof`: the device's convention)."""
        ddof = self.sd_ddof() if ddof is None else ddof
        out = []
        for k, d in enumerate(self.distances):
            vals = [s[k] for s in self.shots if k < len(s) and s[k] is not None]
            if self.linked:
                lost = sum(1 for s in self.shots if k < len(s) and s[k] is None)
            else:
                lost = dict(self.lost_at).get(d, 0)
            if not vals:
                continue
            sd = float(np.std(vals, ddof=ddof)) if len(vals) > 1 else None
            out.append(Stats(d, float(np.mean(vals)), sd, max(vals) - min(vals), len(vals), lost))
        return out

    def sd_ddof(self) -> int:
        """1 (the sample SD), unless the file's own SD line is the population SD (n) of its shots and not the
        sample SD: then 0, so that the SD shown is the one the device shows."""
        sd = self.device_stats.get("sd")
        if sd is None:
            return 1
        first = [s[0] for s in self.shots if s and s[0] is not None]
        if len(first) < 2:
            return 1
        sample, population = float(np.std(first, ddof=1)), float(np.std(first, ddof=0))
        return 0 if abs(population - sd) < abs(sample - sd) else 1

    def muzzle(self) -> Stats | None:
        s = self.stats()
        return s[0] if s and s[0].distance == 0.0 else None


def _number(text: str, where: str, decimal_comma: bool) -> float:
    t = text.strip()
    if decimal_comma:
        t = t.replace(",", ".")
    try:
        v = float(t)
    except ValueError:
        raise InputError(f"{where}: expected a number, got {text!r}") from None
    if not math.isfinite(v):
        raise InputError(f"{where}: expected a finite number, got {text!r}")
    return v


def _plausible(v: float, where: str, raw: str, read_as: str | None) -> float:
    """``v`` (m/s) if inside the profile's muzzle-velocity bounds (``profile.BOUNDS``: what coning models, the one
    source of those limits), else an error naming the row: a reading outside is a typo or the wrong unit."""
    from ..profile import BOUNDS

    lo, hi, text = BOUNDS["rifle.muzzle_velocity"]
    if not lo <= v <= hi:
        read = f" (read as {read_as})" if read_as else ""
        raise InputError(
            f"{where}: {raw!r}{read} is outside the velocities coning models, {text}: "
            "expected a bullet's velocity in that range"
        )
    return v


def _separator(lines: list[str]) -> tuple[str, list[str]]:
    if lines and lines[0].strip().lower().startswith("sep="):
        return (lines[0].strip()[4:5] or ","), lines[1:]
    head = "\n".join(lines[:30])
    return (";" if head.count(";") > head.count(",") else ","), lines


def read(text: str, source: str, system: U.System, distance: float = 0.0) -> Series:
    """A chronograph file (see the module's docstring). ``distance``: where a velocity-only file was read (m)."""
    if len(text) > MAX_FILE:
        raise InputError(f"{source}: over {MAX_FILE // 1_000_000} MB: not a chronograph file")
    text = text.lstrip("\ufeff")
    lines = text.splitlines()
    first = len(lines)
    sep, lines = _separator(lines)
    first = 1 + first - len(lines)  # the file's line number of the first row (after a "sep=" line)
    rows = list(csv.reader(io.StringIO("\n".join(lines)), delimiter=sep))
    if any(r and r[0].strip().lower() in ("device id", "shot id") for r in rows):
        return _labradar(rows, source, sep == ";", first)
    return _plain(rows, source, system, distance, first)


def _labradar(rows: list[list[str]], source: str, decimal_comma: bool, first: int = 1) -> Series:
    device: dict = {}
    stats: dict = {}
    header = None
    shots = []
    v_unit = None
    d_unit = None
    for n, cells in enumerate(rows, start=first):
        cells = [c.strip() for c in cells]
        if not any(cells):
            continue
        key = cells[0].lower()
        where = f"{source}:{n}"
        if header is None:
            if key == "shot id":
                header = [c.lower() for c in cells]
                continue
            value = cells[1] if len(cells) > 1 else ""
            device[cells[0]] = value
            if key == "units velocity":
                v_unit = value
            elif key == "units distances":
                d_unit = value
            elif key == "total number of shots":
                try:
                    stats["shots"] = int(value)
                except ValueError:
                    raise InputError(f"{where}: Total number of shots: expected a count, got {value!r}") from None
            elif key.startswith("stats -"):
                name = {
                    "stats - average": "average",
                    "stats - highest": "highest",
                    "stats - lowest": "lowest",
                    "stats - ext. spread": "spread",
                    "stats - std. dev": "sd",
                }.get(key)
                if name is not None:
                    stats[name] = _number(value, f"{where}: {cells[0]}", decimal_comma)
            continue
        shots.append((n, cells))
    if header is None:
        raise InputError(f"{source}: no 'Shot ID,V0,V10,...' line: not a Labradar report")
    if v_unit is None:
        raise InputError(f"{source}: no 'Units velocity' line (fps or m/s)")
    try:
        U.parse(f"1 {v_unit}", "velocity")
    except U.UnitError:
        raise InputError(f"{source}: Units velocity: expected fps or m/s, got {v_unit!r}") from None
    columns = [(k, float(m.group(1))) for k, h in enumerate(header) if (m := _V_COLUMN.match(h))]
    if not columns:
        raise InputError(f"{source}: the 'Shot ID' line has no V0, V10, ... columns")
    if any(d > 0 for _, d in columns):
        if d_unit is None:
            raise InputError(f"{source}: no 'Units distances' line (yd or m) for the V10, V20, ... columns")
        try:
            U.parse(f"1 {d_unit}", "length")
        except U.UnitError:
            raise InputError(f"{source}: Units distances: expected yd, m or ft, got {d_unit!r}") from None
    distances = tuple(U.parse(f"{d} {d_unit}", "length") if d > 0 else 0.0 for _, d in columns)
    out = []
    for n, cells in shots:
        row = []
        for k, _ in columns:
            raw = cells[k] if k < len(cells) else ""
            if raw == "":
                row.append(None)
                continue
            v = _number(raw, f"{source}:{n}: {header[k].upper()}", decimal_comma)
            if v < 0:
                raise InputError(f"{source}:{n}: {header[k].upper()}: a negative velocity, {raw!r}")
            where = f"{source}:{n}: {header[k].upper()}"
            row.append(_plausible(U.parse(f"{v} {v_unit}", "velocity"), where, raw, v_unit) if v > 0 else None)
        out.append(tuple(row))
    if not any(v is not None for s in out for v in s):
        raise InputError(f"{source}: no shot has a velocity (every track lost)")
    stats = {k: (U.parse(f"{v} {v_unit}", "velocity") if k != "shots" else v) for k, v in stats.items()}
    return Series("labradar", distances, tuple(out), True, device, stats, own_distances=True)


def _unit_of(header: str) -> tuple[str, str | None]:
    m = re.match(r"^\s*([A-Za-z_ ]+?)\s*(?:[\(\[]\s*([^\)\]]+?)\s*[\)\]])?\s*$", header)
    if not m:
        return header.strip().lower(), None
    name = m.group(1).strip().lower()
    unit = m.group(2)
    if unit is None and "_" in name:
        base, _, tail = name.rpartition("_")
        if tail in ("m", "yd", "ft", "fps", "mps"):
            return base, {"fps": "ft/s", "mps": "m/s"}.get(tail, tail)
    return name, unit


def _plain(rows: list[list[str]], source: str, system: U.System, distance: float, first: int = 1) -> Series:
    cols: list[tuple[str, str | None]] | None = None
    data: list[tuple[float, float]] = []
    lost = []
    for n, cells in enumerate(rows, start=first):
        cells = [c.strip() for c in cells]
        if not any(cells) or cells[0].startswith("#"):
            continue
        where = f"{source}:{n}"
        if cols is None and not re.match(r"^[-+.\d]", cells[0]):
            cols = [_unit_of(c) for c in cells]
            names = [c for c, _ in cols]
            if "velocity" not in names:
                raise InputError(f"{where}: the header needs a velocity column (distance,velocity or velocity)")
            continue
        if cols is None:
            cols = [("distance", None), ("velocity", None)] if len(cells) >= 2 else [("velocity", None)]
        named = {c: (cells[k] if k < len(cells) else "", u) for k, (c, u) in enumerate(cols)}
        if len(cells) > len(cols):
            raise InputError(f"{where}: {len(cells)} values for {len(cols)} columns")
        raw, unit = named.get("velocity", ("", None))
        if not raw:
            raise InputError(f"{where}: missing velocity")
        try:
            v = system.parse(raw, "velocity") if unit is None else U.parse(raw, "velocity", default_unit=unit)
        except U.UnitError as exc:
            raise InputError(f"{where}: velocity: {exc}") from None
        if v < 0:
            raise InputError(f"{where}: velocity: expected a velocity above 0, got {raw!r}")
        d = distance
        if "distance" in named:
            raw_d, unit_d = named["distance"]
            try:
                d = system.parse(raw_d, "range") if unit_d is None else U.parse(raw_d, "length", default_unit=unit_d)
            except U.UnitError as exc:
                raise InputError(f"{where}: distance: {exc}") from None
            if not d >= 0:
                raise InputError(f"{where}: distance: expected 0 or more from the muzzle, got {raw_d!r}")
        if v == 0:
            lost.append(d)
            continue
        read_as = unit if unit is not None else (system.unit("velocity") if U.bare_number(raw) is not None else None)
        _plausible(v, f"{where}: velocity", raw, read_as)
        data.append((d, v))
    if not data:
        raise InputError(f"{source}: no velocities (expected distance,velocity or velocity rows)")
    distances = tuple(sorted({d for d, _ in data} | set(lost)))
    index = {d: k for k, d in enumerate(distances)}
    shots = []
    for d, v in data:
        row: list[float | None] = [None] * len(distances)
        row[index[d]] = v
        shots.append(tuple(row))
    return Series(
        "plain",
        distances,
        tuple(shots),
        False,
        {},
        {},
        own_distances=bool(cols and "distance" in dict(cols)),
        lost_at=tuple((d, lost.count(d)) for d in sorted(set(lost))),
    )


def observations(series: Series, label=str) -> tuple[list[Chrono], list[Track]]:
    """The series as the fit's observations: one correlated track (a Doppler string), or one mean per distance."""
    st = series.stats()
    if not st:
        return [], []

    def reading(s: Stats, sd: float) -> Chrono:
        text = f"mean of {s.count}"
        return Chrono(s.distance, s.mean, sd, text, label(s.distance))

    if not series.linked or len(st) == 1:
        out = []
        for s in st:
            shot_sd = s.sd if s.sd is not None else VELOCITY_SIGMA
            out.append(reading(s, math.hypot(shot_sd, READING_FLOOR * s.mean) / math.sqrt(s.count)))
        return out, []
    # one track of the shots seen at every distance (a shot lost at one distance would bias that mean)
    ks = list(range(len(series.distances)))
    full = [shot for shot in series.shots if all(shot[k] is not None for k in ks)]
    while len(full) < 2 and len(ks) > 1:
        ks.pop()
        full = [shot for shot in series.shots if all(shot[k] is not None for k in ks)]
    if len(full) < 2:
        out = []
        for s in st:
            shot_sd = s.sd if s.sd is not None else VELOCITY_SIGMA
            out.append(reading(s, math.hypot(shot_sd, READING_FLOOR * s.mean) / math.sqrt(s.count)))
        return out, []
    v = np.array([[shot[k] for k in ks] for shot in full])
    n = len(full)
    means = v.mean(axis=0)
    cov = np.cov(v, rowvar=False, ddof=1).reshape(len(ks), len(ks))
    # the means' covariance: the shots' / n, plus each reading's own accuracy / n (independent, conservative)
    cov_mean = cov / n + np.diag((READING_FLOOR * means) ** 2 / n)
    st = [Stats(series.distances[k], float(means[i]), None, 0.0, n, 0) for i, k in enumerate(ks)]
    readings = tuple(reading(s, math.sqrt(cov_mean[i][i])) for i, s in enumerate(st))
    return [], [Track(readings, tuple(tuple(float(x) for x in row) for row in cov_mean))]
