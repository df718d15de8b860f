"""A trued profile's predictions with their uncertainty: the [truing] covariance carried to each come-up.

Linear propagation (e.g. Press et al., *Numerical Recipes*, 3rd ed., §15.6): with J the Jacobian of the come-ups
with respect to the truing's parameters (forward differences through the solver, a step of one standard
deviation of each parameter) and C their covariance, the come-ups' covariance is J C J^T; its diagonal's square
roots are the standard deviations stated beside each range. It is the uncertainty the truing leaves (what the
observations did not pin down), not the shot-to-shot dispersion (``coning montecarlo``).

The parameters are those of :mod:`.fit` (``model.Truing``'s contract): the muzzle velocity (m/s) is added to the
flown one; ``drag_scale`` s is the factor of the top knot of ``[truing] drag_scale`` and multiplies the whole
curve; ``drag_scale@M`` adds to the curve's value k(M) at the knot at Mach M, each knot written as s k(M).
"""

from __future__ import annotations

import math
from dataclasses import replace

from ..errors import InputError
from ..model import Profile
from .core import Settings, predict
from .fit import knot_mach

KNOT_MATCH = 5e-3  # Mach: a covariance name's knot and a [truing] knot closer than this are the same


def perturbed(profile: Profile, deltas: dict[str, float]) -> Profile:
    """``profile`` with its truing's parameters moved by ``deltas`` (name -> change, SI)."""
    t = profile.truing
    rifle = profile.rifle
    if "muzzle_velocity" in deltas:
        rifle = replace(rifle, muzzle_velocity=rifle.muzzle_velocity + deltas["muzzle_velocity"])
    knots = tuple(t.drag_scale) if t is not None else ()
    drag = {k: v for k, v in deltas.items() if k != "muzzle_velocity"}
    if drag:
        if not knots:
            knots = ((1.2, 1.0),)
        top = max(knots)[0]
        s = dict(knots)[top]
        s_new = s + drag.get("drag_scale", 0.0)
        out = []
        for m, f in knots:
            k = f / s
            if m != top:
                for name, d in drag.items():
                    km = knot_mach(name)
                    if km is not None and abs(km - m) < KNOT_MATCH:
                        k += d
            out.append((m, s_new * k))
        knots = tuple(out)
    new_t = replace(t, drag_scale=knots) if t is not None else None
    return replace(profile, rifle=rifle, truing=new_t)


def check(profile: Profile) -> None:
    """Refuse a profile whose [truing] has no covariance to propagate (the key named)."""
    t = profile.truing
    if t is None or not t.covariance_parameters:
        raise InputError.about(
            "truing.covariance", "the profile's [truing] has no covariance to carry to the come-ups", hint="covariance"
        )
    knots = [m for m, _ in t.drag_scale]
    for name in t.covariance_parameters:
        km = knot_mach(name)
        if km is not None and not any(abs(km - m) < KNOT_MATCH for m in knots):
            raise InputError(f"truing.covariance.parameters: {name} has no knot at Mach {km:.2f} in truing.drag_scale")


def elevation_sd(profile: Profile, ranges, settings: Settings = Settings(), build=None) -> list[float]:
    """The standard deviation (rad) of the come-up at each range from the truing's covariance.

    ``build(profile, ranges)``: the range table the come-ups are those of (default: :func:`core.predict`; ``coning
    table`` and ``coning card`` pass their own, with their corrections)."""
    check(profile)
    t = profile.truing
    names, cov = t.covariance_parameters, t.covariance
    ranges = list(ranges)
    if build is None:

        def build(p, rs):
            return predict(p, rs, settings)

    base = [r.elevation for r in build(profile, ranges).rows]
    cols = []
    for i, name in enumerate(names):
        h = math.sqrt(cov[i][i])
        if not h > 0:
            cols.append([0.0] * len(ranges))
            continue
        moved = [r.elevation for r in build(perturbed(profile, {name: h}), ranges).rows]
        cols.append([(a - b) / h for a, b in zip(moved, base)])
    out = []
    for k in range(len(ranges)):
        g = [c[k] for c in cols]
        var = sum(g[i] * cov[i][j] * g[j] for i in range(len(g)) for j in range(len(g)))
        out.append(math.sqrt(max(var, 0.0)))
    return out
