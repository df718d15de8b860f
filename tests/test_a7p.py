"""a7p files: a file whose bytes are written here by hand, round trips, and the files that must be refused."""

import hashlib
import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from coning import a7p
from coning import units as U
from coning.a7p import A7pError, A7pProfile, CoefRow, Switch
from support import HAND_FIELDS, HAND_FILE, wrap


def test_decode_hand_built_file():
    p = a7p.decode(HAND_FILE)
    assert (p.profile_name, p.bullet_name, p.device_uuid, p.cartridge_name) == ("Test", "SMK 175", "abc", "")
    assert p.zero_x == -1500 and p.c_zero_w_pitch == -5
    assert (p.sc_height, p.r_twist, p.c_muzzle_velocity, p.c_t_coeff) == (38, 1150, 7925, 1020)
    assert (p.c_zero_air_temperature, p.c_zero_air_pressure, p.c_zero_air_humidity) == (20, 10132, 50)
    assert (p.b_diameter, p.b_weight, p.b_length, p.twist_dir, p.bc_type) == (308, 1750, 1240, 1, 0)
    assert p.switches == [Switch(c_idx=255, distance=10000)]
    assert p.distances == [5000, 10000, 30000, 60000]  # packed and unpacked both read
    assert p.coef_rows == [CoefRow(4960, 5639), CoefRow(5050, 8534)]
    assert p.zero_y == 0 and p.short_name_top == ""  # omitted proto3 fields take their defaults


def test_hand_built_file_to_profile():
    data, notes = a7p.to_profile_dict(a7p.decode(HAND_FILE))
    assert data["bullet"] == {
        "name": "SMK 175",
        "weight": "175 gr",
        "diameter": "0.308 in",
        "length": "1.24 in",
        "drag_model": "G1",
        "bc_bands": [{"bc": 0.505, "above": "853.4 m/s"}, {"bc": 0.496, "above": "563.9 m/s"}],
    }
    assert data["rifle"] == {
        "muzzle_velocity": "792.5 m/s",
        "twist": "11.5 in",
        "twist_direction": "left",
        "sight_height": "38 mm",
        "zero_range": "100 m",
        "mv_temperature": "15 degC",
        "powder_sensitivity": "1.02 %/15degC",
    }
    assert data["zero"] == {
        "temperature": "20 degC",
        "pressure": "1013.2 hPa",
        "humidity": 50,
        "look_angle": "-5 deg",
        "powder_temperature": "12 degC",
    }
    assert data["name"] == "Test"
    text = "\n".join(notes)
    for what in ("zero_x, zero_y", "-1.5", "switches: 1", "4 distances (50 to 600 m)", "device_uuid: 'abc'"):
        assert what in text


def test_encode_writes_checksum_packed_distances_and_descending_rows():
    p = a7p.decode(HAND_FILE)
    out = a7p.encode(p)
    assert out[:32] == hashlib.md5(out[32:]).hexdigest().encode()
    assert b"\xd2\x01\x0a\x88\x27\x90\x4e\xb0\xea\x01\xe0\xd4\x03" in out  # field 26 packed, 10 bytes
    assert a7p.decode(out) == p
    q, _ = a7p.from_profile_dict(a7p.to_profile_dict(p)[0])
    assert [r.mv for r in q.coef_rows] == [8534, 5639]
    assert all(s.c_idx == a7p.UNUSED_SWITCH for s in q.switches) and len(q.switches) == 4


CANONICAL = {
    "schema": 1,
    "name": "m118",
    "description": "a note",
    "bullet": {
        "name": "175 SMK",
        "weight": "175.2 gr",
        "diameter": "0.308 in",
        "length": "1.24 in",
        "drag_model": "G7",
        "bc": 0.243,
    },
    "rifle": {
        "name": "7.62x51",
        "muzzle_velocity": "792.5 m/s",
        "twist": "11.5 in",
        "twist_direction": "right",
        "sight_height": "38 mm",
        "zero_range": "91.44 m",
        "mv_temperature": "21 degC",
        "powder_sensitivity": "1.25 %/15degC",
    },
    "zero": {
        "temperature": "-3 degC",
        "pressure": "987.6 hPa",
        "humidity": 35,
        "look_angle": "4 deg",
        "powder_temperature": "-1 degC",
    },
}


