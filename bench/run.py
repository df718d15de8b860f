"""``make bench``: coning side by side with py-ballisticcalc and ballistics-engine, in one process.

Same shot for everyone (bench/peers.py): zero at 100 yd and rows every 100 yd to 1000 yd.
Measures
- single shot (zero + table): median µs per solver and engine, timed round-robin so a busy
  machine slows every solver alike;
- batch: per-shot µs for 10,000 shots (coning's vectorised batch solver, each peer's fastest
  engine in a loop);
- start-up: ``coning table --format json`` and ``coning jump --wind 10 --format json`` end to end as a
  ratio to ``python -c "import typer"`` in the same run (median of 30 round-robin runs, wall and CPU time),
  beside ``python -c pass``, with the in-process split and the modules imported beyond typer's;
- ``coning batch``: 200 varied requests in one process against 200 separate runs (the same documents,
  the cost per request);
- the drop, windage and velocity of each solver at 1000 yd, beside docs/physics.md §2;
then prints a table and writes bench/results.json (atomically). A peer that cannot be installed
or called is reported and skipped.

Usage: python bench/run.py [--rounds N] [--batch-shots N] [--cli-runs N] [--batch-requests N] [--out FILE]
       python bench/run.py --start-up   (the start-up and batch measurements alone, no peers)
"""

from __future__ import annotations

import argparse
import atexit
import json
import os
import platform
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from datetime import datetime, timezone
from importlib import metadata
from pathlib import Path

import peers

HERE = Path(__file__).resolve().parent
BIN = Path(sys.executable).parent
CONING = [str(BIN / "coning")] if (BIN / "coning").exists() else [sys.executable, "-m", "coning"]

TARGETS = {
    "single_ratio": 0.8,  # coning / the fastest compiled peer engine, same run (issue 26)
    "drop_tolerance_in": 0.05,  # the 1000 yd drop against docs/physics.md §2's
    "batch_us": 10.0,
    "batch_vs_peer": 20.0,
    "start_up_ratio": 1.3,  # coning table / jump over `python -c "import typer"`, paired runs
    "batch_request_ms": 2.0,
    "batch_requests_gain": 50.0,
    "sixdof_s": 0.3,  # 0.5 s of flight
}


def machine() -> dict:
    model = ""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    versions = {}
    for dist in ("coning", "numpy", "py-ballisticcalc", "py-ballisticcalc.exts", "ballistics-engine"):
        try:
            versions[dist] = metadata.version(dist)
        except metadata.PackageNotFoundError:
            versions[dist] = None
    return {
        "nproc": os.cpu_count(),
        "cpu": model or platform.processor(),
        "python": platform.python_version(),
        "platform": platform.platform(),
        "versions": versions,
        "load_average_start": list(os.getloadavg()),
    }


# --- single shot -------------------------------------------------------------------------------


def paired_ratio(samples: dict[str, list[float]], a: str, b: str) -> float:
    """The median over rounds of a's time / b's in the same round (seconds apart: robust to a busy machine)."""
    return statistics.median(x / y for x, y in zip(samples[a], samples[b]))


def time_round_robin(solvers: dict, rounds: int, arg) -> dict[str, list[float]]:
    samples = {name: [] for name in solvers}
    for _ in range(rounds):
        for name, run in solvers.items():
            t0 = time.perf_counter()
            run(arg)
            samples[name].append(time.perf_counter() - t0)
    return samples


