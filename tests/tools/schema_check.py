"""Keep the JSON Schemas in src/coning/schemas/ and the key lists in docs/json.md in step with the documents.

It runs a set of sample command lines (every bundled profile through every command with JSON output, in both
unit systems, and the variants that bring out optional keys) in-process, as ``coning batch`` runs them, and
    python tests/tools/schema_check.py            checks: every document validates against its schema, every
                                            document has a schema, docs/json.md lists the schemas' keys;
                                            exit 1 with the differences otherwise
    python tests/tools/schema_check.py --update   adds what the documents show and the schemas lack (new keys, new
                                            types, keys that became optional), raises ``schema_version``
                                            where a change is incompatible, writes a schema for a new
                                            document, and rewrites the key lists in docs/json.md
    ... --update --prune                    also removes keys no sample shows (an incompatible change)

Added a key? Run ``--update``, read what it says, commit the schema and docs/json.md with the code. Added a
flag that brings out new keys? Add a sample command line to ``samples()`` first. Needs the test extra (jsonschema).

Compatibility (docs/json.md): adding a key keeps the version; removing one, making a required key optional
or letting a key take a new type raises it by one, counted from the schema on the main branch (so a branch
raises a version once, however often it runs ``--update``).
"""

from __future__ import annotations

import argparse
import copy
import json
import os
import re
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
DOCS = ROOT / "docs" / "json.md"
DRAFT = "https://json-schema.org/draft/2020-12/schema"
MAP_KEYS = ("sources", "values")  # objects keyed by data (a source per quantity, a value per profile key)
ID_NOTE = "the request's id, in `coning batch` answers only"
BLOCK = re.compile(r"(<!-- keys: (?P<name>[\w.]+) -->\n)(?P<body>.*?)(<!-- /keys -->)", re.S)

MINIMAL_PROFILE = """\
name = "minimal"
[bullet]
weight = "168 gr"
diameter = "0.308 in"
length = "1.215 in"
bc = 0.223
drag_model = "G7"
[rifle]
muzzle_velocity = "2650 ft/s"
twist = "10 in"
twist_direction = "right"
sight_height = "1.5 in"
zero_range = "100 yd"
"""


DENSITY_COMPASS = ["--density-altitude", "5000ft", "--wind", "10", "--wind-from", "250deg", "--wind-ref", "compass"]
DENSITY_COMPASS += ["--azimuth", "340"]
ALTIMETER = ["--pressure", "30.10inHg", "--pressure-ref", "sea-level", "--altitude", "5000ft"]
CHRONO_SAMPLE = Path(__file__).resolve().parents[1] / "data" / "chrono" / "labradar-sr0007.csv"
PREPARED = [  # profiles the samples read, made by coning itself (docs/conditions.md, docs/truing.md)
    [
        "profile",
        "new",
        "cond",
        "--from",
        "m118lr-175",
        "--set",
        "rifle.mv_temperature=59 degF",
        "--set",
        "rifle.powder_sensitivity=1.2 ft/s/degF",
        "--set",
        "atmosphere.temperature=90 degF",
        "--set",
        "zero.temperature=30 degF",
        "--set",
        "zero.offset_up=1 in",
        "--set",
        "site.latitude=45 deg",
        "--set",
        "site.azimuth=90 deg",
        "--set",
        "bullet.max_spin=300000 rpm",
        "--out",
        "{scratch}/cond.toml",
    ],
    ["profile", "new", "trued", "--from", "6.5cm-140-eldm", "--out", "{scratch}/trued.toml"],
    ["profile", "new", "chrono", "--from", "6.5cm-140-eldm", "--out", "{scratch}/chrono.toml"],
    ["true", "mv", "{scratch}/trued.toml", "--at", "1000yd", "--observed", "9.29mil", "--write"],
    ["true", "drag", "{scratch}/trued.toml", "--at", "1600yd", "--observed", "22.31mil", "--write", "--force"],
]


GEOMETRY = """\
[bullet.geometry]
ogive_length = 2.23
meplat_diameter = 0.20
base_diameter = 0.80
boattail_length = 0.47
rtr = 0.95
"""
BANDS_PROFILE = (
    MINIMAL_PROFILE.replace(
        'bc = 0.223\ndrag_model = "G7"',
        'drag_model = "G1"\nbc_bands = [{ bc = 0.462, above = "2600 ft/s" }, { bc = 0.447, above = "1800 ft/s" }, { bc = 0.424 }]',
    )
    .replace('name = "minimal"', 'name = "bands"')
    .replace("[rifle]", GEOMETRY + "[rifle]")
)
CUSTOM_PROFILE = (
    MINIMAL_PROFILE.replace('bc = 0.223\ndrag_model = "G7"', 'drag_model = "custom"')
    .replace('name = "minimal"', 'name = "custom"')
    .replace("[rifle]", GEOMETRY + "[rifle]")
    + '[bullet.drag_table]\nfile = "cd.csv"\n'
)
# CD against Mach of a boat-tail match bullet (the shape of the G7 function, scaled), with a byte-order mark
CUSTOM_DRAG = "\ufeffmach,cd\n" + "".join(
    f"{m},{c}\n"
    for m, c in zip(
        (0.0, 0.5, 0.8, 0.9, 0.95, 1.0, 1.05, 1.1, 1.2, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0),
        (0.12, 0.12, 0.125, 0.14, 0.17, 0.36, 0.40, 0.40, 0.39, 0.35, 0.30, 0.27, 0.24, 0.20, 0.18),
    )
)
MEASURED_PROFILE = MINIMAL_PROFILE.replace('name = "minimal"', 'name = "measured"').replace(
    "[rifle]",
    # measured inertia and some coefficients, no geometry: CDα² and the damping moments unknown (null)
    '[bullet.inertia]\nix = "0.000247 lb*in^2"\niy = "0.001838 lb*in^2"\n'
    "[bullet.aero]\nmach = [0.8, 2.0, 2.5]\ncl_alpha = [2.2, 2.58, 2.85]\ncm_alpha = [2.4, 2.79, 2.56]\n[rifle]",
)
ZONED = (
    'zones = ["300yd:8mph@10oclock", { start = "600 yd", speed = "5 mph", from = "2 oclock", vertical = "1 mph" }]\n'
)
FIELD_WIND = '[wind]\nreference = "compass"\nspeed = "10 mph"\nfrom = "250 deg"\n\n[site]\nazimuth = "340 deg"'
SWEEP_PREPARED = [  # an imported a7p: the a7p written by coning from a bundled profile, read back
    ["profile", "export", "6.5cm-140-eldm", "--out", "{scratch}/device.a7p"],
    ["profile", "import", "{scratch}/device.a7p", "device", "--out", "{scratch}/device.toml"],
]