def roundtrip(data: dict) -> tuple[dict, list[str]]:
    p, _ = a7p.from_profile_dict(data)
    return a7p.to_profile_dict(a7p.decode(a7p.encode(p)))


def test_roundtrip_canonical_profile_is_exact():
    back, _ = roundtrip(CANONICAL)
    assert back == CANONICAL


@pytest.mark.parametrize(
    "bullet",
    [
        {
            "drag_model": "G1",
            "bc_bands": [
                {"bc": 0.505, "above": "853.4 m/s"},
                {"bc": 0.496, "above": "563.9 m/s"},
                {"bc": 0.485, "above": "0 m/s"},
            ],
        },
        {
            "drag_model": "CUSTOM",
            "drag_table": {"mach": [0.0, 0.9, 1.0, 1.2, 2.5], "cd": [0.14, 0.16, 0.43, 0.434, 0.32]},
        },
    ],
)
def test_roundtrip_bands_and_drag_tables(bullet):
    data = {**CANONICAL, "bullet": {"weight": "175 gr", "diameter": "0.308 in", "length": "1.24 in", **bullet}}
    back, _ = roundtrip(data)
    assert back["bullet"] == data["bullet"]


STEPS = {  # key: (dimension, half the format's step in SI)
    ("bullet", "weight"): ("mass", 0.05 * U.GRAIN),
    ("bullet", "diameter"): ("length", 0.0005 * U.INCH),
    ("bullet", "length"): ("length", 0.0005 * U.INCH),
    ("rifle", "muzzle_velocity"): ("velocity", 0.05),
    ("rifle", "twist"): ("length", 0.005 * U.INCH),
    ("rifle", "sight_height"): ("length", 0.0005),
    ("rifle", "zero_range"): ("length", 0.005),
    ("zero", "temperature"): ("temperature", 0.5),
    ("zero", "pressure"): ("pressure", 5.0),
    ("zero", "look_angle"): ("angle", math.radians(0.5)),
}


def test_roundtrip_other_units_within_half_a_step():
    data = {
        "schema": 1,
        "name": "imperial",
        "bullet": {
            "weight": "168.04 gr",
            "diameter": "7.82 mm",
            "length": "1.2263 in",
            "drag_model": "G1",
            "bc": 0.46251,
        },
        "rifle": {
            "muzzle_velocity": "2800 ft/s",
            "twist": "1:12 in",
            "twist_direction": "right",
            "sight_height": "1.5 in",
            "zero_range": "100 yd",
            "powder_sensitivity": "1.2 ft/s/degF",
        },
        "zero": {"temperature": "59 degF", "pressure": "29.92 inHg", "look_angle": "3.3 deg"},
    }
    back, _ = roundtrip(data)
    for (section, key), (dim, half) in STEPS.items():
        if key in data[section]:
            raw = data[section][key].removeprefix("1:")
            a, b = U.parse(raw, dim), U.parse(back[section][key], dim)
            assert abs(a - b) <= half * (1 + 1e-9), f"{section}.{key}: {raw} came back as {back[section][key]}"
    assert abs(back["bullet"]["bc"] - 0.46251) <= 0.00005
    # 1.2 ft/s per degF at 2800 ft/s is 1.2 * 9/5 * 15 / 2800 = 1.157 % per 15 degC
    assert back["rifle"]["powder_sensitivity"] == "1.157 %/15degC"


def test_other_standard_models_become_their_drag_table():
    from coning.drag import standard_table

    data = {
        **CANONICAL,
        "bullet": {"weight": "175 gr", "diameter": "0.308 in", "length": "1.24 in", "drag_model": "G5", "bc": 0.25},
    }
    p, notes = a7p.from_profile_dict(data)
    form = (175 / 7000 / 0.308**2) / 0.25
    machs, cds = standard_table("G5")
    assert a7p.BC_TYPES[p.bc_type] == "CUSTOM" and len(p.coef_rows) == len(machs)
    for row, m, c in zip(p.coef_rows, reversed(machs), reversed(cds)):
        assert row.mv == round(m * 10000) and row.bc_cd == round(form * c * 10000)
    assert any("G5" in n for n in notes)