def single_shot(solvers: dict, rounds: int, problems: list[str]) -> tuple[dict, dict]:
    """Median µs of each working solver, and its rows for the nominal shot."""
    working, rows = {}, {}
    for name, run in solvers.items():
        try:
            for _ in range(3):  # warm-up: imports, caches, JIT-free but lazy tables
                rows[name] = run(peers.MV_FPS)
            if len(rows[name]) != len(peers.RANGES_YD):
                raise peers.PeerMissing(f"returned {len(rows[name])} rows, expected {len(peers.RANGES_YD)}")
            working[name] = run
        except Exception as exc:
            problems.append(f"{name}: cannot be called ({type(exc).__name__}: {exc})")
            rows.pop(name, None)
    slow = {n: r for n, r in working.items() if n.endswith(peers.PYBC_PYTHON_ENGINE)}
    fast = {n: r for n, r in working.items() if n not in slow}
    samples = time_round_robin(fast, rounds, peers.MV_FPS)
    paired = {n: paired_ratio(samples, "coning", n) for n in samples if n != "coning"}
    samples.update(time_round_robin(slow, max(5, rounds // 20), peers.MV_FPS))  # pure Python: 30 ms a call
    out = {
        n: {
            "median_us": statistics.median(s) * 1e6,
            "runs": len(s),
            "compiled": not n.endswith(peers.PYBC_PYTHON_ENGINE) and n != "coning",
        }
        for n, s in samples.items()
    }
    for n, r in paired.items():
        out[n]["coning_paired_ratio"] = r  # coning / this solver, median of the per-round ratios
    return out, rows


# --- batch -------------------------------------------------------------------------------------


def batch(shots: int, fastest_peers: dict, repeats: int = 5) -> dict:
    import numpy as np

    mvs = np.random.default_rng(0).normal(peers.MV_FPS, 10.0, shots)
    peers.coning_batch(mvs[:100])  # warm-up
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        drop, wind, vel = peers.coning_batch(mvs)
        times.append(time.perf_counter() - t0)
    out = {
        "shots": shots,
        "coning_us_per_shot": statistics.median(times) / shots * 1e6,
        "coning_runs": repeats,
        "peers_looping_us_per_shot": {},
    }
    for name, run in fastest_peers.items():
        t0 = time.perf_counter()
        for mv in mvs:
            run(float(mv))
        out["peers_looping_us_per_shot"][name] = (time.perf_counter() - t0) / shots * 1e6
    return out


# --- the command line --------------------------------------------------------------------------

TABLE = "coning table --format json"
JUMP = "coning jump --wind 10 --format json"
TYPER = 'python -c "import typer"'
CLI_COMMANDS = {
    TABLE: CONING + ["table", "--format", "json"],
    JUMP: CONING + ["jump", "--wind", "10", "--format", "json"],
    TYPER: [sys.executable, "-c", "import typer"],
    "python -c pass": [sys.executable, "-c", "pass"],
}
RATIOS = (TABLE, JUMP)


def _scratch(prefix: str) -> str:
    path = tempfile.mkdtemp(prefix=prefix)
    atexit.register(shutil.rmtree, path, ignore_errors=True)
    return path


def cli_environments() -> dict[str, dict]:
    """ "warm": bytecode cached, as after a normal pip install (here in a private PYTHONPYCACHEPREFIX, so
    nothing is written into the source tree). "as run here": this shell's environment, when it forbids
    bytecode files (PYTHONDONTWRITEBYTECODE, as in this sandbox: coning's modules compile at every start)."""
    base = dict(
        os.environ, XDG_CONFIG_HOME=_scratch("coning-bench-config-"), CONING_CACHE_DIR=_scratch("coning-bench-cache-")
    )
    base.pop("CONING_CACHE", None)
    warm = {k: v for k, v in base.items() if k != "PYTHONDONTWRITEBYTECODE"}
    warm["PYTHONPYCACHEPREFIX"] = _scratch("coning-bench-pyc-")
    # records.py's fast dataclass path off: what records.py saves (docs/architecture.md); and the file cache of
    # derived values (coning.cli.cache) off, as the very first run of a profile (the warm-up runs fill it)
    envs = {
        "warm": warm,
        "std dataclasses": dict(warm, CONING_STD_DATACLASSES="1"),
        "no file cache": dict(warm, CONING_CACHE="off"),
    }
    if os.environ.get("PYTHONDONTWRITEBYTECODE"):
        envs["as run here"] = base
    return envs


def _run_child(cmd: list[str], env: dict, stdin: str | None = None) -> tuple[float, float, int, str]:
    """(wall s, CPU s of the child, exit status, stdout) of one run; the child is reaped with wait4, so
    its CPU time is its own."""
    t0 = time.perf_counter()
    p = subprocess.Popen(
        cmd,
        stdin=subprocess.PIPE if stdin is not None else subprocess.DEVNULL,
        stdout=subprocess.PIPE,
        stderr=subprocess.DEVNULL,
        env=env,
        text=True,
    )
    if stdin is not None:
        p.stdin.write(stdin)
        p.stdin.close()
    out = p.stdout.read()
    p.stdout.close()
    _, status, usage = os.wait4(p.pid, 0)
    p.returncode = os.waitstatus_to_exitcode(status)
    return time.perf_counter() - t0, usage.ru_utime + usage.ru_stime, p.returncode, out


def cli(runs: int) -> dict:
    """Median wall and CPU ms of each command, round-robin, in each environment; the start-up ratios."""
    envs = cli_environments()
    wall = {(mode, k): [] for mode in envs for k in CLI_COMMANDS}
    cpu = {(mode, k): [] for mode in envs for k in CLI_COMMANDS}
    problems = {}
    for env in envs.values():
        for label, cmd in CLI_COMMANDS.items():  # warm the disk cache and the bytecode cache
            for _ in range(2):
                p = subprocess.run(cmd, capture_output=True, env=env)
                if p.returncode != 0:
                    problems[label] = p.stderr.decode(errors="replace").strip()[-300:]
    for _ in range(runs):
        for mode, label in wall:
            w, c, _, _ = _run_child(CLI_COMMANDS[label], envs[mode])
            wall[(mode, label)].append(w)
            cpu[(mode, label)].append(c)
    out = {}
    for label in CLI_COMMANDS:
        out[label] = {mode: statistics.median(wall[(mode, label)]) * 1e3 for mode in envs}
        out[label]["cpu_ms"] = statistics.median(cpu[("warm", label)]) * 1e3
        out[label]["median_ms"] = out[label]["warm"]
        out[label]["runs"] = runs
        if label in problems:
            out[label]["error"] = problems[label]
    for label in RATIOS:
        base = TYPER
        out[label]["ratio_to_import_typer"] = out[label]["warm"] / out[base]["warm"]
        out[label]["cpu_ratio_to_import_typer"] = out[label]["cpu_ms"] / out[base]["cpu_ms"]
        # the ratio within each round, where the two ran seconds apart: its median is robust to a busy machine
        paired = [a / b for a, b in zip(wall[("warm", label)], wall[("warm", base)])]
        out[label]["median_paired_ratio"] = statistics.median(paired)
        paired = [a / b for a, b in zip(wall[("no file cache", label)], wall[("no file cache", base)])]
        out[label]["median_paired_ratio_no_file_cache"] = statistics.median(paired)
    return out


_PHASES = """
import contextlib, io, sys, time
t0 = time.perf_counter()
import typer
t1 = time.perf_counter()
from coning import cli
t2 = time.perf_counter()
cli.command_of(cli._app_for(sys.argv[1:]))  # the one command's click tree, kept for cli.main
t3 = time.perf_counter()
with contextlib.redirect_stdout(io.StringIO()):
    cli.main(sys.argv[1:])
t4 = time.perf_counter()
print((t1 - t0) * 1e3, (t2 - t1) * 1e3, (t3 - t2) * 1e3, (t4 - t3) * 1e3)
"""


def startup_phases(env: dict, runs: int = 9) -> dict:
    """In-process split of one CLI run (warm): import typer; import coning.cli (the app and the core
    commands' registration); ``cli.main``: the click tree of the one command, the command's own imports
    and its work."""
    out = {}
    for label, args in ((TABLE, ["table", "--format", "json"]), (JUMP, ["jump", "--wind", "10", "--format", "json"])):
        rows = []
        for _ in range(runs):
            p = subprocess.run([sys.executable, "-c", _PHASES, *args], capture_output=True, text=True, env=env)
            if p.returncode == 0:
                rows.append([float(v) for v in p.stdout.split()[-4:]])
        if rows:
            typer_ms, cli_ms, tree_ms, work_ms = (statistics.median(col) for col in zip(*rows))
            out[label] = {
                "import_typer_ms": typer_ms,
                "import_coning_cli_ms": cli_ms,
                "click_tree_ms": tree_ms,
                "work_ms": work_ms,  # parsing, the command's own imports, the computation and the output
                "command_ms": tree_ms + work_ms,
            }
    return out


def _default_jobs() -> int:
    from coning.cli.batch_pool import default_jobs

    return default_jobs()


def batch_requests(env: dict, n: int, rounds: int = 7) -> dict:
    """``n`` varied requests in one ``coning batch`` against ``n`` separate runs: documents and cost (the
    batch's medians of ``rounds`` runs)."""
    profiles = ["paper-308-168", "m118lr-175", "6.5cm-140-eldm", "223-77-smk", "338lm-300-smk"]
    requests = []
    for k in range(n):
        name = profiles[k % len(profiles)]
        kind = k % 4
        if kind == 0:
            args = ["table", name, "--range", f"100:{500 + 100 * (k % 6)}:100"]
        elif kind == 1:
            args = ["table", name, "--wind", str(5 + k % 10), "--wind-from", "3oclock", "--units", "metric"]
        elif kind == 2:
            args = ["jump", name, "--wind", str(4 + k % 12)]
        else:
            args = ["drift", name, "--range", "1000"]
        requests.append(args)
    lines = "".join(json.dumps({"id": k, "args": a}) + "\n" for k, a in enumerate(requests))
    # Each run starts from a copy of the file cache as the batch finds it here (the start-up runs filled it for
    # the default profile only): the batch with its default workers and in one process (--jobs 1), in turn,
    # ``rounds`` times; the medians. One run of 200 requests lasts a third of a second, so one run is noise.
    snapshot = env.get("CONING_CACHE_DIR", "")

    def fresh_env() -> dict:
        copy = os.path.join(_scratch("coning-bench-cache-copy-"), "cache")
        if os.path.isdir(snapshot):
            shutil.copytree(snapshot, copy)
        return dict(env, CONING_CACHE_DIR=copy)

    runs = {"default": [], "one": []}
    outs = {"default": set(), "one": set()}
    for _ in range(rounds):
        for mode, flags in (("default", []), ("one", ["--jobs", "1"])):
            wall_k, cpu_k, code, out_k = _run_child(CONING + ["batch", *flags], fresh_env(), stdin=lines)
            runs[mode].append((wall_k, cpu_k))
            outs[mode].add(out_k)
    wall, cpu = (statistics.median(col) for col in zip(*runs["default"]))
    wall_one, cpu_one = (statistics.median(col) for col in zip(*runs["one"]))
    out = next(iter(outs["default"]))
    answers = [json.loads(line) for line in out.splitlines()]
    # the start-up and the first request alone: what the other n - 1 cost beyond them is a request's own cost
    first = "".join(lines.splitlines(keepends=True)[:1])
    alone = [_run_child(CONING + ["batch"], fresh_env(), stdin=first)[:2] for _ in range(rounds)]
    wall_1 = statistics.median(w for w, _ in alone)
    cpu_1 = statistics.median(c for _, c in alone)
    t0 = time.perf_counter()
    separate = [_run_child(CONING + a + ["--format", "json"], env) for a in requests]
    sep_wall = time.perf_counter() - t0
    differ = [
        k
        for k, (ans, one) in enumerate(zip(answers, separate))
        if {key: v for key, v in ans.items() if key != "id"} != json.loads(one[3] or "null")
    ]
    return {
        "requests": n,
        "exit": code,
        "answers": len(answers),
        "same_documents": not differ and len(answers) == n,
        "differ": differ[:10],
        "batch_ms_per_request": wall / n * 1e3,
        "batch_cpu_ms_per_request": cpu / n * 1e3,
        "jobs": _default_jobs(),
        "one_process_ms_per_request": wall_one / n * 1e3,  # --jobs 1
        "one_process_cpu_ms_per_request": cpu_one / n * 1e3,
        "one_process_same_documents": len(outs["default"]) == 1 and outs["one"] == outs["default"],
        "rounds": rounds,
        "batch_ms_per_request_runs": sorted(w / n * 1e3 for w, _ in runs["default"]),
        "one_process_ms_per_request_runs": sorted(w / n * 1e3 for w, _ in runs["one"]),
        # per request beyond the first, the process's start-up excluded (the same run less a run of one request)
        "batch_marginal_ms_per_request": (wall - wall_1) / max(n - 1, 1) * 1e3,
        "batch_marginal_cpu_ms_per_request": (cpu - cpu_1) / max(n - 1, 1) * 1e3,
        "separate_ms_per_request": sep_wall / n * 1e3,
        "separate_cpu_ms_per_request": sum(c for _, c, _, _ in separate) / n * 1e3,
    }


def import_costs(env: dict, top: int = 14) -> list[dict]:
    """Self import time of what ``coning table --format json`` imports beyond ``import typer``, by module
    (coning's) or top-level package (others'), python -X importtime, bytecode cached."""
    cmd = [
        sys.executable,
        "-X",
        "importtime",
        "-c",
        "import sys; from coning.cli import main; sys.exit(main())",
        "table",
        "--format",
        "json",
    ]
    base = subprocess.run(
        [sys.executable, "-X", "importtime", "-c", "import typer"], capture_output=True, text=True, env=env
    ).stderr
    typer_modules = {line.split("|")[2].strip() for line in base.splitlines() if line.count("|") == 2}
    runs = []
    for _ in range(5):
        p = subprocess.run(cmd, capture_output=True, text=True, env=env)
        by_package: dict[str, int] = {}
        for line in p.stderr.splitlines():
            if not line.startswith("import time:") or "|" not in line:
                continue
            parts = line[len("import time:") :].split("|")
            try:
                self_us = int(parts[0])
            except ValueError:
                continue
            name = parts[2].strip()
            if name in typer_modules:
                continue  # paid by `python -c "import typer"` too
            key = name if name.startswith("coning") else name.split(".")[0]
            by_package[key] = by_package.get(key, 0) + self_us
        runs.append(by_package)
    keys = set().union(*runs)
    med = {k: statistics.median(r.get(k, 0) for r in runs) for k in keys}
    ranked = sorted(med.items(), key=lambda kv: -kv[1])[:top]
    return [{"module": k, "self_ms": v / 1e3} for k, v in ranked]


# --- report ------------------------------------------------------------------------------------


def at_1000(rows) -> dict:
    r = next(r for r in rows if abs(r[0] - 1000) < 0.5)
    return {"drop_in": r[1], "windage_in": r[2], "velocity_fps": r[3]}


def evaluate(single: dict | None, batch_res: dict | None, cli_res: dict, requests: dict | None = None) -> list[dict]:
    targets = []
    compiled = {n: v["median_us"] for n, v in (single or {}).items() if v["compiled"]}
    if compiled:
        ours = single["coning"]["median_us"]
        best_name = min(compiled, key=compiled.get)
        ratio = ours / compiled[best_name]
        paired = single[best_name].get("coning_paired_ratio", ratio)
        targets.append(
            {
                "target": f"single shot at most {TARGETS['single_ratio']}x the fastest compiled peer engine",
                "measured": f"coning {ours:.0f} µs vs {best_name} {compiled[best_name]:.0f} µs "
                f"(coning/peer = {ratio:.2f}; paired {paired:.2f})",
                "pass": paired <= TARGETS["single_ratio"],
            }
        )
    if batch_res:
        b = batch_res["coning_us_per_shot"]
        targets.append(
            {
                "target": f"batch under {TARGETS['batch_us']:.0f} µs per shot for {batch_res['shots']:,} shots",
                "measured": f"{b:.2f} µs",
                "pass": b < TARGETS["batch_us"],
            }
        )
        if compiled:
            best = min(compiled.values())
            targets.append(
                {
                    "target": "batch at least 20x the best peer's single-shot rate",
                    "measured": f"{best / b:.0f}x ({best:.0f} µs / {b:.2f} µs)",
                    "pass": best / b >= TARGETS["batch_vs_peer"],
                }
            )
    for label in RATIOS:
        v = cli_res[label]
        r = v["median_paired_ratio"]
        targets.append(
            {
                "target": f"{label} within {TARGETS['start_up_ratio']}x of {TYPER} (median of paired runs)",
                "measured": f"{r:.2f}x paired ({v['warm']:.0f} ms / {cli_res[TYPER]['warm']:.0f} ms = "
                f"{v['ratio_to_import_typer']:.2f}x, CPU {v['cpu_ratio_to_import_typer']:.2f}x; without the file "
                f"cache {v['median_paired_ratio_no_file_cache']:.2f}x)",
                "pass": r <= TARGETS["start_up_ratio"],
            }
        )
    if requests:
        gain = requests["separate_ms_per_request"] / requests["batch_ms_per_request"]
        targets.append(
            {
                "target": f"coning batch: {requests['requests']} requests give the documents of as many separate runs",
                "measured": (
                    "the same"
                    if requests["same_documents"]
                    else f"{len(requests['differ'])}+ differ (ids {requests['differ']})"
                )
                + ("; --jobs 1 the same" if requests["one_process_same_documents"] else "; --jobs 1 DIFFERS"),
                "pass": requests["same_documents"] and requests["one_process_same_documents"],
            }
        )
        targets.append(
            {
                "target": f"coning batch at least {TARGETS['batch_requests_gain']:.0f}x cheaper per "
                "request than separate runs",
                "measured": f"{gain:.0f}x ({requests['batch_ms_per_request']:.1f} ms vs "
                f"{requests['separate_ms_per_request']:.1f} ms per request)",
                "pass": gain >= TARGETS["batch_requests_gain"],
            }
        )
        per = requests["batch_ms_per_request"]
        targets.append(
            {
                "target": f"coning batch: a request in at most {TARGETS['batch_request_ms']:g} ms",
                "measured": f"{per:.2f} ms with {requests['jobs']} worker(s) ({per / TARGETS['batch_request_ms']:.2f}x "
                f"the target; CPU {requests['batch_cpu_ms_per_request']:.2f} ms; beyond the start-up "
                f"{requests['batch_marginal_ms_per_request']:.2f} ms, CPU "
                f"{requests['batch_marginal_cpu_ms_per_request']:.2f} ms); in one process (--jobs 1) "
                f"{requests['one_process_ms_per_request']:.2f} ms",
                "pass": per <= TARGETS["batch_request_ms"],
            }
        )
    return targets


def sixdof_timing(duration: float = 0.5, runs: int = 3) -> dict:
    """Seconds to simulate ``duration`` s of the paper's bullet in 6-DoF (one flight, the default step)."""
    from coning import profile, sixdof, solution, trajectory

    prof = profile.load(None)
    model = solution.model(prof)
    shot = solution.shot(prof)
    b = prof.bullet
    body = sixdof.Body(mass=b.mass, diameter=b.diameter, ix=model.ix, iy=model.iy)
    launch = sixdof.launch_of(prof, trajectory.zero_elevation(shot), 0j, 0j)
    aero, _ = sixdof.aero_from_model(model)
    env = sixdof.environment_of(shot)
    times = []
    for _ in range(runs):
        t0 = time.perf_counter()
        sixdof.simulate(body, launch, env, aero, duration=duration)
        times.append(time.perf_counter() - t0)
    return {"duration_s": duration, "median_s": statistics.median(times), "runs": runs}


def print_report(res: dict) -> None:
    m = res["machine"]
    print(
        f"coning benchmark, {res['when']}: {m['nproc']} x {m['cpu']}, Python {m['python']}, "
        f"numpy {m['versions']['numpy']}"
    )
    v = m["versions"]
    print(
        f"peers: py-ballisticcalc {v['py-ballisticcalc']} (exts {v['py-ballisticcalc.exts']}), "
        f"ballistics-engine {v['ballistics-engine']}; load average at start "
        f"{m['load_average_start'][0]:.2f}, at end {m['load_average_end'][0]:.2f}"
    )
    if res.get("single_shot"):
        print(
            "\nsingle shot, zero + table to 1000 yd (median µs; coning/peer < 1: coning is faster; paired = the "
            "median of the per-round ratios)"
        )
        ours = res["single_shot"]["coning"]["median_us"]
        print(f"  {'solver':38} {'µs':>9} {'coning/peer':>12} {'paired':>8}")
        for name, v in sorted(res["single_shot"].items(), key=lambda kv: kv[1]["median_us"]):
            tag = "" if v["compiled"] or name == "coning" else " (pure Python)"
            paired = f"{v['coning_paired_ratio']:8.2f}" if "coning_paired_ratio" in v else f"{'':8}"
            print(f"  {name + tag:38} {v['median_us']:9.0f} {ours / v['median_us']:12.2f} {paired}")
    b = res.get("batch")
    if b:
        print(f"\nbatch, {b['shots']:,} shots, zero + table each (µs per shot)")
        print(f"  {'coning batch (numpy)':38} {b['coning_us_per_shot']:9.2f}")
        for name, us in b["peers_looping_us_per_shot"].items():
            print(f"  {name + ' (loop)':38} {us:9.1f} {us / b['coning_us_per_shot']:11.0f}x")
    modes = [
        m for m in ("warm", "std dataclasses", "no file cache", "as run here") if m in next(iter(res["cli"].values()))
    ]
    runs = next(iter(res["cli"].values()))["runs"]
    print(
        f"\nstart-up, end to end (median of {runs} round-robin runs, ms; warm = bytecode cached, as after pip "
        "install"
        + "; std dataclasses = warm with CONING_STD_DATACLASSES=1, records.py's saving"
        + "; no file cache = warm, CONING_CACHE=off: the derived values (the ScF fit's flight) computed, as at "
        "a profile's first run"
        + (
            "; as run here = PYTHONDONTWRITEBYTECODE=1, coning compiled at every start"
            if "as run here" in modes
            else ""
        )
        + "; CPU = the process's user + system time, warm)"
    )
    print(f"  {'command':38}" + "".join(f" {m:>12}" for m in modes) + f" {'CPU':>8} {'/ typer':>8}")
    for label, v in res["cli"].items():
        ratio = f" {v['ratio_to_import_typer']:8.2f}" if "ratio_to_import_typer" in v else ""
        print(
            f"  {label:38}"
            + "".join(f" {v[m]:12.1f}" for m in modes)
            + f" {v['cpu_ms']:8.1f}"
            + ratio
            + (f"  ERROR {v['error']}" if "error" in v else "")
        )
    for label in RATIOS:
        v = res["cli"][label]
        if "std dataclasses" in v:
            print(
                f"  {label}: records.py saves {v['std dataclasses'] - v['warm']:.1f} ms of {v['std dataclasses']:.1f}"
            )
        print(
            f"  {label}: {v['median_paired_ratio']:.2f}x `{TYPER}` (median of the per-round ratios; of the "
            f"medians {v['ratio_to_import_typer']:.2f}x; CPU time {v['cpu_ratio_to_import_typer']:.2f}x; without the "
            f"file cache {v['median_paired_ratio_no_file_cache']:.2f}x)"
        )
    for label, ph in res.get("startup_phases", {}).items():
        print(
            f"  split of {label} (warm, in-process): import typer {ph['import_typer_ms']:.1f}, "
            f"import coning.cli {ph['import_coning_cli_ms']:.1f}, the command's click tree {ph['click_tree_ms']:.1f}, "
            f"its work (parsing, its imports, the computation, the output) {ph['work_ms']:.1f} ms"
        )
    rq = res.get("batch_requests")
    if rq:
        print(
            f"\nconing batch, {rq['requests']} requests (tables, jumps, drifts over the bundled profiles) against "
            f"as many separate runs (the batch's medians of {rq['rounds']} runs, each from the same file cache): "
            f"{rq['batch_ms_per_request']:.2f} ms per request in one batch with its "
            f"default {rq['jobs']} worker(s) (CPU {rq['batch_cpu_ms_per_request']:.2f}; beyond the start-up "
            f"{rq['batch_marginal_ms_per_request']:.2f}, CPU {rq['batch_marginal_cpu_ms_per_request']:.2f}); "
            f"{rq['one_process_ms_per_request']:.2f} ms in one process (--jobs 1, CPU "
            f"{rq['one_process_cpu_ms_per_request']:.2f}); {rq['separate_ms_per_request']:.1f} ms per separate run "
            f"(CPU {rq['separate_cpu_ms_per_request']:.1f}); documents "
            + ("the same" if rq["same_documents"] else f"DIFFER at {rq['differ']}")
            + ("" if rq["one_process_same_documents"] else "; --jobs 1 DIFFERS from the default")
        )
    sd = res.get("sixdof")
    if sd:
        print(
            f"\n6-DoF simulation of {sd['duration_s']:g} s of flight (paper's bullet, one flight): "
            f"{sd['median_s']:.2f} s (median of {sd['runs']})"
        )
    if res.get("accuracy_1000yd"):
        print("\nat 1000 yd (docs/physics.md §2: drop 445.66 in, windage 123.62 in, 1048.7 ft/s)")
        print(f"  {'solver':38} {'drop in':>9} {'wind in':>9} {'v ft/s':>9}")
        for name, a in res["accuracy_1000yd"].items():
            print(f"  {name:38} {a['drop_in']:9.2f} {a['windage_in']:9.2f} {a['velocity_fps']:9.1f}")
    print("\ntargets")
    for t in res["targets"]:
        print(f"  [{'pass' if t['pass'] else 'MISS'}] {t['target']}: {t['measured']}")
    if res.get("problems"):
        print("\npeers not measured")
        for p in res["problems"]:
            print(f"  {p}")
    if res.get("startup_imports"):
        print(f"\nwhat {TABLE} imports beyond `import typer` (python -X importtime, warm, median self ms)")
        print("  " + ", ".join(f"{i['module']} {i['self_ms']:.1f}" for i in res["startup_imports"]))


def write_atomic(path: Path, text: str) -> None:
    tmp = path.with_name(path.name + ".tmp")  # ignored by git (.gitignore)
    try:
        with open(tmp, "w", encoding="utf-8") as fh:
            fh.write(text)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def start_up(res: dict, args) -> None:
    """The command-line measurements: start-up ratios, their split, the imports, coning batch."""
    res["cli"] = cli(args.cli_runs)
    warm = cli_environments()["warm"]
    for cmd in CLI_COMMANDS.values():  # fill this environment's bytecode cache
        subprocess.run(cmd, capture_output=True, env=warm)
    res["startup_phases"] = startup_phases(warm)
    res["startup_imports"] = import_costs(warm)
    res["batch_requests"] = batch_requests(warm, args.batch_requests)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--rounds", type=int, default=200, help="round-robin rounds for the single-shot medians")
    ap.add_argument("--batch-shots", type=int, default=10_000)
    ap.add_argument("--cli-runs", type=int, default=30, help="round-robin runs of each command line")
    ap.add_argument("--batch-requests", type=int, default=200, help="requests sent to one coning batch")
    ap.add_argument("--start-up", action="store_true", help="only the command-line measurements (no peers)")
    ap.add_argument("--out", type=Path, default=HERE / "results.json")
    args = ap.parse_args(argv)

    res = {"when": datetime.now(timezone.utc).strftime("%Y-%m-%d %H:%M UTC"), "machine": machine()}
    if args.start_up:
        start_up(res, args)
        res["targets"] = evaluate(None, None, res["cli"], res["batch_requests"])
        res["machine"]["load_average_end"] = list(os.getloadavg())
        print_report(res)
        out = args.out.with_name("results-start-up.json") if args.out == HERE / "results.json" else args.out
        write_atomic(out, json.dumps(res, indent=2, ensure_ascii=False) + "\n")
        print(f"\nwrote {out}")
        return 0

    problems: list[str] = []
    solvers = dict(peers.setup_coning())
    for setup in (peers.setup_py_ballisticcalc, peers.setup_ballistics_engine):
        try:
            solvers.update(setup())
        except peers.PeerMissing as exc:
            problems.append(f"{exc} (pip install -e '.[bench]')")
    res["shot"] = {
        "bullet": ".308 168 gr G7 0.223, 1.215 in",
        "mv_fps": peers.MV_FPS,
        "zero_yd": peers.ZERO_YD,
        "sight_height_in": peers.SIGHT_IN,
        "wind": "10 mph full value from the left",
        "atmosphere": "ICAO sea level, 0 % RH",
        "rows_yd": list(peers.RANGES_YD),
    }
    single, rows = single_shot(solvers, args.rounds, problems)
    res["single_shot"] = single

    fastest = {}
    for peer in ("py-ballisticcalc", "ballistics-engine"):
        compiled = {n: v["median_us"] for n, v in single.items() if n.startswith(peer) and v["compiled"]}
        if compiled:
            best = min(compiled, key=compiled.get)
            fastest[best] = solvers[best]
    res["single_shot_fastest_peer_engines"] = list(fastest)
    res["batch"] = batch(args.batch_shots, fastest)

    drop, wind, vel = peers.coning_batch([peers.MV_FPS])
    acc = {
        "coning": at_1000(rows["coning"]),
        "coning batch": {
            "drop_in": float(drop[0, -1]),
            "windage_in": float(wind[0, -1]),
            "velocity_fps": float(vel[0, -1]),
        },
    }
    acc.update({n: at_1000(r) for n, r in rows.items() if n != "coning"})
    res["accuracy_1000yd"] = acc
    res["reference_1000yd"] = peers.REFERENCE_1000

    res["sixdof"] = sixdof_timing()
    start_up(res, args)
    res["targets"] = evaluate(single, res["batch"], res["cli"], res["batch_requests"])
    sd = res["sixdof"]["median_s"]
    res["targets"].append(
        {
            "target": f"6-DoF: 0.5 s of flight in at most {TARGETS['sixdof_s']:g} s",
            "measured": f"{sd:.3f} s ({sd / TARGETS['sixdof_s']:.2f}x the target; no peer: a time, not a ratio, "
            "so it moves with the load)",
            "pass": sd <= TARGETS["sixdof_s"],
        }
    )
    ref = peers.REFERENCE_1000["drop_in"]
    drop = acc["coning"]["drop_in"]
    res["targets"].append(
        {
            "target": f"single shot: the 1000 yd drop within {TARGETS['drop_tolerance_in']} in of docs/physics.md §2's",
            "measured": f"{drop:.3f} in vs {ref:.2f} in ({drop - ref:+.3f} in)",
            "pass": abs(drop - ref) <= TARGETS["drop_tolerance_in"],
        }
    )
    res["problems"] = problems
    res["machine"]["load_average_end"] = list(os.getloadavg())
    print_report(res)
    write_atomic(args.out, json.dumps(res, indent=2, ensure_ascii=False) + "\n")
    print(f"\nwrote {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