def prepare(scratch: Path) -> None:
    """The files the samples read, in ``scratch``; and no user profile shadows a bundled one."""
    import contextlib
    import io

    from coning import cli

    os.environ["XDG_CONFIG_HOME"] = str(scratch / "config")
    (scratch / "minimal.toml").write_text(MINIMAL_PROFILE, encoding="utf-8")
    (scratch / "bands.toml").write_text(BANDS_PROFILE, encoding="utf-8")
    (scratch / "custom.toml").write_text(CUSTOM_PROFILE, encoding="utf-8")
    (scratch / "measured.toml").write_text(MEASURED_PROFILE, encoding="utf-8")
    (scratch / "cd.csv").write_text(CUSTOM_DRAG, encoding="utf-8")
    from coning import profile as P

    bundled = P.read_text("m118lr-175")[1]  # with wind zones along the range (docs/conditions.md)
    (scratch / "zoned.toml").write_text(
        bundled.replace('name = "m118lr-175"', 'name = "zoned"').replace("[wind]\n", "[wind]\n" + ZONED),
        encoding="utf-8",
    )
    # no bullet length: estimated from the weight and construction, with its SD (docs/estimation.md)
    (scratch / "estimated.toml").write_text(
        bundled.replace('name = "m118lr-175"', 'name = "estimated"').replace('length = "1.240 in"\n', ""),
        encoding="utf-8",
    )
    # what a Kestrel reads (docs/conditions.md): a density altitude and a compass wind with the azimuth of fire
    (scratch / "field.toml").write_text(
        bundled.replace('name = "m118lr-175"', 'name = "field"')
        .replace('[atmosphere]\nstandard = "icao"\n', '[atmosphere]\ndensity_altitude = "5000 ft"\n')
        .replace('[wind]\nspeed = "0 mph"\nfrom = "9 oclock"', FIELD_WIND),
        encoding="utf-8",
    )
    chrono = CHRONO_SAMPLE.read_text(encoding="utf-8")  # a device line that disagrees with the shots: a warning
    (scratch / "chrono-off.csv").write_text(chrono.replace("Average,2701.60", "Average,2705.00"), encoding="utf-8")
    # plain chronograph files (no device statistics lines): a velocity string, and velocities at distances
    (scratch / "string.csv").write_text("velocity\n2701fps\n2695fps\n2712fps\n0\n2688fps\n", encoding="utf-8")
    (scratch / "track.csv").write_text(
        "distance,velocity\n0yd,2702fps\n50yd,2647fps\n100yd,2593fps\n", encoding="utf-8"
    )
    user = P.user_dir()  # profile list: a user's own profile and a broken one beside the bundled ones
    user.mkdir(parents=True, exist_ok=True)
    (user / "mine.toml").write_text(MINIMAL_PROFILE.replace('name = "minimal"', 'name = "mine"'), encoding="utf-8")
    (user / "broken.toml").write_text("garbage = [\n", encoding="utf-8")
    for args in PREPARED + SWEEP_PREPARED:
        out = io.StringIO()
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(out):
            code = cli.main([a.format(scratch=scratch) for a in args])
        if code:
            raise SystemExit(f"`coning {' '.join(args)}` failed: {out.getvalue()}")


