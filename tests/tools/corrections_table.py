"""Print the tables of docs/corrections.md ("Which correction to trust") from the project's own commands.

Every number comes from `coning drift`, `coning table`, `coning jump` and `coning simulate` run in-process
with --format json, for every bundled profile; the decomposition of the paper's Eqs 66-69 integrates the
same trajectory with the yaw of repose and the drag switched one at a time (library calls, shown below).

    .venv/bin/python tests/tools/corrections_table.py        # about a minute: five 6-DoF flights to 1000 yd
"""

from __future__ import annotations

import contextlib
import io
import json
import math
import sys

from coning import aero, cli, drift, profile, solution, stability, trajectory
from coning.units import INCH, YARD

PROFILES = ["paper-308-168", "m118lr-175", "6.5cm-140-eldm", "223-77-smk", "338lm-300-smk"]


def run(*argv: str) -> dict | None:
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            code = cli.main([*argv, "--format", "json"])
        except SystemExit as exc:
            code = exc.code
    if code != 0:
        print(f"# `coning {' '.join(argv)}`: {err.getvalue().strip()}", file=sys.stderr)
        return None
    return json.loads(out.getvalue())


def simulated_drift(name: str, yards: int) -> float | None:
    doc = run("simulate", name, "--wind", "0", "--to-range", f"{yards}yd")
    return doc["measured"]["spin_drift_in"] if doc else None


def drift_row(name: str, yards: int) -> dict:
    d = run("drift", name, "--range", str(yards))
    row = d["rows"][0]
    table = run("table", name, "--range", str(yards), "--no-jump")["rows"][0]
    fp = d["firing_point"]
    return {
        "mpm": row["spin_drift_mpm_in"],
        "scf": row["spin_drift_in"],
        "scf_value": d["scf"],
        "spread": d["scf_fit"]["spread"],
        "table": table["spin_drift_in"],
        "firing_point": fp["scf"] * abs(row["drop_bore_in"]) if fp else None,
        "litz": row["spin_drift_litz_in"],
        "paper": row["spin_drift_paper_in"],
    }


def jump_row(name: str) -> dict:
    j = run("jump", name, "--wind", "10", "--wind-from", "9oclock")["rows"][0]
    sim = run("simulate", name, "--wind", "10", "--wind-from", "9oclock", "--duration", "0.2s")
    return {
        "sixdof": sim["measured"].get("jump_vertical_mrad") if sim else None,
        "mccoy": j["mccoy_mrad"],
        "coning": j["vertical_mrad"],
        "n": j["coning_window_n"],
        "R": j["R"],
        "adjusted": j["mccoy_adjusted_mrad"],
        "litz": j["litz_mrad"],
    }


def decomposition(name: str, yards: int) -> dict[str, float]:
    """The paper's Eqs 66-69 along the point-mass path of ``solution.drift``, with (a) McCoy's P G/M in place
    of Eq 66's adjusted β_R, then (b) also the drag on the drift velocity, dV_R/dt = a_L - (ρ S CD V/2m) V_R."""
    p = profile.load(name)
    b, m = p.bullet, solution.muzzle(p)
    mdl = solution.model(p)
    sh = solution.shot(p, wind=False, step=solution.DENSE_STEP)
    el = trajectory.zero_elevation(solution.shot(p, wind=False))
    dense = trajectory.solve(sh, [yards * YARD], el, dense=True, events=False).dense
    airs = trajectory.airs_along(sh, dense)
    speeds = [r.mach * a for r, (_, a) in zip(dense, airs)]
    spins = stability.spin_history(
        [r.time for r in dense], speeds, [r.mach for r in dense], [rho for rho, _ in airs], mdl, m.spin
    )
    out = {}
    for label, with_drag in (("pgm", False), ("pgm_drag", True)):
        vr = sd = 0.0
        prev = None
        for r, v, (rho, _), p_rev in zip(dense, speeds, airs, spins):
            c = mdl.at(r.mach)
            sg = aero.linear_sg(c.ix, c.iy, p_rev, rho, b.area, b.diameter, v, c.cm_alpha)
            f1, f2 = stability.epicyclic_frequencies(p_rev, c.ix, c.iy, sg)
            acc = (
                stability.dynamic_pressure_area(rho, v, b.area)
                * c.cl_alpha
                / b.mass
                * drift.mccoy_yaw_of_repose(trajectory.G, f1, f2, v)
            )
            decay = rho * b.area * aero.drag_cd0(b, r.mach) * v / (2 * b.mass) if with_drag else 0.0
            if prev is not None:
                dt = r.time - prev[0]
                # trapezoid on dV/dt = a - λ V, implicit in the new λ
                v1 = (vr * (1 - 0.5 * dt * prev[2]) + 0.5 * dt * (prev[1] + acc)) / (1 + 0.5 * dt * decay)
                sd += 0.5 * (vr + v1) * dt
                vr = v1
            prev = (r.time, acc, decay)
        out[label] = sd / INCH
    return out


