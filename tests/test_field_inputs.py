"""What a Kestrel user types (issue 25): density altitude, an altimeter setting, a compass wind, and the
crosswind that explains a miss. Each converts once to SI at the edge and is echoed; the references are
computed here from the ICAO standard atmosphere's own relations."""

import json
import math

import pytest

from coning import atmosphere as A
from coning import cli, table
from coning import wind_truing as W
from coning.constants import LAPSE, PRESSURE_EXPONENT, R_AIR
from coning.units import FOOT, INCH, MIL, YARD, parse
from support import load, setter

T0 = 288.15


def come_ups(p):
    return [r.elevation for r in table.build(p, jump=False, spin_drift=False).rows]


def icao_at(h_geometric: float) -> tuple[float, float]:
    """(T K, p Pa) of ICAO air at a geometric altitude: T = T0 - L H, p = P0 (T/T0)^5.25588, H geopotential."""
    r_earth = 6356766.0
    h = r_earth * h_geometric / (r_earth + h_geometric)
    t = T0 - LAPSE * h
    return t, 101325.0 * (t / T0) ** PRESSURE_EXPONENT


def test_density_altitude_is_the_equivalent_station_air():
    """5000 ft density altitude gives the table of the equivalent station air within 0.01 mil: ICAO's air at
    5000 ft, and at 80 °F the pressure that gives ICAO's 5000 ft density (p = ρ R T, dry air)."""
    t, p = icao_at(5000 * FOOT)
    da = come_ups(load(**{"atmosphere.density_altitude": ("--density-altitude", "5000 ft")}))
    eq = come_ups(load(setter(atmosphere__temperature=f"{t - 273.15} degC", atmosphere__pressure=f"{p} Pa")))
    assert max(abs(a - b) for a, b in zip(da, eq)) < 0.01 * MIL
    rho = p / (R_AIR * t)
    warm = 299.8166666666667  # 80 degF
    da80 = load(setter(atmosphere__density_altitude="5000 ft", atmosphere__temperature="80 degF"))
    assert A.density(da80.air) == pytest.approx(rho, rel=1e-9)
    eq80 = load(setter(atmosphere__temperature="80 degF", atmosphere__pressure=f"{rho * R_AIR * warm} Pa"))
    assert max(abs(a - b) for a, b in zip(come_ups(da80), come_ups(eq80))) < 0.01 * MIL
    assert A.density_altitude(da80.air) == pytest.approx(5000 * FOOT, abs=0.5)
    # the profile key and the flag are one input
    assert da80.field_inputs.density_altitude == pytest.approx(5000 * FOOT)


@pytest.mark.parametrize("humidity", ["50 %", "100 %"])
def test_a_moist_density_altitude_keeps_the_density_and_a_pressure_that_gives_it(humidity):
    """With humidity the density is (p - 0.378 e)/(R T), not proportional to p: the station pressure must be
    ρ R T + 0.378 e (the moist-air gas law, docs/physics.md §1), and the air's density ICAO's at 5000 ft."""
    t, p = icao_at(5000 * FOOT)
    rho = p / (R_AIR * t)
    warm = 299.8166666666667  # 80 degF
    prof = load(
        setter(atmosphere__density_altitude="5000 ft", atmosphere__temperature="80 degF", atmosphere__humidity=humidity)
    )
    rh = float(humidity.split()[0]) / 100
    assert A.density(prof.air) == pytest.approx(rho, rel=1e-9)
    assert prof.air.pressure == pytest.approx(rho * R_AIR * warm + 0.378 * rh * A.saturation_vapour_pressure(warm))
    assert A.density_altitude(prof.air) == pytest.approx(5000 * FOOT, abs=0.5)


def test_altimeter_setting_is_taken_to_the_station():
    """An altimeter setting (QNH) at 5000 ft: the station pressure QNH (1 - L H/T0)^5.25588 the standard
    atmosphere implies, H geopotential."""
    qnh = 30.10 * parse("1 inHg", "pressure")
    p = load(
        setter(
            atmosphere__pressure="30.10 inHg",
            atmosphere__pressure_reference="sea-level",
            atmosphere__altitude="5000 ft",
        )
    )
    _, p_std = icao_at(5000 * FOOT)
    assert p.air.pressure == pytest.approx(qnh * p_std / 101325.0, rel=1e-9)
    assert p.field_inputs.altimeter_setting == pytest.approx(qnh)
    station = load(setter(atmosphere__pressure="30.10 inHg", atmosphere__altitude="5000 ft"))
    assert station.air.pressure == pytest.approx(qnh)  # "station", the default, is taken as given


def test_compass_wind_is_resolved_with_the_azimuth():
    """250° true firing at 340°: the wind comes from 90° left of the line of fire, 9 o'clock."""
    compass = load(setter(wind__speed="10 mph", wind__from="250 deg", wind__reference="compass", site__azimuth=340))
    relative = load(setter(wind__speed="10 mph", wind__from="9 oclock", site__azimuth=340))
    assert compass.wind.direction == pytest.approx(relative.wind.direction)
    assert compass.field_inputs.wind_bearing == pytest.approx(math.radians(250))
    a = table.build(compass).rows[-1]
    b = table.build(relative).rows[-1]
    assert a.windage == pytest.approx(b.windage, abs=1e-9)


