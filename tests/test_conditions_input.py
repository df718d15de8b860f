"""Bad values for every shooting-conditions key (issue 13): one line naming the file, the dotted key and
the expected form, never a traceback."""

import pytest

from coning import profile

SOURCE = "bundled:m118lr-175"

CASES = [
    ("site.latitude", "north", "site.latitude: expected an angle"),
    ("site.latitude", 95, "site.latitude: expected -90 to 90 deg"),
    ("site.azimuth", "east", "site.azimuth: expected an angle"),
    ("rifle.powder_sensitivity", "1.2", 'rifle.powder_sensitivity: expected a powder sensitivity such as "1.2 ft/s'),
    ("rifle.powder_sensitivity", "1.2 ft/s/15", "rifle.powder_sensitivity: expected a powder sensitivity per"),
    ("rifle.powder_sensitivity", "1 %/0degC", "rifle.powder_sensitivity: the temperature step must be positive"),
    ("rifle.powder_sensitivity", "40 ft/s/degF", "rifle.powder_sensitivity: '40 ft/s/degF' is beyond any powder"),
    ("rifle.powder_sensitivity", 1.2, "rifle.powder_sensitivity: expected a powder sensitivity"),
    ("rifle.mv_temperature", "hot", "rifle.mv_temperature: expected a temperature"),
    ("rifle.mv_temperature", "500 degC", "rifle.mv_temperature: '500 degC' is outside what coning models"),
    ("rifle.powder_temperature", "-300 degC", "rifle.powder_temperature: '-300 degC' is outside what coning models"),
    ("rifle.mv_table", [{"temperature": "0 degF"}], "rifle.mv_table: expected a list such as"),
    (
        "rifle.mv_table",
        [{"temperature": "0 degF", "velocity": "2600 ft/s"}, {"temp": 1}],
        "rifle.mv_table[1]: expected { temperature",
    ),
    ("zero.temperature", "warm", "zero.temperature: expected a temperature"),
    ("zero.pressure", "1 hPa", "zero.pressure: '1 hPa' is outside what coning models"),
    ("zero.humidity", 150, "zero.humidity: expected a relative humidity in percent"),
    ("zero.look_angle", "70 deg", "zero.look_angle: must be within +/-60 deg"),
    ("zero.offset_up", "3 ft", "zero.offset_up: '3 ft' is more than any zero offset"),
    ("zero.offset_right", "2", "zero.offset_right: missing unit"),
    ("zero.powder_temperature", "x", "zero.powder_temperature: expected a temperature"),
    ("zero.bogus", 1, "zero.bogus: unknown key"),
    ("wind.zones", "300yd:8mph@10oclock", "wind.zones: expected [[wind.zones]] tables"),
    ("wind.zones", ["300yd-8mph"], "wind.zones[0]: expected START:SPEED@FROM such as 300yd:8mph@10oclock"),
    ("wind.zones", ["300yd:8mph@13oclock"], "wind.zones[0]: a clock direction is from 0 to 12"),
    ("wind.zones", [{"start": "100 yd", "speed": "5 mph"}], "wind.zones[0]: expected start, speed and from"),
    (
        "wind.zones",
        [{"start": "-1 yd", "speed": "5 mph", "from": "90 deg"}],
        "wind.zones[0].start: must not be negative",
    ),
    ("wind.zones", [{"start": "1 yd", "speed": "500 mph", "from": "90 deg"}], "wind.zones[0]: beyond any wind"),
    ("wind.zones", ["100:5@3oclock", "100:6@9oclock"], "wind.zones: two zones start at the same range"),
    ("shot.cant", "50 deg", "shot.cant: '50 deg' is beyond any cant"),
    ("shot.cant", "3", "shot.cant: missing unit"),
    ("bullet.bc_bands", [], "bullet.bc_bands: expected a list such as"),
    ("bullet.bc_bands", [{"bc": 0.5, "above": "fast"}], "bullet.bc_bands[0].above: expected a velocity"),
    ("bullet.bc_bands", [{"bc": 5.0, "above": "0 ft/s"}], "bullet.bc: 5.0 is outside what coning models"),
    (
        "bullet.bc_bands",
        [{"bc": 0.5, "above": "1 ft/s"}, {"bc": 0.4, "above": "1 ft/s"}],
        "bullet.bc_bands: bullet.bc_bands[0] and bullet.bc_bands[1] both start at the same velocity ('1 ft/s')",
    ),
    ("bullet.bc_atmosphere", "metro", 'bullet.bc_atmosphere: expected "icao" or "asm"'),
    ("bullet.drag_table.file", "cd.csv", "bullet.drag_table.file: cannot read"),
]


