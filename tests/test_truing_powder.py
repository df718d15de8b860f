"""A trued muzzle velocity and the powder model together: the trued value holds at the truing's powder
temperature, and the sensitivity carries it to today's (issues 13 and 14)."""

from __future__ import annotations

import pytest

from coning import profile as P
from coning import truing as T
from coning import units as U
from coning.units import FOOT

SENSITIVITY = 1.2  # ft/s per degF


def _profile(tmp_path, air_f: float):
    _, text = P.read_text("m118lr-175")
    text = text.replace(
        'muzzle_velocity = "2600.07 ft/s"',
        f'muzzle_velocity = "2600.07 ft/s"\nmv_temperature = "59 degF"\npowder_sensitivity = "{SENSITIVITY} ft/s/degF"',
    )
    path = tmp_path / "load.toml"
    path.write_text(text, encoding="utf-8")
    return path, P.load(str(path), {"atmosphere.temperature": ("--temperature", f"{air_f} degF")})


def test_a_load_trued_in_the_cold_is_flown_faster_on_a_hot_day(tmp_path):
    path, cold = _profile(tmp_path, 20.0)
    model_cold = cold.rifle.muzzle_velocity / FOOT
    assert model_cold == pytest.approx(2600.07 - SENSITIVITY * 39, abs=1e-6)
    observed = T.ComeUp(range=914.4, value=0.0125, given="12.5 mil")
    result = T.true_mv(cold, observed, T.Settings())
    trued = result.muzzle_velocity / FOOT
    written = T.record(
        cold,
        method="mv",
        date="2026-12-16",
        muzzle_velocity=result.muzzle_velocity,
        observations=(T.observation(cold, observed, "mv", "2026-12-16"),),
    )
    path.write_text(
        path.read_text(encoding="utf-8") + T.section_text(written, U.System("imperial"), tool="coning true mv"),
        encoding="utf-8",
    )
    again_cold = P.load(str(path), {"atmosphere.temperature": ("--temperature", "20 degF")})
    assert again_cold.rifle.muzzle_velocity / FOOT == pytest.approx(trued, abs=1e-3), (
        "round trip at the truing's temperature (the section keeps 0.001 ft/s)"
    )
    trued = again_cold.rifle.muzzle_velocity / FOOT
    hot = P.load(str(path), {"atmosphere.temperature": ("--temperature", "90 degF")})
    expected = trued + SENSITIVITY * 70
    assert hot.rifle.muzzle_velocity / FOOT == pytest.approx(expected, abs=1e-6), (
        f"flown {hot.rifle.muzzle_velocity / FOOT:.2f} ft/s at 90 degF; the trued {trued:.2f} at 20 degF "
        f"plus 70 degF x {SENSITIVITY} ft/s/degF is {expected:.2f}"
    )
    assert hot.conditions.reason.code == "mv.trued_carried"