def run(args, capsys):
    code = cli.main(args)
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def test_field_inputs_are_echoed(capsys):
    code, text, _ = run(
        [
            "table",
            "m118lr-175",
            "--pressure",
            "30.10inHg",
            "--pressure-ref",
            "sea-level",
            "--altitude",
            "5000ft",
            "--wind",
            "10",
            "--wind-from",
            "250deg",
            "--wind-ref",
            "compass",
            "--azimuth",
            "340",
        ],
        capsys,
    )
    assert code == 0
    flat = " ".join(text.split())
    assert "from altimeter setting 30.10 inHg" in flat and "from 250° true, firing at 340°" in flat
    code, text, _ = run(["table", "m118lr-175", "--density-altitude", "5000ft", "--format", "json"], capsys)
    c = json.loads(text)["conditions"]
    assert c["density_altitude_ft"] == pytest.approx(5000.0) and c["altimeter_setting_inhg"] is None
    assert c["wind_from_true_deg"] is None


@pytest.mark.parametrize(
    "args, fragment",
    [
        (["--pressure-ref", "qnh"], '--pressure-ref: expected "station" or "sea-level"'),
        (["--wind-ref", "magnetic"], '--wind-ref: expected "relative" or "compass"'),
        (["--wind-ref", "compass", "--wind-from", "250deg"], "needs the azimuth of fire"),
        (["--wind-ref", "compass", "--wind-from", "9oclock", "--azimuth", "10"], "not a clock"),
        (["--density-altitude", "90000ft"], "--density-altitude: '90000ft' is outside"),
        (["--density-altitude", "5000ft", "--pressure", "25inHg"], "give the density altitude or the pressure"),
    ],
)
def test_bad_field_inputs(capsys, args, fragment):
    code, _, err = run(["table", "m118lr-175", *args], capsys)
    assert code == 2 and fragment in err and len(err.strip().splitlines()) == 1, err


def test_density_altitude_and_pressure_exclude_each_other():
    from coning import profile

    with pytest.raises(profile.ProfileError, match="atmosphere.density_altitude: give the density altitude or"):
        load(setter(atmosphere__density_altitude="5000 ft", atmosphere__pressure="25 inHg"))


# --- the crosswind that explains a miss -------------------------------------------------------------


def test_true_wind_explains_the_miss():
    """0.3 mil right at 800 yd in a 10 mph 9 o'clock wind: the wind found, flown by the table, moves the
    windage by exactly the miss (1e-4 in); about 1.3 mph more from the left (4.45 mph per mil there)."""
    p = load(setter(wind__speed="10 mph", wind__from="9 oclock"))
    r = 800 * YARD
    res = W.true_wind(p, r, 0.3 * MIL)
    flown = load(setter(wind__speed=f"{res.speed} m/s", wind__from=f"{math.degrees(res.direction)} deg"))
    before = table.build(p, ranges=[r]).rows[0].windage
    after = table.build(flown, ranges=[r]).rows[0].windage
    assert after - before == pytest.approx(r * math.tan(0.3 * MIL), abs=1e-4 * INCH)
    mph = parse("1 mph", "velocity")
    assert res.crosswind / mph == pytest.approx(10 + 0.3 * res.per_mil / mph, abs=0.05)
    assert 1.0 < (res.crosswind - res.profile_crosswind) / mph < 1.7
    left = W.true_wind(p, r, -0.3 * MIL)
    assert left.crosswind < res.profile_crosswind < res.crosswind


def test_true_wind_command_prints_and_writes_nothing(capsys, tmp_path):
    from coning import profile

    src, text = profile.read_text("m118lr-175")
    path = tmp_path / "p.toml"
    path.write_text(text, encoding="utf-8")
    code, out, _ = run(["true", "wind", str(path), "--at", "800yd", "--impact", "0.3mil-right"], capsys)
    assert code == 0 and "not written into the profile" in " ".join(out.split())
    assert path.read_text(encoding="utf-8") == text
    code, out, _ = run(
        ["true", "wind", str(path), "--at", "800yd", "--impact", "2.5in-left", "--format", "json"], capsys
    )
    doc = json.loads(out)
    assert doc["schema"] == "coning.true.wind" and doc["written"] is False and doc["crosswind_mph"] < 0
    code, _, err = run(["true", "wind", str(path), "--at", "800yd", "--impact", "0.3mil"], capsys)
    assert code == 2 and "--impact" in err


def test_true_wind_words_its_warning_in_the_document_units_and_suggests_no_refused_wind(coning, coning_json):
    """Review E, item 6: the implausible-crosswind warning is in mph in imperial output (not m/s), and a wind
    above what --wind takes (224 mph) is not suggested as a --wind value."""
    run = ("true", "wind", "m118lr-175", "--at", "800yd", "--impact", "60mil-right")
    doc = coning_json(*run)
    assert doc["crosswind_mph"] > 224
    (warning,) = [w for w in doc["warnings"] if "plausible" in w]
    assert f"a {doc['crosswind_mph']:.0f} mph crosswind" in warning and "m/s" not in warning
    text = " ".join(coning(*run).stdout.split())
    assert "fly it with --wind" not in text and "beyond what --wind takes (at most 224 mph)" in text
    metric = coning_json(*run, "--units", "metric")
    assert any(f"a {metric['crosswind_mps']:.0f} m/s crosswind" in w for w in metric["warnings"])
    small = " ".join(coning("true", "wind", "m118lr-175", "--at", "800yd", "--impact", "1mil-right").stdout.split())
    assert "fly it with --wind" in small