@pytest.mark.parametrize("dotted, value, fragment", CASES, ids=[f"{c[0]}={c[1]!r}"[:60] for c in CASES])
def test_bad_value_is_one_line_naming_the_key(dotted, value, fragment):
    drop = ("bullet.bc",) if dotted.startswith("bullet.bc_bands") else ()
    needs = {"rifle.powder_sensitivity": {"rifle.mv_temperature": "59 degF"}}.get(dotted, {})
    with pytest.raises(profile.ProfileError) as exc:
        src, text = profile.read_text("m118lr-175")
        data = profile.decode(src, text)
        for key in drop:
            data["bullet"].pop(key.split(".")[1])
        for k, v in needs.items():
            profile.set_key(data, k, v)
        profile.set_key(data, dotted, value)
        if dotted.startswith("bullet.drag_table"):
            data["bullet"]["drag_model"] = "custom"
            data["bullet"].pop("bc", None)
        if dotted.startswith("rifle.mv_table"):
            data["rifle"].pop("muzzle_velocity")
        profile.parse_profile(data, src)
    lines = exc.value.problems
    assert any(line == f"{SOURCE}: {fragment}" or line.startswith(f"{SOURCE}: {fragment}") for line in lines), lines
    assert all("\n" not in line and line.startswith(SOURCE) for line in lines)


@pytest.mark.parametrize(
    "edit, fragment",
    [
        (lambda d: d["rifle"].update(powder_sensitivity="1.2 ft/s/degF"), "rifle.mv_temperature: missing"),
        (
            lambda d: d["rifle"].update(
                mv_table=[
                    {"temperature": "0 degF", "velocity": "2500 ft/s"},
                    {"temperature": "90 degF", "velocity": "2600 ft/s"},
                ]
            ),
            "rifle.muzzle_velocity: give rifle.muzzle_velocity or rifle.mv_table, not both",
        ),
        (
            lambda d: d["rifle"].update(
                mv_table=[
                    {"temperature": "0 degF", "velocity": "2500 ft/s"},
                    {"temperature": "90 degF", "velocity": "2600 ft/s"},
                ],
                powder_sensitivity="1 ft/s/degF",
            ),
            "rifle.mv_table: give rifle.powder_sensitivity",
        ),
        (lambda d: d["rifle"].pop("muzzle_velocity"), "rifle.muzzle_velocity: missing required key"),
        (
            lambda d: d["bullet"].update(bc_bands=[{"bc": 0.5, "above": "0 ft/s"}]),
            "bullet.bc_bands: give bullet.bc or bullet.bc_bands, not both",
        ),
        (
            lambda d: (
                d["rifle"].pop("muzzle_velocity"),
                d["rifle"].update(
                    mv_table=[
                        {"temperature": "0 degF", "velocity": "2500 ft/s"},
                        {"temperature": "1 degF", "velocity": "2600 ft/s"},
                    ]
                ),
            ),
            "rifle.mv_table: gives a muzzle velocity of 8400.0 ft/s (2560.3 m/s) at powder 59.0 degF, 15.0 degC (the air "
            "temperature), outside",
        ),
    ],
)
def test_inconsistent_keys(edit, fragment):
    src, text = profile.read_text("m118lr-175")
    data = profile.decode(src, text)
    edit(data)
    with pytest.raises(profile.ProfileError) as exc:
        profile.parse_profile(data, src)
    assert any(line.startswith(f"{SOURCE}: {fragment}") for line in exc.value.problems), exc.value.problems


def test_schema_1_profiles_stay_readable():
    for name in profile.bundled_names():
        p = profile.load(name)
        assert p.zero is None and p.site.latitude is None and p.shot.cant == 0.0 and p.wind.zones == ()
        assert p.conditions.velocity == p.rifle.muzzle_velocity