def test_export_defaults_and_notes():
    data = {
        **CANONICAL,
        "zero": {"temperature": "15 degC"},
        "wind": {"speed": "10 mph", "from": "9 oclock"},
        "table": {"start": "100 m", "stop": "500 m", "step": "100 m"},
    }
    p, notes = a7p.from_profile_dict(data)
    assert p.distances == [9144, 10000, 20000, 30000, 40000, 50000] and p.distances[p.c_zero_distance_idx] == 9144
    assert p.c_zero_air_pressure == 10132  # ICAO standard when the zero pressure is not given
    assert "not carried (the format has no field for them): wind.speed, wind.from" in notes
    q, _ = a7p.from_profile_dict({k: v for k, v in CANONICAL.items()})
    assert [d / 100 for d in q.distances] == sorted({*a7p.DEFAULT_DISTANCES_M, 91.44})


def _body(**replace: bytes) -> bytes:
    fields = list(HAND_FIELDS)
    for index, value in replace.items():
        fields[int(index[1:])] = value
    return b"".join(fields)


@pytest.mark.parametrize(
    "data, reason",
    [
        (HAND_FILE[:20], "truncated"),
        (HAND_FILE[:-3], "checksum"),
        (HAND_FILE[:40] + bytes([HAND_FILE[40] ^ 1]) + HAND_FILE[41:], "checksum"),
        (b"Z" * 32 + HAND_FILE[32:], "not start with 32 hexadecimal"),
        (hashlib.md5(HAND_FILE[32:-1]).hexdigest().encode() + HAND_FILE[32:-1], "truncated"),
        (wrap(_body() + b"\xc0\x01\x05"), "unknown BC type 5"),
        (wrap(_body() + b"\xda\x01\x06" + b"\x08\xbb\x27\x10\xd6\x42"), "duplicated rows at velocity 853.4 m/s"),
        (wrap(_body(i11=b"\x88\x01\x96\x01")), "c_zero_air_humidity: must be 0 to 100"),
        (wrap(_body(i8=b"\x70\x09")), "c_zero_distance_idx: 9"),
        (wrap(_body(i4=b"")), "r_twist: must be positive"),
        (wrap(_body(i5=b"\x5a\x01\x00")), "c_muzzle_velocity: expected a varint"),
        (wrap(_body(i22=b"\xda\x01\x02\x10\x05")), "BC 0 at velocity 5: the BC must be positive"),
        (hashlib.md5(b"\x12\x00").hexdigest().encode() + b"\x12\x00", "no profile message"),
    ],
)
def test_refused(data, reason):
    with pytest.raises(A7pError, match=reason.replace("(", r"\(")):
        a7p.decode(data)


def test_checksum_in_capitals_is_accepted():
    assert a7p.decode(HAND_FILE[:32].upper() + HAND_FILE[32:]).profile_name == "Test"


@pytest.mark.parametrize(
    "change, reason",
    [
        (
            {
                "bullet": {
                    **CANONICAL["bullet"],
                    "drag_model": "G1",
                    "bc_bands": [{"bc": 0.5, "above": "2800 ft/s"}, {"bc": 0.49, "above": "853.44 m/s"}],
                }
            },
            "bullet.bc_bands: duplicated rows at velocity 853.4 m/s",
        ),
        (
            {"bullet": {**CANONICAL["bullet"], "drag_model": "G2", "bc_bands": [{"bc": 0.5, "above": "0 ft/s"}]}},
            "G1 and G7 only",
        ),
        (
            {"bullet": {**CANONICAL["bullet"], "bc_bands": [{"bc": 0.5, "above": f"{v} ft/s"} for v in range(6)]}},
            "at most 5",
        ),
        ({"bullet": {k: v for k, v in CANONICAL["bullet"].items() if k != "weight"}}, "bullet.weight: missing"),
        ({"rifle": {**CANONICAL["rifle"], "powder_sensitivity": "1 %/degK"}}, "rifle.powder_sensitivity"),
        ({"rifle": {**CANONICAL["rifle"], "twist": "12 parsecs"}}, "rifle.twist: unknown length unit"),
        ({"table": {"start": "1 m", "stop": "1000 m", "step": "1 m"}}, "at most 200 distances"),
    ],
)
def test_export_refused(change, reason):
    with pytest.raises(A7pError, match=reason):
        a7p.from_profile_dict({**CANONICAL, **change})