def samples(scratch: Path) -> list[list[str]]:
    """The command lines whose documents define the schemas (and that the tests validate)."""
    from coning import profile as P

    minimal = scratch / "minimal.toml"
    field_commands = [  # with the air and wind as a Kestrel gives them (docs/conditions.md)
        ["montecarlo", "m118lr-175", "--range", "500", "--shots", "30", "--seed", "4"],
        ["simulate", "m118lr-175", "--duration", "0.03"],
        ["true", "mv", "m118lr-175", "--at", "800yd", "--observed", "7.3mil"],
        ["true", "drag", "m118lr-175", "--at", "1200yd", "--observed", "14mil"],
        ["true", "fit", "m118lr-175", "--at", "600yd", "--observed", "4.6mil", "--at", "900yd", "--observed", "8.6mil"],
        ["true", "sight", "m118lr-175", "--dialed", "10mil", "--moved", "35.28in", "--at", "100yd"],
        ["true", "wind", "m118lr-175", "--at", "800yd", "--impact", "0.3mil-right"],
        ["reticle", "m118lr-175", "--range", "500"],
        ["wez", "m118lr-175", "--range", "500", "--max-shots", "200", "--interval", "20%"],
    ]
    e = str(scratch / "estimated.toml")
    estimated_commands = [  # the bullet's length estimated, with its SD (docs/estimation.md)
        ["table", e],
        ["drift", e],
        ["jump", e, "--wind", "10"],
        ["stability", e],
        ["twist", e],
        ["profile", "show", e],
        ["montecarlo", e, "--range", "500", "--shots", "30", "--seed", "4"],
        ["pbr", e, "--vital", "6in"],
        ["true", "mv", e, "--at", "800yd", "--observed", "7.3mil"],
        ["true", "drag", e, "--at", "1200yd", "--observed", "14mil"],
        ["true", "fit", e, "--at", "600yd", "--observed", "4.6mil", "--at", "900yd", "--observed", "8.6mil"],
        ["true", "sight", e, "--dialed", "10mil", "--moved", "35.28in", "--at", "100yd"],
        ["true", "wind", e, "--at", "800yd", "--impact", "0.3mil-right"],
        ["reticle", e, "--range", "500"],
        ["wez", e, "--range", "500", "--max-shots", "200", "--interval", "20%"],
    ]
    runs: list[list[str]] = []
    for name in P.bundled_names():
        for units in ("imperial", "metric"):
            u = ["--units", units]
            runs += [
                ["table", name, *u],
                ["jump", name, "--wind", "10", *u],
                ["drift", name, *u],
                ["stability", name, *u],
                ["twist", name, *u],
                ["card", name, *u],
                ["profile", "show", name, *u],
                ["pbr", name, "--vital", "6in", *u],
            ]
    for units in ("imperial", "metric"):
        u = ["--units", units]
        runs += [  # no aerodynamic data: the corrections by Litz's rules
            ["table", str(minimal), "--wind", "10", "--wind-from", "9oclock", *u],
            ["card", str(minimal), *u],
            ["profile", "show", str(minimal), *u],
            *[[c, str(minimal), *u] for c in ("stability", "twist", "drift")],  # estimated (docs/estimation.md)
            ["jump", str(minimal), "--wind", "10", *u],
            ["montecarlo", str(minimal), "--range", "300yd", "--shots", "50", "--seed", "3", *u],
            ["table", "--no-jump", "--no-spin-drift", "--wind", "0", *u],
            ["table", "--sg", "1.4", "--jump-method", "litz", "--drift-method", "coning", *u],
            ["stability", "--at", "600yd", "--sg", "1.6", *u],
            [
                "montecarlo",
                "--range",
                "600",
                "--shots",
                "200",
                "--mv-sd",
                "10",
                "--bc-sd",
                "2%",
                "--wind-sd",
                "2",
                "--wind-dir-sd",
                "10",
                "--range-sd",
                "5",
                "--aim-sd",
                "0.3",
                "--seed",
                "1",
                *u,
            ],
            [
                "montecarlo",
                "m118lr-175",
                "--range",
                "800",
                "--shots",
                "100",
                "--target",
                "12x18in",
                "--seed",
                "2",
                "--no-sources",
                *u,
            ],
            ["simulate", "--duration", "0.05", *u],
            [
                "wez",
                "--range",
                "300,900",
                "--target",
                "18x30in",
                "--target",
                "10in",
                "--target",
                "silhouette:18x30in",
                "--max-shots",
                "2000",
                *u,
            ],
            ["reticle", "--range", "300,600", "--wind", "10", *u],
            ["compare", "paper-308-168", "m118lr-175", "--range", "300,600", *u],
            ["compare", "m118lr-175", "6.5cm-140-eldm", "--plot", str(scratch / f"cmp-{units}.svg"), "--force", *u],
            ["compare", "paper-308-168", "6.5cm-140-eldm", "--range", "0,600", "--target", "18x30in", *u],
            ["reticle", "--reticle", "moa-hash", "--magnification", "5", "--range", "500", *u],
            ["wez", "--range", "500", "--max-shots", "500", "--plot", str(scratch / f"wez-{units}.svg"), "--force", *u],
            ["wez", "--range", "800", "--only", "precision,mv", "--precision-sd", "0.2moa", "--max-shots", "500", *u],
            ["wez", str(scratch / "trued.toml"), "--range", "600", "--max-shots", "1000", "--bc-sd", "1%", *u],
            # the optional columns of tables and cards (docs/cards.md)
            [
                "table",
                "6.5cm-140-eldm",
                "--target-speed",
                "3",
                "--min-energy",
                "1500",
                "--min-velocity",
                "2000",
                "--come-ups",
                "incremental",
                "--target-height",
                "20in",
                *u,
            ],
            [
                "table",
                "--range",
                "0:3000:500",
                "--min-energy",
                "100",
                "--min-velocity",
                "500",
                "--target-height",
                "10in",
                "--target-speed",
                "2",
                "--target-angle",
                "45",
                *u,
            ],
            ["table", "--range", "100:500:100", "--min-energy", "1", "--min-velocity", "100", *u],  # never crossed
            [
                "card",
                "6.5cm-140-eldm",
                "--winds",
                "5,10",
                "--target-speed",
                "3,6",
                "--min-energy",
                "1500",
                "--min-velocity",
                "2000",
                "--come-ups",
                "incremental",
                *u,
            ],
            ["pbr", str(minimal), "--vital", "8in", "--sight-height", "5in", *u],
            # the shooting conditions (docs/conditions.md) and truing (docs/truing.md)
            [
                "table",
                "--latitude",
                "45",
                "--azimuth",
                "90",
                "--cant",
                "2",
                "--powder-temperature",
                "90",
                "--wind-zone",
                "300yd:15mph@3oclock",
                "--look-angle",
                "10",
                *u,
            ],
            ["table", str(scratch / "cond.toml"), *u],
            ["table", str(scratch / "trued.toml"), *u],
            ["table", str(scratch / "trued.toml"), "--range", "1000,1600", "--truing-uncertainty", *u],
            ["chrono", "import", str(CHRONO_SAMPLE), *u],
            [
                "montecarlo",
                str(scratch / "trued.toml"),
                "--range",
                "800",
                "--shots",
                "100",
                "--seed",
                "3",
                "--no-sources",
                *u,
            ],
            ["drift", "--scf", "firing-point", *u],
            ["jump", "--wind", "0", *u],  # no crosswind: no rows, a note
            ["true", "mv", "6.5cm-140-eldm", "--at", "1000yd", "--observed", "9.29mil", *u],
            ["true", "drag", "6.5cm-140-eldm", "--at", "1600yd", "--observed", "21.2mil", *u],
            [
                "true",
                "fit",
                "6.5cm-140-eldm",
                "--at",
                "600yd",
                "--observed",
                "4.1mil",
                "--at",
                "800yd",
                "--observed",
                "6.4mil",
                "--at",
                "1000yd",
                "--observed",
                "9.3mil",
                "--sigma",
                "0.1mil",
                *u,
            ],
            ["true", "sight", "6.5cm-140-eldm", "--dialed", "10mil", "--moved", "35.28in", "--at", "100yd", *u],
            # field inputs and the wind truing (issue 25, docs/conditions.md)
            [
                "table",
                "m118lr-175",
                "--density-altitude",
                "5000ft",
                "--wind",
                "10",
                "--wind-from",
                "250deg",
                "--wind-ref",
                "compass",
                "--azimuth",
                "340",
                "--latitude",
                "40",
                *u,
            ],
            [
                "table",
                "m118lr-175",
                "--pressure",
                "30.10inHg",
                "--pressure-ref",
                "sea-level",
                "--altitude",
                "5000ft",
                *u,
            ],
            ["true", "wind", "m118lr-175", "--at", "800yd", "--impact", "0.3mil-right", *u],
            ["true", "wind", "--wind-zone", "300yd:15mph@3oclock", "--at", "800yd", "--impact", "2moa-left", *u],
            *[[*c, *field, *u] for c in field_commands for field in (DENSITY_COMPASS, ALTIMETER)],
            ["pbr", str(scratch / "field.toml"), "--vital", "6in", *u],
            ["pbr", "m118lr-175", "--vital", "6in", *ALTIMETER, *u],
            *[[*c, *u] for c in estimated_commands],
            ["chrono", "import", str(scratch / "chrono-off.csv"), *u],
            ["chrono", "import", str(CHRONO_SAMPLE), "--write", str(scratch / "chrono.toml"), "--force", *u],
            ["true", "drag", "6.5cm-140-eldm", "--at", "600yd", "--observed", "4.3mil", *u],  # supersonic: a note
            ["true", "drag", "6.5cm-140-eldm", "--at", "1600yd", "--observed", "22.5mil", "--bc-sd", "3%", *u],
            [  # one observation far off: warnings
                "true",
                "fit",
                "6.5cm-140-eldm",
                *("--at", "600yd", "--observed", "4.1mil", "--at", "800yd", "--observed", "6.4mil"),
                *("--at", "1000yd", "--observed", "11mil", "--sigma", "0.1mil"),
                *u,
            ],
            [  # a trued profile's MV overridden, its MV SD given
                "wez",
                str(scratch / "trued.toml"),
                *("--range", "600", "--mv", "2700fps", "--mv-sd", "12", "--max-shots", "300"),
                *u,
            ],
        ]
    runs += [
        [
            "simulate",
            "--to-range",
            "30yd",
            "--wind",
            "0",
            "--initial-yaw",
            "2",
            "--csv",
            str(scratch / "s.csv"),
            "--plot",
            str(scratch / "s.png"),
            "--force",
        ],
        ["drift", "--method", "scf", "--range", "100,1000"],
        ["card", "--size", "index", "--winds", "5,10"],
        ["profile", "show", "--mv", "2700", "--wind", "5"],
        ["profile", "list"],
        ["bullets", "search", "sierra 168"],
        ["bullets", "search", "no such bullet anywhere"],
    ]
    return runs


