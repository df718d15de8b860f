"""How good the construction estimate is: each bundled profile flown as given and stripped to what a shooter
knows (weight, diameter, length, BC, construction), compared key by key (docs/estimation.md).

The spread of these comparisons is the uncertainty every estimated result states (``UNCERTAINTY``); the test
suite recomputes it, so the stated numbers are the method's own record, not chosen.
"""

from __future__ import annotations

import copy
import math

from . import solution
from .constants import YARD
from .model import Profile
from .records import dataclass

STRIPPED = ("geometry", "inertia", "aero")  # what a shooter does not have
VALIDATION_RANGE = 1000 * YARD  # the "last range": spin drift and jump at 1000 yd

# 1-SD relative uncertainty of each estimated result: the root-mean-square of the relative differences of the
# validation table (docs/estimation.md, tests/test_estimation.py recomputes it), rounded up to 0.5 %.
UNCERTAINTY = {"sg": 0.025, "ix": 0.035, "iy": 0.075, "spin_drift": 0.08, "jump": 0.045}


@dataclass(frozen=True)
class Comparison:
    name: str
    construction: str
    values: dict  # quantity -> (with measured data, estimated)

    def error(self, key: str) -> float:
        ref, est = self.values[key]
        return est / ref - 1.0


def stripped(data: dict) -> dict:
    """A profile document without what a shooter would not know."""
    doc = copy.deepcopy(data)
    for k in STRIPPED:
        doc["bullet"].pop(k, None)
    return doc


def _numbers(profile: Profile) -> dict:
    st, _ = solution.stability(profile)
    mdl = solution.model(profile)
    dr = solution.drift(profile, [VALIDATION_RANGE], methods=("mpm",))
    jp = solution.jump(profile, 10 * 0.44704, math.radians(270.0), stab=st)
    return {
        "ix": mdl.ix,
        "iy": mdl.iy,
        "sg": st.sg,
        "cm_alpha_2.0": mdl.at(2.0).cm_alpha,
        "cm_alpha_1.2": mdl.at(1.2).cm_alpha,
        "spin_drift": abs(dr.rows[-1].mpm),
        "jump": abs(jp.mccoy) * (VALIDATION_RANGE - 10 * YARD),  # m at the last range (docs/physics.md §4)
    }


def compare(data: dict, source: str) -> Comparison:
    """One bundled profile: its numbers as given and with STRIPPED removed."""
    from . import profile as P

    given = P.parse_profile(data, source)
    est = P.parse_profile(stripped(data), source)
    a, b = _numbers(given), _numbers(est)
    return Comparison(given.name, est.bullet.construction or "", {k: (a[k], b[k]) for k in a})


def spread(comparisons: list[Comparison], key: str) -> float:
    """Root-mean-square relative difference of ``key`` over the comparisons."""
    errs = [c.error(key) for c in comparisons]
    return math.sqrt(sum(e * e for e in errs) / len(errs))


def _ceil_half_percent(x: float) -> float:
    return math.ceil(x * 200.0 - 1e-9) / 200.0


def stated_uncertainty(comparisons: list[Comparison]) -> dict[str, float]:
    """What ``UNCERTAINTY`` must be for these comparisons: the largest relative difference of each key,
    rounded up to 0.5 % (tests/test_estimation.py holds the two equal)."""
    return {k: _ceil_half_percent(max(abs(c.error(k)) for c in comparisons)) for k in UNCERTAINTY}


def _length_sensitivity(length_cal: float) -> float:
    """d ln Sg / d ln L of Miller's rule, Sg ∝ 1/(l (1 + l^2)) (docs/physics.md §3)."""
    return (1.0 + 3.0 * length_cal**2) / (1.0 + length_cal**2)


def uncertainty(profile: Profile) -> dict | None:
    """The 1-SD uncertainty the estimate puts on Sg (absolute, at the muzzle), spin drift and jump (relative),
    or None when nothing the coning corrections use is estimated. An estimated length adds its effect through
    Miller's rule on Sg and through Sg on Litz's drift ``(Sg + 1.2)`` and jump ``0.01 Sg`` terms."""
    b = profile.bullet
    if not (b.estimated("inertia") or b.estimated("length")):
        return None
    sg = solution.miller_sg(profile)
    rel_sg = UNCERTAINTY["sg"]
    drift_rel, jump_rel = UNCERTAINTY["spin_drift"], UNCERTAINTY["jump"]
    if b.estimated("length"):
        from_length = _length_sensitivity(b.length_cal) * b.length_sd / b.length
        rel_sg = math.hypot(rel_sg, from_length)
        drift_rel = math.hypot(drift_rel, from_length * sg / (sg + 1.2))
        litz_k = 0.01 * sg / (0.01 * sg - 0.0024 * b.length_cal + 0.032)
        jump_rel = math.hypot(jump_rel, from_length * litz_k)
    return {
        "sg": sg,
        "sg_sd": rel_sg * sg,
        "spin_drift_sd": drift_rel,
        "jump_sd": jump_rel,
        "length": b.length,
        "length_sd": b.length_sd if b.estimated("length") else None,
    }
