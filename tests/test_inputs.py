"""One parser per quantity: `coning profile new --set KEY=VALUE` accepts exactly what the matching flag
accepts, and means the same by it (issue 11)."""

import pytest

from coning import inputs, profile_write
from coning import profile as P
from coning.cli import common
from coning.errors import InputError

TEXTS = {
    "rifle.twist": ["1:8", "1:8 in", "203 mm", "8", "1 in 10", "1:x", "eight"],
    "rifle.muzzle_velocity": ["2650", "2650 ft/s", "808 m/s", "fast", "2650 m"],
    "bullet.weight": ["175", "175 gr", "11.3 g", "175 grr"],
    "bullet.diameter": ["0.308", "7.82 mm", "0.308 furlong"],
    "bullet.length": ["1.24", "31.5 mm"],
    "bullet.bc": ["0.243", "x"],
    "rifle.sight_height": ["1.75", "45 mm"],
    "rifle.zero_range": ["200", "200 m", "-5"],
    "atmosphere.temperature": ["40", "4 degC", "hot"],
    "atmosphere.pressure": ["26.5", "900 hPa"],
    "atmosphere.altitude": ["5000", "1500 m"],
    "atmosphere.humidity": ["40", "wet"],
    "wind.speed": ["10", "4 m/s", "10 beaufort"],
    "wind.from": ["9oclock", "270deg", "9", "north"],
    "table.look_angle": ["5", "-3 deg", "0.05 rad"],
    "bullet.drag_model": ["G1"],
    "rifle.twist_direction": ["left"],
    "site.latitude": ["45", "45 deg", "north"],
    "site.azimuth": ["90", "1.5 rad"],
    "rifle.powder_temperature": ["40", "5 degC", "hot"],
    "shot.cant": ["5", "2 deg", "90"],
    "atmosphere.density_altitude": ["5000", "1500 m", "high"],
    "atmosphere.pressure_reference": ["sea-level", "station", "qnh"],
    "wind.reference": ["relative", "compass"],  # compass without an azimuth: refused by both
    "wind.zones": [],  # repeatable START:SPEED@FROM strings, read by the profile (tests/test_conditions.py)
}
FLAGS = {key: name for name, (key, _) in common.OVERRIDES.items()}


def test_every_flag_key_is_tried():
    assert set(TEXTS) == set(inputs.KEYS) == set(FLAGS)


@pytest.mark.parametrize("key,text", [(k, t) for k, ts in TEXTS.items() for t in ts if inputs.KEYS[k] != "zones"])
def test_set_accepts_what_the_flag_accepts(key, text, tmp_path):
    flag = "--" + FLAGS[key].replace("_", "-")
    try:
        via_flag = P.load("paper-308-168", common.overrides_from({FLAGS[key]: text}, "imperial"))
    except InputError as exc:
        via_flag = exc
    try:
        via_set = profile_write.new_profile(
            "x", "paper-308-168", [f"{key}={text}"], [], keep_aero=True, set_origin="--set"
        ).profile
    except InputError as exc:
        via_set = exc
    assert isinstance(via_flag, InputError) == isinstance(via_set, InputError), (flag, text, via_flag, via_set)
    if isinstance(via_flag, InputError):
        assert str(via_set).startswith(f"--set {key}") and str(via_flag).startswith(flag), (via_set, via_flag)
        return
    # the same values (NaN = NaN in [bullet.aero]); only the name differs
    assert profile_write.profile_values(via_set)[1:] == profile_write.profile_values(via_flag)[1:], (key, text)