# --- the sweep: every command x both unit systems x the option families x every profile family -------------

NO_AERO = ("minimal", "device")  # profiles without the moments of inertia: jump, drift, stability, twist refuse
NO_TWIST = ("measured",)  # twist needs CDα², which this profile does not give
CONDITIONS = ["--latitude", "45", "--azimuth", "90", "--cant", "2", "--look-angle", "5"]  # Coriolis, cant, slope
ZONES = ["--wind-zone", "300yd:15mph@3oclock", "--wind-zone", "700yd:5mph@10oclock"]


def sweep_profiles(scratch: Path) -> list[str]:
    """Every profile family of the sweep: the bundled ones, no aerodynamic data, BC bands, a custom drag table
    (read with a byte-order mark), a [zero] section with powder temperature, a site and a spin limit, a trued
    profile, an imported a7p, wind zones along the range, measured inertia and coefficients without CDα²."""
    from coning import profile as P

    return [*P.bundled_names()] + [
        str(scratch / f"{n}.toml")
        for n in ("minimal", "bands", "custom", "measured", "cond", "trued", "device", "zoned")
    ]


def _predicted(prof: str, units: str, ranges: str) -> list[dict]:
    """The profile's table rows at ``ranges``, as ``coning table`` gives them."""
    from coning.cli import batch_line as batch

    doc, code, _ = batch.run(["table", prof, "--range", ranges, "--units", units])
    if code:
        raise SystemExit(f"`coning table {prof} --range {ranges}` failed: {doc.get('error')}")
    return doc["rows"]


def _subsonic(prof: str, units: str, *flags: str) -> tuple[str, float]:
    """(a range where the bullet flies below Mach 0.9, the elevation there in mil): a ``true drag`` sample."""
    from coning.cli import batch_line as batch

    unit = "yd" if units == "imperial" else "m"
    doc, code, _ = batch.run(["table", prof, "--range", "500:2500:100", *flags, "--units", units])
    if code:
        raise SystemExit(f"`coning table {prof}` failed: {doc.get('error')}")
    row = next((r for r in doc["rows"] if r["mach"] < 0.9), doc["rows"][-1])
    return f"{row[f'range_{unit}']:g}{unit}", row["elevation_mil"]


