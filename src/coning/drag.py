"""Drag: the standard drag functions G1 G2 G5 G6 G7 G8 GI GS, or a custom CD table.

docs/physics.md §2: form factor ``i = (W_lb/d_in^2)/BC`` and ``CD(M) = i * CD_G(M)``.
Each table is parsed from the shipped CSV the first time it is asked for (only that one).
"""

from __future__ import annotations

import math
from bisect import bisect_left, bisect_right
from functools import cache
from pathlib import Path

from .constants import BC_UNIT

STANDARD_MODELS = ("G1", "G2", "G5", "G6", "G7", "G8", "GI", "GS")


DRAG_FUNCTIONS = Path(__file__).absolute().parent / "data" / "drag_functions.csv"  # package data


@cache
def _csv_lines() -> tuple[str, ...]:
    """The shipped table (``table,mach,cd`` rows), read once."""
    return tuple(DRAG_FUNCTIONS.read_text(encoding="utf-8").splitlines()[1:])


@cache
def _table(model: str) -> tuple[tuple[float, ...], tuple[float, ...]]:
    prefix = model + ","
    points = sorted(
        (float(m), float(c))
        for m, c in (line[len(prefix) :].split(",") for line in _csv_lines() if line.upper().startswith(prefix))
    )
    if not points:
        raise KeyError(model)
    return tuple(m for m, _ in points), tuple(c for _, c in points)


def standard_table(model: str) -> tuple[tuple[float, ...], tuple[float, ...]]:
    """(mach, cd) of a standard drag function."""
    return _table(model.upper())


def reference_area(diameter: float) -> float:
    """The aerodynamic reference area ``S = π d^2/4`` of every coefficient (docs/physics.md §2)."""
    return math.pi * diameter**2 / 4.0


def form_factor(mass: float, diameter: float, bc: float) -> float:
    """``i = (W/d^2)/BC`` with W/d^2 the sectional density; all SI (BC in kg/m^2)."""
    return (mass / diameter**2) / bc


def bc_si(bc_lb_in2: float) -> float:
    return bc_lb_in2 * BC_UNIT


MAX_UNIFORM_CELLS = 20000


def uniform_segments(machs, cds, scale: float = 1.0):
    """The broken line through (mach, cd) on an even Mach grid, when one exists.

    The standard tables put every Mach on a 0.025 grid; on the widest even grid of which every table
    Mach is a whole multiple the same broken line is found by arithmetic instead of a search. Returns
    (inverse spacing, shift, intercepts, slopes) with cell ``k = int(M * inv_q + shift)`` (clamped to
    0..len-1) holding ``cd = intercept[k] + slope[k] * M``, cells 0 and len-1 flat at the end values;
    or None for an uneven table.
    """
    m = [float(v) for v in machs]
    c = [float(v) * scale for v in cds]
    if len(m) < 2 or any(b <= a for a, b in zip(m, m[1:])):
        return None
    smallest = min(b - a for a, b in zip(m, m[1:]))
    for parts in range(1, 9):
        q = smallest / parts
        cells = [(v - m[0]) / q for v in m]
        if cells[-1] <= MAX_UNIFORM_CELLS and all(abs(x - round(x)) < 1e-6 for x in cells):
            break
    else:
        return None
    n = round(cells[-1])
    q = (m[-1] - m[0]) / n
    nodes = [m[0] + q * k for k in range(n + 1)]
    nodes[-1] = m[-1]
    seg = _segments(m, c)
    values = [seg(x) for x in nodes]  # exact: every node lies on one segment of the broken line
    slopes = [(values[k + 1] - values[k]) / (nodes[k + 1] - nodes[k]) for k in range(n)]
    intercepts = [values[k] - slopes[k] * nodes[k] for k in range(n)]
    return 1.0 / q, 1.0 - m[0] / q, [values[0], *intercepts, values[-1]], [0.0, *slopes, 0.0]


def _segments(m: list[float], c: list[float]):
    """``cd(M)`` by search: linear between table points, held constant beyond the ends."""
    slope = [(c[k + 1] - c[k]) / (m[k + 1] - m[k]) for k in range(len(m) - 1)]
    lo, hi, c_lo, c_hi = m[0], m[-1], c[0], c[-1]
    last = len(m) - 2

    def cd(mach: float) -> float:
        if mach <= lo:
            return c_lo
        if mach >= hi:
            return c_hi
        k = bisect_right(m, mach) - 1
        if k > last:
            k = last
        return c[k] + slope[k] * (mach - m[k])

    cd.knots = (m, c, slope)  # for a caller that looks up several lines at once (aero.merged_lines)
    return cd


def interpolator(machs, cds, scale: float = 1.0):
    """A scalar ``cd(M)``: linear between table points, held constant beyond the ends."""
    return _interpolator(tuple(machs), tuple(cds), scale)


@cache
def _interpolator(machs: tuple[float, ...], cds: tuple[float, ...], scale: float):
    u = uniform_segments(machs, cds, scale)
    if u is None:
        return _segments([float(v) for v in machs], [float(v) * scale for v in cds])
    inv_q, shift, intercept, slope = u
    top = len(intercept) - 1

    def cd(mach: float) -> float:
        k = int(mach * inv_q + shift)
        if k < 0:
            k = 0
        elif k > top:
            k = top
        return intercept[k] + slope[k] * mach

    cd.uniform = (inv_q, shift, intercept, slope, top)  # for a caller that writes the lookup out (trajectory)
    return cd


def cd_at(machs, cds, mach: float, scale: float = 1.0) -> float:
    return interpolator(machs, cds, scale)(mach)


def band_index(thresholds, value: float) -> int:
    """The band of ``value`` among increasing ``thresholds``: the last one strictly below it (each band
    applies *above* its threshold, Sierra's rule), 0 below the lowest."""
    k = bisect_left(thresholds, value) - 1
    return k if k > 0 else 0


def modulated(cd, a0: float, bands=(), knots=()):
    """``cd(M)`` times the BC-band factor and the drag scale, as a new scalar ``cd(M)``.

    ``bands``: (velocity m/s, form-factor multiplier) in increasing velocity, each applying above its
    velocity (Sierra's stepped BCs: the form factor of docs/physics.md §2 is i = (W/d^2)/BC, so a band's BC
    multiplies CD by BC_ref/BC_band); the velocity is M a0 with a0 the firing point's speed of sound (the
    lapse along a rifle trajectory changes it by under 0.01 %). ``knots``: (Mach, factor) of a drag scale,
    piecewise linear and constant beyond the ends, multiplying CD (issue 14's truing hook). Both empty:
    ``cd`` itself, at no cost.
    """
    if not bands and not knots:
        return cd
    thresholds = [v for v, _ in bands]
    factors = [f for _, f in bands]
    scale = _segments([float(m) for m, _ in knots], [float(f) for _, f in knots]) if len(knots) > 1 else None
    constant = float(knots[0][1]) if len(knots) == 1 else 1.0

    def cd_modulated(mach: float) -> float:
        c = cd(mach) * constant
        if factors:
            c *= factors[band_index(thresholds, mach * a0)]
        if scale is not None:
            c *= scale(mach)
        return c

    return cd_modulated