def test_encode_refuses_long_short_names():
    p = a7p.decode(HAND_FILE)
    p.short_name_top = "123456789"
    with pytest.raises(A7pError, match="short_name_top: at most 8"):
        a7p.encode(p)


int32 = st.integers(-(1 << 31), (1 << 31) - 1)


@settings(max_examples=60, deadline=None)
@given(
    st.builds(
        A7pProfile,
        profile_name=st.text(max_size=20),
        zero_x=int32,
        zero_y=int32,
        c_zero_w_pitch=st.integers(-89, 89),
        c_zero_air_humidity=st.integers(0, 100),
        c_muzzle_velocity=st.integers(1, 20000),
        b_diameter=st.integers(1, 1000),
        b_weight=st.integers(1, 20000),
        r_twist=st.integers(1, 5000),
        bc_type=st.sampled_from([0, 1]),
        distances=st.lists(st.integers(1, 300000), min_size=1, max_size=200),
        coef_rows=st.lists(
            st.builds(CoefRow, bc_cd=st.integers(1, 20000), mv=st.integers(0, 20000)),
            min_size=1,
            max_size=5,
            unique_by=lambda r: r.mv,
        ),
    )
)
def test_any_valid_profile_survives_encode_decode(p):
    assert a7p.decode(a7p.encode(p)) == p


def test_export_scales_the_drag_by_the_truing_or_warns_that_it_cannot():
    """A [truing] drag scale (piecewise linear in Mach, constant beyond its ends) multiplies a custom table
    point by point, with a point added at each knot inside it; over BC bands it cannot, and says so."""
    from coning.model import Truing

    table = {"mach": [0.5, 1.0, 2.0], "cd": [0.2, 0.4, 0.3]}
    data = {**CANONICAL, "bullet": {**CANONICAL["bullet"], "drag_model": "CUSTOM", "drag_table": table}}
    data["bullet"].pop("bc", None)
    truing = Truing(drag_scale=((0.8, 1.1), (1.5, 0.9)))
    e = a7p.export(data, truing)
    rows = sorted((r.mv / 10000, r.bc_cd / 10000) for r in e.profile.coef_rows)
    # 0.5: held at 1.1; 0.8: a knot, CD 0.2 + 0.6 x 0.2 = 0.32 times 1.1; 1.0: 1.1 - 0.2/0.7 x 0.2; 2.0: held at 0.9
    expected = [(0.5, 0.22), (0.8, 0.352), (1.0, 0.4 * (1.1 - 0.2 * 0.2 / 0.7)), (1.5, 0.35 * 0.9), (2.0, 0.27)]
    assert [m for m, _ in rows] == [m for m, _ in expected]
    assert [c for _, c in rows] == pytest.approx([c for _, c in expected], abs=1e-4)
    assert not e.holds
    banded = {
        **CANONICAL,
        "bullet": {
            **CANONICAL["bullet"],
            "drag_model": "G1",
            "bc_bands": [{"bc": 0.505, "above": "853.4 m/s"}, {"bc": 0.485, "above": "0 m/s"}],
        },
    }
    banded["bullet"].pop("bc", None)
    e = a7p.export(banded, Truing(drag_scale=((1.0, 1.05),), sight_scale=1.02))
    assert any(h.startswith("truing.drag_scale") for h in e.holds)
    assert any(h.startswith("truing.sight_scale") for h in e.holds)