def sweep(scratch: Path, prof: str, units: str, index: int = 0) -> list[list[str]]:
    """The sweep's command lines for one profile in one unit system (tests/test_schema_sweep.py runs every
    profile of ``sweep_profiles`` in both): every command with JSON, plain and with the option families
    (Coriolis, cant and look angle; wind zones; --sigma; truing observations 2-3 % off the prediction; Monte
    Carlo spreads). ``index`` varies the 6-DoF run between profiles (short, crosswind, a wind zone)."""
    u = ["--units", units]
    yd = units == "imperial"
    near, mid, far = ("300yd", "600yd", "900yd") if yd else ("275m", "550m", "825m")
    muzzle, *rows = _predicted(prof, units, f"0,{near},{mid},{far}")
    seen = [f"{row['elevation_mil'] * 1.03:.2f}mil" for row in rows]
    chrono = f"{muzzle['velocity_fps' if yd else 'velocity_mps'] * 0.99:.1f}{'fps' if yd else 'mps'}"
    at_chrono = ["--chrono", chrono, "--chrono-at", "15ft"]
    aero = not any(Path(prof).stem == n for n in NO_AERO)
    sub, sub_elevation = _subsonic(prof, units)
    sub_c, sub_c_elevation = _subsonic(prof, units, *CONDITIONS)
    runs = [
        ["table", prof, *u],
        ["table", prof, "--range", "0:1000:250", *CONDITIONS, *u],
        ["table", prof, "--range", "100,500,900", "--wind", "10", "--wind-from", "3oclock", *ZONES, *u],
        ["table", prof, "--range", "200,600", "--come-ups", "incremental", "--target-speed", "3", *u],
        ["table", prof, "--range", "300,700", "--sg", "1.6", "--jump-method", "litz", "--drift-method", "litz", *u],
        ["card", prof, "--size", "index", "--target-speed", "3,6", "--come-ups", "incremental", *u],
        ["card", prof, "--winds", "5,10", "--min-velocity", "1500", *CONDITIONS, *ZONES, *u],
        ["pbr", prof, "--vital", "6in", *u],
        ["pbr", prof, "--vital", "10in", "--sight-height", "2in", *u],
        ["profile", "show", prof, *u],
        ["profile", "show", prof, *CONDITIONS, *ZONES, *u],
        ["profile", "show", prof, "--mv", "2700" if yd else "820", "--wind", "5", "--wind-from", "4oclock", *u],
        ["true", "mv", prof, "--at", mid, "--observed", seen[1], *u],
        ["true", "mv", prof, "--at", mid, "--observed", seen[1], "--sigma", "0.1mil", *CONDITIONS, *u],
        ["true", "drag", prof, "--at", sub, "--observed", f"{sub_elevation * 1.01:.2f}mil", *u],
        ["true", "drag", prof, "--at", sub_c, "--observed", f"{sub_c_elevation * 1.01:.2f}mil", *CONDITIONS, *u],
        [
            "true",
            "fit",
            prof,
            *("--at", near, "--observed", seen[0], "--at", mid, "--observed", seen[1]),
            *("--at", far, "--observed", seen[2], "--sigma", "0.1mil"),
            *u,
        ],
        [
            "true",
            "fit",
            prof,
            *("--at", mid, "--observed", seen[1], "--at", far, "--observed", seen[2]),
            *("--mv-sd", "15" if yd else "5", "--bc-sd", "3%", *at_chrono, "--chrono-sd", "10fps", "--sigma", "0.1mil"),
            *u,
        ],
        ["true", "mv", prof, *at_chrono, "--sigma", "10fps", *u],
        ["true", "fit", prof, "--at", near, "--observed", seen[0], "--sigma", "0.1mil", *u],
        ["table", prof, "--range", "0:3000:500", "--min-energy", "500", "--target-height", "10in", *u],
        ["table", prof, "--range", "500", "--mv", "2650" if yd else "808", *u],
        ["montecarlo", prof, "--range", near, "--shots", "30", "--seed", "3", "--mv", "2650" if yd else "808", *u],
        ["true", "sight", prof, "--dialed", "10mil", "--moved", "35.28in", "--at", "100yd", *u],
        ["montecarlo", prof, "--range", mid, "--shots", "40", "--seed", "1", "--no-sources", *u],
        [
            "montecarlo",
            prof,
            *("--range", far, "--shots", "40", "--seed", "2", "--mv-sd", "10", "--wind-sd", "2"),
            *("--target", "12x18in", *CONDITIONS, *u),
        ],
    ]
    overrides = ["--bc", "0.25", "--drag-model", "G7", "--weight", "170gr", "--temperature", "5degC"]
    overrides += ["--pressure", "950hPa", "--altitude", "900m", "--humidity", "50", "--zero", "200yd"]
    overrides += ["--sight-height", "2in", "--twist", "9in", "--twist-direction", "left", "--length", "1.3in"]
    observations = scratch / f"obs-{Path(prof).stem}-{units}.csv"
    observations.write_text(
        "range,come_up,unit,sigma\n"
        f"{near},{rows[0]['elevation_moa'] * 1.03:.2f},moa,0.3\n"
        f"{mid},{rows[1]['elevation_mil'] * 1.03:.2f},mil,0.1\n"
        f"{far},{rows[2]['drop_in' if yd else 'drop_cm'] * 1.03:.1f},{'in' if yd else 'cm'},2\n"
        f"15ft,{chrono},,10fps\n",
        encoding="utf-8",
    )
    runs += [  # the shot's own flags, and the options that change no key but may change a value's type
        ["table", prof, "--range", "100,600", "--no-truing", "--no-jump", "--no-spin-drift", *overrides, *u],
        ["profile", "show", prof, "--no-truing", *overrides, *u],
        ["card", prof, "--range", "0:800:200", "--target-angle", "45", "--target-speed", "3", *u],
        ["true", "fit", prof, "--observations", str(observations), *u],
        ["true", "fit", prof, "--observations", str(observations), "--mv-sd", "15" if yd else "5", *CONDITIONS, *u],
        [
            "montecarlo",
            prof,
            *("--range", mid, "--shots", "30", "--seed", "5", "--sources", "--wind-sd", "2"),
            *(*ZONES, "--wind-zones-correlated", "--jump-method", "litz", "--drift-method", "litz", *u),
        ],
    ]
    other = "paper-308-168" if Path(prof).stem == "m118lr-175" else "m118lr-175"
    runs += [  # the WEZ (cheap: few shots, a wide interval), reticle holds, loads compared, the wind trued
        ["wez", prof, "--range", f"{near},{far}", "--max-shots", "200", "--interval", "20%", "--seed", "1", *u],
        [
            "wez",
            prof,
            *("--range", mid, "--target", "10in", "--target", "silhouette:18x30in", "--max-shots", "200"),
            *("--interval", "20%", "--only", "precision,mv,wind_speed", *CONDITIONS, *ZONES, *u),
        ],
        ["reticle", prof, "--range", f"{near},{mid}", "--wind", "10", "--wind-from", "3oclock", *u],
        ["reticle", prof, "--reticle", "moa-hash", "--magnification", "5", "--range", mid, *CONDITIONS, *ZONES, *u],
        ["compare", prof, other, "--range", f"{near},{far}", *u],
        ["compare", prof, other, "--range", mid, "--target", "18x30in", *CONDITIONS, *u],
        ["true", "wind", prof, "--at", mid, "--impact", "0.3mil-right", *u],
        ["true", "wind", prof, "--at", far, "--impact", "2moa-left", *CONDITIONS, *ZONES, *u],
    ]
    if aero:
        simulate = [
            ["--duration", "0.04"],
            ["--to-range", "60yd", "--wind", "10", "--wind-from", "3oclock"],
            ["--duration", "0.05", "--wind-zone", "30yd:10mph@3oclock", "--initial-yaw", "1"],
            ["--duration", "0.03", "--sample", "0.5", "--initial-pitch", "1", "--initial-pitch-rate", "5 deg/s"],
        ][index % 4]
        runs += [
            ["jump", prof, "--wind", "10", *u],
            ["jump", prof, "--wind", "8", "--wind-from", "3oclock", *CONDITIONS, *u],
            ["drift", prof, *u],
            ["drift", prof, "--range", "300,800", *CONDITIONS, *ZONES, *u],
            ["stability", prof, *u],
            ["stability", prof, "--at", mid, *CONDITIONS, *u],
            ["stability", prof, "--at", sub, "--sg", "1.3", *u],
            ["stability", prof, "--coning-angle", "0.3", "--mv", "2650" if yd else "808", *overrides, *u],
            ["jump", prof, "--range", f"{near},{far}", "--wind", "10", "--wind-from", "2oclock", *overrides, *u],
            ["drift", prof, "--range", f"0,{near},{sub}", "--method", "all", *u],
            ["drift", prof, "--method", "scf", "--sg", "1.4", *u],
            # a subsonic load: no firing-point ScF or jump (the procedure starts above Mach 1.2)
            ["drift", prof, "--mv", "1200" if yd else "365", "--range", "100,300", *u],
            ["jump", prof, "--mv", "1200" if yd else "365", "--wind", "10", *u],
            *(
                [["twist", prof, *u], ["twist", prof, "--target-sg", "1.4", "--target-sg", "3", "--e", "0.003", *u]]
                if Path(prof).stem not in NO_TWIST
                else []
            ),
            ["simulate", prof, *simulate, *u],
        ]
    return runs


