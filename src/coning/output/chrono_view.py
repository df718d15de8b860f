"""``coning chrono import``'s view: the statistics of a chronograph string at each distance, in the user's units."""

from __future__ import annotations

from . import hints as H
from .render import Column, Tabular, clean


def check_device(series, out) -> tuple[bool | None, list[str]]:
    """Whether the file's own statistics lines (Labradar: the muzzle velocities V0) agree with ours, and how."""
    dev = series.device_stats
    m = series.muzzle()
    if not dev or m is None:
        return None, []
    vu = out.unit("velocity")
    tol = 0.006  # the device prints two decimals: agreement to the last printed digit (plus its unit conversion)
    pairs = [
        ("average", m.mean, "Stats - Average"),
        ("sd", m.sd, "Stats - Std. Dev"),
        ("spread", m.es, "Stats - Ext. Spread"),
    ]
    problems = []
    for key, ours, line in pairs:
        if key in dev and ours is not None and abs(out("velocity", ours) - out("velocity", dev[key])) > tol * 5:
            problems.append(
                f"{line} {out('velocity', dev[key]):.2f} {vu} differs from the {out('velocity', ours):.2f} {vu} of "
                "the shots listed"
            )
    if "shots" in dev and dev["shots"] != m.count + m.lost and dev["shots"] != m.count:
        problems.append(f"Total number of shots {dev['shots']} differs from the {m.count + m.lost} shot rows listed")
    return not problems, problems


def stats(series, source: str, out, written: str | None = None) -> tuple[Tabular, dict]:
    vu, ru = out.unit("velocity"), out.unit("range")
    st = series.stats()
    cols = [
        Column(out.key("range", "distance"), f"distance {ru}", 0, json_digits=3),
        Column("count", "shots", 0),
        Column("lost", "lost", 0),
        Column(out.key("velocity", "mean"), f"mean {vu}", 1, json_digits=3),
        Column(out.key("velocity", "sd"), f"SD {vu}", 1, json_digits=3),
        Column(out.key("velocity", "es"), f"ES {vu}", 1, json_digits=3),
    ]
    rows = [
        {
            out.key("range", "distance"): out("range", s.distance),
            "count": float(s.count),
            "lost": float(s.lost),
            out.key("velocity", "mean"): out("velocity", s.mean),
            out.key("velocity", "sd"): out("velocity", s.sd) if s.sd is not None else None,
            out.key("velocity", "es"): out("velocity", s.es),
        }
        for s in st
    ]
    ok, problems = check_device(series, out)
    m = series.muzzle() or (st[0] if st else None)
    kind = "Labradar report" if series.kind == "labradar" else "chronograph CSV"
    sub = [f"{kind} {source}"]
    for key in ("Device ID", "Series No"):
        if key in series.device:
            sub[-1] += f"; {key} {series.device[key]}"
    if m is not None:
        sd = f", SD {out('velocity', m.sd):.1f} {vu}" if m.sd is not None else " (one shot: no SD)"
        where = "at the muzzle" if m.distance == 0 else f"at {out('range', m.distance):g} {ru}"
        sub.append(
            f"{where}: mean {out('velocity', m.mean):.1f} {vu}{sd}, ES {out('velocity', m.es):.1f} {vu}, "
            f"{m.count} shot{'s' if m.count != 1 else ''}"
        )
    foot = []
    lost = sum(s.lost for s in st)
    if lost:
        foot.append(f"{lost} lost track reading{'s' if lost != 1 else ''} (a 0 in the file) dropped, not averaged")
    if ok:
        foot.append("the count, mean, SD and ES at the muzzle equal the device's own statistics lines")
    foot += [f"warning: {p}" for p in problems]
    foot.append(
        "SD: the sample standard deviation (n - 1)"
        if series.sd_ddof() == 1
        else "SD: the population standard deviation (n), the device's convention"
    )
    foot[-1] += "; ES: highest - lowest"
    if len(st) > 1:
        span = st[-1].distance - st[0].distance
        foot.append(
            f"the velocities at {len(st)} distances over {out('range', span):.0f} {ru} are drag observations: "
            + H.hint(out, "chrono_fit", source=source)
        )
    if written:
        foot.append(written)
    tab = Tabular(title=f"Chronograph string: {source}", columns=cols, rows=rows, subtitle=sub, footer=foot)
    doc = {
        "file": source,
        "kind": series.kind,
        "units": out.system,
        "device": dict(series.device),
        "device_stats": {
            k: (clean(out("velocity", v), 3) if k != "shots" else v) for k, v in series.device_stats.items()
        },
        "matches_device": ok,
        "distances": [
            {
                out.key("range", "distance"): clean(out("range", s.distance), 3),
                "count": s.count,
                "lost": s.lost,
                out.key("velocity", "mean"): clean(out("velocity", s.mean), 3),
                out.key("velocity", "sd"): clean(out("velocity", s.sd), 3) if s.sd is not None else None,
                out.key("velocity", "es"): clean(out("velocity", s.es), 3),
            }
            for s in st
        ],
        "warnings": problems,
        "written": written,
    }
    return tab, doc