def fmt(v, digits=2) -> str:
    return "–" if v is None else f"{v:.{digits}f}"


def main() -> None:
    print("Spin drift at 1000 yd (in, from the bore line; `coning table` column: referenced to the zero)\n")
    print(
        "| profile | MPM | 6-DoF | ScF (MPM fit) | ScF spread | table (zeroed) | firing-point ScF | Litz | paper Eqs 66–69 |"
    )
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|")
    for name in PROFILES:
        for yards in (1000, 800):
            six = simulated_drift(name, yards)
            d = drift_row(name, yards)
            tag = name if yards == 1000 else f"{name} at 800 yd"
            print(
                f"| {tag} | {fmt(d['mpm'])} | {fmt(six) if six is not None else 'tumbles'} | {fmt(d['scf'])} "
                f"({d['scf_value']:.4f}) | {d['spread'] * 100:.1f} % | {fmt(d['table'])} | {fmt(d['firing_point'])} "
                f"| {fmt(d['litz'])} | {fmt(d['paper'])} |"
            )
            if six is not None:
                break  # the 6-DoF flew it to 1000 yd; otherwise add the 800 yd row it does fly
    print("\nVertical crosswind jump, 10 mph from 9 o'clock (mrad)\n")
    print("| profile | 6-DoF | McCoy Eq 12.98 | coning (Eqs 24–40) | Eq 33 n (R) | McCoy + CD | Litz |")
    print("|---|---:|---:|---:|---:|---:|---:|")
    for name in PROFILES:
        j = jump_row(name)
        print(
            f"| {name} | {fmt(j['sixdof'], 4)} | {fmt(j['mccoy'], 4)} | {fmt(j['coning'], 4)} | {j['n']} "
            f"({j['R']:.3f}) | {fmt(j['adjusted'], 4)} | {fmt(j['litz'], 4)} |"
        )
    print("\nThe paper's Eqs 66-69 taken apart, M118LR at 1000 yd (in)\n")
    d = drift_row("m118lr-175", 1000)
    parts = decomposition("m118lr-175", 1000)
    print("| integration | SD | ratio to the next |")
    print("|---|---:|---:|")
    print(
        f"| Eq 66's β_R = g/(2 f2 V), no drag on V_R (the paper as written) | {d['paper']:.2f} | "
        f"× {d['paper'] / parts['pgm']:.2f} |"
    )
    print(f"| McCoy's β_R = P·G/M, no drag on V_R | {parts['pgm']:.2f} | × {parts['pgm'] / parts['pgm_drag']:.2f} |")
    print(f"| McCoy's β_R = P·G/M, drag on V_R | {parts['pgm_drag']:.2f} | × {parts['pgm_drag'] / d['mpm']:.3f} |")
    print(f"| modified point mass (lift inside the equations of motion) | {d['mpm']:.2f} | |")
    if not math.isfinite(d["mpm"]):
        raise SystemExit(1)


if __name__ == "__main__":
    main()