SWEEP_EXTRA = [  # the documents that take no profile
    ["profile", "list"],
    ["bullets", "search", "sierra 168"],
    ["bullets", "search", "berger 6.5"],
    ["bullets", "search", "hornady eld"],
    ["bullets", "search", "no such bullet anywhere"],
]


def sweep_runs(scratch: Path) -> list[list[str]]:
    """Every command line of the sweep (``prepare`` made the profiles)."""
    runs = []
    for k, prof in enumerate(sweep_profiles(scratch)):
        for units in ("imperial", "metric"):
            runs += sweep(scratch, prof, units, k)
    for units in ("imperial", "metric"):  # a chronograph file (the only document of a file, not a profile)
        runs += [
            ["chrono", "import", str(CHRONO_SAMPLE), "--units", units],
            ["chrono", "import", str(scratch / "chrono-off.csv"), "--units", units],  # a Labradar file: no --distance
            ["chrono", "import", str(scratch / "string.csv"), "--distance", "15ft", "--units", units],
            ["chrono", "import", str(scratch / "track.csv"), "--units", units],
        ]
    return runs + SWEEP_EXTRA


BAD_REQUESTS = ['{"id": 1, "args": ["table", "--range", "x"]}', "not json"]


def documents(scratch: Path, with_sweep: bool = True) -> list[tuple[str, dict]]:
    """(sample, document) for every sample (and every command line of the sweep), run in-process as
    ``coning batch`` runs a request."""
    from coning.cli import batch_line as batch

    prepare(scratch)

    out = []
    for args in samples(scratch) + (sweep_runs(scratch) if with_sweep else []):
        doc, code, _ = batch.run(args)
        if code:
            raise SystemExit(f"sample `coning {' '.join(args)}` failed: {doc.get('error')}")
        del doc["id"]
        out.append((" ".join(args), doc))
    for line in BAD_REQUESTS:
        doc, _, _ = batch.run_line(line)
        out.append((line, doc))
    return out


# --- inferring a schema from documents ----------------------------------------------------------


def json_type(value) -> str:
    if isinstance(value, bool):
        return "boolean"
    if isinstance(value, int):
        return "integer"
    return {float: "number", str: "string", type(None): "null", dict: "object", list: "array"}[type(value)]


def _types(node: dict) -> list[str]:
    t = node.get("type", [])
    return [t] if isinstance(t, str) else list(t)


def _set_types(node: dict, types: list[str]) -> None:
    if "integer" in types and "number" in types:
        types = [t for t in types if t != "integer"]
    node["type"] = types[0] if len(types) == 1 else types


def infer(values: list, key: str = "") -> dict:
    """The schema of the values seen at one place in the documents."""
    node: dict = {}
    types = list(dict.fromkeys(json_type(v) for v in values))
    _set_types(node, types)
    objects = [v for v in values if isinstance(v, dict)]
    if objects:
        if key in MAP_KEYS:
            node["additionalProperties"] = infer([x for o in objects for x in o.values()])
        else:
            keys = list(dict.fromkeys(k for o in objects for k in o))
            node["properties"] = {k: infer([o[k] for o in objects if k in o], k) for k in keys}
            node["required"] = [k for k in keys if all(k in o for o in objects)]
            node["additionalProperties"] = False
    items = [x for v in values if isinstance(v, list) for x in v]
    if items:
        node["items"] = infer(items)
    return node


def _head(name: str, node: dict, version: int) -> dict:
    """The document's own keys: its name and version as constants, and the batch id."""
    props = {"schema": {"const": name}, "schema_version": {"const": version}, "id": {"description": ID_NOTE}}
    props.update({k: v for k, v in node["properties"].items() if k not in props})
    node["properties"] = props
    node["required"] = ["schema", "schema_version"] + [
        k for k in node["required"] if k not in ("schema", "schema_version", "id")
    ]
    return node


def fresh_schema(name: str, docs: list[dict], version: int = 1) -> dict:
    """A schema from scratch: one variant per unit system when the documents carry ``units``."""
    command = name.removeprefix("coning.").replace(".", " ")
    schema = {
        "$schema": DRAFT,
        "title": name,
        "description": (
            f"The JSON document `coning {command}` prints (docs/json.md)."
            if name != "coning.error"
            else "A failed request's answer in `coning batch` (docs/json.md)."
        ),
        "type": "object",
    }
    systems = list(dict.fromkeys(d.get("units") for d in docs))
    if systems == [None]:
        schema.update(_head(name, infer(docs), version))
        schema["type"] = "object"
        return schema
    variants = {}
    for system in systems:
        v = _head(name, infer([d for d in docs if d.get("units") == system]), version)
        v["properties"]["units"] = {"const": system}
        variants[system] = v
    schema["properties"] = {"schema": {"const": name}, "schema_version": {"const": version}, "units": {"enum": systems}}
    schema["required"] = ["schema", "schema_version", "units"]
    first, *rest = systems
    schema["if"] = {"properties": {"units": {"const": first}}}
    schema["then"] = {"$ref": f"#/$defs/{first}"}
    schema["else"] = {"$ref": f"#/$defs/{rest[0]}"} if rest else False
    schema["$defs"] = variants
    return schema


# --- merging what the documents show into a schema -------------------------------------------------


