"""Air: the ICAO standard atmosphere with station conditions and humidity (docs/physics.md §1).

Pure functions on SI floats: temperature in K, pressure in Pa, relative humidity
as a fraction 0..1, altitude in metres (geometric, converted to geopotential).
"""

from __future__ import annotations

import math

from .constants import (
    ASM_HUMIDITY,
    ASM_PRESSURE,
    ASM_TEMPERATURE,
    EARTH_RADIUS,
    GAMMA,
    LAPSE,
    PRESSURE_EXPONENT,
    R_AIR,
    SEA_LEVEL_PRESSURE,
    SEA_LEVEL_TEMPERATURE,
    TROPOPAUSE,
)
from .errors import InputError
from .records import dataclass

T0 = SEA_LEVEL_TEMPERATURE  # K, ICAO sea level (59 degF)
P0 = SEA_LEVEL_PRESSURE  # Pa (29.921 inHg)
RHO0 = 1.2250  # kg/m^3 (0.0764742 lbm/ft^3)


@dataclass(frozen=True)
class Air:
    """Station conditions, SI."""

    temperature: float  # K
    pressure: float  # Pa, station (not corrected to sea level)
    humidity: float = 0.0  # relative, 0..1
    altitude: float = 0.0  # m above sea level


def geopotential(altitude: float) -> float:
    return EARTH_RADIUS * altitude / (EARTH_RADIUS + altitude)


def icao(altitude: float = 0.0) -> Air:
    """ICAO standard air at a geometric altitude below the tropopause (docs/physics.md §1)."""
    h = geopotential(altitude)
    if h > TROPOPAUSE:
        raise InputError("altitude above the ICAO troposphere (36,090 ft) is not supported")
    t = T0 - LAPSE * h
    return Air(temperature=t, pressure=P0 * (t / T0) ** PRESSURE_EXPONENT, humidity=0.0, altitude=altitude)


def saturation_vapour_pressure(temperature: float) -> float:
    """Saturation vapour pressure over water in Pa (Buck 1981), T in K."""
    c = temperature - 273.15
    return 611.21 * math.exp((18.678 - c / 234.5) * (c / (257.14 + c)))


def _vapour_fraction(air: Air) -> float:
    """e/p, the vapour pressure e = RH e_s as a fraction of the station pressure p: McCoy's
    ``RH% e_s/29.92 inHg`` (MEB pp. 167-169) with the station's pressure for his sea-level 29.92, so the
    humidity factors are the gas law's for moist air, ρ = (p/(R T))(1 - 0.378 e/p), at any altitude
    (issue 25; at 29.92 inHg they are McCoy's exactly)."""
    return air.humidity * saturation_vapour_pressure(air.temperature) / air.pressure


def density(air: Air) -> float:
    """Air density in kg/m^3: dry-air gas law at the station, times the humidity factor
    ``1 - 0.378 e/p`` (McCoy's ``1 - 0.00378 RH% e_s/29.92`` at sea-level pressure; docs/physics.md §1)."""
    dry = air.pressure / (R_AIR * air.temperature)
    return dry * (1.0 - 0.378 * _vapour_fraction(air))


def speed_of_sound(air: Air) -> float:
    """Speed of sound in m/s: sqrt(gamma R T) (= 49.0223 sqrt(T degR) ft/s), times the humidity factor
    ``1 + 0.14 e/p`` (McCoy's ``1 + 0.0014 RH% e_s/29.92`` at sea-level pressure; docs/physics.md §1)."""
    return math.sqrt(GAMMA * R_AIR * air.temperature) * (1.0 + 0.14 * _vapour_fraction(air))


def density_ratio(air: Air) -> float:
    """Density relative to ICAO sea level, rho/rho0."""
    return density(air) / RHO0


def asm_density() -> float:
    """Density of the Army Standard Metro atmosphere (59 degF, 29.53 inHg, 78 % RH), kg/m^3, by ``density``:
    1.20290 kg/m^3, 0.042 % below its tabulated 0.0751265 lb/ft^3 (``constants.ASM_DENSITY_TABULATED``)."""
    return density(Air(temperature=ASM_TEMPERATURE, pressure=ASM_PRESSURE, humidity=ASM_HUMIDITY))


def asm_to_icao_bc() -> float:
    """BC_ICAO / BC_ASM = rho_ASM / rho_ICAO (0.982): a BC measured against Army Standard Metro air, which is
    thinner than ICAO's, is that much smaller referenced to ICAO (the retardation ρ CD_G/BC is the same;
    the form factor of docs/physics.md §2)."""
    return asm_density() / RHO0


# --- field inputs (issue 25): density altitude and the altimeter setting ----------------------------


def geometric(geopotential_height: float) -> float:
    """The geometric altitude of a geopotential one (the inverse of ``geopotential``)."""
    return EARTH_RADIUS * geopotential_height / (EARTH_RADIUS - geopotential_height)


def density_altitude(air: Air) -> float:
    """The density altitude of ``air`` (m, geometric): the altitude of the ICAO standard atmosphere whose
    density is this air's (humidity included, as a Kestrel reports it). ICAO Doc 7488/3: ρ = ρ0 (T/T0)^(g0/(L R) - 1)
    with T = T0 - L H, so H = (T0/L)(1 - (ρ/ρ0)^(1/4.25588))."""
    h = T0 / LAPSE * (1.0 - (density(air) / RHO0) ** (1.0 / (PRESSURE_EXPONENT - 1.0)))
    return geometric(h)


def from_density_altitude(
    density_alt: float, temperature: float | None, humidity: float = 0.0, altitude: float = 0.0
) -> Air:
    """Station air of the density altitude ``density_alt`` (m): the ICAO density there, at the station
    ``temperature`` (K; None = the ICAO temperature at the density altitude, so the air is ICAO's there) and
    ``humidity``; the pressure is what gives that density. ``density`` is ρ = (p - 0.378 e)/(R T) with the
    vapour pressure e = RH e_s(T), so p = ρ R T + 0.378 e (not proportional to ρ once the air is moist)."""
    std = icao(density_alt)
    t = std.temperature if temperature is None else temperature
    rho = std.pressure / (R_AIR * std.temperature)  # ICAO's density at the density altitude
    vapour = humidity * saturation_vapour_pressure(t)
    return Air(temperature=t, pressure=rho * R_AIR * t + 0.378 * vapour, humidity=humidity, altitude=altitude)


def station_pressure(altimeter_setting: float, altitude: float) -> float:
    """Station pressure (Pa) from an altimeter setting (QNH: the pressure reduced to sea level, Pa) at the
    station ``altitude`` (m): the standard atmosphere's pressure-height relation with QNH for P0,
    ``p = QNH (1 - L H/T0)^(g0/(L R))``, H geopotential (ICAO Doc 7488/3; the altimeter's own relation)."""
    return altimeter_setting * (1.0 - LAPSE * geopotential(altitude) / T0) ** PRESSURE_EXPONENT
