"""Gravity at the firing point: WGS-84 normal gravity by latitude and height (docs/physics.md §2).

Pure functions on SI floats. Without a latitude the point mass uses standard gravity
(``constants.G0``, 9.80665 m/s^2, the value of latitude ~45.5° at sea level).
"""

from __future__ import annotations

import math

from .constants import G0, WGS84_A, WGS84_E2, WGS84_F, WGS84_GAMMA_E, WGS84_K, WGS84_M


def somigliana(latitude: float) -> float:
    """Normal gravity on the WGS-84 ellipsoid (m/s^2) at geodetic ``latitude`` (rad): Somigliana's closed
    form, NIMA TR8350.2 Eq 4-1, ``γ = γe (1 + k sin²φ)/sqrt(1 - e² sin²φ)``."""
    s2 = math.sin(latitude) ** 2
    return WGS84_GAMMA_E * (1.0 + WGS84_K * s2) / math.sqrt(1.0 - WGS84_E2 * s2)


def normal_gravity(latitude: float, height: float = 0.0) -> float:
    """Normal gravity (m/s^2) at ``latitude`` (rad) and ``height`` (m above the ellipsoid; a station's
    altitude above sea level serves, the geoid being within ~100 m of it): Somigliana's value with the
    free-air series of NIMA TR8350.2 Eq 4-3,
    ``γh = γ [1 - (2/a)(1 + f + m - 2 f sin²φ) h + 3 h²/a²]`` (-3.09e-6 m/s^2 per metre)."""
    s2 = math.sin(latitude) ** 2
    a = WGS84_A
    factor = 1.0 - 2.0 / a * (1.0 + WGS84_F + WGS84_M - 2.0 * WGS84_F * s2) * height + 3.0 * height * height / (a * a)
    return somigliana(latitude) * factor


def site_gravity(latitude: float | None, height: float = 0.0) -> tuple[float, str]:
    """(g m/s^2, how it was found): WGS-84 normal gravity at a known latitude and the station height,
    else standard gravity."""
    if latitude is None:
        return G0, "standard gravity 9.80665 m/s² (no latitude given)"
    g = normal_gravity(latitude, height)
    return g, f"WGS-84 normal gravity {g:.5f} m/s² at the latitude and station altitude (Somigliana, free air)"