def merge(old: dict | None, new: dict, path: str, changes: list[tuple[str, str]], prune: bool) -> dict:
    """``old`` widened by ``new``; each change noted as (kind, path): added, widened, optional, removed, unseen."""
    if old is None:
        return new
    if "const" in old or "enum" in old or "$ref" in old:
        return old
    out = copy.deepcopy(old)
    if "type" in new or "type" in old:
        had = _types(old)
        more = [t for t in _types(new) if t not in had and not (t == "integer" and "number" in had)]
        if more:
            changes.append(("widened", f"{path}: now also {', '.join(more)}"))
            _set_types(out, had + more)
    if "properties" in new or "properties" in old:
        was, now = old.get("properties", {}), new.get("properties", {})
        props = {}
        for k, sub in now.items():
            if k not in was:
                changes.append(("added", f"{path}.{k}"))
            props[k] = merge(was.get(k), sub, f"{path}.{k}", changes, prune)
        for k, sub in was.items():
            if k in props:
                continue
            if prune:
                changes.append(("removed", f"{path}.{k}"))
            else:
                changes.append(("unseen", f"{path}.{k}"))
                props[k] = sub
        out["properties"] = props
        required = [k for k in new.get("required", []) if k in old.get("required", []) or k not in was]
        for k in old.get("required", []):
            if k in now and k not in required:
                changes.append(("optional", f"{path}.{k}"))
        out["required"] = [k for k in props if k in required or (k in old.get("required", []) and k not in now)]
        out.setdefault("additionalProperties", False)
    if isinstance(new.get("additionalProperties"), dict):
        out["additionalProperties"] = merge(
            old.get("additionalProperties") if isinstance(old.get("additionalProperties"), dict) else None,
            new["additionalProperties"],
            f"{path}.*",
            changes,
            prune,
        )
    if "items" in new:
        out["items"] = merge(old.get("items"), new["items"], f"{path}[]", changes, prune)
    return out


INCOMPATIBLE = ("widened", "optional", "removed")

NO_ERRORS = "always null: this truing has no standard errors (`coning true fit` gives them)"
HELD_MV = "always null: `coning true drag` holds the muzzle velocity (`coning true fit` fits both)"
CALM = "always null: `coning pbr` flies no wind (a level, calm sight-in), so a compass wind's bearing does not apply"
REVIEWED = {  # what no document can show, typed from the code that builds it (output/truing_view.py, views.py);
    # a dotted key is a key within an object (a unit system's variant lacking it is skipped)
    "coning.pbr": {"conditions.wind_from_true_deg": {"type": "null", "description": CALM}},
    "coning.true.drag": {
        "standard_errors.muzzle_velocity_fps": {"type": "null", "description": HELD_MV},
        "standard_errors.muzzle_velocity_mps": {"type": "null", "description": HELD_MV},
        "standard_errors.correlation": {"type": "null", "description": HELD_MV},
    },
    "coning.true.mv": {"warnings": {"items": {"type": "string"}}},
    "coning.twist": {"warnings": {"items": {"type": "string"}}},
    "coning.true.sight": {
        "standard_errors": {"type": "null", "description": NO_ERRORS},
        "residuals": {"maxItems": 0, "description": "always empty: a tall-target test has no come-up to compare"},
    },
}


def reviewed(name: str, schema: dict) -> dict:
    """``schema`` with the keys of ``REVIEWED`` typed as reviewed (in every unit system's variant)."""
    out = copy.deepcopy(schema)
    for variant in variants(out).values():
        for key, patch in REVIEWED.get(name, {}).items():
            node = variant
            for part in key.split("."):
                node = node.get("properties", {}).get(part)
                if node is None:
                    break
            if node is not None:
                node.update(patch)
    return out


def unreviewed_gaps(name: str, schema: dict) -> list[str]:
    """Keys typed only null and lists without an item type (a schema inferred from too few documents), but for
    those of ``REVIEWED``."""
    gaps = []

    known = REVIEWED.get(name, {})

    def walk(node: dict, path: str, key: str | None) -> None:
        types = _types(node)
        gap = types == ["null"] or ("array" in types and "items" not in node and "maxItems" not in node)
        if gap and key not in known:
            gaps.append(path)
        for k, sub in node.get("properties", {}).items():
            walk(sub, f"{path}.{k}", f"{key}.{k}" if key else None)
        if isinstance(node.get("items"), dict):
            walk(node["items"], f"{path}[]", None)
        if isinstance(node.get("additionalProperties"), dict):
            walk(node["additionalProperties"], f"{path}.*", None)

    for system, variant in variants(schema).items():
        for k, sub in variant.get("properties", {}).items():
            walk(sub, f"{system or '(top)'}.{k}", k)
    return gaps


def merge_schema(old: dict, new: dict, prune: bool) -> tuple[dict, list[tuple[str, str]]]:
    changes: list[tuple[str, str]] = []
    out = copy.deepcopy(old)
    if "$defs" in new:
        for system, variant in new["$defs"].items():
            out.setdefault("$defs", {})[system] = merge(
                old.get("$defs", {}).get(system), variant, system, changes, prune
            )
        systems = list(out["$defs"])
        out["properties"]["units"] = {"enum": systems}
    else:
        body = merge(
            {k: v for k, v in old.items() if k in ("type", "properties", "required", "additionalProperties")},
            {k: v for k, v in new.items() if k in ("type", "properties", "required", "additionalProperties")},
            "",
            changes,
            prune,
        )
        out.update(body)
    return out, changes


def set_version(schema: dict, version: int) -> None:
    for node in [schema, *schema.get("$defs", {}).values()]:
        node["properties"]["schema_version"] = {"const": version}


BASE_BRANCH = "main"


def committed(path: Path) -> dict | None:
    """The schema on the main branch (else at HEAD), or None for a new document: versions are counted from
    it, so that a branch raises a version once however often ``--update`` runs on it."""
    import subprocess

    where = path.relative_to(ROOT).as_posix()
    for ref in (BASE_BRANCH, "HEAD"):
        try:
            known = (
                subprocess.run(
                    ["git", "rev-parse", "--verify", "--quiet", ref], cwd=ROOT, capture_output=True, timeout=30
                ).returncode
                == 0
            )
            if not known:
                continue
            p = subprocess.run(["git", "show", f"{ref}:{where}"], cwd=ROOT, capture_output=True, text=True, timeout=30)
        except (OSError, subprocess.SubprocessError):
            return None
        return json.loads(p.stdout) if p.returncode == 0 else None
    return None


def versioned(schema: dict, base: dict | None) -> dict:
    """``schema`` with its version: the main branch's, raised by one if ``schema`` changes it incompatibly;
    the first for a document the main branch has no schema for."""
    if base is None:
        out = copy.deepcopy(schema)
        set_version(out, 1)
        return out
    changes: list[tuple[str, str]] = []
    if "$defs" in schema:
        for system, variant in schema["$defs"].items():
            merge(base.get("$defs", {}).get(system), variant, system, changes, prune=True)
    else:
        merge(base, schema, "", changes, prune=True)
    version = base["properties"]["schema_version"]["const"]
    out = copy.deepcopy(schema)
    set_version(out, version + 1 if any(kind in INCOMPATIBLE for kind, _ in changes) else version)
    return out


# --- docs/json.md ---------------------------------------------------------------------------------


