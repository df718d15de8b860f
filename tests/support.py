"""What several test modules share: the reference trajectory of docs/physics.md §2 and its shot, the batch
solver's comparison with the single-shot solver, a bundled profile edited as its TOML, and a hand-built a7p
file. A support module, not a test module (no test imports another test module: tests/test_architecture.py)."""

import contextlib
import hashlib
import io
import math

from coning import atmosphere as A
from coning import batch as B
from coning import drag, profile
from coning import trajectory as T
from coning.units import FOOT, GRAIN, INCH, YARD

# --- the reference trajectory (test_trajectory, test_batch, test_cli, test_conditions) ------------------

# yd: (drop in, drop MOA, wind in, v ft/s, energy ft lbf, t s)
REFERENCE = {
    100: (0.00, 0.00, 0.80, 2448.6, 2236, 0.1178),
    200: (4.31, 2.06, 3.34, 2256.1, 1899, 0.2454),
    300: (15.47, 4.92, 7.84, 2072.9, 1603, 0.3841),
    400: (34.73, 8.29, 14.53, 1898.3, 1344, 0.5354),
    500: (63.68, 12.16, 23.73, 1731.0, 1118, 0.7009),
    600: (104.27, 16.59, 35.83, 1570.4, 920, 0.8828),
    700: (159.01, 21.69, 51.31, 1416.6, 749, 1.0840),
    800: (231.15, 27.59, 70.75, 1270.6, 602, 1.3077),
    900: (324.93, 34.48, 94.83, 1135.3, 481, 1.5577),
    1000: (445.66, 42.56, 123.62, 1048.7, 410, 1.8345),
}


def reference_shot(**kw) -> T.Shot:
    m, d = 168 * GRAIN, 0.308 * INCH
    machs, cds = drag.standard_table("G7")
    base = dict(
        muzzle_velocity=2650 * FOOT,
        mass=m,
        diameter=d,
        drag_mach=machs,
        drag_cd=cds,
        form_factor=drag.form_factor(m, d, drag.bc_si(0.223)),
        sight_height=1.5 * INCH,
        zero_range=100 * YARD,
        air=A.icao(),
        wind_speed=10 * 0.44704,
        wind_from=math.radians(270),
    )
    base.update(kw)
    return T.Shot(**base)


# --- the batch solver against the single-shot one (test_batch, test_conditions) -------------------------

REL = 1e-6
FIELDS = ("time", "drop", "windage", "velocity", "energy", "drop_bore")
# Near-zero values (drop at the zero range, windage with no wind) compare absolutely: 1e-6 of a
# typical drop at 100 yd is 1e-7 m.
FLOOR = 1e-9


def close(a: float, b: float) -> bool:
    return abs(a - b) <= REL * abs(b) + FLOOR


def compare(rows: B.Rows, i: int, single: T.Trajectory, where: str):
    for j, r in enumerate(single.rows):
        for name in FIELDS:
            got, want = getattr(rows, name)[i, j], getattr(r, name)
            assert close(got, want), (
                f"{where}, {r.range:.2f} m {name}: batch {got!r} vs single {want!r} "
                f"(off by {abs(got - want) / max(abs(want), FLOOR):.2e} relative)"
            )


# --- a hand-built a7p file (test_a7p, test_interop_cli) -------------------------------------------------

# The profile message, field by field: tag byte(s) = (number << 3) | wire type, then the value. Numbers
# above 127 take two varint bytes; a negative int32 takes ten.
HAND_FIELDS = [
    b"\x0a\x04Test",  # 1 profile_name "Test"
    b"\x1a\x07SMK 175",  # 3 bullet_name
    b"\x38" + b"\xa4\xf4" + b"\xff" * 7 + b"\x01",  # 7 zero_x = -1500 (10-byte two's complement)
    b"\x48\x26",  # 9 sc_height = 38 mm
    b"\x50\xfe\x08",  # 10 r_twist = 1150 (11.5 in)
    b"\x58\xf5\x3d",  # 11 c_muzzle_velocity = 7925 (792.5 m/s)
    b"\x60\x0f",  # 12 c_zero_temperature = 15 degC
    b"\x68\xfc\x07",  # 13 c_t_coeff = 1020 (1.02 %/15 degC)
    b"\x70\x01",  # 14 c_zero_distance_idx = 1
    b"\x78\x14",  # 15 c_zero_air_temperature = 20 degC
    b"\x80\x01\x94\x4f",  # 16 c_zero_air_pressure = 10132 (1013.2 hPa)
    b"\x88\x01\x32",  # 17 c_zero_air_humidity = 50 %
    b"\x90\x01\xfb" + b"\xff" * 8 + b"\x01",  # 18 c_zero_w_pitch = -5 deg
    b"\x98\x01\x0c",  # 19 c_zero_p_temperature = 12 degC
    b"\xa0\x01\xb4\x02",  # 20 b_diameter = 308 (0.308 in)
    b"\xa8\x01\xd6\x0d",  # 21 b_weight = 1750 (175.0 gr)
    b"\xb0\x01\xd8\x09",  # 22 b_length = 1240 (1.240 in)
    b"\xb8\x01\x01",  # 23 twist_dir = LEFT; 24 bc_type omitted = G1
    b"\xca\x01\x06" + b"\x08\xff\x01\x20\x90\x4e",  # 25 switch {c_idx 255, distance 10000}
    b"\xd2\x01\x07" + b"\x88\x27\x90\x4e\xb0\xea\x01",  # 26 distances packed: 5000, 10000, 30000
    b"\xd0\x01\xe0\xd4\x03",  # 26 one more, unpacked: 60000
    b"\xda\x01\x06" + b"\x08\xe0\x26\x10\x87\x2c",  # 27 row {bc 4960, v 5639}
    b"\xda\x01\x06" + b"\x08\xba\x27\x10\xd6\x42",  # 27 row {bc 5050, v 8534}
    b"\xc0\x02\x07",  # 40: unknown varint, skipped
    b"\xca\x02\x02hi",  # 41: unknown bytes, skipped
    b"\xea\x01\x03abc",  # 29 device_uuid
]


def wrap(body: bytes) -> bytes:
    """Payload field 1 = the profile (length as a hand-written varint), prefixed by its MD5 in hex."""
    n = len(body)
    length = bytes([n]) if n < 128 else bytes([n & 0x7F | 0x80, n >> 7])
    payload = b"\x0a" + length + body
    return hashlib.md5(payload).hexdigest().encode() + payload


HAND_FILE = wrap(b"".join(HAND_FIELDS))


# --- a bundled profile with its TOML edited (test_conditions, test_exactness, test_field_inputs) -----------

BASE = "m118lr-175"


def load(edit=None, ref=BASE, source=None, **overrides):
    """A bundled profile with its decoded TOML edited by ``edit(data)`` (and ``overrides`` as flags)."""
    src, text = profile.read_text(ref)
    data = profile.decode(src, text)
    if edit:
        edit(data)
    origins = {}
    for dotted, (flag, value) in overrides.items():
        profile.set_key(data, dotted, value)
        origins[dotted] = flag
    return profile.parse_profile(data, source or src, origins)


def setter(**keys):
    """edit(data) that sets dotted keys."""

    def edit(data):
        for dotted, value in keys.items():
            profile.set_key(data, dotted.replace("__", "."), value)

    return edit


def run(*args) -> tuple[int, str, str]:
    """``coning ARGS`` in-process: (exit code, stdout, stderr)."""
    from coning import cli

    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            code = cli.main([str(a) for a in args])
        except SystemExit as exc:
            code = exc.code
    return code, out.getvalue(), err.getvalue()