def variants(schema: dict) -> dict[str, dict]:
    return schema.get("$defs") or {"": schema}


def key_tree(node: dict) -> str:
    """``a, b?, c {d, e}, rows [{f, g}], sources {…}``: ? = not always present, {…} = keyed by data."""
    parts = []
    required = node.get("required", [])
    for key, sub in node.get("properties", {}).items():
        if key == "id":
            continue
        mark = "" if key in required else "?"
        if "properties" in sub:
            parts.append(f"{key}{mark} {{{key_tree(sub)}}}")
        elif isinstance(sub.get("additionalProperties"), dict):
            parts.append(f"{key}{mark} {{…}}")
        elif "properties" in sub.get("items", {}):
            parts.append(f"{key}{mark} [{{{key_tree(sub['items'])}}}]")
        else:
            parts.append(f"{key}{mark}")
    return ", ".join(parts)


def _paths(node: dict, prefix: str = "") -> list[str]:
    out = []
    for key, sub in node.get("properties", {}).items():
        out.append(prefix + key)
        inner = sub if "properties" in sub else sub.get("items", {})
        if "properties" in inner:
            out += _paths(inner, prefix + key + ".")
    return out


def docs_block(schema: dict) -> str:
    name = schema["title"]
    version = schema["properties"]["schema_version"]["const"]
    shown = variants(schema)
    first = next(iter(shown.values()))
    text = f"`{name}`, version {version}: `{key_tree(first)}`\n"
    if len(shown) > 1:
        (a_name, a), (b_name, b) = list(shown.items())[:2]
        pa, pb = _paths(a), _paths(b)
        if len(pa) == len(pb):
            renamed = dict.fromkeys(
                f"`{x.rsplit('.', 1)[-1]}` → `{y.rsplit('.', 1)[-1]}`" for x, y in zip(pa, pb) if x != y
            )
            text += f"\n{b_name.capitalize()}: " + (", ".join(renamed) if renamed else "the same keys") + ".\n"
        else:
            text += f"\n{b_name.capitalize()}: `{key_tree(b)}`\n"
    return text


def docs_text(schemas: dict[str, dict], text: str) -> str:
    """docs/json.md with every key list rewritten from the schemas."""

    def block(m: re.Match) -> str:
        name = m.group("name")
        return m.group(1) + (docs_block(schemas[name]) if name in schemas else m.group("body")) + m.group(4)

    return BLOCK.sub(block, text)


def documented(text: str) -> dict[str, str]:
    return {m.group("name"): m.group("body") for m in BLOCK.finditer(text)}


# --- the command ----------------------------------------------------------------------------------


def validate(schema: dict, doc: dict) -> list[str]:
    import jsonschema

    validator = jsonschema.Draft202012Validator(schema)
    return [
        f"{'/'.join(str(p) for p in e.absolute_path) or '(top)'}: {e.message}"
        for e in sorted(validator.iter_errors(doc), key=lambda e: list(map(str, e.absolute_path)))
    ]


def write_json(path: Path, data: dict) -> None:
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(json.dumps(data, indent=2, ensure_ascii=False) + "\n", encoding="utf-8")
    os.replace(tmp, path)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--update", action="store_true", help="widen the schemas and rewrite docs/json.md's key lists")
    ap.add_argument("--prune", action="store_true", help="with --update: drop keys no sample shows")
    ap.add_argument(
        "--same-documents",
        action="store_true",
        help="with --update: the documents did not change, the schemas were wrong: keep the versions",
    )
    ap.add_argument("--no-sweep", action="store_true", help="the samples only, not the sweep (faster)")
    args = ap.parse_args(argv)
    sys.path.insert(0, str(ROOT / "src"))
    from coning.output import schemas as S

    with tempfile.TemporaryDirectory(prefix="coning-schemas-") as scratch:
        docs = documents(Path(scratch), with_sweep=not args.no_sweep)
    by_name: dict[str, list[dict]] = {}
    for _, doc in docs:
        by_name.setdefault(doc["schema"], []).append(doc)
    problems: list[str] = []
    current: dict[str, dict] = {}
    for name, group in by_name.items():
        try:
            old = json.loads(S.path(name).read_text(encoding="utf-8"))
        except FileNotFoundError:
            old = None
        if args.update:
            new = fresh_schema(name, group)
            if old is None:
                merged, changes = new, [("new", name)]
            else:
                merged, changes = merge_schema(old, new, args.prune)
            base = committed(S.path(name))
            merged = reviewed(name, merged)
            if args.same_documents and old is not None:
                set_version(merged, old["properties"]["schema_version"]["const"])
            else:
                merged = versioned(merged, base)
            for kind, where in changes:
                print(f"{name}: {kind} {where}")
            version = merged["properties"]["schema_version"]["const"]
            if base is not None and version != base["properties"]["schema_version"]["const"]:
                print(f"{name}: schema_version {version}: changed incompatibly since {BASE_BRANCH}")
            if json.dumps(merged) != json.dumps(old):  # the order of keys counts: docs/json.md lists them so
                write_json(S.path(name), merged)
            current[name] = merged
        elif old is None:
            problems.append(f"{name}: no schema (run tests/tools/schema_check.py --update)")
            continue
        else:
            current[name] = old
    for sample, doc in docs:
        schema = current.get(doc["schema"])
        if schema is not None:
            if args.update:  # the documents were stamped before a version changed; the next run stamps the new one
                doc = {**doc, "schema_version": schema["properties"]["schema_version"]["const"]}
            problems += [f"`coning {sample}` ({doc['schema']}): {e}" for e in validate(schema, doc)]
    text = DOCS.read_text(encoding="utf-8")
    missing = [n for n in current if n not in documented(text)]
    problems += [f"docs/json.md: no key list for {n} (add '<!-- keys: {n} -->' and '<!-- /keys -->')" for n in missing]
    if args.update:
        new_text = docs_text(current, text)
        if new_text != text:
            DOCS.write_text(new_text, encoding="utf-8")
            print("docs/json.md: key lists rewritten")
    elif docs_text(current, text) != text:
        problems.append(
            "docs/json.md: the key lists differ from the schemas (run tests/tools/schema_check.py --update)"
        )
    for p in problems:
        print(p, file=sys.stderr)
    if not problems:
        print(f"{len(docs)} documents of {len(current)} kinds validate; docs/json.md matches the schemas")
    return 1 if problems else 0


if __name__ == "__main__":
    raise SystemExit(main())
